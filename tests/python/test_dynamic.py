"""remesh.DynamicMesher: steps, transfer maps as scipy.sparse matrices."""

import numpy as np
import pytest
import scipy.sparse

import remesh
from conftest import tet_volumes, twisted


@pytest.fixture(scope="module")
def bar(data_dir):
    return remesh.read(data_dir / "bar_delaunay.node")


@pytest.mark.parametrize("boundary", ["constrained", "fixed"])
def test_maps_over_a_twist(bar, boundary):
    # Both boundary modes keep the domain exactly, so sum(V * f) is conserved.
    m = remesh.DynamicMesher(bar.points, bar.tets, min_angle=15, max_angle=160, boundary=boundary)
    r = m.improve()
    rest = r.points
    rng = np.random.default_rng(1)
    strain = rng.standard_normal((len(r.tets), 9))     # per-tet state, 9 columns
    velocity = rng.standard_normal((len(rest), 3))     # per-vertex state
    repaired = 0
    for step in range(1, 21):
        pos = twisted(rest, 9.0 * step)
        before = tet_volumes(pos, m.tets) @ strain
        r = m.step(pos)
        assert isinstance(r.tet_map, scipy.sparse.csr_matrix) and isinstance(r.vertex_map, scipy.sparse.csr_matrix)
        assert r.tet_map.shape == (len(r.tets), len(strain))
        assert r.vertex_map.shape == (len(r.points), len(rest))
        np.testing.assert_allclose(r.tet_map.sum(axis=1), 1.0, rtol=0, atol=1e-12)
        np.testing.assert_allclose(r.vertex_map.sum(axis=1), 1.0, rtol=0, atol=1e-12)
        np.testing.assert_allclose(r.tet_map @ np.full(strain.shape[0], 2.5), 2.5, rtol=0, atol=1e-12)
        np.testing.assert_allclose(r.vertex_map @ np.full((len(rest), 3), -1.0), -1.0, rtol=0, atol=1e-12)
        strain = r.tet_map @ strain
        after = tet_volumes(r.points, r.tets) @ strain
        np.testing.assert_allclose(after, before, rtol=1e-10, atol=0)
        # Barycentric vertex weights reproduce linear fields: the positions themselves.
        np.testing.assert_allclose(r.vertex_map @ pos, r.points, rtol=0, atol=1e-10)
        velocity = r.vertex_map @ velocity
        rest = r.vertex_map @ rest
        assert velocity.shape == (len(r.points), 3)
        assert r.stats["inverted_after"] == 0 and (tet_volumes(r.points, r.tets) > 0).all()
        assert r.changed_tets.dtype == bool and r.changed_tets.shape == (len(r.tets),)
        if r.status == remesh.StepStatus.REPAIRED:
            repaired += 1
            assert r.stats["remeshed_volume"] > 0 and r.changed_tets.any()
            assert r.stats["min_dihedral"] >= 15 - 1e-9 and r.stats["max_dihedral"] <= 160 + 1e-9
        np.testing.assert_array_equal(m.points, r.points)
        np.testing.assert_array_equal(m.tets, r.tets)
        assert r.stats["cumulative_remeshed_volume"] == pytest.approx(m.cumulative_remeshed_volume)
    assert repaired > 0  # the twist did make the mesher remesh


def test_step_result_and_status(cube1k):
    m = remesh.DynamicMesher(cube1k.points, cube1k.tets)
    assert m.improve().status == "repaired"  # cube1k has dihedral angles below 10 degrees
    r = m.step(m.points)
    assert r.status == "unchanged" and r.status is remesh.StepStatus.UNCHANGED and r.identity
    assert (r.tet_map != scipy.sparse.identity(len(r.tets))).nnz == 0
    assert r.points.dtype == np.float64 and r.tets.dtype == np.int32 and r.fixed.dtype == bool
    assert set(r.stats) >= {"step", "bad_tets_before", "bad_tets_after", "inverted_before", "inverted_after",
                            "tets_changed", "tets", "vertices", "min_dihedral", "max_dihedral", "remeshed_volume",
                            "cumulative_remeshed_volume", "seconds", "operations", "substeps"}
    assert "unchanged" in repr(r)


def test_step_displacements_and_fixed(cube1k):
    p, t = cube1k.points, cube1k.tets
    d = 0.3 * np.sin(3 * p[:, [1, 2, 0]])
    a = remesh.DynamicMesher(p, t).step(p + d)
    b = remesh.DynamicMesher(p, t).step_displacements(d)
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.tets, b.tets)
    # Fixed vertices follow the given positions but are never smoothed or removed.
    fixed = p[:, 0] < 0.3
    m = remesh.DynamicMesher(p, t, fixed=fixed)
    np.testing.assert_array_equal(m.fixed, fixed)
    r = m.step(p + d)
    kept = r.vertex_map[:, np.flatnonzero(fixed)]
    assert r.fixed.sum() == fixed.sum() and kept.nnz >= fixed.sum()
    np.testing.assert_array_equal(r.points[r.fixed], (p + d)[fixed])
    m.set_fixed(0, False)
    assert not m.fixed[0]
    m.set_fixed(np.ones(len(r.points), bool))
    assert m.fixed.all()


def test_substeps(cube1k):
    # A move that inverts tets on the straight line goes in safe sub-steps.
    def mesher(**kw):
        m = remesh.DynamicMesher(cube1k.points, cube1k.tets, **kw)
        m.improve()
        return m

    m = mesher(max_substeps=32)
    far = twisted(m.points, 150.0)
    old_tets = len(m.tets)
    r = m.step(far)
    assert r.stats["substeps"] > 1 and r.stats["inverted_before"] == 0 and r.stats["inverted_after"] == 0
    assert r.tet_map.shape[1] == old_tets and r.vertex_map.shape[1] == len(far)
    one = mesher(max_substeps=1).step(far)
    assert one.stats["substeps"] == 1 and one.stats["inverted_before"] > 0


def test_without_maps_and_other_schedules(cube1k):
    p, t = cube1k.points, cube1k.tets
    r = remesh.DynamicMesher(p, t, transfer_maps=False).step(twisted(p, 40.0))
    assert r.tet_map is None and r.vertex_map is None
    r = remesh.DynamicMesher(p, t, schedule="none").step(twisted(p, 40.0))
    assert len(r.tets) == len(t)
    messages = []
    m = remesh.DynamicMesher(p, t, logger=lambda level, msg: messages.append(level), log_level="debug",
                             size="1x", min_volume_length=0.001, threads=1, passes="sequential")
    m.step(twisted(p, 40.0))
    assert messages
