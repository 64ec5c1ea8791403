#!/bin/sh
# Campaign throughput of batch mode (docs/batch.md): reentry montecarlo on 1
# thread, scalar (--batch 1) against --batch 4 and 8, with and without wind,
# at 1e-8 and 1e-14, runs in alternation (ROUNDS rounds); prints the CPU
# seconds of each run (the one line's "CPU"). Usage:
#   bench/batch_campaign.sh build/apps/reentry/reentry [N] [ROUNDS]
set -eu
REENTRY=${1:?usage: $0 path/to/reentry [N] [ROUNDS]}
N=${2:-400}
ROUNDS=${3:-2}
for wind in --no-wind --wind; do
  for tol in 1e-8 1e-14; do
    r=0
    while [ "$r" -lt "$ROUNDS" ]; do
      for b in 1 4 8; do
        line=$("$REENTRY" montecarlo --n "$N" --threads 1 --batch "$b" --tol "$tol" $wind --progress off)
        cpu=$(echo "$line" | sed -n 's/.*CPU \([0-9.]*\) s.*/\1/p')
        wall=$(echo "$line" | sed -n 's/.* in \([0-9.]*\) s.*/\1/p')
        echo "$wind tol=$tol batch=$b round=$r cpu_s=$cpu wall_s=$wall"
      done
      r=$((r + 1))
    done
  done
done
