# SPDX-License-Identifier: GPL-2.0-or-later
"""sift.sim equals ``sift simulate`` / ``sift modes`` and obeys the physics it models."""

import json
import subprocess

import numpy as np

import sift
from sift import sim


def test_steady_equals_the_cli(cli, tmp_path):
    columns, manifest = sim.steady(gear=3, rpm=2000, duration=0.3, fs=2000)
    out = tmp_path / "trace.npy"
    subprocess.run([cli, "--quiet", "simulate", "steady", "--gear", "3", "--rpm", "2000",
                    "--duration", "0.3", "--fs", "2000", "-o", str(out)], check=True)
    table = np.load(out)
    names = json.loads((tmp_path / "trace.npy.json").read_text())["columns"]
    assert list(columns) == names
    for k, name in enumerate(names):
        assert np.array_equal(columns[name], table[:, k]), name
    cli_manifest = json.loads((tmp_path / "trace.npy.manifest.json").read_text())
    for key in ("channels", "units", "rows", "sample_rate", "gears", "solver", "parameters"):
        assert manifest[key] == cli_manifest[key], key


def test_steady_runs_at_its_speed():
    columns, manifest = sim.steady(gear=2, rpm=1800, duration=0.5, fs=1000)
    assert manifest["rows"] == 501 and columns["time_s"][-1] == 0.5
    np.testing.assert_allclose(columns["rpm"], 1800.0, rtol=1e-9)


def test_integrator_is_chosen_and_recorded():
    _, auto = sim.steady(gear=2, rpm=1800, duration=0.2, fs=1000)
    _, bdf = sim.steady(gear=2, rpm=1800, duration=0.2, fs=1000, integrator="bdf")
    assert auto["solver"]["integrator"] == "erk" and bdf["solver"]["integrator"] == "bdf"


def test_shift_changes_gear():
    columns, manifest = sim.shift(2, 3, shift_at=0.2, duration=1.6, fs=1000)  # the shift takes 1.1 s
    assert manifest["shifts"][0]["from"] == 2 and manifest["shifts"][0]["to"] == 3
    assert manifest["clutch_events"]  # the clutches slip and lock


def test_modes_equal_the_cli(cli):
    r = sim.modes(gear=2, variant="paper")
    text = subprocess.run([cli, "modes", "--gear", "2", "--variant", "paper", "--json"],
                          check=True, capture_output=True, text=True).stdout
    cli_json = json.loads(text)
    assert r["gears"][0]["modes"] == cli_json["gears"][0]["modes"]
    f = r["gears"][0]["frequency_hz"]
    assert np.all(np.diff(f) >= 0) and f.size == len(cli_json["gears"][0]["modes"])


def test_bad_options_are_value_errors():
    import pytest
    with pytest.raises(ValueError, match="--from 2 --to 4"):
        sim.shift(2, 4)
    with pytest.raises(ValueError, match="--rpm"):
        sim.sweep(rpm="3000")
    with pytest.raises(ValueError, match="--fmin 10 must be below --fmax 5"):
        sim.frf(fmin=10, fmax=5)
    with pytest.raises(ValueError, match="--quantity 'jerk'"):
        sim.frf(quantity="jerk")


def test_frf_equals_the_cli(cli, tmp_path):
    h = sim.frf(gear=3, fmin=5, fmax=500, points=300, log=True)
    out = tmp_path / "frf.npy"
    subprocess.run([cli, "--quiet", "frf", "--gear", "3", "--fmin", "5", "--fmax", "500",
                    "--points", "300", "--log", "-o", str(out)], check=True)
    table = np.load(out)
    assert list(h) == ["freq_hz", "magnitude", "phase_deg", "real", "imag"]
    for k, name in enumerate(h):
        assert np.array_equal(h[name], table[:, k]), name
    np.testing.assert_allclose(h["magnitude"], np.hypot(h["real"], h["imag"]), rtol=1e-14)
    # A resonance of gear 3 (sift modes) shows as the response's peak near it.
    modes = sim.modes(gear=3)["gears"][0]
    f_peak = h["freq_hz"][np.argmax(h["magnitude"])]
    assert np.min(np.abs(modes["frequency_hz"] - f_peak)) / f_peak < 0.05
