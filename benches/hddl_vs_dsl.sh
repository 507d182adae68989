#!/usr/bin/env bash
# The compiled HDDL Rover against our hand-written DSL Rover on the same problems, side by
# side in one run (issue #17: "the compiled HDDL Rover plans as fast as our hand-written
# DSL Rover on problems both can read").
#
#   bash benches/hddl_vs_dsl.sh [RUNS] [PROBLEM...]
#   default: 5 runs of each of Rover-GTOHP p01-p30
#
# Both read the same facts: every Rover-GTOHP problem (HDDL) is also written as an IPC
# Rovers STRIPS problem by dropping its `(:htn ...)` block (objects, init and goal are
# STRIPS Rovers'). `hddl` plans the HDDL problem (its task network, total order) with the
# domain compiled by `hddl_domain!`; `rover --variant task-only` plans the STRIPS problem
# (its goals) with the domain written with `operator!`/`method!`. Each process is timed
# whole (start-up, reading, planning, writing), the two alternate run by run, and the
# table gives the medians, their ratio and both plans' lengths. Plans are checked by
# independent tools when present: the HDDL plan by pandaPIparser -V ($PANDAPIPARSER, else
# /work/tools-build/pandaPIparser), the STRIPS plan by VAL against data/rovers-ipc2002's
# domain ($VALIDATE, else /tmp/val/bin/Validate; ../shared/tools/build-val.sh builds it).
# CI does not run this script.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
shift || true
src=../shared/benchmarks/hddl-ipc2020/total-order/Rover-GTOHP
if [ $# -gt 0 ]; then problems=("$@"); else problems=("$src"/p*.hddl); fi
. benches/hddl_verifier.sh
validate=${VALIDATE:-/tmp/val/bin/Validate}
cargo build -q --release --example hddl --example rover
bin=${CARGO_TARGET_DIR:-target}/release/examples
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

strips() { # HDDL problem -> STRIPS problem without the task network
  python3 - "$1" "$2" <<'EOF'
import re, sys
s = re.sub(r';[^\n]*', '', open(sys.argv[1]).read())
i = s.find('(:htn')
if i >= 0:
    depth = 0
    for j in range(i, len(s)):
        depth += {'(': 1, ')': -1}.get(s[j], 0)
        if depth == 0:
            s = s[:i] + s[j + 1:]
            break
open(sys.argv[2], 'w').write(s)
EOF
}
# Microseconds, read in this shell: no `date` process (nor command substitution) between a
# program and the clock.
now_us() { now=${EPOCHREALTIME/[.,]/}; }
median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

echo "| problem | HDDL actions | HDDL ms (search) | DSL steps | DSL ms (search) | HDDL / DSL time | HDDL verified | DSL verified |"
echo "|---|---:|---:|---:|---:|---:|---|---|"
ratios=()
for p in "${problems[@]}"; do
  stem=$(basename "$p" .hddl)
  strips "$p" "$work/$stem.pddl"
  : >"$work/h.ms"; : >"$work/d.ms"
  for _ in $(seq "$runs"); do
    now_us; t0=$now
    "$bin/hddl" "$src/domain.hddl" "$p" --out "$work/$stem.hddl.plan" >/dev/null 2>"$work/$stem.hddl.err"
    now_us; t1=$now
    "$bin/rover" --variant task-only --no-scale --no-geometric "$work/$stem.pddl" --out "$work/dsl" >"$work/$stem.table"
    now_us; t2=$now
    echo "$((t1 - t0))" >>"$work/h.ms"
    echo "$((t2 - t1))" >>"$work/d.ms"
  done
  h=$(median <"$work/h.ms"); d=$(median <"$work/d.ms")
  ratio=$(echo "$h / $d" | bc -l)
  ratios+=("$ratio")
  actions=$(awk '/^==>/{on=1;next} /^root/{on=0} on && NF' "$work/$stem.hddl.plan" | wc -l)
  steps=$(grep -E "^\| $stem \|" "$work/$stem.table" | awk -F'|' '{gsub(/ /, "", $5); print $5}')
  solved=$(grep -E "^\| $stem \|" "$work/$stem.table" | awk -F'|' '{gsub(/ /, "", $4); print $4}')
  [ "$solved" = yes ] || steps="not solved"
  # In-process search time of each (the last run): hddl's "N actions, M nodes, T s" line, the table's ms.
  hs=$(grep -oE '[0-9.]+ s$' "$work/$stem.hddl.err" | tail -1 | awk '{printf "%.1f", $1 * 1000}')
  ds=$(grep -E "^\| $stem \|" "$work/$stem.table" | awk -F'|' '{gsub(/ /, "", $6); print $6}')
  if [ -x "$verifier" ]; then
    if "$verifier" -V "$src/domain.hddl" "$p" "$work/$stem.hddl.plan" 2>&1 | grep -q "Plan verification result: .*true"; then v=yes; else v=**NO**; fi
  else
    v="(no verifier)"
  fi
  if [ -x "$validate" ]; then
    if LD_LIBRARY_PATH="$(dirname "$validate")" "$validate" data/rovers-ipc2002/domain.pddl "$work/$stem.pddl" "$work/dsl/$stem.task-only.plan" 2>&1 | grep -q "Plan valid"; then w=yes; else w=**NO**; fi
  else
    w="(no VAL)"
  fi
  printf "| %s | %s | %.1f (%s) | %s | %.1f (%s) | %.2f | %s | %s |\n" "$stem" "$actions" "$(echo "$h / 1000" | bc -l)" "$hs" "$steps" "$(echo "$d / 1000" | bc -l)" "$ds" "$ratio" "$v" "$w"
done
m=$(printf "%s\n" "${ratios[@]}" | median)
printf "\nmedian HDDL / DSL whole-process time over %d problems: %.2f (%d runs each, alternating)\n" "${#problems[@]}" "$m" "$runs"
