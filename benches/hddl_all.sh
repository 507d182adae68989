#!/usr/bin/env bash
# Every HDDL benchmark folder through benches/hddl.sh: per folder, whether its domain
# compiles (compiled in, or on demand), problems solved within the limit, plans verified
# by pandaPIparser -V; one Markdown row each, the folders' own tables in OUT_DIR.
#
#   bash benches/hddl_all.sh [TIME_LIMIT_S [OUT_DIR]] [-- FOLDER_ROOT ...]
#   e.g. bash benches/hddl_all.sh 10 /tmp/hddl-all
#
# FOLDER_ROOTs default to ../shared/benchmarks/hddl-ipc2020 and
# ../shared/benchmarks/hddl-ipc2020-others (each TRACK/DOMAIN/ below it is a folder).
# A folder with one domain per problem plans its first HDDL_PER_PROBLEM_DOMAINS
# problems (default 3): each is a compilation of its own; HDDL_MAX_PROBLEMS=N plans the
# first N of every other folder. CI does not run this script.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=${1:-10}
out=${2:-$(mktemp -d)}
shift $(( $# < 2 ? $# : 2 ))
[ "${1:-}" = "--" ] && shift
roots=("$@")
[ ${#roots[@]} -eq 0 ] && roots=(../shared/benchmarks/hddl-ipc2020 ../shared/benchmarks/hddl-ipc2020-others)
mkdir -p "$out"
echo "| track | domain | problems | compiles | ready (s) | solved in ${limit} s | verified |"
echo "|---|---|---:|---|---:|---:|---:|"
for root in "${roots[@]}"; do
  for dir in "$root"/*/*/; do
    dir=${dir%/}
    track=$(basename "$(dirname "$dir")"); name=$(basename "$dir")
    problems=$(ls "$dir"/*.hddl | grep -v -E '/domain[^/]*\.hddl$|-domain\.hddl$' | wc -l)
    max=${HDDL_MAX_PROBLEMS:-}
    if ls "$dir"/*-domain.hddl > /dev/null 2>&1; then max=${HDDL_PER_PROBLEM_DOMAINS:-3}; fi
    table="$out/$track-$name.md"
    HDDL_MAX_PROBLEMS=$max bash benches/hddl.sh "$dir" "$limit" > "$table" 2>&1 || true
    ready=$(grep -c "| domain ready |" "$table" || true)
    broken=$(grep -m1 "domain does not compile" "$table" | cut -d'|' -f3 | sed 's/ domain does not compile: //' || true)
    secs=$(grep "| domain ready |" "$table" | awk -F'|' '{s += $5} END {printf "%.1f", s / 1000}' || true)
    summary=$(grep -E '^solved ' "$table" || echo "solved ?/?, verified ?/?")
    solved=$(echo "$summary" | sed -E 's/^solved ([0-9?]+)\/([0-9?]+).*/\1/')
    tried=$(echo "$summary" | sed -E 's/^solved ([0-9?]+)\/([0-9?]+).*/\2/')
    verified=$(echo "$summary" | sed -E 's/.*verified ([0-9?]+)\/.*/\1/')
    if [ -n "$broken" ]; then compiles="no: $broken"; else compiles="yes ($ready)"; fi
    shown=$problems; [ -n "$max" ] && [ "$tried" != "$problems" ] && shown="$problems (first $tried)"
    echo "| $track | $name | $shown | $compiles | $secs | $solved | $verified |"
  done
done
