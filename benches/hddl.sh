#!/usr/bin/env bash
# Plans every problem of an HDDL benchmark folder with the `hddl` example (release build,
# whole-process time), verifies every plan with pandaPIparser -V, prints a Markdown table.
#
#   bash benches/hddl.sh FOLDER [TIME_LIMIT_S [ANYTIME_MS]]
#   e.g. bash benches/hddl.sh ../shared/benchmarks/hddl-ipc2020/total-order/Rover-GTOHP 60
#
# FOLDER holds the problems and their domain: NAME-domain.hddl beside NAME.hddl
# (Entertainment, Monroe, PCP), else domain.hddl. A domain compiled into the example
# (htn-support's build script lists every domain under HTN_HDDL_BENCHMARKS, default
# ../shared/benchmarks/hddl-ipc2020) plans at once; any other is compiled on demand
# first (once, cached under target/hddl-cache), timed apart: the "domain ready" lines.
# HDDL_MAX_PROBLEMS=N plans the first N problems only (Monroe's 20-25 domains are as
# many compilations). The verifier is
# $PANDAPIPARSER, else /work/tools-build/pandaPIparser, built (outside the repository) by
#   bash ../shared/tools/build-pandapiparser.sh /work/tools-build
# Without it the plans are reported unverified. CI does not run this script.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(cd "${1:?usage: benches/hddl.sh FOLDER [TIME_LIMIT_S [ANYTIME_MS]]}" && pwd)
limit=${2:-60}
# ANYTIME_MS: after each first plan, search that long for shorter ones (`--anytime`).
anytime=()
[ -n "${3:-}" ] && anytime=(--anytime "$3")
. benches/hddl_verifier.sh
cargo build -q --release --example hddl
bin=${CARGO_TARGET_DIR:-target}/release/examples/hddl
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
echo "| problem | result | actions | time (ms) | verified |"
echo "|---|---|---|---|---|"
solved=0; verified=0; total=0; actions=0
ready=" "
for p in "$dir"/*.hddl; do
  stem=$(basename "$p" .hddl)
  case "$stem" in domain* | *-domain) continue ;; esac
  domain=$dir/domain.hddl
  [ -f "$dir/$stem-domain.hddl" ] && domain=$dir/$stem-domain.hddl
  if [ -n "${HDDL_MAX_PROBLEMS:-}" ] && [ "$total" -ge "$HDDL_MAX_PROBLEMS" ]; then break; fi
  total=$((total + 1))
  # The domain made ready once (compiled on demand if it is not compiled in), timed apart.
  case "$ready" in *" $domain "*) ;; *)
    t0=$(now)
    if "$bin" "$domain" "$p" --prepare 2> "$work/prepare.err"; then
      ms=$(echo "($(now) - $t0) * 1000" | bc -l | xargs printf '%.0f')
      echo "| $(basename "$domain") | domain ready | | $ms | |"
    else
      why=$(grep -m1 -E "error" "$work/prepare.err" | cut -c1-160)
      echo "| $(basename "$domain") | domain does not compile: ${why:-$(tail -1 "$work/prepare.err" | cut -c1-160)} | | | |"
    fi
    ready="$ready$domain " ;;
  esac
  t0=$(now)
  # The example stops itself at --time-limit; `timeout` only guards against a hang.
  if timeout $((limit + 10)) "$bin" "$domain" "$p" --out "$work/$stem.plan" --time-limit "$limit" "${anytime[@]}" 2> "$work/$stem.err"; then
    t1=$(now)
    ms=$(echo "($t1 - $t0) * 1000" | bc -l | xargs printf '%.0f')
    n=$(awk '/^==>/{on=1;next} /^root/{on=0} on && NF' "$work/$stem.plan" | wc -l)
    solved=$((solved + 1)); actions=$((actions + n))
    if [ -x "$verifier" ]; then
      if "$verifier" -V "$domain" "$p" "$work/$stem.plan" 2>&1 | grep -q "Plan verification result: .*true"; then
        v=yes; verified=$((verified + 1))
      else
        v=**NO**
      fi
    else
      v="(no verifier)"
    fi
    echo "| $stem | solved | $n | $ms | $v |"
  else
    t1=$(now)
    ms=$(echo "($t1 - $t0) * 1000" | bc -l | xargs printf '%.0f')
    why=$(tail -1 "$work/$stem.err" | cut -c1-120)
    echo "| $stem | not solved: $why | | $ms | |"
  fi
done
echo
echo "solved $solved/$total, verified $verified/$solved, $actions actions in all (limit ${limit} s per problem${3:+, anytime $3 ms})"
