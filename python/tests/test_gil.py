"""Long computations release the GIL (a behaviour check, not a benchmark)."""

import threading
import time

import pytest

import illum

from conftest import EXAMPLES


def busy_scene():
    # The office at 2 cm spacing (300 × 200 points, 200 rows), direct and shadowed light only:
    # about 0.2 s on one thread of an idle core.
    text = (EXAMPLES / "office.toml").read_text().replace("spacing = 0.1", "spacing = 0.02")
    return illum.Scene.from_toml(text, base_dir=EXAMPLES)


def calc(scene, log=None):
    return scene.calc(threads=1, interreflection=False, progress=log)


def test_python_threads_run_while_a_calculation_runs():
    scene = busy_scene()
    done = threading.Event()
    ticks = [0]

    def count():
        while not done.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        t0 = time.perf_counter()
        before = ticks[0]
        calc(scene)
        elapsed = time.perf_counter() - t0
        during = ticks[0] - before
    finally:
        done.set()
        counter.join()
    assert elapsed > 0.02
    # A Python loop makes millions of steps per second; with the GIL held by the
    # calculation it would make almost none (it would get the GIL only at the 0.1 s wake-ups).
    assert during > 100_000 * elapsed, (during, elapsed)


def test_two_calculations_advance_at_the_same_time():
    """Each calculation's progress reports (work done, every 0.1 s) are logged with the time:
    with the GIL held, the second could not start before the first had finished."""
    text = (EXAMPLES / "office.toml").read_text().replace("spacing = 0.1", "spacing = 0.01")
    scene = illum.Scene.from_toml(text, base_dir=EXAMPLES)  # 600 × 400 points: about 1 s
    logs = [[], []]

    def run(k):
        calc(scene, lambda stage, done, total: logs[k].append((time.perf_counter(), done, total)))

    ts = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    a, b = logs
    assert a[-1][1] == a[-1][2] and b[-1][1] == b[-1][2]  # both finished all their work
    # work was done in both while the other was still running
    first_end = min(a[-1][0], b[-1][0])
    assert any(0 < d < tot for _, d, tot in a if _ < first_end) or any(
        0 < d < tot for _, d, tot in b if _ < first_end
    )
    overlap_a = [d for t, d, tot in a if t < b[-1][0] and 0 < d < tot]
    overlap_b = [d for t, d, tot in b if t < a[-1][0] and 0 < d < tot]
    assert overlap_a and overlap_b, "the calculations ran one after the other"
