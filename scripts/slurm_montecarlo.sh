#!/usr/bin/env bash
# A reentry Monte Carlo campaign of 10^6 trajectories on a SLURM cluster
# (docs/scaling.md): 8 nodes x 4 ranks x 8 threads (one rank per NUMA
# domain / L3 slice of a 32-core node), Open MPI. Re-submitting the same
# script after a time-out or a node failure resumes the campaign (--resume:
# only the missing trajectories are flown, the file ends identical).
#
#   sbatch scripts/slurm_montecarlo.sh            # or: N=100000 sbatch ...
#SBATCH --job-name=reentry-mc
#SBATCH --nodes=8
#SBATCH --ntasks-per-node=4
#SBATCH --cpus-per-task=8
#SBATCH --time=00:30:00
#SBATCH --output=reentry-mc-%j.log
#SBATCH --open-mode=append
#SBATCH --requeue
set -euo pipefail

N=${N:-1000000}
SEED=${SEED:-1}
REENTRY=${REENTRY:-$PWD/build/apps/reentry/reentry}
OUT=${OUT:-$PWD/campaign/mc_${N}_seed${SEED}.csv}   # on a shared file system: rank 0 writes it
mkdir -p "$(dirname "$OUT")"

export OMP_NUM_THREADS=1   # TBB threads only (--threads)
# The JIT's disk cache per node-local disk: every rank compiles once, then hits the cache.
export TAYLORC_CACHE=${TMPDIR:-/tmp}/taylorc-jit-cache

srun --mpi=pmix --cpu-bind=cores "$REENTRY" montecarlo \
  --n "$N" --seed "$SEED" --wind --tol 1e-8 --backend jit \
  --threads "$SLURM_CPUS_PER_TASK" --chunk 64 \
  --out "$OUT" --summary "${OUT%.csv}_summary.json" --progress off --resume
