"""Whole-mesh quality, as `remesh quality --json` reports it."""

import json

from . import _remesh
from ._arrays import as_points, as_tets

__all__ = ["quality"]


def quality(points, tets, *, measure: str = "biasedminsine", bias: float = 0.7, tensor=None,
            threads: int = 0) -> dict:
    """Quality summary of a mesh: a dict with the keys of ``remesh quality --json``.

    tets, vertices, min_dihedral, max_dihedral (degrees), inverted,
    worst_minsine, worst_biasedminsine, worst_vlrms3, worst_radiusratio,
    worst_sqrtradiusratio, volume, histogram (90 bins of 2 degrees),
    thresholds, thresholded_means (of ``measure``), measure, and tensor (its
    description) when ``tensor`` is given.

    measure: minsine | biasedminsine | vlrms3 | radiusratio | sqrtradiusratio.
    bias: factor on obtuse-angle sines of biasedminsine.
    tensor: anisotropy, angles and measures in isotropic space: a spec string
    as ``--tensor`` (e.g. "stretch:x:3"), a 3x3 array, an (n, 3, 3) array of
    per-vertex tensors or a callable point -> 3x3 array.
    threads: 0 = all cores; the result is the same for any count."""
    points = as_points(points)
    tets = as_tets(tets, len(points))
    options = dict(measure=measure, bias=bias, tensor=tensor, threads=threads)
    return json.loads(_remesh.quality(points, tets, options))
