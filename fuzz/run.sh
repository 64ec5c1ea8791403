#!/usr/bin/env bash
# Runs every fuzz target of BUILD for SECONDS each (make fuzz FUZZ_SECONDS=N).
# Corpora live in BUILD/fuzz/corpus/<target> (seeded from models/ and tests/
# on first use, growing with each run); crashes, leaks, timeouts and
# mismatches are written to BUILD/fuzz/artifacts/ and fail the run. Turn each
# into a regression test in the normal suite (docs/hardening.md).
#   usage: fuzz/run.sh BUILD SECONDS [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=$1 seconds=$2
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_frontend fuzz_csv fuzz_disk_cache fuzz_expressions)
corpus=$build/fuzz/corpus artifacts=$build/fuzz/artifacts
mkdir -p "$artifacts"

seed() {  # seed TARGET FILES...: copies FILES into an empty corpus
  local dir=$corpus/$1
  shift
  [ -d "$dir" ] && return
  mkdir -p "$dir"
  local f
  for f in "$@"; do [ -f "$f" ] && cp "$f" "$dir/$(echo "$f" | tr '/' '_')"; done
  return 0
}
seed fuzz_frontend models/*.ode models/horus/*.ode tests/frontend/errors/*.ode tests/frontend/data/*.ode
seed fuzz_csv models/data/*.csv tests/*/data/*.csv
seed fuzz_disk_cache
seed fuzz_expressions
# Binary seeds: an entry-shaped input for the cache reader, a few models.
printf '\x01payload of a valid entry\x10\x00\x00\x00\x00' > "$corpus/fuzz_disk_cache/cut"
printf '\x01payload of a valid entry\x30\x00\x00\x00\x41' > "$corpus/fuzz_disk_cache/flip"
printf '\x00TAYLORCJ\x04\x00\x00\x00\x50\x00\x00\x00' > "$corpus/fuzz_disk_cache/header"
printf '\x0b\x21\x04\x20\x07\x09\x09\x02\x05\x03\x06\x07\x08\x09' > "$corpus/fuzz_expressions/a"
printf '\x05\x10\x03\x61\x19\x29\x39\x49\x59\x69\x79\x89\x99\x09' > "$corpus/fuzz_expressions/b"

declare -A max_len=([fuzz_frontend]=8192 [fuzz_csv]=4096 [fuzz_disk_cache]=4096 [fuzz_expressions]=256)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export TAYLORC_CACHE=off
status=0
for t in "${targets[@]}"; do
  echo "== $t: ${seconds} s"
  if ! "$build/fuzz/$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -max_len="${max_len[$t]}" \
      -print_final_stats=1 -artifact_prefix="$artifacts/$t-" "$corpus/$t" 2>"$build/fuzz/$t.log"; then
    echo "$t FAILED: $(grep -m1 -E 'ERROR|SUMMARY|mismatch|differ' "$build/fuzz/$t.log" || tail -1 "$build/fuzz/$t.log")"
    echo "   log: $build/fuzz/$t.log, input: $(ls -t "$artifacts/$t-"* 2>/dev/null | head -1)"
    status=1
  else
    grep -E '^stat::number_of_executed_units|^stat::new_units_added' "$build/fuzz/$t.log" | tr '\n' ' '
    echo
  fi
done
exit $status
