"""Reading and writing meshes in every format of the library (TetGen
.node/.ele/.face, Medit .mesh, VTK XML .vtu, legacy VTK .vtk)."""

import os
from typing import NamedTuple, Optional

import numpy as np

from . import _remesh
from ._arrays import as_int_vector, as_points, as_tets

__all__ = ["Mesh", "read", "write"]


class Mesh(NamedTuple):
    """A tetrahedral mesh as arrays with 0-based indices.

    ``points`` (n, 3) float64, ``tets`` (m, 4) int32, and the optional parts
    (None when absent): ``tet_labels`` (m,) region labels, ``point_markers``
    (n,), ``faces`` (k, 3) marked boundary triangles and ``face_markers`` (k,).
    ``remesh.write(path, *mesh)`` writes it back."""

    points: np.ndarray
    tets: np.ndarray
    tet_labels: Optional[np.ndarray] = None
    point_markers: Optional[np.ndarray] = None
    faces: Optional[np.ndarray] = None
    face_markers: Optional[np.ndarray] = None


def read(path) -> Mesh:
    """Read a mesh; the format follows from the extension (.node/.ele/.face or
    a TetGen base name, .mesh, .vtu, .vtk).

    Raises remesh.IoError (an OSError) naming the file and line of a problem."""
    return Mesh(**_remesh.read(os.fspath(path)))


def write(path, points, tets, tet_labels=None, point_markers=None, faces=None, face_markers=None, *,
          cell_data=None, point_data=None) -> None:
    """Write a mesh atomically; the format follows from the extension.

    ``cell_data`` / ``point_data``: {name: array with one value or row per
    tet / point}, written as VTU arrays (a .vtu path only). Doubles read back
    bit-exactly. Raises ValueError for bad arrays, remesh.IoError when the
    file cannot be written."""
    points = as_points(points)
    tets = as_tets(tets, len(points))
    tet_labels = as_int_vector(tet_labels, len(tets), "tet_labels")
    point_markers = as_int_vector(point_markers, len(points), "point_markers")
    if faces is not None:
        faces = as_tets(faces, len(points), "faces", columns=3)
        face_markers = as_int_vector(face_markers, len(faces), "face_markers")
    for name, arrays, rows in (("cell_data", cell_data, len(tets)), ("point_data", point_data, len(points))):
        for key, values in (arrays or {}).items():
            if np.shape(values)[:1] != (rows,):
                raise ValueError(f"{name}[{key!r}]: need {rows} rows, got shape {np.shape(values)}")
    _remesh.write(os.fspath(path), points, tets, tet_labels, point_markers, faces, face_markers,
                  cell_data, point_data)
