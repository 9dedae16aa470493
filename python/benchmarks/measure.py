# SPDX-License-Identifier: GPL-2.0-or-later
"""The figures of docs/python.md: binding overhead on sift.emd, two threads against serial,
and sift.batch on 1 and 2 workers. Run with the build's package on the path:

    PYTHONPATH=build/release/python OMP_NUM_THREADS=1 /usr/bin/python3 python/benchmarks/measure.py
"""

import os
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

import sift
from sift import batch


def best(fn, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def signal(n, seed):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 1e4
    return np.sin(2 * np.pi * 120 * t) + 0.5 * np.sin(2 * np.pi * 13 * t) + 0.1 * rng.standard_normal(n)


def overhead(n=100_000, repeat=20):
    """Wall time of the sift.emd call against the decomposition inside it (summary elapsed_s,
    timed in C++ around the same cli::decompose the program runs), call by call: what the
    binding adds (argument checks, views, the summary) whatever else the machine is doing."""
    x = signal(n, 1)
    shares = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        d = sift.emd(x, 1e4)
        wall = time.perf_counter() - t0
        shares.append((wall - d.summary["elapsed_s"]) / d.summary["elapsed_s"])
    k = d.summary["elapsed_s"]
    print(f"emd of {n} samples: decomposition {k * 1e3:.1f} ms; binding overhead median "
          f"{100 * float(np.median(shares)):.3f} %, max {100 * max(shares):.3f} % of it")


def threads(n=100_000):
    xs = [signal(n, 2), signal(n, 3)]

    def serial():
        for x in xs:
            sift.emd(x)

    def concurrent():
        ts = [threading.Thread(target=sift.emd, args=(x,)) for x in xs]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    s, c = best(serial), best(concurrent)
    print(f"two emd of {n} samples: serial {s * 1e3:.0f} ms, two threads {c * 1e3:.0f} ms, "
          f"ratio {c / s:.2f}")


def batch_speed(files=24):
    from distributed import Client, LocalCluster
    with tempfile.TemporaryDirectory() as d:
        indir = Path(d) / "in"
        indir.mkdir()
        for i in range(files):
            sift.write(indir / f"r{i:02d}.npy", {"accel": signal(60_000, i)}, 1e4)
        times = {}
        for workers in (1, 2):
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                client.run(lambda: __import__("sift"))  # import on the workers first
                t0 = time.perf_counter()
                batch.run(indir, Path(d) / f"out{workers}", ["emd"], client=client)
                times[workers] = time.perf_counter() - t0
        print(f"batch of {files} files (emd of 60000 samples each): 1 worker {times[1]:.2f} s, "
              f"2 workers {times[2]:.2f} s, speed-up {times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    for what in sys.argv[1:] or ["overhead", "threads", "batch"]:
        {"overhead": overhead, "threads": threads, "batch": batch_speed}[what]()
