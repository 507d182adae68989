#!/usr/bin/env bash
# IPC-2002 Rovers, temporal track, side by side: our planner (`rover --temporal`, release
# build, all 20 problems in one process) and LPG-td (PyPI `up-lpg`, binary `lpg`, first
# solution: `-n 1`), every plan checked with VAL. Prints a Markdown table and totals:
# valid plans, total makespan, whole-process time of each and their ratio.
#
#   bash benches/rovers_temporal.sh [PROBLEM_DIR]
#
# Builds VAL with ../shared/tools/build-val.sh (in ${VAL_DIR:-/tmp/val}); installs up-lpg
# in a venv under ${LPG_VENV:-/work/venv-lpg} on first use (outside the repository).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(cd "${1:-../shared/benchmarks/rovers-time-ipc2002}" && pwd)
val_dir=${VAL_DIR:-/tmp/val}
validate=$(bash ../shared/tools/build-val.sh "$val_dir" | tail -1)
venv=${LPG_VENV:-/work/venv-lpg}
find_lpg='import importlib.util, os; s = importlib.util.find_spec("up_lpg"); print(os.path.join(os.path.dirname(s.origin), "lpg"))'
if ! "$venv/bin/python" -c "$find_lpg" >/dev/null 2>&1; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q up-lpg
fi
lpg=$("$venv/bin/python" -c "$find_lpg")
cargo build -q --release --example rover
ours=${CARGO_TARGET_DIR:-target}/release/examples/rover
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
now() { date +%s.%N; }
val() { # domain problem plan -> makespan, or "invalid"
  local out
  out=$(LD_LIBRARY_PATH="$val_dir/bin" "$validate" -t 0.001 "$1" "$2" "$3" 2>&1 || true)
  if grep -q "Plan valid" <<<"$out"; then grep "Final value" <<<"$out" | awk '{print $3}'; else echo invalid; fi
}

t0=$(now)
"$ours" --temporal "$dir"/p*.pddl --out "$work/ours" >"$work/ours.table"
t1=$(now)
ours_time=$(echo "$t1 - $t0" | bc -l)

lpg_time=0
echo "| problem | ours makespan (VAL) | LPG-td first makespan (VAL) | LPG-td time (s) |"
echo "|---|---:|---:|---:|"
ours_valid=0; lpg_valid=0; ours_total=0; lpg_total=0
for p in "$dir"/p*.pddl; do
  name=$(basename "$p" .pddl)
  ours_ms=$(val "$dir/domain.pddl" "$p" "$work/ours/$name.plan")
  [ "$ours_ms" != invalid ] && { ours_valid=$((ours_valid + 1)); ours_total=$(echo "$ours_total + $ours_ms" | bc -l); }
  s=$(now)
  (cd "$work" && timeout 120 "$lpg" -o "$dir/domain.pddl" -f "$p" -n 1 -out "$work/$name.lpg" >/dev/null 2>&1 || true)
  e=$(now)
  lpg_time=$(echo "$lpg_time + $e - $s" | bc -l)
  lpg_ms=invalid
  if [ -f "$work/$name.lpg" ]; then
    # LPG writes `[5.0000])`: the stray `)` is not IPC syntax.
    grep -E '^[0-9.]+:' "$work/$name.lpg" | sed -E 's/\]\)\s*$/]/' >"$work/$name.lpg.plan"
    lpg_ms=$(val "$dir/domain.pddl" "$p" "$work/$name.lpg.plan")
  fi
  [ "$lpg_ms" != invalid ] && { lpg_valid=$((lpg_valid + 1)); lpg_total=$(echo "$lpg_total + $lpg_ms" | bc -l); }
  printf "| %s | %s | %s | %.2f |\n" "$name" "$ours_ms" "$lpg_ms" "$(echo "$e - $s" | bc -l)"
done
printf "\nours: %d/20 valid, total makespan %.1f, whole process %.3f s (all 20 in one run)\n" "$ours_valid" "$ours_total" "$ours_time"
printf "LPG-td first solution: %d/20 valid, total makespan %.1f, whole process %.3f s (20 runs)\n" "$lpg_valid" "$lpg_total" "$lpg_time"
printf "time ratio (LPG-td / ours): %.1fx\n" "$(echo "$lpg_time / $ours_time" | bc -l)"
