#!/usr/bin/env bash
# Our `hddl` example against HyperTensioN's C++ backend, problem by problem, side by side
# in one run (issue #17: "each problem solved faster than HyperTensioN's C++ backend solves
# it (both binaries already compiled; whole-process time of the run)").
#
#   bash benches/hddl_vs_hypertension.sh FOLDER HT_DIR [PAIRS [LIMIT_S]]
#   e.g. bash benches/hddl_vs_hypertension.sh ../shared/benchmarks/hddl-ipc2020/total-order/Rover-GTOHP /tmp/ht/rover-to
#   default: 11 pairs of runs on each problem of FOLDER that HT_DIR has a binary for, each
#   run stopped after LIMIT_S seconds (default 60)
#
# FOLDER holds domain.hddl and the problems. HT_DIR holds one HyperTensioN binary per
# problem, named after the problem (`p01`, ...),
# built outside the repository from HyperTensioN's sources (Hype.rb with the extensions it
# ran with at IPC 2020, `typredicate pullup dejavu`, and its C++ output `cpp`, then
# `g++ -O3 -DIPC`): HyperTensioN compiles each domain and problem into one program, which
# prints its plan in the IPC format. Nothing of it is in this repository.
#
# Each pair runs ours, then theirs, each process timed whole (start-up, reading, planning,
# the plan written to the standard output, sent to /dev/null), after one warm-up run of
# each (a problem where a warm-up takes over 2 s gets 3 pairs): its wall time, from a
# shell that starts it as any shell does (see `wall`), then, where `perf` can count
# (linux-perf, perf_event_paranoid <= 2), its cpu time in a second run of each. Every run
# is stopped after LIMIT_S seconds of cpu. The table gives the wall medians, the median of
# the pair-by-pair ratios (ours / theirs) with its range, the median of the pairs' cpu
# ratios, and both plans' lengths; one more run of each writes its plan, which
# pandaPIparser -V checks ($PANDAPIPARSER, else /work/tools-build/pandaPIparser; built by
# ../shared/tools/build-pandapiparser.sh). CI does not run this script.
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: benches/hddl_vs_hypertension.sh FOLDER HT_DIR [PAIRS [LIMIT_S]]"
src=$(cd "${1:?$usage}" && pwd)
ht=$(cd "${2:?$usage}" && pwd)
pairs=${3:-11}
limit=${4:-60}
problems=()
for p in "$src"/*.hddl; do
  case "$(basename "$p")" in domain*) ;; *) problems+=("$p") ;; esac
done
. benches/hddl_verifier.sh
cargo build -q --release --example hddl
bin=${CARGO_TARGET_DIR:-target}/release/examples/hddl
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Microseconds, from bash itself: a `date` process would add its own start-up to a run.
now() { local t=${EPOCHREALTIME/[.,]/}; echo "$t"; }
# wall OUT PROGRAM ARGS...: PROGRAM's wall time in microseconds, to OUT. The clock is read
# in this shell (no command substitution), and a subshell sets the limit (cpu seconds) and
# becomes the program: one fork and one exec between the readings, as for any program
# started from a shell (`timeout PROGRAM` would add the fork and exec of `timeout`, 5-6 ms
# here, to both sides and pull every ratio towards 1).
wall() {
  local out=$1 t0 t1; shift
  t0=${EPOCHREALTIME/[.,]/}
  (ulimit -t "$limit"; exec "$@") >/dev/null 2>&1 || true
  t1=${EPOCHREALTIME/[.,]/}
  echo "$((t1 - t0))" >"$out"
}
# cpu OUT PROGRAM ARGS...: PROGRAM's cpu time in microseconds (perf stat's task-clock), to
# OUT; "-" where perf cannot count (not installed, or perf_event_paranoid above 2).
if perf stat -x, -o /dev/null -e task-clock true 2>/dev/null; then
  cpu() {
    local out=$1; shift
    (ulimit -t "$limit"; exec perf stat -x, -o "$out.perf" -e task-clock "$@") >/dev/null 2>&1 || true
    awk -F, '/task-clock/ {printf "%d\n", $1 * 1000}' "$out.perf" >"$out"
  }
else
  cpu() { echo - >"$1"; }
fi
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
actions() { awk '/^==>/{on=1;next} /^root/{on=0} on && NF' "$1" | wc -l; }
verified() {
  if [ ! -x "$verifier" ]; then echo "(no verifier)"; return; fi
  if "$verifier" -V "$src/domain.hddl" "$1" "$2" 2>&1 | grep -q "Plan verification result: .*true"; then
    echo yes
  else
    echo "**NO**"
  fi
}

echo "| problem | ours ms | HyperTensioN ms | ours / theirs, median of pairs (range) | cpu, ours / theirs | ours actions | their actions | verified (ours, theirs) |"
echo "|---|---:|---:|---|---:|---:|---:|---|"
faster=0; total=0; refuted=0; ours_actions=0; their_actions=0
for p in "${problems[@]}"; do
  stem=$(basename "$p" .hddl)
  [ -x "$ht/$stem" ] || continue
  total=$((total + 1))
  timeout "$limit" "$bin" "$src/domain.hddl" "$p" >/dev/null 2>&1 || true
  w0=$(now)
  if ! timeout "$limit" "$ht/$stem" >/dev/null 2>&1; then
    # Not solved in the limit (or failed): ours alone, once.
    t0=$(now)
    timeout "$limit" "$bin" "$src/domain.hddl" "$p" >"$work/ours.plan" 2>/dev/null || true
    t1=$(now)
    na=$(actions "$work/ours.plan")
    printf "| %s | %.1f | not solved in %s s | | | %s | | %s, |\n" "$stem" "$(echo "($t1 - $t0) / 1000" | bc -l)" \
      "$limit" "$na" "$(verified "$p" "$work/ours.plan")"
    faster=$((faster + 1))
    continue
  fi
  w1=$(now)
  # A problem one of them takes seconds on (HyperTensioN's p30) gets 3 pairs.
  n=$pairs
  if [ $((w1 - w0)) -gt 2000000 ] && [ "$n" -gt 3 ]; then n=3; fi
  : >"$work/a"; : >"$work/b"; : >"$work/r"; : >"$work/c"
  for _ in $(seq "$n"); do
    wall "$work/ta" "$bin" "$src/domain.hddl" "$p"
    wall "$work/tb" "$ht/$stem"
    cpu "$work/ca" "$bin" "$src/domain.hddl" "$p"
    cpu "$work/cb" "$ht/$stem"
    read -r a <"$work/ta"; read -r b <"$work/tb"; read -r ca <"$work/ca"; read -r cb <"$work/cb"
    echo "$a" >>"$work/a"; echo "$b" >>"$work/b"
    echo "$a $b" | awk '{if ($2 > 0) printf "%.4f\n", $1 / $2; else print "inf"}' >>"$work/r"
    if [ "$ca" != - ]; then echo "$ca $cb" | awk '{if ($2 > 0) printf "%.4f\n", $1 / $2; else print "inf"}' >>"$work/c"; fi
  done
  am=$(median <"$work/a"); bm=$(median <"$work/b"); rm=$(median <"$work/r")
  cm=-; if [ -s "$work/c" ]; then cm=$(median <"$work/c" | awk '{printf "%.2f", $1}'); fi
  lo=$(sort -g "$work/r" | head -1); hi=$(sort -g "$work/r" | tail -1)
  timeout "$limit" "$bin" "$src/domain.hddl" "$p" >"$work/ours.plan" 2>/dev/null || true
  timeout "$limit" "$ht/$stem" >"$work/theirs.plan" 2>/dev/null || true
  na=$(actions "$work/ours.plan"); nb=$(actions "$work/theirs.plan")
  vo=$(verified "$p" "$work/ours.plan"); vt=$(verified "$p" "$work/theirs.plan")
  if [ "$vt" = "**NO**" ] && [ "$vo" = yes ]; then
    # Their plan is wrong: the problem is not solved by them (counted, not summed).
    refuted=$((refuted + 1)); faster=$((faster + 1))
  else
    ours_actions=$((ours_actions + na)); their_actions=$((their_actions + nb))
    if awk -v r="$rm" 'BEGIN {exit !(r < 1)}'; then faster=$((faster + 1)); fi
  fi
  printf "| %s | %.1f | %.1f | %.2f (%.2f-%.2f) | %s | %s | %s | %s, %s |\n" "$stem" "$(echo "$am / 1000" | bc -l)" \
    "$(echo "$bm / 1000" | bc -l)" "$rm" "$lo" "$hi" "$cm" "$na" "$nb" "$vo" "$vt"
done
echo
echo "ours faster (median of the pairs under 1, or theirs not solved: no plan in the limit, or one the verifier refutes) on $faster of $total problems ($refuted of their plans refuted);"
echo "actions in all, where both solved: ours $ours_actions, theirs $their_actions"
