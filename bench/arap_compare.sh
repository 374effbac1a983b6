#!/usr/bin/env bash
# Runs morphspace's arap morph and the numpy/scipy implementation beside it on
# the same meshes, checks that both compute the same in-between, and prints
# the ratios. Needs python3 with numpy and scipy (pip install numpy scipy).
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
cargo run --release -q -p morphspace-core --example arap_timing -- --dump "$tmp" > "$tmp/rust.txt"
python3 bench/arap_scipy.py --dump "$tmp" > "$tmp/scipy.txt"
python3 - "$tmp" <<'PY'
import sys
import numpy as np
d = sys.argv[1]
for dim in (2, 3):
    a = np.loadtxt(f"{d}/arap_{dim}d.txt")
    b = np.loadtxt(f"{d}/arap_{dim}d_scipy.txt").ravel()
    print(f"check {dim}-D: max |rust - scipy| = {np.abs(a - b).max():.2e}")
rows = lambda f: [l.split() for l in open(f"{d}/{f}").read().splitlines()[1:]]
print("dim faces  rust_ms  solves_ms  rust/solves  new_target_ms  scipy_ms  scipy/rust  scipy/new_target")
for r, s in zip(rows("rust.txt"), rows("scipy.txt")):
    rc, rs, rn, sc = float(r[2]), float(r[3]), float(r[4]), float(s[2])
    print(f"{r[0]:>3} {r[1]:>6} {rc:8.2f} {rs:10.2f} {rc / rs:12.2f} {rn:14.2f} {sc:9.2f} {sc / rc:11.2f} {sc / rn:17.2f}")
PY
rm -rf "$tmp"
