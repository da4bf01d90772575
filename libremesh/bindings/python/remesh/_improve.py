"""Static mesh improvement: the schedule behind `remesh improve`."""

import json
from typing import Callable, Optional, Tuple

import numpy as np

from . import _remesh
from ._arrays import as_points, as_tets

__all__ = ["improve"]


def improve(points, tets, *,
            min_angle: Optional[float] = None, max_angle: Optional[float] = None,
            measure: str = "biasedminsine", bias: float = 0.7,
            boundary: str = "constrained", quadric_offset: float = 0.8, quadric_scale: float = 500.0,
            hausdorff: float = 1e-3, hausdorff_abs: bool = False, feature_angle: float = 45.0,
            time_limit: Optional[float] = None, min_relative_gain: float = 0.01,
            smoothing: bool = True, edge_removal: bool = True, face_removal: bool = True,
            multi_face_removal: bool = True, flip22: bool = True, boundary_edge_removal: bool = True,
            contraction: bool = True, insertion: bool = True, boundary_insertion: bool = True,
            resize_escape: bool = True, goal_focus: bool = True, smooth_past_goal: bool = False,
            size=None, size_field: Optional[str] = None, size_array: Optional[str] = None,
            size_ramp: Optional[str] = None, size_point: Optional[str] = None,
            size_range: Optional[Tuple[float, float]] = None, size_relax: Optional[float] = None,
            keep_sizes: bool = False, size_phase: bool = True,
            tensor=None, tensor_sizes: bool = True, tensor_stages: int = 1,
            seed: int = 0, passes: str = "auto", threads: int = 0, check: bool = False,
            progress: Optional[Callable[[str, float, str], Optional[bool]]] = None,
            logger: Optional[Callable[[str, str], None]] = None, log_level: str = "info",
            ) -> Tuple[np.ndarray, np.ndarray, dict]:
    """Improve a tet mesh: smoothing, flips, edge and multi-face removal,
    contraction and insertion push the worst tets to high quality.

    Returns ``(points, tets, stats)``: the new (n', 3) float64 points, the
    (m', 4) int32 tets (positively oriented) and the run's statistics (the
    dict ``remesh improve --stats`` writes: before, after, passes,
    operations, stop_reason, ...). The output does not depend on ``threads``.

    Every keyword is the ``remesh improve`` flag of the same name
    (``--no-edge-removal`` is ``edge_removal=False``):

    min_angle, max_angle: stop once every dihedral angle is within them (degrees).
    measure: objective, minsine | biasedminsine | vlrms3 | radiusratio | sqrtradiusratio;
    bias: factor on obtuse-angle sines of biasedminsine.
    boundary: fixed | constrained (along flat facets and straight ridges) | quadric;
    quadric_offset, quadric_scale: alpha and beta of quadric smoothing.
    hausdorff (with boundary="hausdorff"): the surface may move and be
    re-triangulated within this distance of the input surface, both ways, as
    a fraction of the input's bounding-box diagonal (hausdorff_abs=True: a
    length); feature_angle: edges folding by more than this (degrees) are
    kept as features. stats["surface"] reports the measured distances, the
    volume change and the features found.
    time_limit: seconds (checked between operations). min_relative_gain: on meshes
    of >= 2000 tets a round must raise the worst quality or the thresholded
    means by this fraction of their rise so far.
    smoothing ... boundary_insertion: switch single operations off;
    resize_escape: at a plateau outside 40-140 degrees retry from a
    size-regularized mesh. goal_focus: with min_angle/max_angle, work first
    on the tets that miss the goal (ImproveTuning::goal_focus);
    smooth_past_goal: with min_angle/max_angle, smooth every vertex to its
    optimum instead of stopping once its tets meet the goal (slower; a
    margin beyond the goal for meshes that will deform).
    size: size control, the ideal edge length: a number, a spec string as
    ``--size`` ("2x" = twice the median edge, "ramp:x:0.1:0.3",
    "point:X,Y,Z:NEAR:FAR:R"), one value per vertex, or a callable point -> length;
    size_field: a file of per-vertex lengths (size_array: its .vtu point array);
    size_ramp / size_point: the ``--size-ramp`` / ``--size-point`` specs;
    size_range: (s, l), acceptable lengths as multiples of the ideal one;
    size_relax: the desperation pass may create lengths in [s/F, F*l];
    keep_sizes: no coarsening or refining, limits around the median input
    edge; size_phase=False: only limit lengths, no refine/coarsen phase.
    tensor: anisotropy E(x): a spec string as ``--tensor`` ("stretch:x:3",
    "sink", ...), a 3x3 array, (n, 3, 3) per-vertex tensors or a callable
    point -> 3x3; tensor_sizes=False: no isotropic-space size control;
    tensor_stages: approach E in N stages (0 = auto).
    seed: renumber the mesh by a permutation from seed first (0 = none).
    passes: auto | sequential | speculative. threads: 0 = all cores.
    check: run the consistency checker after every pass (slow).
    progress: called after every pass as progress(stage, fraction, status);
    returning False stops the run (the mesh so far is returned).
    logger: called as logger(level, message) for the library's messages of
    at least log_level (debug | info | warning | error).

    The GIL is released while the library works (callbacks take it back).
    Raises ValueError naming the argument for bad arrays,
    remesh.InvalidMeshError for an invalid mesh (folds, degenerate tets) and
    remesh.OptionError for impossible options."""
    points = as_points(points)
    tets = as_tets(tets, len(points))
    has_size = any(v is not None for v in (size, size_field, size_ramp, size_point))
    if size_range is not None and not (has_size or keep_sizes or tensor is not None):
        raise _remesh.OptionError("size_range: needs size, size_field, size_ramp, size_point, keep_sizes or tensor")
    if not size_phase and not (has_size or tensor is not None):
        raise _remesh.OptionError("size_phase=False: needs a size target or tensor")
    if (not tensor_sizes or tensor_stages != 1) and tensor is None:
        raise _remesh.OptionError("tensor_sizes, tensor_stages: need tensor")
    options = dict(
        min_angle=min_angle, max_angle=max_angle, measure=measure, bias=bias, boundary=boundary,
        quadric_offset=quadric_offset, quadric_scale=quadric_scale, hausdorff=hausdorff,
        hausdorff_abs=hausdorff_abs, feature_angle=feature_angle, time_limit=time_limit,
        min_relative_gain=min_relative_gain, smoothing=smoothing, edge_removal=edge_removal,
        face_removal=face_removal, multi_face_removal=multi_face_removal, flip22=flip22,
        boundary_edge_removal=boundary_edge_removal, contraction=contraction, insertion=insertion,
        boundary_insertion=boundary_insertion, resize_escape=resize_escape, goal_focus=goal_focus,
        smooth_past_goal=smooth_past_goal, size=size,
        size_field=None if size_field is None else str(size_field), size_array=size_array,
        size_ramp=size_ramp, size_point=size_point,
        size_range=None if size_range is None else tuple(float(x) for x in size_range),
        size_relax=size_relax, keep_sizes=keep_sizes, size_phase=size_phase, tensor=tensor,
        tensor_sizes=tensor_sizes, tensor_stages=tensor_stages, seed=seed, passes=passes,
        threads=threads, check=check)
    if seed < 0:
        raise _remesh.OptionError(f"seed: need a number >= 0, got {seed}")
    new_points, new_tets, stats = _remesh.improve(points, tets, options, progress, logger, log_level)
    return new_points, new_tets, json.loads(stats)
