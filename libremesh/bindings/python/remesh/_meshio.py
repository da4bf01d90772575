"""Conversion to and from meshio.Mesh (meshio is imported on first use)."""

import numpy as np

from ._io import Mesh
from ._arrays import as_points, as_tets

__all__ = ["from_meshio", "to_meshio"]

# Cell-data names that meshio's readers use for region labels and markers.
_LABEL_KEYS = ("label", "region", "marker", "boundary_marker", "medit:ref", "gmsh:physical", "cell_tags")


def _labels(mesh, block_index):
    for key in _LABEL_KEYS:
        if key in mesh.cell_data:
            return np.asarray(mesh.cell_data[key][block_index]).astype(np.int32).ravel()
    return None


def from_meshio(mesh) -> Mesh:
    """The tetrahedra of a meshio.Mesh as a remesh.Mesh.

    Tets come from the "tetra" blocks ("tetra10": their corner vertices),
    marked faces from the "triangle" blocks; labels and markers from a cell
    array named label, region, marker, medit:ref or gmsh:physical."""
    points = np.asarray(mesh.points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"mesh.points: need 3-D points, got shape {points.shape}")
    tets, labels, faces, markers = [], [], [], []
    for i, block in enumerate(mesh.cells):
        if block.type in ("tetra", "tetra10"):
            tets.append(np.asarray(block.data)[:, :4])
            labels.append(_labels(mesh, i))
        elif block.type == "triangle":
            faces.append(np.asarray(block.data))
            markers.append(_labels(mesh, i))
    if not tets:
        raise ValueError("mesh: has no tetra cells")
    tet_labels = np.concatenate(labels) if all(lab is not None for lab in labels) else None
    face_array = np.concatenate(faces) if faces else None
    face_markers = np.concatenate(markers) if faces and all(m is not None for m in markers) else None
    if face_array is not None and face_markers is None:
        face_array = None  # unmarked triangles carry nothing the library uses
    points = as_points(points, "mesh.points")
    return Mesh(points, as_tets(np.concatenate(tets), len(points), "mesh tetra cells"), tet_labels, None,
                None if face_array is None else as_tets(face_array, len(points), "mesh triangle cells", 3),
                face_markers)


def to_meshio(points, tets=None, *, cell_data=None, point_data=None, tet_labels=None):
    """A meshio.Mesh of the tets (one "tetra" block).

    ``points`` may also be a remesh.Mesh (then ``tets`` is omitted);
    ``cell_data`` / ``point_data``: {name: array with one value or row per tet / point}."""
    import meshio

    if isinstance(points, Mesh):
        mesh = points
        points, tets = mesh.points, mesh.tets
        tet_labels = mesh.tet_labels if tet_labels is None else tet_labels
    points = as_points(points)
    tets = as_tets(tets, len(points))
    cells = {name: [np.asarray(v)] for name, v in (cell_data or {}).items()}
    if tet_labels is not None:
        cells.setdefault("label", [np.asarray(tet_labels, dtype=np.int32)])
    return meshio.Mesh(points, [("tetra", tets)], point_data=dict(point_data or {}), cell_data=cells)
