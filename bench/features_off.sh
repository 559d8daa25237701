#!/bin/bash
# What the effects the engine can simulate cost when a scene has none of
# them: the EDMD main case (N = 1e4 elastic disks, phi = 0.70, periodic)
# run by the engine (every kernel compiled in; it picks the one without
# effects) and by its reference build SANDSWIM_EDMD_FLAT_ONLY (only that
# kernel exists, as if walls, lid, swimmer, restitution, TC and gravity had
# never been written), side by side:
#   - wall clock: alternating runs, each the median of 5 segments of 2 time
#     units after t = 10 (CPU time of the process);
#   - instructions a collision (valgrind --tool=cachegrind --cache-sim=no,
#     deterministic): one time unit (about 1.1e5 collisions) after t = 10,
#     minus the same run stopped at t = 10.
# usage: bench/features_off.sh [BUILD_DIR]    (default: build; ROUNDS=5)
set -euo pipefail
B=${1:-build}
ENGINE=$B/bench_edmd_main
REF=$B/bench_edmd_main_flat_only
for bin in "$ENGINE" "$REF"; do
  if [ ! -x "$bin" ]; then
    echo "features_off.sh: $bin is missing; build it with" >&2
    echo "  cmake --build $B --target bench_edmd_main bench_edmd_main_flat_only" >&2
    exit 1
  fi
done
ROUNDS=${ROUNDS:-5}

rate() { "$1" | awk '{print $2}'; }
median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

e_rates=() r_rates=()
for _ in $(seq "$ROUNDS"); do
  e_rates+=("$(rate "$ENGINE")")
  r_rates+=("$(rate "$REF")")
done
e_med=$(printf '%s\n' "${e_rates[@]}" | median)
r_med=$(printf '%s\n' "${r_rates[@]}" | median)

printf '| %-52s | %12s | %s\n' "main case, phi = 0.70, N = 1e4" "value" "runs"
printf '|%s|%s|\n' "$(printf -- '-%.0s' {1..54})" "$(printf -- '-%.0s' {1..14})"
printf '| %-52s | %12.4g | %s\n' "engine, all effects compiled in [coll/s]" "$e_med" "${e_rates[*]}"
printf '| %-52s | %12.4g | %s\n' "reference build, only the no-effect kernel [coll/s]" "$r_med" "${r_rates[*]}"
printf '| %-52s | %+11.1f%% | reference/engine - 1 (target < 2%%)\n' "cost of the effects, off, by wall clock" \
  "$(awk -v a="$e_med" -v b="$r_med" 'BEGIN {print 100 * (b / a - 1)}')"

if command -v valgrind > /dev/null; then
  irefs() {    # instructions of one run: binary, arguments...
    valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null "$@" 2>&1 \
      | awk '/I +refs:/ {gsub(",", "", $NF); print $NF}'
  }
  per_collision() {
    local base full n
    base=$(irefs "$1" --rounds 0)
    full=$(irefs "$1" --rounds 1 --duration 1)
    n=$("$1" --rounds 1 --duration 1 | awk '{print $4}')
    awk -v a="$base" -v b="$full" -v n="$n" 'BEGIN {printf "%.1f", (b - a) / n}'
  }
  e_ir=$(per_collision "$ENGINE")
  r_ir=$(per_collision "$REF")
  printf '| %-52s | %12s |\n' "engine, instructions a collision" "$e_ir"
  printf '| %-52s | %12s |\n' "reference build, instructions a collision" "$r_ir"
  printf '| %-52s | %+11.2f%% | engine/reference - 1 (target < 2%%)\n' "cost of the effects, off, by instructions" \
    "$(awk -v a="$e_ir" -v b="$r_ir" 'BEGIN {print 100 * (a / b - 1)}')"
else
  echo "(valgrind not installed: no instruction counts)"
fi
