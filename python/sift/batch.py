# SPDX-License-Identifier: GPL-2.0-or-later
"""Batch analysis of a folder of recordings on Dask: one task per file.

    python3 -m sift.batch INDIR OUTDIR [--workers N | --scheduler tcp://HOST:PORT]
                          [--analysis dominant|emd|hht|stft ...] [--bands LO:HI,...]
                          [--rpm-column rpm] [--orders 1,2,4] [--channel NAME] [--force]

Every recording in INDIR (.wav .flac .aiff .rf64 .ogg .csv .npy) is read with sift.read and
analysed on a worker; the results of FILE go to OUTDIR/FILE.<analysis>.(csv|npy|npz) and its
row of the summary to OUTDIR/FILE.summary.json, each written to a temporary file and renamed
into place, the row last. A file whose row exists (as new as the file, with the same analyses)
is finished: a rerun skips it.
A file that fails has its error in the summary and is tried again by the next run; it never
stops the batch. Dask reruns the task of a worker that died (a killed process) elsewhere.

OUTDIR/summary.csv has one row per file: file, duration_s, sample_rate_hz, dominant_hz (the
Welch PSD's peak, parabolically interpolated), band_<lo>_<hi>_hz (mean-square value in the
band, signal units^2), order_<o>_amp (the amplitude of engine order o, when the file has the
rpm column) and error (empty when it succeeded).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

EXTENSIONS = {".wav", ".flac", ".aiff", ".aif", ".rf64", ".ogg", ".csv", ".npy"}
ANALYSES = ("dominant", "emd", "hht", "stft")
DEFAULT_BANDS = "0:50,50:200,200:1000,1000:inf"
SUMMARY = "summary.csv"


def recordings(indir: Path) -> List[Path]:
    """The recordings of INDIR (not its subfolders, not NPY side files), by name."""
    return sorted(p for p in Path(indir).iterdir()
                  if p.is_file() and p.suffix.lower() in EXTENSIONS)


def parse_bands(spec: str) -> List[Tuple[float, float]]:
    bands = []
    for item in spec.split(","):
        lo, _, hi = item.partition(":")
        try:
            band = (float(lo), float(hi))
        except ValueError:
            raise ValueError(f"--bands '{spec}': write LO:HI,... in Hz") from None
        if not 0 <= band[0] < band[1]:
            raise ValueError(f"--bands '{spec}': {item} needs 0 <= LO < HI")
        bands.append(band)
    return bands


def band_name(band: Tuple[float, float]) -> str:
    def num(v):
        return "inf" if math.isinf(v) else f"{v:g}"
    return f"band_{num(band[0])}_{num(band[1])}_hz"


def _atomic(path: Path, write) -> None:
    """write(file_object) into a temporary file beside `path`, then rename it into place."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _atomic_text(path: Path, text: str) -> None:
    _atomic(path, lambda f: f.write(text.encode()))


def dominant_frequency(f: np.ndarray, p: np.ndarray) -> float:
    """The PSD's peak (DC excluded), refined by a parabola through log p at the peak and its
    neighbours."""
    k = 1 + int(np.argmax(p[1:]))
    if 1 <= k < len(p) - 1 and min(p[k - 1], p[k], p[k + 1]) > 0:
        a, b, c = np.log(p[k - 1]), np.log(p[k]), np.log(p[k + 1])
        den = a - 2 * b + c
        shift = 0.5 * (a - c) / den if den != 0 else 0.0
        return float(f[k] + shift * (f[1] - f[0]))
    return float(f[k])


def order_amplitude(x: np.ndarray, rpm: np.ndarray, fs: float, order: float) -> float:
    """Amplitude of the component locked to engine order `order`: 2 |mean(x e^{-i o theta})|
    with theta the shaft angle integrated from rpm (a tone A cos(o theta) reads A)."""
    omega = 2 * np.pi * rpm / 60.0
    theta = np.concatenate([[0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) / fs)])
    return float(2.0 * abs(np.mean(x * np.exp(-1j * order * theta))))


