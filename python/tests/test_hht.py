# SPDX-License-Identifier: GPL-2.0-or-later
"""Instantaneous frequency, Hilbert and marginal spectra, dominant tracks: analytic truths."""

import numpy as np
import pytest

import sift

FS = 1000.0


def tone(f=40.0, n=4000, a=1.5):
    t = np.arange(n) / FS
    return a * np.cos(2 * np.pi * f * t)


@pytest.mark.parametrize("method", ["analytic", "nht", "dq", "gzc"])
def test_tone_if_is_its_frequency(method):
    amp, freq = sift.instantaneous(tone(), FS, method=method)
    assert amp.shape == freq.shape == (1, 4000)
    inner = slice(200, -200)
    # dq interpolates its phase across each extremum (|F| > 0.95), a few samples a period.
    np.testing.assert_allclose(freq[0, inner], 40.0, rtol=1e-3 if method != "dq" else 0.06)
    assert abs(np.median(freq[0, inner]) - 40.0) < 1e-3
    # The spline envelope of nht/dq/gzc passes through sampled extrema (25 samples a period):
    # within 1 %; the analytic signal's modulus is exact to rounding.
    np.testing.assert_allclose(amp[0, inner], 1.5, rtol=1e-3 if method == "analytic" else 1e-2)


def test_instantaneous_of_a_decomposition():
    t = np.arange(6000) / FS
    x = np.sin(2 * np.pi * 80 * t) + np.sin(2 * np.pi * 9 * t)
    d = sift.emd(x, FS, max_imfs=2)
    _, freq = sift.instantaneous(d, FS)
    inner = slice(600, -600)
    assert abs(np.median(freq[0, inner]) - 80.0) < 0.5
    assert abs(np.median(freq[1, inner]) - 9.0) < 0.5


def test_hilbert_spectrum_shape_and_energy():
    x = tone(n=2000)
    t, f, h = sift.hilbert_spectrum(x, FS, bins=100, decimate=1, keep_unreliable=True)
    assert h.shape == (100, 2000) and t.shape == (2000,) and f.shape == (100,)
    # Every sample lands in the 40 Hz bin with energy a^2 / 2.
    peak = np.argmax(h.sum(axis=1))
    assert abs(f[peak] - 40.0) <= (f[1] - f[0])
    np.testing.assert_allclose(h.sum(axis=0)[100:-100], 1.5**2 / 2, rtol=1e-3)


def test_marginal_peaks_at_the_tone():
    f, m = sift.marginal(tone(f=123.0), FS, bins=500)
    assert abs(f[np.argmax(m)] - 123.0) <= 1.0


def test_dominant_track_follows_the_tone():
    track = sift.dominant(tone(f=60.0), FS, band=(10, 200), bins=190, fmin=10, fmax=200)
    freq = track["freq_hz"][5:-5]
    np.testing.assert_allclose(freq[~np.isnan(freq)], 60.0, atol=1.0)
    assert set(track) == {"time_s", "freq_hz", "value", "imf"}
