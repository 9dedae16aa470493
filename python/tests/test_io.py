# SPDX-License-Identifier: GPL-2.0-or-later
"""sift.write then sift.read gives the same signal back, in each format the CLI writes."""

import json

import numpy as np
import pytest

import sift


@pytest.mark.parametrize("ext", ["csv", "npy"])
def test_table_round_trip_is_exact(tmp_path, rng, ext):
    x, y = rng.standard_normal(777), rng.standard_normal(777) * 1e-5
    path = tmp_path / f"rec.{ext}"
    sift.write(path, {"accel": x, "rpm": y}, 2048.0)
    s = sift.read(path)
    assert s.names == ["accel", "rpm"]
    assert s.sample_rate == pytest.approx(2048.0, rel=1e-12)
    assert np.array_equal(s["accel"], x) and np.array_equal(s["rpm"], y)


@pytest.mark.parametrize("ext,tol", [("wav", 1e-7), ("flac", 2.0**-22)])
def test_audio_round_trip(tmp_path, ext, tol):
    t = np.arange(4000) / 8000.0
    x = 0.9 * np.sin(2 * np.pi * 440 * t)
    path = tmp_path / f"tone.{ext}"
    sift.write(path, x, 8000.0)
    s = sift.read(path)
    assert s.sample_rate == 8000.0 and len(s) == x.size
    assert np.max(np.abs(s[0] - x)) <= tol


def test_csv_without_time_needs_the_rate(tmp_path):
    path = tmp_path / "plain.csv"
    sift.write(path, np.arange(10.0), time=False)
    with pytest.raises(ValueError):
        sift.read(path)
    assert sift.read(path, sample_rate=5.0).sample_rate == 5.0


def test_npy_side_file_holds_names_and_rate(tmp_path):
    path = tmp_path / "m.npy"
    sift.write(path, np.ones((2, 5)), 10.0, names=["a", "b"])
    side = json.loads((tmp_path / "m.npy.json").read_text())
    assert side["columns"] == ["time_s", "a", "b"] and side["sample_rate"] == 10.0
    assert np.load(path).shape == (5, 3)


def test_write_refuses_infinity(tmp_path):
    with pytest.raises((ValueError, RuntimeError)):
        sift.write(tmp_path / "x.csv", np.array([1.0, np.inf]), 1.0)
    assert not (tmp_path / "x.csv").exists()  # nothing half-written
