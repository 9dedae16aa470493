#!/usr/bin/env bash
# The flagship demo (make demo): simulate the paper's 2 -> 3 dual-clutch shift at an engine
# speed of 100 rad/s, then ask the STFT and the Hilbert-Huang transform what drives the
# relative acceleration of engine and flywheel (theta2'' - theta1''), as in Fig. 11-12.
# Each step prints its command. Outputs go to build/demo/ (SIFT_DEMO_OUT to change).
set -euo pipefail
sift=${1:-build/release/bin/sift}
here=$(cd "$(dirname "$0")" && pwd)
out=${SIFT_DEMO_OUT:-build/demo}
mkdir -p "$out"
step() { echo; echo "\$ sift ${*}"; "$sift" "$@"; }
# The most frequent value of a track's freq_hz column, to the nearest 0.5 Hz.
mode_of_track() {
  awk -F, '!/^#/ && $1 != "time_s" && $3 > 0 { f = int($2 * 2 + 0.5) / 2; n[f]++ }
           END { best = -1; for (f in n) if (n[f] > best) { best = n[f]; m = f }; printf "%.1f", m }' "$1"
}

echo "== Sift demo: a 2 -> 3 shift of the paper's dual-clutch powertrain, analysed two ways =="
rpm=954.93  # 100 rad/s, the paper's Section 3.1 engine speed
step simulate shift --from 2 --to 3 --rpm "$rpm" --duration 3 --fs 2000 \
  --channels time_s,accel_J2-accel_J1,rpm -o "$out/shift23.csv"
step info "$out/shift23.csv"
step dominant "$out/shift23.csv" --channel accel_J2-accel_J1 --method stft --band 10:200 \
  -o "$out/dominant_stft.csv"
step dominant "$out/shift23.csv" --channel accel_J2-accel_J1 --method hht --band 10:200 \
  -o "$out/dominant_hht.csv"
step compare "$out/shift23.csv" --channel accel_J2-accel_J1 --fmax 150 --frame 512 --hop 64 \
  --png "$out/compare.png"
step marginal "$out/shift23.csv" --channel accel_J2-accel_J1 --mask orders:4,2 --rpm-column rpm \
  --fmax 150 --bins 600 --peaks 2 -o "$out/marginal_peaks_orders.csv"

f2=$(awk -v r="$rpm" 'BEGIN { printf "%.1f", 2 * r / 60 }')
f4=$(awk -v r="$rpm" 'BEGIN { printf "%.1f", 4 * r / 60 }')
echo
echo "== What Sift sees =="
echo "engine orders 2 and 4 at $rpm rpm: $f2 Hz and $f4 Hz (the paper: about 32 and 64 Hz)"
echo "dominant frequency by STFT (most frequent along the track): $(mode_of_track "$out/dominant_stft.csv") Hz"
echo "dominant frequency by HHT  (most frequent along the track): $(mode_of_track "$out/dominant_hht.csv") Hz"
echo "time-frequency maps side by side: $out/compare.png"
echo "(here plain EMD leaves orders 2 and 4, an octave apart, in one IMF, whose instantaneous"
echo " frequency swings about the stronger; the STFT resolves both: see the two maps)"
peaks=$(awk -F, '!/^#/ && $1 != "rank" { printf "%s%.2f", (n++ ? " and " : ""), $2 }' "$out/marginal_peaks_orders.csv")
echo "HHT with masks that follow orders 4 and 2 along the rpm channel: marginal peaks at $peaks Hz"
echo "the whole study of the paper (Table 2 to Fig. 23, report.md): make study, or sift study OUTDIR"
