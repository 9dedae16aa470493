# SPDX-License-Identifier: GPL-2.0-or-later
"""sift.emd against the sift program, bit for bit, and its own truths."""

import json
import subprocess

import numpy as np
import pytest
from conftest import two_tones

import sift


def run_cli(cli, tmp_path, x, fs, *options):
    """Decomposes x with `sift emd`, the input written and read back through sift::io."""
    src = tmp_path / "in.csv"
    sift.write(src, {"x": x}, fs)
    out, summary = tmp_path / "imfs.npy", tmp_path / "emd.json"
    subprocess.run([cli, "--quiet", "emd", str(src), "-o", str(out), "--summary", str(summary),
                    *options], check=True)
    table = np.load(out)  # time_s, imf_1..imf_K, residue
    return sift.read(src)["x"], table[:, 1:-1].T, table[:, -1], json.loads(summary.read_text())


@pytest.mark.parametrize("kwargs,options", [
    (dict(), []),
    (dict(preset="rilling"), ["--preset", "rilling"]),
    (dict(stop="fixed:10", spline="pchip", boundary="linear", max_imfs=4),
     ["--stop", "fixed:10", "--spline", "pchip", "--boundary", "linear", "--max-imfs", "4"]),
    (dict(method="ceemdan", ensemble=20, noise=0.25, seed=7, threads=2),
     ["--method", "ceemdan", "--ensemble", "20", "--noise", "0.25", "--seed", "7",
      "--threads", "2"]),
    (dict(method="eemd", ensemble=10, seed=3), ["--method", "eemd", "--ensemble", "10",
                                                 "--seed", "3"]),
])
def test_emd_equals_cli_bit_for_bit(cli, tmp_path, rng, kwargs, options):
    _, x = two_tones(3000)
    x = x + 0.05 * rng.standard_normal(x.size)
    xs, imfs, residue, summary = run_cli(cli, tmp_path, x, 1000.0, *options)
    d = sift.emd(xs, 1000.0, **kwargs)
    assert d.imfs.shape == imfs.shape
    assert np.array_equal(d.imfs, imfs)  # the same bits, not merely close
    assert np.array_equal(d.residue, residue)
    assert d.stats == summary["imfs"]
    for key in ("imf_count", "stop", "all_converged", "energy_leak", "reconstruction_error"):
        assert d.summary[key] == summary[key], key


@pytest.mark.parametrize("method", ["emd", "eemd", "ceemdan", "iceemdan"])
def test_reconstruction(method):
    _, x = two_tones(2000)
    d = sift.emd(x, 1000.0, method=method, ensemble=8, seed=1)
    assert np.max(np.abs(d.reconstruct() - x)) <= 1e-12 * np.max(np.abs(x))
    assert len(d.stats) == len(d) and d.imfs.shape[1] == x.size


def test_emd_separates_two_tones():
    t, x = two_tones(4000)
    d = sift.emd(x, 1000.0)
    # The first IMF is the 50 Hz tone, to a few per cent away from the ends.
    inner = slice(400, -400)
    err = d.imfs[0][inner] - np.sin(2 * np.pi * 50 * t[inner])
    assert np.sqrt(np.mean(err**2)) < 0.05


def test_defaults_are_the_cli_defaults():
    assert sift.emd_defaults()["ensemble"] == 100 and sift.emd_defaults()["noise"] == 0.2


def test_no_copy_of_the_input_or_the_result():
    x = np.sin(np.arange(5000) * 0.1)
    d = sift.emd(x)
    assert not d.imfs.flags.owndata and d.imfs.flags.c_contiguous
    assert d.imfs.base is not None and d.residue.base is not None
