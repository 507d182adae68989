#!/usr/bin/env bash
# Our fleet allocation beside the routing solvers, on the same point-visit instances:
# OR-Tools' routing solver (min-max makespan: a global span cost on time, guided local
# search, 10 s and 60 s) and PyVRP (total duration, 10 s), from PyPI in a scratch venv
# outside the repository. A measurement, never part of CI (.ci/run).
#
#   benches/fleet_vs_routing.sh                 # 2, 8, 32, 128 robots, seeds 1 and 2
#   ROBOTS="2 8" SEEDS="1" benches/fleet_vs_routing.sh
#
# Prints a Markdown table per instance (see fleet_vs_routing.py) and writes
# $OUT/results.json and $OUT/fleet_vs_routing.svg.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv=${VENV:-/work/venv-routing}
robots=${ROBOTS:-2 8 32 128}
seeds=${SEEDS:-1 2}
out=${OUT:-$root/target/fleet-vs-routing}
case "$venv" in "$root"/*) echo "VENV must lie outside the repository" >&2; exit 2 ;; esac
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -c 'import ortools, pyvrp' 2>/dev/null || "$venv/bin/pip" install -q ortools pyvrp
export CARGO_BUILD_JOBS=${CARGO_BUILD_JOBS:-1}
(cd "$root" && cargo build --release --example fleet)
dirs=()
for n in $robots; do
    for s in $seeds; do
        d="$out/$n-$s"
        mkdir -p "$d"
        "$root/target/release/examples/fleet" --robots "$n" --seed "$s" --point-visits --export "$d" > "$d/ours.txt" 2>&1
        dirs+=("$d")
    done
done
"$venv/bin/python" "$root/benches/fleet_vs_routing.py" --short "${SHORT:-10}" --long "${LONG:-60}" --pyvrp "${PYVRP:-10}" --out "$out" "${dirs[@]}"
