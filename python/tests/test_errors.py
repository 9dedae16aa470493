# SPDX-License-Identifier: GPL-2.0-or-later
"""Bad input raises ValueError with a one-line message naming the problem."""

import numpy as np
import pytest

import sift

GOOD = np.sin(np.arange(1000) * 0.05)

BAD_SIGNALS = {
    "nan": (np.array([0.0, np.nan, 1.0, 2.0]), "NaN at sample 1"),
    "inf": (np.array([0.0, 1.0, np.inf, 2.0]), "Inf at sample 2"),
    "empty": (np.array([]), "0 samples"),
    "2-D": (np.zeros((3, 100)), "2-D array where a 1-D signal is meant"),
    "complex": (np.ones(100, dtype=complex), "not a real number type"),
    "strings": (np.array(["a", "b"]), "not a real number type"),
    "object": (np.array([None, 1.0], dtype=object), "not a real number type"),
}

CALLS = {
    "emd": lambda x: sift.emd(x),
    "stft": lambda x: sift.stft(x, nperseg=2),
    "welch": lambda x: sift.welch(x, nperseg=2),
    "hilbert": lambda x: sift.hilbert(x),
}


@pytest.mark.parametrize("call", CALLS)
@pytest.mark.parametrize("bad", BAD_SIGNALS)
def test_bad_signal_is_a_value_error(call, bad):
    x, message = BAD_SIGNALS[bad]
    with pytest.raises(ValueError) as e:
        CALLS[call](x)
    assert message in str(e.value) and "\n" not in str(e.value)


@pytest.mark.parametrize("fs", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_sample_rate(fs):
    for call in (lambda: sift.emd(GOOD, fs), lambda: sift.stft(GOOD, fs),
                 lambda: sift.welch(GOOD, fs), lambda: sift.instantaneous(GOOD, fs)):
        with pytest.raises(ValueError, match="sample rate"):
            call()


@pytest.mark.parametrize("kwargs,message", [
    (dict(method="vmd"), "--method 'vmd'"),
    (dict(preset="scipy"), "scipy"),
    (dict(ensemble=0, method="eemd"), "--ensemble 0: not in [1, 100000]"),
    (dict(noise=-0.1, method="eemd"), "--noise -0.1"),
    (dict(max_imfs=1000), "--max-imfs 1000"),
    (dict(stop="often"), "--stop 'often'"),
    (dict(stop="fixed:x"), "'x' is not a number"),
    (dict(spline="bezier"), "--spline 'bezier': use one of not-a-knot"),
    (dict(boundary="wrap"), "--boundary 'wrap'"),
    (dict(mask="orders:2"), "--mask orders:2: the shaft speed has 0 values for 1000"),
    (dict(max_imfs=-1), "wrong type"),
])
def test_bad_emd_option_has_the_cli_message(kwargs, message):
    with pytest.raises(ValueError) as e:
        sift.emd(GOOD, 100.0, **kwargs)
    assert message in str(e.value)


def test_bad_fft_options():
    with pytest.raises(ValueError, match="noverlap"):
        sift.stft(GOOD, nperseg=64, noverlap=64)
    with pytest.raises(ValueError):
        sift.stft(GOOD, window="nosuchwindow")
    with pytest.raises(ValueError):
        sift.welch(GOOD[:10], nperseg=256)  # fewer samples than a segment
    with pytest.raises(ValueError, match="--if 'phase'"):
        sift.instantaneous(GOOD, 1.0, method="phase")


def test_unreadable_file_names_it(tmp_path):
    missing = tmp_path / "nothing.wav"
    with pytest.raises(ValueError, match="nothing.wav"):
        sift.read(missing)
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,x\n0,1\n0.001,oops\n")
    with pytest.raises(ValueError, match="bad.csv"):
        sift.read(bad)
