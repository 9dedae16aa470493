# SPDX-License-Identifier: GPL-2.0-or-later
"""Sift from Python: EMD/HHT, the STFT and Welch's PSD, and Sift's file formats, on NumPy.

Every function takes 1-D float64 arrays (other real dtypes are converted once; C-contiguous
float64 is used in place, uncopied) and returns NumPy arrays that own Sift's results without a
copy. The computation runs with the GIL released, so Python threads decompose in parallel.

Errors: bad input (NaN or Inf samples, an empty or 2-D signal where 1-D is meant, a complex or
object dtype, a sample rate <= 0, an option out of its range) raises ValueError with the same
one-line message as the ``sift`` program; a computation that fails raises RuntimeError.

Functions: emd, stft, istft, welch, hilbert, instantaneous, hilbert_spectrum, marginal,
dominant, read, write; the powertrain simulator is sift.sim and the batch runner sift.batch
(``python3 -m sift.batch INDIR OUTDIR``). See docs/python.md.
"""

from __future__ import annotations

import json as _json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _sift

__version__ = _sift.__version__

__all__ = [
    "Decomposition", "Signal", "emd", "emd_defaults", "stft", "istft", "welch", "hilbert",
    "instantaneous", "hilbert_spectrum", "marginal", "dominant", "read", "write", "sim",
]

METHODS = ("emd", "eemd", "ceemdan", "iceemdan")


def emd_defaults() -> Dict[str, Any]:
    """The defaults ``sift emd`` uses (and so sift.emd): method, preset, ensemble, noise, seed,
    threads and the mask settings."""
    return dict(_sift.emd_defaults())


@dataclass
class Decomposition:
    """The result of sift.emd.

    imfs     K x n float64: IMF k is ``imfs[k]``, highest frequency first, signal units.
    residue  n float64: what is left after the IMFs (``x == imfs.sum(0) + residue`` to rounding).
    stats    one dict per IMF, as ``sift emd --summary`` writes them: imf (1-based), siftings,
             stop (the rule that ended the sifting), converged, maxima, minima, zero_crossings,
             is_imf (extrema and zero crossings differ by at most one), energy_share.
    summary  the decomposition's diagnostics as --summary writes them: imf_count, stop,
             all_converged, orthogonality_index, orthogonality_emdm, energy_leak, non_imfs,
             reconstruction_error, and elapsed_s (the decomposition alone, s, GIL released).
    fs       the sample rate, Hz.
    """

    imfs: np.ndarray
    residue: np.ndarray
    stats: List[Dict[str, Any]]
    summary: Dict[str, Any] = field(default_factory=dict)
    fs: float = 1.0

    def __len__(self) -> int:
        return int(self.imfs.shape[0])

    def reconstruct(self) -> np.ndarray:
        """The sum of the IMFs and the residue: the signal, to rounding."""
        return self.imfs.sum(axis=0) + self.residue


def emd(x, fs: float = 1.0, method: str = "emd", preset: str = "default", *,
        stop: Optional[str] = None, spline: Optional[str] = None,
        boundary: Optional[str] = None, max_imfs: Optional[int] = None,
        max_siftings: Optional[int] = None, ensemble: Optional[int] = None,
        noise: Optional[float] = None, seed: Optional[int] = None,
        threads: Optional[int] = None, mask: Optional[str] = None,
        mask_phases: Optional[int] = None, mask_amplitude: Optional[float] = None,
        mask_refinements: Optional[int] = None, mask_rule: Optional[str] = None,
        rpm=None) -> Decomposition:
    """Empirical mode decomposition of the 1-D signal x, as ``sift emd`` (same defaults, same
    numbers to the last bit).

    x         1-D array of finite samples (at least 1), signal units.
    fs        sample rate, Hz, (0, inf); used by frequency masks and order masks.
    method    "emd", "eemd" (ensemble EMD, Wu & Huang 2009), "ceemdan" (Torres et al. 2011) or
              "iceemdan" (Colominas et al. 2014).
    preset    "default", "rilling" (emd.m), "pyemd" (PyEMD), "libeemd" or "emd" (emd 0.4): the
              stop rule, spline, boundary and IMF count of that implementation.
    None below means the preset's value (or the CLI's default, see emd_defaults()):
    stop      "fixed:N", "snumber:S", "fixh:S", "sd:T", "rilling:T1,T2,A" or "pyemd:T".
    spline    "not-a-knot", "natural", "pchip" or "akima".
    boundary  "mirror", "linear", "none" or "antisymmetric".
    max_imfs  IMFs to extract, [0, inf); 0 = until the residue is monotone.
    max_siftings  the sifting cap per IMF.
    ensemble  members of an ensemble method, [1, inf) (default 100).
    noise     added noise, standard deviations of x, (0, inf) (default 0.2).
    seed      the ensemble's seed (default 0); results are equal for any thread count.
    threads   worker threads of an ensemble (default 1).
    mask      masked EMD: "zc" or "auto", "F1,F2,..." in Hz (below fs/2) or "orders:O1,..."
              (engine orders; needs rpm, the shaft speed in rpm, one value per sample).

    Returns a Decomposition. ValueError on bad input or options (the CLI's message, naming
    the option as --stop etc.).
    """
    if method not in METHODS:
        raise ValueError(f"--method '{method}': use one of {', '.join(METHODS)}")
    options = dict(method=method, preset=preset, stop=stop, spline=spline, boundary=boundary,
                   max_imfs=max_imfs, max_siftings=max_siftings, ensemble=ensemble,
                   noise=noise, seed=seed, threads=threads, mask=mask,
                   mask_phases=mask_phases, mask_amplitude=mask_amplitude,
                   mask_refinements=mask_refinements, mask_rule=mask_rule)
    r = _sift.emd(x, float(fs), rpm, options)
    summary = _json.loads(r["summary"])
    stats = summary.pop("imfs")
    return Decomposition(imfs=r["imfs"], residue=r["residue"], stats=stats, summary=summary,
                         fs=float(fs))


