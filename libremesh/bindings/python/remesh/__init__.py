"""libremesh for Python: improve tetrahedral meshes and keep them good while
they deform.

    points, tets = remesh.read("cube.node")[:2]
    print(remesh.quality(points, tets)["min_dihedral"])
    points, tets, stats = remesh.improve(points, tets, min_angle=30)

    mesher = remesh.DynamicMesher(points, tets, min_angle=10, max_angle=170)
    r = mesher.step(new_positions)
    strain = r.tet_map @ strain        # per-tet state, any number of columns
    velocity = r.vertex_map @ velocity  # per-vertex state

Arrays: float64 (n, 3) points and integer (m, 4) tets (other dtypes are
converted). Errors: ValueError naming the argument for bad arrays;
remesh.InvalidMeshError and remesh.OptionError (ValueError subclasses),
remesh.IoError (an OSError) from the library. See docs/python.md.
"""

from ._remesh import Error, InvalidMeshError, IoError, OptionError, openmp_enabled
from ._io import Mesh, read, write
from ._meshio import from_meshio, to_meshio
from ._quality import quality
from ._improve import improve
from ._dynamic import DynamicMesher, StepResult, StepStatus

__all__ = [
    "Error", "InvalidMeshError", "IoError", "OptionError",
    "Mesh", "read", "write", "from_meshio", "to_meshio",
    "quality", "improve",
    "DynamicMesher", "StepResult", "StepStatus",
    "openmp_enabled",
]
