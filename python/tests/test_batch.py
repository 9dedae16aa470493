# SPDX-License-Identifier: GPL-2.0-or-later
"""sift.batch on a LocalCluster of two worker processes: twenty recordings with known tones,
a bad file among them, a rerun that skips what is finished, and a worker killed mid-run."""

import csv
import os
import signal
import threading

import numpy as np
import pytest

import sift
from sift import batch

distributed = pytest.importorskip("distributed")

FS = 2000.0


def make_folder(folder, count=20, bad=True):
    """Recording i: a tone at 25 + 17 i Hz (WAV, CSV or NPY in turn); every fourth that is not
    a WAV (rec04, rec08, rec16) has an rpm channel with the tone as its 2nd order. Returns
    {name: tone Hz}."""
    folder.mkdir()
    rng = np.random.default_rng(5)
    tones = {}
    t = np.arange(int(3 * FS)) / FS
    for i in range(count):
        f = 25.0 + 17.0 * i
        x = 0.5 * np.sin(2 * np.pi * f * t + i) + 0.01 * rng.standard_normal(t.size)
        ext = ("wav", "csv", "npy")[i % 3]
        name = f"rec{i:02d}.{ext}"
        if i % 4 == 0 and ext != "wav":
            rpm = np.full(t.size, 60.0 * f / 2.0)  # order 2 is the tone
            sift.write(folder / name, {"accel": x, "rpm": rpm}, FS)
        else:
            sift.write(folder / name, {"accel": x}, FS)
        tones[name] = f
    if bad:
        (folder / "broken.csv").write_text("time_s,accel\n0,1\n0.0005,not-a-number\n")
    return tones


def read_summary(outdir):
    with open(outdir / "summary.csv") as f:
        return {r["file"]: r for r in csv.DictReader(f)}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def check(rows, tones, outdir):
    summary = read_summary(outdir)
    assert set(summary) == set(tones) | {"broken.csv"}
    assert len(rows) == len(summary)
    for name, f in tones.items():
        r = summary[name]
        assert r["error"] == "", r["error"]
        assert abs(float(r["dominant_hz"]) - f) < 0.5, (name, r["dominant_hz"], f)
        assert float(r["duration_s"]) == pytest.approx(3.0)
        assert float(r["sample_rate_hz"]) == pytest.approx(FS)
        # The tone's mean-square value 0.125 is in the band that holds it.
        band = "band_0_50_hz" if f < 50 else "band_50_200_hz" if f < 200 else "band_200_1000_hz"
        assert float(r[band]) == pytest.approx(0.125, rel=0.05), (name, band)
        if r.get("order_2_amp"):
            assert float(r["order_2_amp"]) == pytest.approx(0.5, rel=0.02)
            assert float(r["order_1_amp"]) < 0.02
    assert sum(1 for r in summary.values() if r.get("order_2_amp")) == 3
    assert "broken.csv" in summary["broken.csv"]["error"]
    assert summary["broken.csv"]["dominant_hz"] == ""


def test_batch_analyses_a_folder_and_skips_on_rerun(tmp_path, client):
    tones = make_folder(tmp_path / "in")
    out = tmp_path / "out"
    rows = batch.run(tmp_path / "in", out, ["dominant", "emd"], client=client)
    check(rows, tones, out)
    assert (out / "rec01.csv.emd.npy").exists() and (out / "rec01.csv.dominant.csv").exists()
    track = sift.read(out / "rec05.npy.dominant.csv")["freq_hz"]
    assert abs(np.median(track) - tones["rec05.npy"]) < FS / 256
    assert not list(out.glob("*.part"))  # no temporary left behind

    # A rerun analyses only what did not finish: the broken file.
    before = {p.name: p.stat().st_mtime_ns for p in out.glob("rec*.summary.json")}
    messages = []
    rows = batch.run(tmp_path / "in", out, ["dominant", "emd"], client=client,
                     log=messages.append)
    assert "20 finished before, 1 to analyse" in messages[0]
    assert before == {p.name: p.stat().st_mtime_ns for p in out.glob("rec*.summary.json")}
    check(rows, tones, out)


def test_a_killed_worker_loses_nothing(tmp_path, client):
    tones = make_folder(tmp_path / "in", bad=True)
    out = tmp_path / "out"
    pids = list(client.run(os.getpid).values())
    killed = []

    def kill_after_first(message):
        # The first finished file: kill one worker process while the others are running.
        if message.startswith("  ") and not killed:
            killed.append(pids[0])
            os.kill(pids[0], signal.SIGKILL)

    rows = batch.run(tmp_path / "in", out, ["emd", "hht", "stft"], client=client,
                     log=kill_after_first)
    assert killed
    check(rows, tones, out)
    assert len(list(out.glob("rec*.summary.json"))) == 20


def test_command_line(tmp_path):
    make_folder(tmp_path / "in", count=3, bad=False)
    code = batch.main([str(tmp_path / "in"), str(tmp_path / "out"), "--workers", "2"])
    assert code == 0
    assert len(read_summary(tmp_path / "out")) == 3
    assert batch.main([str(tmp_path / "in"), str(tmp_path / "out"), "--bands", "9:1"]) == 2
