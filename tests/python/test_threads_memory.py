"""The GIL is released while the library works, and steps do not leak."""

import threading
import time

import numpy as np

import remesh
from conftest import rss_bytes, twisted


def test_step_runs_while_another_thread_runs(data_dir):
    mesh = remesh.read(data_dir / "ball2k.node")
    m = remesh.DynamicMesher(mesh.points, mesh.tets)
    done = threading.Event()
    seconds = {}

    def work():
        # Twisted back and forth (steps of a few sub-steps, 0.04-0.1 s each)
        # until the library has run long enough to tell.
        t0 = time.perf_counter()
        try:
            for k in range(40):
                m.step(twisted(m.points, 180.0 if k % 2 == 0 else -180.0))
                if time.perf_counter() - t0 > 0.3:
                    break
            seconds["step"] = time.perf_counter() - t0
        finally:
            done.set()

    worker = threading.Thread(target=work)
    ticks = 0
    worker.start()
    while not done.is_set():  # pure-Python work: runs only while the step does not hold the GIL
        ticks += 1
        time.sleep(0)
    worker.join()
    assert seconds["step"] > 0.05, "the steps are too short to tell"
    # With the GIL held through the step, the loop would get only the few
    # ticks of the interpreter's switch interval (5 ms) around it.
    assert ticks > 1000 * seconds["step"], (ticks, seconds)


def test_two_threads_share_one_mesher(cube1k):
    m = remesh.DynamicMesher(cube1k.points, cube1k.tets)
    pos = twisted(cube1k.points, 60.0)
    results, errors = [], []

    def go():
        try:
            results.append(m.improve())
        except Exception as e:  # noqa: BLE001 - recorded for the assertion
            errors.append(e)

    threads = [threading.Thread(target=go) for _ in range(4)]
    m.step(pos)
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(results) == 4


def test_a_thousand_steps_do_not_grow_memory(cube1k):
    m = remesh.DynamicMesher(cube1k.points, cube1k.tets)
    rest = m.improve().points
    strain = np.zeros((len(m.tets), 9))
    rng = np.random.default_rng(0)
    growth, repaired = [], 0
    for step in range(1000):
        # Jitter about the rest shape (deterministic): some 65 of the steps repair.
        r = m.step(rest + 0.008 * rng.standard_normal(rest.shape))
        repaired += r.status != "unchanged"
        strain = r.tet_map @ strain + 1.0
        rest = r.vertex_map @ rest
        if step == 199:
            base = rss_bytes()
        if step >= 200 and step % 100 == 99:
            growth.append(rss_bytes() - base)
    assert repaired > 50
    # A leak of one step's arrays (~100 kB) would add up to ~80 MB.
    assert max(growth) < 8 * 2**20, growth
