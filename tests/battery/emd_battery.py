#!/usr/bin/python3
"""The battery that chose Sift's default EMD (docs/conventions-emd.md, "Choosing the default").

usage: emd_battery.py SIFT_PROGRAM [--markdown]

Signals with known truth, each decomposed by `sift emd` under every candidate setting:
  - two tones cos(2 pi 50 t) + a cos(2 pi 50 r t) over Rilling & Flandrin's (2008) plane,
    r in 0.3..0.8, a in 1/4..4 (fs 1000, 4 s): separated when each tone has its own IMF that
    correlates >= 0.95 with it;
  - intermittency: a 50 Hz sine for 4 s then 0.3 sin 2 pi 200 t (fs 2000, 8 s; issue #13), and a
    100 Hz tone with 400 Hz bursts;
  - tone + chirp + trend, step + tone (as in shared/reference/emd), AM-FM with known IF;
  - white noise (n 4096, ten seeds): IMF count, mean-frequency ratio of successive IMFs
    (Flandrin et al. 2004 expect about 2), IMFs that are not IMFs.
Rows other than the presets start from the default (mirror ends, Sift's conventions, the 1e-10
amplitude floor, automatic IMF count) and change what they name.
Per candidate it prints the energy leak (sum ||c_k||^2 / ||x||^2), emd.m's orthogonality index,
separation and IF error. Uses Debian's numpy and scipy; runs in under a minute.
"""
import json, os, subprocess, sys, tempfile
import numpy as np
from scipy.signal import hilbert

CANDIDATES = [
    ("**default** (Rilling, cap 100, pchip)", []),
    ("fix_h 4, cap 50, cubic (the old default)", ["--stop", "fixh:4", "--max-siftings", "50", "--spline", "not-a-knot"]),
    ("S-number 4 (Huang 2003), cap 50, cubic", ["--stop", "snumber:4", "--max-siftings", "50", "--spline", "not-a-knot"]),
    ("fixed 10, cubic", ["--stop", "fixed:10", "--spline", "not-a-knot"]),
    ("Cauchy SD 0.2, cap 100, cubic", ["--stop", "sd:0.2", "--spline", "not-a-knot"]),
    ("Rilling, cap 100, cubic", ["--spline", "not-a-knot"]),
    ("Rilling, cap 30, cubic", ["--max-siftings", "30", "--spline", "not-a-knot"]),
    ("Rilling, cap 100, akima", ["--spline", "akima"]),
    ("Rilling, cap 100, cubic, linear ends", ["--spline", "not-a-knot", "--boundary", "linear"]),
    ("fix_h 4, cap 50, pchip", ["--stop", "fixh:4", "--max-siftings", "50"]),
    ("preset rilling (emd.m)", ["--preset", "rilling"]),
    ("preset pyemd", ["--preset", "pyemd"]),
    ("preset libeemd", ["--preset", "libeemd"]),
    ("preset emd (emd 0.4)", ["--preset", "emd"]),
]


