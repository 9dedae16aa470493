#!/usr/bin/env bash
# The flagship demo (make demo): what Sift sees in a signal. Each step prints its command.
set -euo pipefail
sift=${1:-build/release/bin/sift}
here=$(cd "$(dirname "$0")" && pwd)
out=${SIFT_DEMO_OUT:-build/demo}
mkdir -p "$out"
step() { echo; echo "\$ sift ${*}"; "$sift" "$@"; }

echo "== Sift demo: an engine run-up recorded by an accelerometer (samples/runup.wav) =="
step info "$here/runup.wav"
