#!/usr/bin/env bash
# The main job of `make run`: a demonstration of the compiler and runtime on
# the shipped models (until the reentry application exists).
set -euo pipefail
build=${1:-build}
tc="$build/apps/taylorc"
out=out
mkdir -p "$out"

echo "== The paper's Eq. 13 example: x' = (x^2 + 1) / cos x"
"$tc" decompose models/example13.ode
"$tc" jet models/example13.ode --order 6
"$tc" run models/example13.ode --t-end 0.5 --tol 1e-15

echo
echo "== Kepler, e = 0.5: decomposition and 100 orbits at tol 1e-15"
"$tc" decompose models/kepler.ode
"$tc" run models/kepler.ode --t-end 628.3185307179587 --tol 1e-15 --json
"$tc" run models/kepler.ode --t-end 6.283185307179586 --set e=0.9 --grid 0.1 --csv "$out/kepler_e09.csv"
echo "(one orbit at e = 0.9 written to $out/kepler_e09.csv)"

echo
echo "== Pendulum and Lotka-Volterra (conserved quantities as outputs)"
"$tc" run models/pendulum.ode --t-end 100 --tol 1e-15
"$tc" run models/lotka_volterra.ode --t-end 50 --tol 1e-15