def analyse(path: str, outdir: str, analyses: Sequence[str], bands: Sequence[Tuple[float, float]],
            rpm_column: str, orders: Sequence[float], channel: Optional[str]) -> Dict:
    """One recording: its summary row; its results written into outdir. Never raises: an
    error is the row's `error`."""
    import sift  # on the worker

    src, out = Path(path), Path(outdir)
    row: Dict = {"file": src.name, "error": ""}
    try:
        s = sift.read(src)
        fs = s.sample_rate
        names = [n for n in s.names if n != rpm_column]
        if channel:
            if channel not in s.channels:
                raise ValueError(f"{src}: no channel {channel} (has {', '.join(s.names)})")
            name = channel
        elif names:
            name = names[0]
        else:
            raise ValueError(f"{src}: no channel besides {rpm_column}")
        x = s.channels[name]
        row.update(duration_s=len(x) / fs, sample_rate_hz=fs, channel=name)
        nper = int(min(len(x), max(256, 2 ** round(math.log2(max(fs, 1.0))))))
        f, p = sift.welch(x, fs, nperseg=nper)
        row["dominant_hz"] = dominant_frequency(f, p)
        df = f[1] - f[0]
        for band in bands:
            inside = (f >= band[0]) & (f < band[1])
            row[band_name(band)] = float(np.sum(p[inside]) * df)
        if rpm_column in s.channels:
            for o in orders:
                row[f"order_{o:g}_amp"] = order_amplitude(x, s.channels[rpm_column], fs, o)
        stem = out / src.name
        if "emd" in analyses or "hht" in analyses:
            d = sift.emd(x, fs)
        if "emd" in analyses:
            cols = {f"imf_{k + 1}": imf for k, imf in enumerate(d.imfs)}
            cols["residue"] = d.residue
            sift.write(f"{stem}.emd.npy", cols, fs)
        if "hht" in analyses:
            t, fr, h = sift.hilbert_spectrum(d, fs)
            _atomic(Path(f"{stem}.hht.npz"), lambda fo: np.savez(fo, t=t, f=fr, H=h))
        if "stft" in analyses:
            fr, t, z = sift.stft(x, fs, nperseg=min(nper, len(x)))
            _atomic(Path(f"{stem}.stft.npz"), lambda fo: np.savez(fo, t=t, f=fr, Z=z))
        if "dominant" in analyses:
            fr, t, z = sift.stft(x, fs, nperseg=min(nper, len(x)))
            track = fr[np.argmax(np.abs(z[1:]), axis=0) + 1]
            sift.write(f"{stem}.dominant.csv", {"time_s": t, "freq_hz": track})
        row["analyses"] = list(analyses)
        _atomic_text(Path(f"{stem}.summary.json"), json.dumps(row, indent=1))
    except Exception as e:  # noqa: BLE001 - every failure belongs in the summary
        row["error"] = f"{type(e).__name__}: {e}".replace("\n", " ")
    return row


def finished(outdir: Path, src: Path, analyses: Sequence[str]) -> Optional[Dict]:
    """The row of a file a previous run finished (its .summary.json, as new as the input, with the same
    analyses), or None."""
    marker = outdir / f"{src.name}.summary.json"
    try:
        if marker.stat().st_mtime < src.stat().st_mtime:
            return None
        row = json.loads(marker.read_text())
    except (OSError, ValueError):
        return None
    return row if sorted(row.get("analyses", [])) == sorted(analyses) else None


def write_summary(outdir: Path, rows: Iterable[Dict]) -> Path:
    rows = sorted(rows, key=lambda r: r["file"])
    fixed = ["file", "duration_s", "sample_rate_hz", "dominant_hz"]
    extra = []  # bands in --bands order, then orders, as the rows hold them
    for r in rows:
        extra += [k for k in r if k not in fixed + extra + ["error", "analyses", "channel"]]
    columns = fixed + extra + ["error"]
    text = io.StringIO()
    w = csv.DictWriter(text, columns, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})
    path = outdir / SUMMARY
    _atomic_text(path, text.getvalue())
    return path


