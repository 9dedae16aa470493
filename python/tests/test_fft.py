# SPDX-License-Identifier: GPL-2.0-or-later
"""sift.stft / istft / welch / hilbert against scipy.signal on signals scipy itself makes."""

import numpy as np
import pytest
from scipy import signal

import sift

TOL = 1e-10


def close(a, b, tol=TOL):
    """Relative to the largest magnitude of the reference (scipy)."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(np.max(np.abs(b)), 1e-300)
    err = np.max(np.abs(a - b)) / scale if a.size else 0.0
    assert err <= tol, err


@pytest.fixture
def chirp():
    fs = 2000.0
    t = np.arange(5003) / fs
    return fs, signal.chirp(t, f0=10, f1=600, t1=t[-1], method="quadratic") + 0.3 * signal.sawtooth(
        2 * np.pi * 33 * t)


@pytest.mark.parametrize("nperseg,noverlap,nfft", [(256, None, None), (100, 75, 128),
                                                   (255, 10, None), (64, 0, 256)])
@pytest.mark.parametrize("window", ["hann", "hamming", "blackman", ("kaiser", 6.0),
                                    ("tukey", 0.3), "boxcar"])
def test_stft_equals_scipy(chirp, nperseg, noverlap, nfft, window):
    fs, x = chirp
    f, t, z = sift.stft(x, fs, window=window, nperseg=nperseg, noverlap=noverlap, nfft=nfft)
    fr, tr, zr = signal.stft(x, fs, window=window, nperseg=nperseg, noverlap=noverlap, nfft=nfft)
    close(f, fr)
    close(t, tr)
    close(z, zr)


@pytest.mark.parametrize("boundary,padded,detrend,scaling", [
    (None, False, False, "spectrum"), ("even", True, False, "spectrum"),
    ("zeros", False, "constant", "spectrum"), ("zeros", True, False, "psd")])
def test_stft_options_equal_scipy(rng, boundary, padded, detrend, scaling):
    x = signal.lfilter([1.0], [1.0, -0.9], rng.standard_normal(3001))
    kw = dict(nperseg=128, noverlap=96, boundary=boundary, padded=padded, detrend=detrend,
              scaling=scaling)
    f, t, z = sift.stft(x, 500.0, **kw)
    fr, tr, zr = signal.stft(x, 500.0, **kw)
    close(t, tr)
    close(z, zr)


def test_stft_output_is_a_view_of_the_result():
    x = np.random.default_rng(1).standard_normal(4096)
    _, _, z = sift.stft(x, nperseg=256)
    assert not z.flags.owndata and z.base is not None  # Sift's buffer, not a copy


@pytest.mark.parametrize("nperseg,noverlap", [(256, None), (128, 96), (64, 48)])
def test_istft_equals_scipy_and_inverts(rng, nperseg, noverlap):
    x = rng.standard_normal(2500)
    _, _, z = signal.stft(x, 100.0, nperseg=nperseg, noverlap=noverlap)
    t, y = sift.istft(z, 100.0, nperseg=nperseg, noverlap=noverlap)
    tr, yr = signal.istft(z, 100.0, nperseg=nperseg, noverlap=noverlap)
    close(t, tr)
    close(y, yr)
    close(y[: len(x)], x, 1e-12)


@pytest.mark.parametrize("kw", [dict(), dict(nperseg=512, noverlap=100),
                                dict(nperseg=200, nfft=256, window="hamming"),
                                dict(scaling="spectrum"), dict(average="median"),
                                dict(detrend=False, window=("kaiser", 9.0))])
def test_welch_equals_scipy(rng, kw):
    x = signal.lfilter([1.0, 0.5], [1.0, -1.2, 0.8], rng.standard_normal(10000)) + 2.0
    f, p = sift.welch(x, 1e3, **kw)
    fr, pr = signal.welch(x, 1e3, **kw)
    close(f, fr)
    close(p, pr)


@pytest.mark.parametrize("n", [1, 2, 7, 64, 1000, 4097])
def test_hilbert_equals_scipy(rng, n):
    x = rng.standard_normal(n)
    close(sift.hilbert(x), signal.hilbert(x))


def test_hilbert_of_a_cosine_is_a_sine():
    t = np.arange(1000) / 1000.0
    z = sift.hilbert(np.cos(2 * np.pi * 10 * t))  # whole periods: exact up to rounding
    np.testing.assert_allclose(z.imag, np.sin(2 * np.pi * 10 * t), atol=1e-12)
