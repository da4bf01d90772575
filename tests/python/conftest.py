"""Fixtures of the Python tests. ctest runs them with PYTHONPATH at the build
tree's package (build/release/python) and REMESH_CLI at the remesh command."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import remesh

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"


@pytest.fixture(scope="session")
def data_dir():
    return DATA


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("REMESH_CLI", str(ROOT / "build" / "release" / "tools" / "remesh"))
    assert os.access(path, os.X_OK), f"the remesh command is not at {path} (set REMESH_CLI)"

    def run(*args):
        out = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
        return out.stdout

    run.quality_json = lambda mesh: json.loads(run("quality", mesh, "--json"))
    return run


@pytest.fixture(scope="session")
def cube1k():
    return remesh.read(DATA / "cube1k.node")


def twisted(points, degrees, axis=0):
    """Points twisted about the bar's long axis by ``degrees`` per unit of length
    along it, times the fraction of the bar's length (the far end turns most)."""
    lo, hi = points[:, axis].min(), points[:, axis].max()
    c = (points.min(axis=0) + points.max(axis=0)) / 2
    a = np.radians(degrees) * (points[:, axis] - lo) / (hi - lo)
    j, k = [i for i in range(3) if i != axis]
    out = points.copy()
    y, z = points[:, j] - c[j], points[:, k] - c[k]
    out[:, j] = c[j] + np.cos(a) * y - np.sin(a) * z
    out[:, k] = c[k] + np.sin(a) * y + np.cos(a) * z
    return out


def tet_volumes(points, tets):
    a, b, c, d = (points[tets[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6.0


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
