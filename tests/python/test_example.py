"""examples/python/twist_bar.py runs (a shorter twist) and writes a VTU
series that the remesh command reads with no inverted tet in any frame."""

import os
import pathlib
import subprocess
import sys

import meshio

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python" / "twist_bar.py"


def test_twist_bar_example(tmp_path, cli):
    out = tmp_path / "twist"
    run = subprocess.run([sys.executable, str(EXAMPLE), "-o", str(out), "--twist-degrees", "90",
                          "--twist-time", "0.3", "--release-time", "0.1", "--every", "40"],
                         capture_output=True, text=True, env=dict(os.environ), timeout=600)
    assert run.returncode == 0, run.stderr
    frames = sorted(out.glob("frame_*.vtu"))
    assert len(frames) >= 5 and (out / "twist.pvd").read_text().count("<DataSet") == len(frames)
    first, last = meshio.read(frames[0]), meshio.read(frames[-1])
    assert {"max_strain", "remeshed"} <= set(last.cell_data) and "velocity" in last.point_data
    assert last.cell_data["max_strain"][0].max() > 0  # the bar was strained
    assert abs(last.points - first.points).max() > 0.1  # and moved
    for frame in frames:
        q = cli.quality_json(frame)
        assert q["inverted"] == 0, frame.name
        assert 10 - 1e-9 <= q["min_dihedral"] and q["max_dihedral"] <= 170 + 1e-9, (frame.name, q)
