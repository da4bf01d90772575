"""Bad input gets a ValueError naming the argument (or the library's
exception), never a crash."""

import numpy as np
import pytest

import remesh

TET = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)


def two_tets():
    points = np.vstack([TET, [[1, 1, 1]]])
    return points, np.array([[0, 1, 2, 3], [1, 2, 3, 4]])


API = {
    "quality": lambda p, t: remesh.quality(p, t),
    "improve": lambda p, t: remesh.improve(p, t),
    "DynamicMesher": lambda p, t: remesh.DynamicMesher(p, t),
    "write": lambda p, t: remesh.write("/nonexistent-dir/x.vtu", p, t),
}


@pytest.mark.parametrize("call", API.values(), ids=API.keys())
def test_bad_arrays_name_the_argument(call):
    p, t = two_tets()
    for points, match in ((p[:, :2], "points: .*shape"), (p.ravel(), "points: .*shape"),
                          (np.array([["a", "b", "c"]] * 5), "points: .*float64"),
                          (np.where(np.arange(15).reshape(5, 3) == 7, np.nan, p), "points: row 2 is not finite"),
                          (np.where(np.arange(15).reshape(5, 3) == 3, np.inf, p), "points: row 1 is not finite")):
        with pytest.raises(ValueError, match=match):
            call(points, t)
    for tets, match in ((t[:, :3], "tets: .*shape"), (t + 0.5, "tets: .*integer"),
                        (t.astype(bool), "tets: .*integer"), ([[0, 1, 2, 5]], "tets: row 0 refers to vertex 5"),
                        ([[0, 1, 2, 3], [0, -1, 2, 3]], "tets: row 1 refers to vertex -1")):
        with pytest.raises(ValueError, match=match):
            call(p, tets)


def test_other_dtypes_are_converted():
    p, t = two_tets()
    base = remesh.quality(p, t)
    assert remesh.quality(p.astype(np.float32), t.astype(np.uint16)) == base
    assert remesh.quality(p.tolist(), t.astype(float)) == base  # integral floats are indices
    assert remesh.quality(np.asfortranarray(p), t[:, ::-1][:, ::-1]) == base  # non-contiguous views


def test_invalid_meshes_raise_invalid_mesh_error():
    p, t = two_tets()
    # Inverted and overlapping: the second tet folds back over the first.
    folded = np.vstack([p[:4], [[0.2, 0.2, 0.2]]])
    with pytest.raises(remesh.InvalidMeshError):
        remesh.improve(folded, t)
    with pytest.raises(remesh.InvalidMeshError):
        remesh.DynamicMesher(folded, t)
    # A flat tet and a repeated vertex.
    flat = p.copy()
    flat[4] = [0.5, 0.5, 0.0]
    with pytest.raises(remesh.InvalidMeshError):
        remesh.DynamicMesher(flat, [[0, 1, 2, 4]])
    with pytest.raises(remesh.InvalidMeshError):
        remesh.improve(p, [[0, 1, 2, 2]])
    assert issubclass(remesh.InvalidMeshError, ValueError) and issubclass(remesh.InvalidMeshError, remesh.Error)


def test_step_arguments(cube1k):
    m = remesh.DynamicMesher(cube1k.points, cube1k.tets)
    n = len(cube1k.points)
    with pytest.raises(ValueError, match=f"positions: need {n} rows"):
        m.step(cube1k.points[:-1])
    bad = cube1k.points.copy()
    bad[5, 1] = np.nan
    with pytest.raises(ValueError, match="positions: row 5 is not finite"):
        m.step(bad)
    with pytest.raises(ValueError, match="displacements"):
        m.step_displacements(np.zeros((n, 2)))
    with pytest.raises(ValueError, match="fixed"):
        m.set_fixed(np.zeros(3, bool))
    with pytest.raises(IndexError, match="vertex"):
        m.set_fixed(n)
    with pytest.raises(ValueError, match="fixed"):
        remesh.DynamicMesher(cube1k.points, cube1k.tets, fixed=np.zeros(4, bool))
    with pytest.raises(remesh.OptionError, match="schedule"):
        remesh.DynamicMesher(cube1k.points, cube1k.tets, schedule="local")
    with pytest.raises(remesh.OptionError):
        remesh.DynamicMesher(cube1k.points, cube1k.tets, min_angle=75)
    # The mesher is untouched by the rejected calls.
    assert m.step(cube1k.points).stats["inverted_after"] == 0