def run(sift, x, fs, args, work):
    np.savetxt(f"{work}/x.csv", x, fmt="%.17g")
    r = subprocess.run([sift, "-q", "emd", f"{work}/x.csv", "--fs", str(fs), "-o", f"{work}/o.npy",
                        "--summary", f"{work}/s.json"] + args, capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise RuntimeError(r.stderr)
    m = np.load(f"{work}/o.npy")
    return m[:, 1:-1], m[:, -1], json.load(open(f"{work}/s.json"))


def corr(a, b):
    na, nb = np.linalg.norm(a), np.linalg.norm(b)
    return 0.0 if na == 0 or nb == 0 else float(np.dot(a, b) / (na * nb))


def separated(imfs, comps):
    best = []
    for c in comps:
        cs = [corr(imfs[:, k], c) for k in range(imfs.shape[1])]
        if not cs or max(cs) < 0.95:
            return False
        best.append(int(np.argmax(cs)))
    return len(set(best)) == len(best)


def if_error(imf, fs, truth_if, trim):
    ph = np.unwrap(np.angle(hilbert(imf)))
    f = np.gradient(ph) * fs / (2 * np.pi)
    return float(np.sqrt(np.mean((f - truth_if)[trim:-trim] ** 2)))


def battery(sift, args, work):
    out = {}
    fs, n = 1000.0, 4000
    t = np.arange(n) / fs
    sep = total = 0
    leaks = []
    for r in (0.3, 0.4, 0.5, 0.6, 0.7, 0.8):
        for a in (0.25, 0.5, 1.0, 2.0, 4.0):
            hi, lo = np.cos(2 * np.pi * 50 * t), a * np.cos(2 * np.pi * 50 * r * t)
            imfs, _, s = run(sift, hi + lo, fs, args, work)
            sep += separated(imfs, [hi, lo])
            total += 1
            leaks.append((s["energy_leak"], f"tones r {r} a {a}"))
    out["two tones separated"] = f"{sep}/{total}"
    # Intermittency (issue #13's signal) and bursts.
    t2 = np.arange(16000) / 2000.0
    x = np.where(t2 < 4, np.sin(2 * np.pi * 50 * t2), 0.3 * np.sin(2 * np.pi * 200 * t2))
    imfs, _, s = run(sift, x, 2000.0, args, work)
    out["intermittent: IMFs, leak"] = f"{s['imf_count']}, {s['energy_leak']:.2f}"
    leaks.append((s["energy_leak"], "intermittent"))
    burst = np.sin(2 * np.pi * 100 * t) + np.where((t % 1.0) < 0.2, 0.5 * np.sin(2 * np.pi * 400 * t), 0)
    _, _, s = run(sift, burst, fs, args, work)
    leaks.append((s["energy_leak"], "bursts"))
    # Tone + chirp + trend.
    tone, chirp = 0.5 * np.sin(2 * np.pi * 120 * t), np.cos(2 * np.pi * (10 * t + 3.75 * t * t))
    imfs, res, s = run(sift, tone + chirp + 0.4 * t + 0.05 * t * t, fs, args, work)
    out["tone+chirp+trend separated"] = "yes" if separated(imfs, [tone, chirp]) else "no"
    leaks.append((s["energy_leak"], "tone+chirp+trend"))
    # Step + tone.
    t3 = np.arange(2000) / fs
    st = np.where(t3 >= 1.0, 1.0, 0.0) + 0.5 * np.sin(2 * np.pi * 20 * t3)
    _, _, s = run(sift, st, fs, args, work)
    leaks.append((s["energy_leak"], "step+tone"))
    # AM-FM: one IMF expected; IF error of the best IMF.
    am = (1 + 0.5 * np.cos(np.pi * t)) * np.cos(2 * np.pi * 50 * t - 10 * np.cos(2 * np.pi * t))
    imfs, _, s = run(sift, am, fs, args, work)
    k = int(np.argmax([corr(imfs[:, j], am) for j in range(imfs.shape[1])]))
    out["AM-FM: IMFs, IF rms Hz"] = (f"{s['imf_count']}, "
                                     f"{if_error(imfs[:, k], fs, 50 + 10 * np.sin(2 * np.pi * t), 200):.4f}")
    leaks.append((s["energy_leak"], "AM-FM"))
    worst = max(leaks)
    out["leak: worst (signal), cases > 1.5"] = (f"{worst[0]:.2f} ({worst[1]}), "
                                               f"{sum(v > 1.5 for v, _ in leaks)}/{len(leaks)}")
    # White noise.
    counts, ratios, non, orth = [], [], 0, []
    for seed in range(10):
        w = np.random.default_rng(seed).standard_normal(4096)
        imfs, _, s = run(sift, w, 1.0, args, work)
        counts.append(s["imf_count"])
        non += s["non_imfs"]
        orth.append(s["orthogonality_emdm"])
        zc = [np.count_nonzero(np.diff(np.signbit(imfs[:, j]))) for j in range(imfs.shape[1])]
        ratios += [zc[j] / zc[j + 1] for j in range(min(5, len(zc) - 1)) if zc[j + 1] > 0]
    out["noise: IMFs, ratio, non-IMFs"] = f"{np.mean(counts):.1f}, {np.median(ratios):.2f}, {non}"
    out["noise: emd.m orthogonality"] = f"{np.mean(orth):.3f}"
    return out


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    sift = sys.argv[1]
    work = tempfile.mkdtemp(prefix="emd-battery-")
    rows = [(name, battery(sift, args, work)) for name, args in CANDIDATES]
    cols = list(rows[0][1])
    print("| candidate | " + " | ".join(cols) + " |")
    print("| --- " * (len(cols) + 1) + "|")
    for name, r in rows:
        print(f"| {name} | " + " | ".join(r[c] for c in cols) + " |")


main()
