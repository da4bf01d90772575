"""remesh.quality and remesh.improve agree with `remesh quality --json` and
`remesh improve`."""

import json

import numpy as np
import pytest

import remesh


def test_quality_is_the_cli_json(cli, data_dir, cube1k):
    q = remesh.quality(cube1k.points, cube1k.tets)
    assert q == cli.quality_json(data_dir / "cube1k.node")
    assert len(q["histogram"]) == 90 and q["inverted"] == 0
    qt = remesh.quality(cube1k.points, cube1k.tets, measure="minsine", tensor="stretch:x:3")
    out = cli("quality", data_dir / "cube1k.node", "--json", "--measure", "minsine", "--tensor", "stretch:x:3")
    assert qt == json.loads(out)
    assert qt["tensor"] and qt["measure"] == "minsine"
    # The same tensor as a 3x3 array or a callable gives the same angles.
    e = np.diag([3.0, 1.0, 1.0])
    for tensor in (e, lambda x: e):
        q2 = remesh.quality(cube1k.points, cube1k.tets, measure="minsine", tensor=tensor)
        assert q2["min_dihedral"] == qt["min_dihedral"]


def test_improve_matches_the_cli(cli, tmp_path, data_dir, cube1k):
    cli("improve", data_dir / "cube1k.node", "-o", tmp_path / "out.node", "--min-angle", 30, "-q")
    expected = remesh.read(tmp_path / "out.node")
    points, tets, stats = remesh.improve(cube1k.points, cube1k.tets, min_angle=30)
    np.testing.assert_array_equal(points, expected.points)
    np.testing.assert_array_equal(tets, expected.tets)
    assert stats["after"]["min_dihedral"] >= 30 or stats["stop_reason"]
    assert stats["before"]["min_dihedral"] == remesh.quality(cube1k.points, cube1k.tets)["min_dihedral"]
    assert remesh.quality(points, tets)["min_dihedral"] == stats["after"]["min_dihedral"]


def test_improve_options_and_sizes(cli, tmp_path, data_dir, cube1k):
    cli("improve", data_dir / "cube1k.node", "-o", tmp_path / "s.node", "--size", "2x", "--no-insertion",
        "--boundary", "fixed", "--passes", "sequential", "-q")
    expected = remesh.read(tmp_path / "s.node")
    points, tets, stats = remesh.improve(cube1k.points, cube1k.tets, size="2x", insertion=False,
                                         boundary="fixed", passes="sequential")
    np.testing.assert_array_equal(points, expected.points)
    np.testing.assert_array_equal(tets, expected.tets)
    assert stats["size"]["field"].startswith("constant") and stats["size"]["phase_ran"]
    assert len(tets) < len(cube1k.tets)  # coarsened toward twice the median edge


def test_progress_and_logger(cube1k):
    calls, messages = [], []
    remesh.improve(cube1k.points, cube1k.tets, progress=lambda *a: calls.append(a),
                   logger=lambda level, m: messages.append((level, m)), log_level="debug")
    assert calls and all(isinstance(s, str) and isinstance(f, float) for s, f, _ in calls)
    assert messages
    # Returning False stops after the first pass; the mesh is still valid.
    stopped = []
    p, t, stats = remesh.improve(cube1k.points, cube1k.tets, progress=lambda *a: stopped.append(a) or False)
    assert len(stopped) == 1 and len(stats["passes"]) == 1
    assert remesh.quality(p, t)["inverted"] == 0

    def boom(*a):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        remesh.improve(cube1k.points, cube1k.tets, progress=boom)
    with pytest.raises(KeyError, match="from the callback"):
        remesh.improve(cube1k.points, cube1k.tets, size=lambda x: boom())


def test_option_errors(cube1k):
    p, t = cube1k.points, cube1k.tets
    with pytest.raises(remesh.OptionError, match="boundary.*'free'"):
        remesh.improve(p, t, boundary="free")
    with pytest.raises(remesh.OptionError, match="measure"):
        remesh.improve(p, t, measure="aspect")
    with pytest.raises(remesh.OptionError, match="passes"):
        remesh.improve(p, t, passes="parallel")
    with pytest.raises(remesh.OptionError, match="min_angle"):
        remesh.improve(p, t, min_angle=80)
    with pytest.raises(remesh.OptionError, match="choose one"):
        remesh.improve(p, t, size=0.1, size_ramp="x:0.1:0.2")
    with pytest.raises(remesh.OptionError, match="size"):
        remesh.improve(p, t, size="3y")
    with pytest.raises(remesh.OptionError, match="tensor"):
        remesh.improve(p, t, tensor="stretch:w:3")
    with pytest.raises(ValueError):
        remesh.improve(p, t, size_range=(2, 1), size=0.1)
    with pytest.raises(TypeError):
        remesh.improve(p, t, no_such_option=1)
    assert issubclass(remesh.OptionError, ValueError)


def test_improve_hausdorff_matches_the_cli_and_reports_the_surface(cli, tmp_path, data_dir):
    mesh = remesh.read(data_dir / "octopus.node")
    cli("improve", data_dir / "octopus.node", "-o", tmp_path / "h.node", "--boundary", "hausdorff",
        "--hausdorff", 2e-3, "--time-limit", 2, "--seed", 1, "-q", "--stats", tmp_path / "h.json")
    cli_stats = json.loads((tmp_path / "h.json").read_text())
    points, tets, stats = remesh.improve(mesh.points, mesh.tets, boundary="hausdorff", hausdorff=2e-3,
                                         time_limit=2, seed=1)
    s = stats["surface"]
    assert s["bound"] == pytest.approx(2e-3 * s["diagonal"])
    assert 0 < s["hausdorff"] <= s["bound"]
    assert s["feature_edges"] == cli_stats["surface"]["feature_edges"] > 0
    # hausdorff=0 is the constrained mode: no surface report.
    _, _, exact = remesh.improve(mesh.points, mesh.tets, boundary="hausdorff", hausdorff=0.0, time_limit=1)
    assert "surface" not in exact
