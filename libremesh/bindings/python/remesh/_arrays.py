"""Argument checks shared by the API: NumPy arrays in the dtypes and shapes
the extension takes, with errors that name the argument."""

import numpy as np

__all__ = ["as_points", "as_tets", "as_int_vector"]


def as_points(a, name="points", rows=None):
    """``a`` as a C-contiguous float64 (n, 3) array (no copy when it already is one)."""
    try:
        arr = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: cannot be read as float64 coordinates ({e})") from None
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name}: need an array of shape (n, 3), got shape {arr.shape}")
    if rows is not None and arr.shape[0] != rows:
        raise ValueError(f"{name}: need {rows} rows (one per vertex), got {arr.shape[0]}")
    finite = np.isfinite(arr)
    if not finite.all():
        row = int(np.flatnonzero(~finite.all(axis=1))[0])
        raise ValueError(f"{name}: row {row} is not finite: {arr[row].tolist()}")
    return np.ascontiguousarray(arr)


def _as_indices(a, name, columns):
    arr = np.asarray(a)
    if arr.dtype.kind == "f" and arr.size and np.isfinite(arr).all() and (arr == np.round(arr)).all():
        arr = arr.astype(np.int64)
    elif arr.dtype.kind == "f" and not arr.size:
        arr = arr.astype(np.int64)
    if arr.dtype.kind not in "iu":
        raise ValueError(f"{name}: need integer vertex indices, got dtype {arr.dtype}")
    if columns is None:
        if arr.ndim != 1:
            raise ValueError(f"{name}: need a 1-D array, got shape {arr.shape}")
    elif arr.ndim != 2 or arr.shape[1] != columns:
        raise ValueError(f"{name}: need an array of shape (m, {columns}), got shape {arr.shape}")
    return arr


def as_tets(a, vertices, name="tets", columns=4):
    """``a`` as a C-contiguous int32 (m, columns) array whose entries index
    ``vertices`` points."""
    arr = _as_indices(a, name, columns)
    if arr.size:
        bad = (arr < 0) | (arr >= vertices)
        if bad.any():
            row, col = (int(i) for i in np.argwhere(bad)[0])
            raise ValueError(
                f"{name}: row {row} refers to vertex {int(arr[row, col])}, not in [0, {vertices})")
    return np.ascontiguousarray(arr, dtype=np.int32)


def as_int_vector(a, length, name):
    """``a`` as an int32 vector of ``length`` entries, or None."""
    if a is None:
        return None
    arr = _as_indices(a, name, None)
    if arr.shape[0] != length:
        raise ValueError(f"{name}: need {length} entries, got {arr.shape[0]}")
    return np.ascontiguousarray(arr, dtype=np.int32)
