#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Reference data for tests/fft/*_test.cpp, made with Debian's scipy 1.10 / numpy 1.24.

Run from anywhere with Debian's interpreter (python3-scipy):  /usr/bin/python3 generate.py
The tests only read the committed .txt files; CI never runs this script.

File format (read by read_blocks() in tests/fft/scipy_reference_test.cpp): blocks
    <name> <count> <v_1> ... <v_count>
with every number written with 17 significant digits (exact round trip of a double).
"""
import os

import numpy as np
import scipy
from scipy import signal

HERE = os.path.dirname(os.path.abspath(__file__))


def write(fname, blocks, comment):
    path = os.path.join(HERE, fname)
    with open(path, "w") as f:
        f.write(f"# {comment}\n# scipy {scipy.__version__}, numpy {np.__version__}; "
                "made by generate.py\n")
        for name, values in blocks:
            values = np.atleast_1d(np.asarray(values, dtype=float)).ravel()
            f.write(f"{name} {values.size}\n")
            for i in range(0, values.size, 4):
                f.write(" ".join(f"{v:.17g}" for v in values[i:i + 4]) + "\n")


def stft_case(fname, seed, n, fs, **kw):
    rng = np.random.RandomState(seed)
    x = rng.standard_normal(n)
    f, t, z = signal.stft(x, fs=fs, **kw)
    params = dict(kw)
    nperseg = params.get("nperseg", 256)
    noverlap = params.get("noverlap", nperseg // 2)
    nfft = params.get("nfft", nperseg)
    blocks = [("seed", seed), ("fs", fs), ("nperseg", nperseg), ("noverlap", noverlap),
              ("nfft", nfft),
              ("boundary_even", 1 if params.get("boundary", "zeros") == "even" else 0),
              ("boundary_none", 1 if params.get("boundary", "zeros") is None else 0),
              ("padded", 1 if params.get("padded", True) else 0),
              ("detrend_constant", 1 if params.get("detrend", False) == "constant" else 0),
              ("x", x), ("freqs", f), ("times", t),
              # z is bins x frames; write frames x bins (row-major), as sift::fft::stft.
              ("re", z.real.T), ("im", z.imag.T)]
    write(fname, blocks, f"scipy.signal.stft(x, fs={fs}, **{kw}), x = RandomState({seed})"
          f".standard_normal({n})")


def main():
    # scipy.signal.stft defaults (the 'scipy' preset) on an even frame
    stft_case("stft_default.txt", 1, 700, 1.0, nperseg=64)
    # odd frame, odd hop, sample rate, default noverlap = nperseg // 2
    stft_case("stft_odd.txt", 2, 613, 250.0, nperseg=45)
    # zero padding nfft > nperseg, custom overlap
    stft_case("stft_nfft.txt", 3, 300, 1000.0, nperseg=48, noverlap=24, nfft=128)
    # reflect boundary ('even'), no tail padding, constant detrend
    stft_case("stft_even_detrend.txt", 4, 509, 2.0, nperseg=50, noverlap=30,
              boundary="even", padded=False, detrend="constant")
    # no boundary extension (frames start at sample 0)
    stft_case("stft_noboundary.txt", 5, 400, 8000.0, nperseg=32, noverlap=24, boundary=None,
              padded=False)

    # analytic signal, odd and even lengths
    blocks = []
    for n in (63, 64):
        rng = np.random.RandomState(10 + n)
        x = rng.standard_normal(n)
        z = signal.hilbert(x)
        blocks += [(f"x{n}", x), (f"re{n}", z.real), (f"im{n}", z.imag)]
    write("hilbert.txt", blocks, "scipy.signal.hilbert(RandomState(10 + n).standard_normal(n))")

    # windows, n = 15 and 16, periodic (fftbins=True) and symmetric
    blocks = []
    specs = [("rectangular", "boxcar"), ("hann", "hann"), ("hamming", "hamming"),
             ("blackman", "blackman"), ("blackman_harris", "blackmanharris"),
             ("flat_top", "flattop"), ("kaiser", ("kaiser", 8.6)), ("tukey", ("tukey", 0.5)),
             ("tukey03", ("tukey", 0.3))]
    for n in (15, 16):
        for name, spec in specs:
            for periodic in (True, False):
                w = signal.get_window(spec, n, fftbins=periodic)
                blocks.append((f"{name}_{'p' if periodic else 's'}{n}", w))
    write("windows.txt", blocks, "scipy.signal.get_window(spec, n, fftbins=periodic)")

    # Welch: noise plus a tone, density/spectrum, mean/median
    rng = np.random.RandomState(7)
    fs = 1000.0
    n = 3000
    t = np.arange(n) / fs
    x = 0.5 * rng.standard_normal(n) + 2.0 * np.sin(2 * np.pi * 123.0 * t) + 0.3
    blocks = [("x", x), ("fs", fs)]
    for tag, kw in [("density_mean", dict(scaling="density", average="mean")),
                    ("spectrum_mean", dict(scaling="spectrum", average="mean")),
                    ("density_median", dict(scaling="density", average="median")),
                    ("density_nfft", dict(scaling="density", nperseg=100, noverlap=25,
                                          nfft=256, window="hamming"))]:
        f, p = signal.welch(x, fs=fs, **kw)
        blocks += [(f"{tag}_freqs", f), (f"{tag}_values", p)]
    write("welch.txt", blocks, "scipy.signal.welch(x, fs=1000, ...) of noise + tone + offset; "
          "see generate.py for the cases")


if __name__ == "__main__":
    main()
