#!/usr/bin/env bash
# Anytime plan quality, side by side in one run: IPC-2002 Rovers (STRIPS, hybrid) plan
# length and the temporal track's makespan, first plan vs `--anytime MS` (default 500 ms
# per problem). Prints one Markdown table and the totals. The plans are checked in the
# tests (tests/rovers_anytime.rs: the STRIPS and temporal checkers) and, for the temporal
# track, with VAL by benches/rovers_temporal.sh.
#
#   bash benches/rovers_anytime.sh [MS]
set -euo pipefail
cd "$(dirname "$0")/.."
ms=${1:-500}
cargo build -q --release --example rover
rover=${CARGO_TARGET_DIR:-target}/release/examples/rover
strips=data/rovers-ipc2002
temporal=../shared/benchmarks/rovers-time-ipc2002
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$rover" "$strips"/p*.pddl --variant hybrid >"$work/first"
"$rover" "$strips"/p*.pddl --variant hybrid --anytime "$ms" >"$work/anytime"
"$rover" --temporal "$temporal"/p*.pddl >"$work/tfirst"
"$rover" --temporal "$temporal"/p*.pddl --anytime "$ms" >"$work/tanytime"
# Rows `| pNN | ...`: problem, then the columns asked for.
rows() { grep -E '^\| p[0-9]+ ' "$1" | awk -F'|' -v a="$2" -v b="$3" '{gsub(/ /, "", $2); gsub(/ ms/, "", $(b)); print $2, $(a), $(b)}'; }
rows "$work/first" 5 6 >"$work/s1"
rows "$work/anytime" 5 6 >"$work/s2"
rows "$work/tfirst" 3 5 >"$work/t1"
rows "$work/tanytime" 3 5 >"$work/t2"
echo "| problem | steps, first plan | ms | steps, anytime $ms ms | ms | makespan, first plan | ms | makespan, anytime $ms ms | ms |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
paste -d' ' "$work/s1" "$work/s2" "$work/t1" "$work/t2" | awk '
  { printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $5, $6, $8, $9, $11, $12
    s1 += $2; s2 += $5; t1 += $8; t2 += $11; m1 += $3; m2 += $6; n1 += $9; n2 += $12 }
  END { printf "| **total** | %d | %.1f | %d | %.1f | %.2f | %.1f | %.2f | %.1f |\n", s1, m1, s2, m2, t1, n1, t2, n2 }'