def run(indir, outdir, analyses: Sequence[str] = (), *, client=None, workers: int = 2,
        scheduler: Optional[str] = None, bands: str = DEFAULT_BANDS, rpm_column: str = "rpm",
        orders: Sequence[float] = (1, 2, 4), channel: Optional[str] = None,
        force: bool = False, log=None) -> List[Dict]:
    """Analyses every recording of indir into outdir and writes outdir/summary.csv; returns the
    rows. Uses `client` if given, else connects to `scheduler`, else starts a LocalCluster of
    `workers` single-threaded worker processes."""
    indir, outdir = Path(indir), Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    for a in analyses:
        if a not in ANALYSES:
            raise ValueError(f"--analysis '{a}': use {', '.join(ANALYSES)}")
    band_list = parse_bands(bands)
    files = recordings(indir)
    rows, todo = [], []
    for src in files:
        done = None if force else finished(outdir, src, analyses)
        (rows.append(done) if done else todo.append(src))
    if log:
        log(f"sift.batch: {len(files)} recordings, {len(files) - len(todo)} finished before, "
            f"{len(todo)} to analyse")
    if todo:
        own = None
        if client is None:
            from distributed import Client, LocalCluster
            if scheduler:
                own = client = Client(scheduler)
            else:
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
                own = client = Client(cluster)
        try:
            from distributed import as_completed
            futures = [client.submit(analyse, str(src), str(outdir), list(analyses), band_list,
                                     rpm_column, list(orders), channel, key=f"sift-{src.name}",
                                     pure=False)
                       for src in todo]
            for fut in as_completed(futures):
                row = fut.result()
                rows.append(row)
                if log:
                    log(f"  {row['file']}: " + (row["error"] or f"{row.get('dominant_hz', 0):.3f} Hz"))
        finally:
            if own is not None:
                cluster = getattr(own, "cluster", None)
                own.close()
                if cluster is not None:
                    cluster.close()
    write_summary(outdir, rows)
    return rows


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m sift.batch", description=__doc__.split("\n\n")[0])
    ap.add_argument("indir")
    ap.add_argument("outdir")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                       help="worker processes of the LocalCluster (default: the cores)")
    where.add_argument("--scheduler", help="an existing Dask scheduler, tcp://HOST:PORT")
    ap.add_argument("--analysis", nargs="*", default=[], choices=ANALYSES,
                    help="results to write per file besides the summary row")
    ap.add_argument("--bands", default=DEFAULT_BANDS, help="LO:HI,... Hz (default %(default)s)")
    ap.add_argument("--rpm-column", default="rpm", help="shaft speed channel, rpm")
    ap.add_argument("--orders", default="1,2,4", help="engine orders to report (default 1,2,4)")
    ap.add_argument("--channel", help="channel to analyse (default: the first but rpm)")
    ap.add_argument("--force", action="store_true", help="analyse finished files again")
    a = ap.parse_args(argv)
    try:
        orders = [float(o) for o in a.orders.split(",") if o]
        t0 = time.perf_counter()
        rows = run(a.indir, a.outdir, a.analysis, workers=a.workers, scheduler=a.scheduler,
                   bands=a.bands, rpm_column=a.rpm_column, orders=orders, channel=a.channel,
                   force=a.force, log=lambda m: print(m, file=sys.stderr))
    except (ValueError, OSError) as e:
        print(f"sift.batch: {e}", file=sys.stderr)
        return 2
    failed = sum(1 for r in rows if r.get("error"))
    print(f"sift.batch: {len(rows)} files, {failed} failed, {time.perf_counter() - t0:.2f} s; "
          f"{Path(a.outdir) / SUMMARY}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
