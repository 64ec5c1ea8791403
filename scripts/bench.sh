#!/usr/bin/env bash
# `make bench`: every benchmark program (Google Benchmark, built with
# -O3 -march=native, bench/) and the reentry timing tables (RKF/TSI ratios
# next to the paper's, experiments.md E2-E3), in one run on this machine.
# Results: out/bench/*.json (docs/benchmarks.md says how to read them).
set -euo pipefail
build=${1:-build}
out=out/bench
mkdir -p "$out"
for b in bench_kernels bench_jit bench_root_finding bench_events bench_rk; do
  exe="$build/bench/$b"
  if [ ! -x "$exe" ]; then
    echo "bench.sh: $exe not built (configure with -DTAYLORC_BUILD_BENCH=ON)" >&2
    exit 1
  fi
  echo "== $b"
  "$exe" --benchmark_out="$out/$b.json" --benchmark_out_format=json
done
echo "== reentry bench (all integrators, no wind and wind seed 1)"
"$build/apps/reentry/reentry" bench --backends cpp,jit,jit-unrolled --integrators tsi,rkf56,rkf56-gstop,dopri5,rkf78 \
  --json "$out/reentry.json"
