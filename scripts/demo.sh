#!/usr/bin/env bash
# The main job of `make run`: a short taylorc demonstration, then the
# reentry application (docs/reentry.md): the reference HORUS trajectory
# without and with wind, its plots (paper Figs. 1-3, ground track) in out/,
# the TSI-vs-RKF comparison (paper Tables 3-4, Fig. 4), small Monte Carlo
# campaigns with their plots, the paper's Tables 2/5/6 with a small batch,
# a work-precision diagram and a short timing table.
set -euo pipefail
build=${1:-build}
tc="$build/apps/taylorc"
re="$build/apps/reentry/reentry"
out=out
mkdir -p "$out"
# matplotlib comes from Debian's python3-matplotlib (scripts/install-deps.sh).
py=/usr/bin/python3
[ -x "$py" ] || py=python3

echo "== taylorc: the paper's Eq. 13 example x' = (x^2 + 1) / cos x and a Kepler orbit"
"$tc" decompose models/example13.ode
"$tc" run models/example13.ode --t-end 0.5 --tol 1e-15
"$tc" run models/kepler.ode --t-end 628.3185307179587 --tol 1e-15

echo
echo "== reentry: the reference trajectory, no wind (models/horus.ode, LLVM JIT, tol 1e-10)"
"$re" simulate --csv "$out/reference.csv"
"$re" simulate --json > "$out/reference.json"

echo
echo "== reentry: the same profile through wind profile seed 1 (models/horus_wind.ode)"
"$re" wind --seed 1 --csv "$out/wind1_samples.csv" --fine "$out/wind1_fine.csv" --export "$out/wind1.csv"
"$re" simulate --wind-seed 1 --csv "$out/wind1_traj.csv"
"$re" simulate --wind-seed 1 --json > "$out/wind1.json"
echo "-- reproduced from the exported profile ($out/wind1.csv):"
"$re" simulate --wind-file "$out/wind1.csv" | sed -n 2p

echo
echo "== reentry: three more wind profiles (seeds 2-4)"
for s in 2 3 4; do
  "$re" wind --seed "$s" --export "$out/wind$s.csv" > /dev/null
  "$re" simulate --wind-seed "$s" --csv "$out/wind${s}_traj.csv" | sed -n '2p;4p;7,99p' | sed "s/^/  seed $s: /"
done

echo
echo "== reentry compare: TSI vs RKF5(6) with and without G-stop vs a long double reference (Tables 3-4, Fig. 4)"
"$re" compare --csv "$out/fig4_compare.csv"

echo
echo "== reentry montecarlo: 300 dispersed profiles, each through its own random wind (docs/reentry.md)"
"$re" montecarlo --n 300 --wind --backend cpp --tol 1e-8 --out "$out/mc_wind.csv" --summary "$out/mc_wind_summary.json"
"$re" montecarlo --n 300 --backend cpp --tol 1e-8 --out "$out/mc.csv" --summary "$out/mc_summary.json"

echo
echo "== reentry tables: the paper's Tables 2, 5, 6 with a small batch (N = 20; docs/paper-tables.md has a larger run)"
"$re" tables --n 20 --tols 1e-6,1e-10,1e-14 --orders 6-18 --json "$out/tables.json" --markdown "$out/tables.md"
sed -n '/## Table 2/,/## Table 5/p' "$out/tables.md" | head -12

echo
echo "== reentry workprecision: error vs a long double reference against CPU time (5 trajectories)"
"$re" workprecision --n 5 --tols 1e-6,1e-8,1e-10,1e-12,1e-14 --json "$out/workprecision.json"

echo
echo "== plots"
if "$py" -c "import matplotlib" 2> /dev/null; then
  "$py" scripts/plot_trajectory.py --csv "no wind=$out/reference.csv" --csv "wind 1=$out/wind1_traj.csv" \
    --csv "wind 2=$out/wind2_traj.csv" --csv "wind 3=$out/wind3_traj.csv" --csv "wind 4=$out/wind4_traj.csv" \
    --out "$out/fig1_trajectory.png" --constraints-out "$out/constraints.png"
  "$py" scripts/plot_wind.py --samples "$out/wind1_samples.csv" --fine "$out/wind1_fine.csv" \
    --out "$out/fig2_wind.png" --title "wind profile, seed 1"
  "$py" scripts/plot_distance.py --csv "no wind=$out/reference.csv" --json "no wind=$out/reference.json" \
    --csv "wind 1=$out/wind1_traj.csv" --json "wind 1=$out/wind1.json" --out "$out/fig3_distance.png"
  "$py" scripts/plot_groundtrack.py --csv "no wind=$out/reference.csv" --csv "wind 1=$out/wind1_traj.csv" \
    --csv "wind 2=$out/wind2_traj.csv" --csv "wind 3=$out/wind3_traj.csv" --csv "wind 4=$out/wind4_traj.csv" \
    --out "$out/groundtrack.png"
  "$py" scripts/plot_compare.py --csv "$out/fig4_compare.csv" --out "$out/fig4_compare.png"
  "$py" scripts/plot_montecarlo.py --csv "$out/mc_wind.csv" --track "$out/reference.csv" \
    --footprint "$out/mc_wind_footprint.png" --histograms "$out/mc_wind_histograms.png" \
    --title "300 dispersed flights, random winds"
  "$py" scripts/plot_montecarlo.py --csv "$out/mc.csv" --track "$out/reference.csv" \
    --footprint "$out/mc_footprint.png" --histograms "$out/mc_histograms.png" --title "300 dispersed flights, no wind"
  "$py" scripts/plot_workprecision.py --json "$out/workprecision.json" --out "$out/workprecision.png"
  ls -1 "$out"/*.png
else
  echo "(matplotlib not found: no plots)"
fi

echo
echo "== timing: microseconds per reference trajectory (reentry bench; full table: docs/reentry.md)"
"$re" bench --tols 1e-6,1e-10,1e-14 --min-time 0.2
