#!/usr/bin/env bash
# The JSON (and CSV) outputs of `reentry simulate` with every integrator and
# of `taylorc run` for the models in models/, one file per run, for a
# byte-for-byte comparison of two builds (a refactoring of the integrators
# must not change a digit):
#
#   scripts/integrator_outputs.sh BUILD_DIR OUT_DIR      # write the outputs
#   scripts/integrator_outputs.sh --compare DIR_A DIR_B  # cmp every file
#
# Each run's stdout goes to NAME.json, its exit status and stderr to
# NAME.rc (failures are outputs too). --timing is never used, so every
# output is deterministic.
set -u

if [ "${1:-}" = "--compare" ]; then
  a=$2 b=$3 same=0 differ=0
  for f in "$a"/*; do
    name=$(basename "$f")
    if cmp -s "$f" "$b/$name"; then
      same=$((same + 1))
    else
      echo "DIFFERS: $name"
      differ=$((differ + 1))
    fi
  done
  for f in "$b"/*; do [ -e "$a/$(basename "$f")" ] || { echo "ONLY IN $b: $(basename "$f")"; differ=$((differ + 1)); }; done
  echo "$same identical, $differ different"
  [ "$differ" -eq 0 ]
  exit
fi

build=$(cd "${1:?build dir}" && pwd)
out=${2:?output dir}
mkdir -p "$out"
out=$(cd "$out" && pwd)
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
reentry=$build/apps/reentry/reentry
taylorc=$build/apps/taylorc
data=$root/tests/gstop/data

run() {  # NAME COMMAND...
  local name=$1
  shift
  (cd "$out" && "$@" >"$name.json" 2>"$name.err")
  echo "rc $?" >"$out/$name.rc"
  cat "$out/$name.err" >>"$out/$name.rc"
  rm -f "$out/$name.err"
}

for integ in tsi rkf56 rkf56-gstop dopri5 rkf78; do
  for tol in 1e-6 1e-10 1e-13; do
    run "horus_${integ}_${tol}" "$reentry" simulate --backend cpp --integrator "$integ" --tol "$tol" --json
    run "horus_wind1_${integ}_${tol}" "$reentry" simulate --backend cpp --integrator "$integ" --tol "$tol" \
      --wind-seed 1 --json
    run "cartesian_${integ}_${tol}" "$reentry" simulate --backend cpp --integrator "$integ" --tol "$tol" \
      --cartesian --json
  done
  run "horus_wind3_model_${integ}" "$reentry" simulate --backend cpp --integrator "$integ" --tol 1e-9 \
    --wind-seed 3 --profile model --json
  run "horus_csv_${integ}" "$reentry" simulate --backend cpp --integrator "$integ" --tol 1e-9 --wind-seed 2 \
    --csv "csv_${integ}.csv" --csv-dt 7 --json
done

for model in "$root"/models/*.ode; do
  m=$(basename "$model" .ode)
  for tol in 1e-8 1e-15; do
    run "run_${m}_${tol}" "$taylorc" run "$model" --backend interp --t-end 20 --tol "$tol" --json
  done
done
for finder in poly ratio muller newton; do
  for gs in "" --no-gstop; do
    run "ball_spline_${finder}${gs}" "$taylorc" run "$root/models/ball.ode" --backend interp --t-end 100 \
      --set c=0.97 --spline "wind=$data/wind_points.csv" --finder "$finder" $gs --json
    run "ball_coeffs_${finder}${gs}" "$taylorc" run "$root/models/ball.ode" --backend interp --t-end 40 \
      --table "wind=$data/wind_coeffs.csv" --finder "$finder" $gs --json
  done
done
run ball_pchip_back "$taylorc" run "$root/models/ball.ode" --backend interp --t-end -3 \
  --pchip "wind=$data/wind_points.csv" --json
run ball_linear_events "$taylorc" run "$root/models/ball.ode" --backend interp --t-end 100 --max-events 25 \
  --linear "wind=$data/wind_points.csv" --json
run ball_linear_csv "$taylorc" run "$root/models/ball.ode" --backend interp --t-end 20 --grid 0.25 \
  --csv ball_linear.csv --linear "wind=$data/wind_points.csv" --json
echo "$(ls "$out" | wc -l) files in $out"
