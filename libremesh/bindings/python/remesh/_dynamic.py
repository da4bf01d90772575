"""The step API: a DynamicMesher keeps a deforming mesh within dihedral
bounds and returns transfer maps as scipy.sparse matrices."""

import enum
from dataclasses import dataclass, field
from typing import Callable, Optional, Tuple

import numpy as np
import scipy.sparse

from . import _remesh
from ._arrays import as_points, as_tets

__all__ = ["DynamicMesher", "StepResult", "StepStatus"]


class StepStatus(str, enum.Enum):
    """How a step ended; compares equal to its name ("repaired", ...)."""

    UNCHANGED = "unchanged"            #: every tet was within bounds; the mesh is as given
    REPAIRED = "repaired"              #: bad tets were repaired; every tet is within bounds now
    BOUNDS_NOT_MET = "bounds_not_met"  #: the best valid mesh found; some tets are still out of bounds
    INVERTED_INPUT = "inverted_input"  #: the positions invert tets; inverted tets may remain

    def __str__(self):
        return self.value


@dataclass(repr=False)
class StepResult:
    """What a step returns.

    points (n, 3) float64, tets (m, 4) int32: the new mesh (positive tets);
    fixed (n,) bool; changed_tets (m,) bool: created or reshaped by the step;
    tet_map (m, m_old) and vertex_map (n, n_old): scipy.sparse.csr_matrix
    transfer maps, so that ``field_new = r.tet_map @ field_old`` for a per-tet
    field of any number of columns (rows sum to 1; the tet map conserves
    sum(volume * field) where the domain is kept, the vertex map reproduces
    linear fields); None when the mesher was made with transfer_maps=False.
    vertex_old_tet (n,): the old tet containing each moved or new vertex (-1: 1:1).
    stats: the step's figures (StepStats: bad_tets_before/after,
    inverted_before/after, tets_changed, tets, vertices, min_dihedral,
    max_dihedral, remeshed_volume, cumulative_remeshed_volume, ...,
    seconds, operations, substeps, repair_work; times: the split of seconds
    into motion, scan, boundary, repair and output)."""

    status: StepStatus
    points: np.ndarray
    tets: np.ndarray
    fixed: np.ndarray
    changed_tets: np.ndarray
    tet_map: Optional[scipy.sparse.csr_matrix]
    vertex_map: Optional[scipy.sparse.csr_matrix]
    vertex_old_tet: Optional[np.ndarray]
    identity: bool
    stats: dict = field(default_factory=dict)

    def __repr__(self):
        s = self.stats
        return (f"StepResult(status={self.status.value!r}, tets={len(self.tets)}, vertices={len(self.points)}, "
                f"dihedral={s.get('min_dihedral', 0):.2f}-{s.get('max_dihedral', 0):.2f}, "
                f"substeps={s.get('substeps')})")


def _csr(triplet):
    if not triplet:
        return None
    data, indices, indptr, shape = triplet
    return scipy.sparse.csr_matrix((data, indices, indptr), shape=shape, copy=False)


def _result(d):
    return StepResult(status=StepStatus(d["status"]), points=d["points"], tets=d["tets"], fixed=d["fixed"],
                      changed_tets=d["changed_tets"], tet_map=_csr(d["tet_map"]),
                      vertex_map=_csr(d["vertex_map"]), vertex_old_tet=d["vertex_old_tet"],
                      identity=d["identity"], stats=d["stats"])


