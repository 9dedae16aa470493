# SPDX-License-Identifier: GPL-2.0-or-later
"""The GIL is released: two threads decomposing at once take about half the serial time."""

import os
import threading
import time

import numpy as np
import pytest

import sift

N = 400_000


def signal_of(seed):
    rng = np.random.default_rng(seed)
    t = np.arange(N) / 1e4
    return np.sin(2 * np.pi * 120 * t) + 0.5 * np.sin(2 * np.pi * 13 * t) + 0.1 * rng.standard_normal(N)


def timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
def test_two_threads_take_about_half_the_serial_time():
    xs = [signal_of(1), signal_of(2)]
    sift.emd(xs[0][:1000])  # warm the plan caches

    def serial():
        for x in xs:
            sift.emd(x, max_imfs=6)

    def concurrent():
        threads = [threading.Thread(target=sift.emd, args=(x,), kwargs=dict(max_imfs=6))
                   for x in xs]
        for th in threads:
            th.start()
        for th in threads:
            th.join()

    # Best of three each, so that another process on the machine does not decide it.
    ratios = []
    for _ in range(3):
        s, c = timed(serial), timed(concurrent)
        ratios.append(c / s)
        if c / s <= 0.75:
            break
    if min(ratios) > 0.75 and os.getloadavg()[0] > (os.cpu_count() or 1) - 0.5:
        # Other processes hold the cores: two threads cannot get two of them. (That the GIL is
        # released is checked regardless, below.)
        pytest.skip(f"machine busy (load {os.getloadavg()[0]:.1f}): ratios {ratios}")
    assert min(ratios) <= 0.75, ratios


def test_the_gil_is_released_while_decomposing():
    # Python keeps running in the main thread while another thread decomposes: with the GIL
    # held through the call, the loop below could not turn until the call returned.
    x = signal_of(5)
    started, done = threading.Event(), threading.Event()

    def work():
        started.set()
        sift.emd(x, max_imfs=6)
        done.set()

    th = threading.Thread(target=work)
    th.start()
    started.wait()
    turns = 0
    while not done.is_set():
        turns += 1
    th.join()
    assert turns > 10_000, turns


def test_concurrent_results_equal_serial_ones():
    xs = [signal_of(3)[:50_000], signal_of(4)[:50_000]]
    serial = [sift.emd(x).imfs for x in xs]
    out = [None, None]

    def work(i):
        out[i] = sift.emd(xs[i]).imfs

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert all(np.array_equal(a, b) for a, b in zip(serial, out))