def _window(window) -> Tuple[str, Optional[float]]:
    if isinstance(window, str):
        return window, None
    if isinstance(window, (tuple, list)) and len(window) == 2 and isinstance(window[0], str):
        return window[0], float(window[1])
    raise ValueError(f"window {window!r}: a name ('hann') or (name, parameter) for kaiser/tukey")


def _detrend(detrend) -> str:
    if detrend is False or detrend is None:
        return "none"
    if detrend in ("constant",):
        return detrend
    raise ValueError(f"detrend {detrend!r}: use False or 'constant'")


def stft(x, fs: float = 1.0, window="hann", nperseg: int = 256,
         noverlap: Optional[int] = None, nfft: Optional[int] = None, detrend=False,
         return_onesided: bool = True, boundary: Optional[str] = "zeros", padded: bool = True,
         scaling: str = "spectrum") -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Short-time Fourier transform, with scipy.signal.stft's arguments, shapes and scaling.

    x         1-D real signal, finite samples.
    fs        sample rate, Hz, (0, inf).
    window    "hann", "hamming", "blackman", "blackmanharris", "flattop", "boxcar", or
              ("kaiser", beta) / ("tukey", alpha); periodic, as scipy's get_window.
    nperseg   frame length, samples, [1, 2^31); noverlap in [0, nperseg) (None: nperseg // 2);
              nfft in [nperseg, 2^31) (None: nperseg).
    detrend   False or "constant" (each frame's mean removed).
    boundary  "zeros", "even" or None (no centring pad); padded: zero-fill the tail so that
              the last samples make a frame.
    scaling   "spectrum" (Z = DFT(w x) / sum(w)) or "psd" (Z = DFT(w x) / sqrt(fs sum(w^2))).

    Returns (f, t, Z): f the nfft // 2 + 1 frequencies, Hz; t the frame centres, s; Z complex,
    len(f) x len(t). Only one-sided output (real input).
    """
    if not return_onesided:
        raise ValueError("return_onesided=False: sift.stft gives the one-sided spectrum only")
    name, parameter = _window(window)
    return _sift.stft(x, float(fs), name, parameter, int(nperseg), noverlap, nfft,
                      _detrend(detrend), "none" if boundary is None else boundary, bool(padded),
                      scaling)


def istft(Zxx, fs: float = 1.0, window="hann", nperseg: Optional[int] = None,
          noverlap: Optional[int] = None, nfft: Optional[int] = None,
          boundary: bool = True) -> Tuple[np.ndarray, np.ndarray]:
    """Inverse STFT by weighted overlap-add, as scipy.signal.istft (input_onesided=True,
    scaling 'spectrum'): sift.istft(*sift.stft(x)[2:]) gives x back wherever the frames cover
    it (NOLA). Zxx is len(f) x frames; nperseg defaults to 2 (len(f) - 1). Returns (t, x)."""
    z = np.asarray(Zxx)
    if z.ndim != 2:
        raise ValueError("Zxx: a 2-D array (frequencies x frames)")
    if nperseg is None:
        nperseg = 2 * (z.shape[0] - 1) if nfft is None else int(nfft)
    name, parameter = _window(window)
    return _sift.istft(z, float(fs), name, parameter, int(nperseg), noverlap, nfft,
                       bool(boundary))


def welch(x, fs: float = 1.0, window="hann", nperseg: int = 256,
          noverlap: Optional[int] = None, nfft: Optional[int] = None,
          detrend="constant", scaling: str = "density",
          average: str = "mean") -> Tuple[np.ndarray, np.ndarray]:
    """Welch's averaged periodogram, as scipy.signal.welch.

    x needs at least nperseg samples (scipy shortens nperseg instead; Sift refuses).
    scaling "density" gives V^2/Hz, "spectrum" V^2 per bin; average "mean" or "median".
    Returns (f, Pxx), f in Hz.
    """
    name, parameter = _window(window)
    return _sift.welch(x, float(fs), name, parameter, int(nperseg), noverlap, nfft,
                       _detrend(detrend), scaling, average)


def hilbert(x) -> np.ndarray:
    """The analytic signal x + i H{x} of the 1-D real signal x, as scipy.signal.hilbert
    (FFT over the whole length, no padding). Returns complex128, len(x)."""
    return _sift.hilbert(x)


def _imfs_of(imfs) -> np.ndarray:
    return imfs.imfs if isinstance(imfs, Decomposition) else imfs


def instantaneous(imfs, fs: float = 1.0,
                  method: str = "analytic") -> Tuple[np.ndarray, np.ndarray]:
    """Instantaneous amplitude and frequency of each IMF (K x n, or one 1-D IMF, or a
    Decomposition).

    method   "analytic" (FFT Hilbert transform), "nht" (normalised Hilbert transform), "dq"
             (direct quadrature) or "gzc" (generalised zero crossing), Huang et al. 2009.
    Returns (amplitude, frequency), each K x n: signal units and Hz. The ends (one mean period)
    and low-amplitude samples are unreliable (docs/conventions-hht.md).
    """
    return _sift.instantaneous(_imfs_of(imfs), float(fs), method)


def _spectrum_options(method, bins, fmin, fmax, log, value, decimate, keep_unreliable, spread):
    return dict(method=method, bins=bins, fmin=fmin, fmax=fmax, log=log, value=value,
                decimate=decimate, keep_unreliable=keep_unreliable, spread=spread)


_SPECTRUM_DOC = """
    imfs     K x n IMFs (or a Decomposition); fs the sample rate, Hz.
    method   the instantaneous frequency: "analytic", "nht", "dq" or "gzc".
    bins     frequency bins, [1, 2^31) (default 256); fmin, fmax the grid, Hz (fmax None or 0:
             fs / 2); log: logarithmic bins (fmin > 0).
    value    "energy" (a^2 / 2 per sample) or "amplitude".
    decimate samples per time step (None: about 2000 steps, as sift hht).
    keep_unreliable  keep the samples flagged unreliable (ends, low amplitude, negative f).
    spread   spread each sample over the bins its frequency passes on the way to the next.
"""


def hilbert_spectrum(imfs, fs: float = 1.0, method: str = "analytic", *, bins: int = None,
                     fmin: float = None, fmax: float = None, log: bool = None,
                     value: str = None, decimate: int = None, keep_unreliable: bool = None,
                     spread: bool = None) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The Hilbert spectrum, as ``sift hht`` computes it. Returns (t, f, H): t the step
    centres, s; f the bin centres, Hz; H len(f) x len(t), summed over the IMFs."""
    return _sift.hilbert_spectrum(_imfs_of(imfs), float(fs), _spectrum_options(
        method, bins, fmin, fmax, log, value, decimate, keep_unreliable, spread))


def marginal(imfs, fs: float = 1.0, method: str = "analytic", *, bins: int = None,
             fmin: float = None, fmax: float = None, log: bool = None, value: str = None,
             decimate: int = None, keep_unreliable: bool = None,
             spread: bool = None) -> Tuple[np.ndarray, np.ndarray]:
    """The marginal Hilbert spectrum (the time mean of hilbert_spectrum), as ``sift marginal``.
    Returns (f, values): bin centres, Hz, and energy (or amplitude) per bin."""
    return _sift.marginal(_imfs_of(imfs), float(fs), _spectrum_options(
        method, bins, fmin, fmax, log, value, decimate, keep_unreliable, spread))


def dominant(imfs, fs: float = 1.0, band: Optional[Tuple[float, float]] = None,
             jump_penalty: float = 0.0, max_jump: int = 0, method: str = "analytic", *,
             bins: int = None, fmin: float = None, fmax: float = None, log: bool = None,
             value: str = None, decimate: int = None, keep_unreliable: bool = None,
             spread: bool = None) -> Dict[str, np.ndarray]:
    """The dominant-frequency ridge of the Hilbert spectrum, as ``sift dominant --method hht``.

    band          (lo, hi) Hz to look in (default every frequency).
    jump_penalty  ridge continuity, [0, inf): cost per squared bin of jump (0: the largest
                  cell of each step); max_jump truncates the cost at that many bins.
    Returns a dict of arrays named as the CLI's columns: time_s, freq_hz (NaN where nothing
    is in the band), value, imf (0-based, -1 where none).
    """
    lo, hi = (0.0, float("inf")) if band is None else (float(band[0]), float(band[1]))
    return dict(_sift.dominant(_imfs_of(imfs), float(fs), lo, hi, float(jump_penalty),
                               int(max_jump), _spectrum_options(
                                   method, bins, fmin, fmax, log, value, decimate,
                                   keep_unreliable, spread)))


for _f in (hilbert_spectrum, marginal, dominant):
    _f.__doc__ += _SPECTRUM_DOC


@dataclass
class Signal:
    """A recording as sift.read returns it.

    channels     dict name -> 1-D float64 array (the order of the file).
    sample_rate  Hz.
    format       e.g. "WAV (PCM_16)", "CSV", "NPY".
    start_time   time of the first sample, s (a CSV's time column), or None.
    metadata     the file's strings (audio title, comment, ...).
    path         where it was read from.
    """

    channels: Dict[str, np.ndarray]
    sample_rate: float
    format: str = ""
    start_time: Optional[float] = None
    metadata: Dict[str, str] = field(default_factory=dict)
    path: str = ""

    @property
    def names(self) -> List[str]:
        return list(self.channels)

    def __getitem__(self, name: Union[str, int]) -> np.ndarray:
        if isinstance(name, int):
            return list(self.channels.values())[name]
        return self.channels[name]

    def __len__(self) -> int:
        return len(next(iter(self.channels.values()))) if self.channels else 0


def read(path: str, sample_rate: Optional[float] = None,
         allow_nonfinite: bool = False) -> Signal:
    """Reads a recording as ``sift`` does: WAV/FLAC/AIFF/RF64/OGG (libsndfile), CSV (a time
    column gives the rate; otherwise pass sample_rate, Hz) and NPY (with its .json side file).
    NaN/Inf samples are refused unless allow_nonfinite. ValueError naming the file and the
    problem when it cannot be read."""
    r = _sift.read(str(path), sample_rate, bool(allow_nonfinite))
    return Signal(channels=dict(zip(r["names"], r["channels"])), sample_rate=r["sample_rate"],
                  format=r["format"], start_time=r["start_time"], metadata=dict(r["metadata"]),
                  path=r["path"])


def write(path: str, data, fs: float = 0.0, *, names: Optional[Sequence[str]] = None,
          time: bool = True, nan_is_missing: bool = False, command_line: str = "") -> None:
    """Writes columns as ``sift`` does, by extension: .csv (17 significant digits, '#'
    provenance lines), .npy (+ .json side file of names and rate), .wav/.flac/.aiff/.rf64/.ogg
    (float32 where the container allows, else PCM_24; samples in [-1, 1] for PCM), .json.

    data   a dict name -> 1-D array, a 1-D array, or a 2-D array of channels x samples.
    fs     sample rate, Hz; when > 0 and `time`, a first column time_s = i / fs is written
           (so sift.read recovers the rate from a CSV). Audio needs fs > 0.
    names  column names for array data (default ch1, ch2, ...).
    The file is written to a temporary beside PATH and renamed: never half a file.
    """
    if isinstance(data, dict):
        names, columns = list(data), [np.asarray(v, dtype=np.float64) for v in data.values()]
    else:
        a = np.asarray(data, dtype=np.float64)
        a = a.reshape(1, -1) if a.ndim == 1 else a
        if a.ndim != 2:
            raise ValueError("write: data must be 1-D, channels x samples, or a dict of columns")
        columns = list(a)
        names = list(names) if names is not None else [f"ch{i + 1}" for i in range(len(columns))]
    if fs > 0 and time and columns and "time_s" not in names:
        names = ["time_s"] + list(names)
        columns = [np.arange(len(columns[0])) / float(fs)] + columns
    _sift.write(str(path), list(names), columns, float(fs), bool(nan_is_missing), command_line)

from . import sim  # noqa: E402  (sift.sim: the powertrain simulator)