class DynamicMesher:
    """Keeps a deforming tet mesh good (reference ch. 8, the step API).

    Each step hands it the vertices' new positions (in the numbering of the
    last step's mesh); it repairs only the tets whose dihedral angles left
    [min_angle, max_angle] and returns the new mesh with transfer maps for
    per-tet and per-vertex state. Positions that would invert a tet are
    reached in safe sub-steps (max_substeps, default 32; 1 = none); valid
    positions are taken at once.

    fixed: per-vertex flags (bool array) of vertices that are never
    smoothed or removed (they still follow the given positions); the tets
    between four fixed vertices may be flipped (only into tets within the
    bounds) unless keep_fixed_tets=True.
    min_angle, max_angle: the dihedral bounds (degrees); min_quality > 0
    bounds quality under ``measure`` instead.
    measure, bias: the objective (default minsine).
    boundary: quadric (default) | constrained | fixed | hausdorff; quadric_offset,
    quadric_scale: alpha, beta; flip_angle: boundary flips across folds of up
    to this many degrees; hausdorff, hausdorff_abs, feature_angle: as in
    remesh.improve, each repair bounded against the surface it starts from.
    smoothing ... boundary_insertion: which operations the repair may use.
    size, size_field, size_array, size_ramp, size_point, keep_sizes,
    size_range: size limits as in remesh.improve.
    tensor: anisotropy as in remesh.improve.
    schedule: dynamic (local repair, default) | static | none.
    transfer_maps: compute the maps (default True).
    passes: auto | sequential | speculative; threads: 0 = all cores (the
    result does not depend on it). check: consistency check after every step.
    max_rounds, topological_mean_gain, min_volume_length, substep_margin,
    max_tet_growth, max_step_work: the repair's tuning knobs (None: the library's defaults,
    DynamicTuning in dynamic.hpp).
    logger: logger(level, message) for the library's messages of at least
    log_level.

    The GIL is released during construction, step, step_displacements and
    improve. One mesher serves one thread at a time (calls from several
    threads take turns). Raises ValueError naming the argument for bad
    arrays, remesh.InvalidMeshError for an invalid mesh, remesh.OptionError
    for impossible options."""

    def __init__(self, points, tets, *, fixed=None,
                 min_angle: float = 10.0, max_angle: float = 170.0, min_quality: float = 0.0,
                 measure: str = "minsine", bias: float = 0.7,
                 boundary: str = "quadric", quadric_offset: float = 0.8, quadric_scale: float = 500.0,
                 flip_angle: float = 20.0,
                 hausdorff: float = 1e-3, hausdorff_abs: bool = False, feature_angle: float = 45.0,
                 smoothing: bool = True, edge_removal: bool = True, face_removal: bool = True,
                 multi_face_removal: bool = True, flip22: bool = True, boundary_edge_removal: bool = True,
                 contraction: bool = True, insertion: bool = True, boundary_insertion: bool = True,
                 size=None, size_field: Optional[str] = None, size_array: Optional[str] = None,
                 size_ramp: Optional[str] = None, size_point: Optional[str] = None,
                 keep_sizes: bool = False, size_range: Optional[Tuple[float, float]] = None,
                 tensor=None, schedule: str = "dynamic", max_substeps: int = 32,
                 transfer_maps: bool = True, passes: str = "auto", threads: int = 0, check: bool = False,
                 keep_fixed_tets: bool = False, max_rounds: Optional[int] = None, topological_mean_gain: Optional[float] = None,
                 min_volume_length: Optional[float] = None, substep_margin: Optional[float] = None,
                 max_tet_growth: Optional[float] = None, max_step_work: Optional[float] = None,
                 logger: Optional[Callable[[str, str], None]] = None, log_level: str = "info"):
        points = as_points(points)
        tets = as_tets(tets, len(points))
        if fixed is not None:
            fixed = np.asarray(fixed)
            if fixed.shape != (len(points),):
                raise ValueError(f"fixed: need one flag per vertex ({len(points)}), got shape {fixed.shape}")
            fixed = fixed.astype(bool).view(np.uint8)
        options = dict(
            min_angle=min_angle, max_angle=max_angle, min_quality=min_quality, measure=measure, bias=bias,
            boundary=boundary, quadric_offset=quadric_offset, quadric_scale=quadric_scale, flip_angle=flip_angle,
            hausdorff=hausdorff, hausdorff_abs=hausdorff_abs, feature_angle=feature_angle,
            smoothing=smoothing, edge_removal=edge_removal, face_removal=face_removal,
            multi_face_removal=multi_face_removal, flip22=flip22, boundary_edge_removal=boundary_edge_removal,
            contraction=contraction, insertion=insertion, boundary_insertion=boundary_insertion, size=size,
            size_field=None if size_field is None else str(size_field), size_array=size_array,
            size_ramp=size_ramp, size_point=size_point, keep_sizes=keep_sizes,
            size_range=None if size_range is None else tuple(float(x) for x in size_range), tensor=tensor,
            schedule=schedule, max_substeps=max_substeps, transfer_maps=transfer_maps, passes=passes,
            threads=threads, check=check, keep_fixed_tets=keep_fixed_tets, max_rounds=max_rounds, topological_mean_gain=topological_mean_gain,
            min_volume_length=min_volume_length, substep_margin=substep_margin, max_tet_growth=max_tet_growth,
            max_step_work=max_step_work)
        self._m = _remesh.DynamicMesher(points, tets, fixed, options, logger, log_level)
        self._vertices = len(points)

    def _run(self, d):
        r = _result(d)
        self._vertices = len(r.points)
        return r

    def step(self, positions) -> StepResult:
        """Move every vertex to positions[i] ((n, 3), the current numbering),
        repair the tets out of bounds and return the new mesh and maps."""
        return self._run(self._m.step(as_points(positions, "positions", self._vertices)))

    def step_displacements(self, displacements) -> StepResult:
        """As step, with positions = current points + displacements."""
        return self._run(self._m.step_displacements(as_points(displacements, "displacements", self._vertices)))

    def improve(self) -> StepResult:
        """Repair at the current positions without moving anything."""
        return self._run(self._m.improve())

    def set_fixed(self, vertex_or_flags, fixed: bool = True) -> None:
        """Mark one vertex (an index) fixed or free, or set every vertex's
        flag from a bool array of one flag per vertex."""
        if np.ndim(vertex_or_flags) == 0:
            if not isinstance(vertex_or_flags, (int, np.integer)) or isinstance(vertex_or_flags, bool):
                raise ValueError(f"vertex: need an index, got {vertex_or_flags!r}")
            self._m.set_fixed_vertex(int(vertex_or_flags), bool(fixed))
        else:
            flags = np.asarray(vertex_or_flags)
            if flags.shape != (self._vertices,):
                raise ValueError(f"fixed: need one flag per vertex ({self._vertices}), got shape {flags.shape}")
            self._m.set_fixed_mask(flags.astype(bool).view(np.uint8))

    @property
    def points(self) -> np.ndarray:
        """The current points (a copy)."""
        return self._m.points

    @property
    def tets(self) -> np.ndarray:
        """The current tets (a copy)."""
        return self._m.tets

    @property
    def fixed(self) -> np.ndarray:
        """Per vertex: True if fixed (a copy)."""
        return self._m.fixed

    @property
    def cumulative_remeshed_volume(self) -> float:
        """Remeshed volume so far, summed over the steps, as a fraction of the
        domain volume (created tets and tets with a smoothed vertex)."""
        return self._m.cumulative_remeshed_volume(True)

    @property
    def cumulative_remeshed_volume_topological(self) -> float:
        """As cumulative_remeshed_volume, created tets only."""
        return self._m.cumulative_remeshed_volume(False)

    def __repr__(self):
        return f"DynamicMesher(vertices={self._vertices})"
