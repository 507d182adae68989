#!/usr/bin/env bash
# Whole-process time per IPC-2002 Rovers problem: our hybrid HTN planner (release build of
# the rover example) vs Fast Downward's LAMA-first (PyPI package `up-fast-downward`),
# side by side in one run, same files, same machine. Prints a Markdown table.
#
#   bash benches/rovers_vs_fd.sh [PROBLEM_DIR]
#
# Installs up-fast-downward in a venv under ${FD_VENV:-/tmp/htn-fd-venv} on first use.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(cd "${1:-../shared/benchmarks/rovers-ipc2002}" && pwd)
venv=${FD_VENV:-/tmp/htn-fd-venv}
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q up-fast-downward
fi
fd=$("$venv/bin/python" - <<'PY'
import importlib.util, os
spec = importlib.util.find_spec("up_fast_downward")
print(os.path.join(os.path.dirname(spec.origin), "downward", "fast-downward.py"))
PY
)
cargo build -q --release --example rover
ours=target/release/examples/rover
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
echo "| problem | ours (ms) | ours length | LAMA-first (ms) | LAMA-first length | time ratio |"
echo "|---|---|---|---|---|---|"
tot_ours=0; tot_fd=0; len_ours=0; len_fd=0
for p in "$dir"/p[0-9][0-9].pddl; do
  stem=$(basename "$p" .pddl)
  t0=$(now)
  "$ours" "$p" --variant hybrid --no-scale --out "$work/ours" > /dev/null
  t1=$(now)
  (cd "$work" && "$venv/bin/python" "$fd" --alias lama-first --plan-file "$work/$stem.fd.plan" "$dir/domain.pddl" "$p" > /dev/null 2>&1) || true
  t2=$(now)
  lo=$(grep -c '^(' "$work/ours/$stem.plan" || true)
  lf=$(grep -c "^(" "$work/$stem.fd.plan" 2>/dev/null || true)
  mo=$(echo "($t1 - $t0) * 1000" | bc -l); mf=$(echo "($t2 - $t1) * 1000" | bc -l)
  printf "| %s | %.1f | %d | %.1f | %d | %.0fx |\n" "$stem" "$mo" "$lo" "$mf" "$lf" "$(echo "$mf / $mo" | bc -l)"
  tot_ours=$(echo "$tot_ours + $mo" | bc -l); tot_fd=$(echo "$tot_fd + $mf" | bc -l)
  len_ours=$((len_ours + lo)); len_fd=$((len_fd + lf))
done
printf "| **total** | %.1f | %d | %.1f | %d | %.0fx |\n" "$tot_ours" "$len_ours" "$tot_fd" "$len_fd" "$(echo "$tot_fd / $tot_ours" | bc -l)"
