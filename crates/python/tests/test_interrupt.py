"""Long calls release the GIL and stop at Ctrl-C."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import tetcloud

N = 400_000


@pytest.fixture(scope="module")
def big():
    return np.random.default_rng(41).random((N, 3))


def test_gil_is_released(big):
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    tri = tetcloud.delaunay(big)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # The other thread kept running while the triangulation did.
    assert len(during) > 0.3 * (end - start) / 0.005
    assert tri.npoints == N


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals need the main thread")
def test_ctrl_c_interrupts(big):
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        tetcloud.delaunay(big)
    elapsed = time.perf_counter() - start
    timer.join()
    # Well before the triangulation could have finished (about a second here).
    assert elapsed < 0.6
    time.sleep(1.5)  # let the abandoned worker finish before the next test measures time
