#!/usr/bin/env bash
# Mutation testing of the code that decides and the code that reports (never in .ci/run).
#
#   benches/mutants.sh [GROUP...] [--file GLOB] [--re REGEX] [--in-diff FILE | --base REV]
#                      [--shard K/N] [--timeout SECONDS] [--fresh | --recheck] [--lane NAME]
#                      [--list] [--table]
#
# Each GROUP (default: all, in the order below) names source files, optionally leaving out
# mutants by a regex over their names, and the tests that judge them.
# --file GLOB (repeatable) mutates those files instead of the group's, judged by the
# group's tests; --re REGEX keeps the mutants whose names match.
# A mutant is judged by the tests named for its group only, so "missed" here means missed
# by those tests: the table says which ones they were.
#
# Resumable: outcomes accumulate in target/mutants/ledger/GROUP.tsv (the last verdict on a
# mutant wins), keyed by the mutant's description and its rank among the group's mutants
# with that description (benches/mutants/ledger.py), so that a verdict survives lines
# moved above it and its file moved within the group; a run skips the mutants that have a verdict there, so an interrupted run
# goes on where it stopped, and --shard K/N (1-based) splits a group across runs or
# machines. --recheck judges the missed and timed-out mutants again (after adding a
# test); --fresh forgets a group's verdicts first. Builds are incremental: the tree is
# synced by content into the fixed folder target/mutants/tree and built into the fixed
# target folder target/mutants/target with the `mutants` profile (no debug info); each
# run first runs the group's tests on that unmutated copy, and skips the group if they fail.
# --lane NAME gives a run its own copy and target folder (tree-NAME, target-NAME), so that
# two runs on different groups go on side by side.
#
# --table rewrites the table of docs/testing.md from the ledgers (it is also rewritten at
# the end of every run). --list prints the mutants a run would test, and their count.
# --in-diff FILE (a unified diff) or --base REV (the diff from REV to the work tree) keep
# the mutants in changed lines only: the habit for an issue that adds semantics.
set -euo pipefail
# The whole script is read before it runs (one brace group), so that editing it while a
# long run goes on cannot change what that run does.
{
cd "$(dirname "$0")/.."
ROOT=$PWD
WORK=$ROOT/target/mutants
MUTANTS_VERSION=27.1.0
LEDGER_PY=$ROOT/benches/mutants/ledger.py

# --- The groups: files (globs from the workspace root), mutants left out, tests. ---------
GROUPS_IN_ORDER=(repair figures report schedule selection geometry checkers loaders apply executive protocol meet graphs)
declare -A FILES EXCLUDE TESTS ARGS
# Judged by the crate's own tests where they reach the code (a mutant then rebuilds one
# crate, not the workspace above it); by the integration tests of the facade otherwise.
FILES[repair]="htn-exec/src/repair.rs htn-exec/src/monitor.rs"
TESTS[repair]="htn-exec htn"
ARGS[repair]="--lib --test repair"
FILES[figures]="support/src/mission/fleet.rs support/src/mission/selection_table.rs support/src/rovers/table.rs"
TESTS[figures]="htn-support htn"
ARGS[figures]="--lib --test figures_selection --test figures_rover"
# The mission report's figures; the trajectories it samples for mission.json are not.
FILES[report]="support/src/mission/report.rs"
EXCLUDE[report]='(in|replace) trajectory\b'
TESTS[report]="htn-support htn"
ARGS[report]="--lib --test figures_mission"
FILES[schedule]="htn-core/src/schedule.rs htn-core/src/timing.rs"
TESTS[schedule]="htn-core"
ARGS[schedule]="--lib --test search --test schedule"
FILES[selection]="htn-select/src/model.rs htn-select/src/model/bnb.rs htn-select/src/explain.rs"
TESTS[selection]="htn-select htn"
ARGS[selection]="--lib --test selection --test explain"
FILES[geometry]="geo-planner/src/geom.rs geo-planner/src/polygon.rs geo-planner/src/inflate.rs geo-planner/src/attitude.rs"
TESTS[geometry]="geo-planner"
ARGS[geometry]=""
FILES[checkers]="support/src/check/strips.rs support/src/check/temporal.rs"
TESTS[checkers]="htn-support htn"
ARGS[checkers]="--lib --test strips_checker --test rovers_temporal"
FILES[loaders]="htn-lang/src/pddl/check.rs htn-lang/src/hddl/check.rs htn-lang/src/hddl/order.rs htn-core/src/pddl/hddl/write.rs"
TESTS[loaders]="htn-lang htn-core"
ARGS[loaders]="--lib --test search --test hddl_check --test pddl_check --test hddl_order"
FILES[apply]="htn-core/src/search/apply.rs htn-core/src/state/relation.rs htn-core/src/search/loops.rs"
TESTS[apply]="htn-core"
ARGS[apply]="--lib --test search --test schedule"
# The live executive: dispatch, feedback, observations, revisions (its own unit tests and
# the facade's executive and repair tests).
FILES[executive]="htn-exec/src/executive/*.rs"
EXCLUDE[executive]='executive/tests\.rs'
TESTS[executive]="htn-exec htn"
ARGS[executive]="--lib --test executive --test repair"
# The protocol, the session and the journal (htn-serve's bad-input, journal, schema tests).
FILES[protocol]="htn-serve/src/protocol/*.rs htn-serve/src/session.rs htn-serve/src/journal.rs"
TESTS[protocol]="htn-serve"
ARGS[protocol]=""
# Robots meeting along the schedule: waits, detours (tests/meet.rs' properties and cases).
FILES[meet]="htn-geo/src/geometric/meet.rs htn-geo/src/geometric/meet/resolve.rs"
TESTS[meet]="htn-geo htn"
ARGS[meet]="--lib --test meet --test figures_mission"
# Graphs carried over to a changed world (geo-planner's unit tests and doctests).
FILES[graphs]="geo-planner/src/visibility/extend.rs geo-planner/src/planner/mod.rs"
TESTS[graphs]="geo-planner"
ARGS[graphs]=""

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 2; }

chosen=() extra=() user_files=() diff_file="" base="" shard="" timeout="" fresh=0 recheck=0 list=0 table_only=0 lane=""
while (($#)); do
    case $1 in
        --file) user_files+=("$2"); shift 2 ;;
        --re) extra+=(--re "$2"); shift 2 ;;
        --in-diff) diff_file=$(realpath "$2"); shift 2 ;;
        --base) base=$2; shift 2 ;;
        --shard) shard=$2; shift 2 ;;
        --timeout) timeout=$2; shift 2 ;;
        --fresh) fresh=1; shift ;;
        --recheck) recheck=1; shift ;;
        --lane) lane=$2; shift 2 ;;
        --list) list=1; shift ;;
        --table) table_only=1; shift ;;
        -h | --help) usage ;;
        -*) echo "mutants.sh: unknown flag $1 (see --help)" >&2; exit 2 ;;
        *)
            [[ -v FILES[$1] ]] || { echo "mutants.sh: unknown group $1; groups: ${GROUPS_IN_ORDER[*]}" >&2; exit 2; }
            chosen+=("$1"); shift ;;
    esac
done
((${#chosen[@]})) || chosen=("${GROUPS_IN_ORDER[@]}")
if [[ -n $shard ]]; then
    [[ $shard =~ ^([0-9]+)/([0-9]+)$ ]] && ((BASH_REMATCH[1] >= 1 && BASH_REMATCH[1] <= BASH_REMATCH[2])) ||
        { echo "mutants.sh: --shard takes K/N with 1 <= K <= N, not $shard" >&2; exit 2; }
    shard="$((BASH_REMATCH[1] - 1))/${BASH_REMATCH[2]}" # cargo-mutants counts from 0
fi
# A lane has its own tree copy and target folder, so that two runs on different groups go
# on side by side (a mutant's build is mostly one crate after another, on one core).
[[ -z $lane || $lane =~ ^[a-z0-9]+$ ]] || { echo "mutants.sh: --lane takes a short lowercase name" >&2; exit 2; }
TREE=$WORK/tree${lane:+-$lane}
SCRATCH=$WORK/scratch${lane:+-$lane}
mkdir -p "$WORK/ledger" "$WORK/out" "$SCRATCH"
if [[ -n $base ]]; then
    diff_file=$SCRATCH/base.diff
    git diff "$base" -- '*.rs' >"$diff_file"
fi

# Selects a group's mutants for cargo-mutants (run in the tree copy or the source tree).
group_filters() {
    local g=$1 f
    if ((${#user_files[@]})); then
        for f in "${user_files[@]}"; do printf '%s\n' --file "$f"; done
    else
        for f in ${FILES[$g]}; do printf '%s\n' --file "$f"; done
    fi
    [[ -z ${EXCLUDE[$g]:-} ]] || printf '%s\n' --exclude-re "${EXCLUDE[$g]}"
}

# The group's mutants as cargo-mutants names them ("file:line:col: description").
list_group() {
    local g=$1
    mapfile -t filters < <(group_filters "$g")
    # cargo-mutants' own words when it refuses (a diff out of date with the tree, say).
    cargo mutants --list --workspace "${filters[@]}" "${extra[@]}" \
        ${diff_file:+--in-diff "$diff_file"} 2>"$SCRATCH/list.err" ||
        { echo "mutants.sh: cargo-mutants cannot list group $g:" >&2; cat "$SCRATCH/list.err" >&2; return 1; }
}

# The group's every mutant, whatever this run's filters: the ledger's keys rank mutants
# over the whole group.
whole_group() {
    local -a extra=() user_files=()
    local diff_file=""
    list_group "$1"
}

# The per-file table, from the ledgers, restricted to the mutants that exist now.
write_table() {
    local tmp=$SCRATCH/table.md g
    {
        echo "| group | file | mutants | caught | missed | unviable | timeout | not yet run | caught of viable |"
        echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
        for g in "${GROUPS_IN_ORDER[@]}"; do
            whole_group "$g" >"$WORK/now-$g.txt"
            python3 "$LEDGER_PY" rows "$g" "$WORK/ledger/$g.tsv" "$WORK/now-$g.txt"
        done | tee "$tmp.rows"
        # The whole list, and which tree the verdicts were last taken on.
        awk -F' [|] ' '/^[|] [a-z]/ { m += $3; c += $4; x += $5; u += $6; t += $7; p += $8 }
            END { v = c + x + t; printf "| all | | %d | %d | %d | %d | %d | %d | %s |\n", m, c, x, u, t, p, v ? sprintf("%.1f %%", 100 * (c + t) / v) : "-" }' "$tmp.rows"
        echo
        echo "Verdicts kept in \`target/mutants/ledger/\` when the table was written, on the tree of commit $(git rev-parse --short HEAD)$(git diff --quiet -- '*.rs' || echo ' with changes')."
    } >"$tmp"
    python3 - "$ROOT/docs/testing.md" "$tmp" <<'PY'
import sys
doc, table = sys.argv[1], open(sys.argv[2]).read()
start, end = "<!-- mutants table: begin -->", "<!-- mutants table: end -->"
text = open(doc).read()
if start not in text or end not in text:
    sys.exit(f"mutants.sh: {doc} lacks the markers {start} / {end}")
head, rest = text.split(start, 1)
_, tail = rest.split(end, 1)
open(doc, "w").write(f"{head}{start}\n{table}{end}{tail}")
PY
    echo "mutants.sh: table written to docs/testing.md"
}

if ((table_only)); then write_table; exit 0; fi
if ((list)); then
    for g in "${chosen[@]}"; do
        list_group "$g" | sed "s/^/$g  /"
    done | tee "$SCRATCH/list.txt"
    echo "$(wc -l <"$SCRATCH/list.txt") mutants"
    exit 0
fi

if ! cargo mutants --version 2>/dev/null | grep -q "$MUTANTS_VERSION"; then
    echo "mutants.sh: installing cargo-mutants $MUTANTS_VERSION from crates.io" >&2
    cargo install --locked cargo-mutants --version "$MUTANTS_VERSION"
fi

# The tree copy: the files git knows (tracked or not ignored); files gone from the source
# go from the copy too.
sync_tree() {
    local tree=$TREE
    mkdir -p "$tree"
    git ls-files -z --cached --others --exclude-standard | sort -z >"$SCRATCH/files.z"
    (cd "$tree" && find . -path ./target -prune -o -type f -printf '%P\0' | sort -z) >"$SCRATCH/tree-files.z"
    comm -z -13 "$SCRATCH/files.z" "$SCRATCH/tree-files.z" | (cd "$tree" && xargs -0r rm -f --)
    # Only files whose content differs are copied, so an unchanged file keeps its mtime
    # and its build, and a mutant left behind by an interrupted run is undone (and rebuilt).
    while IFS= read -r -d '' f; do
        [[ -e $f ]] || continue
        if [[ ! -e $tree/$f ]] || ! cmp -s "$f" "$tree/$f"; then
            mkdir -p "$tree/$(dirname "$f")"
            # A fresh mtime: the build of what was there (a mutant, say) is then stale.
            cp "$f" "$tree/$f"
        fi
    done <"$SCRATCH/files.z"
}
sync_tree

export CARGO_TARGET_DIR=$WORK/target${lane:+-$lane}
export PROPTEST_RNG_SEED=20261216 # the seed .ci/run uses: a verdict repeats

# Adds the verdicts of a group's last cargo-mutants run (finished or not) to its ledger,
# keyed by benches/mutants/ledger.py (by description and rank, not line and column).
merge_verdicts() {
    python3 "$LEDGER_PY" merge "$2" "$3" "$1"
}

for g in "${chosen[@]}"; do
    out=$WORK/out/$g
    ledger=$WORK/ledger/$g.tsv
    ((fresh)) && rm -rf "$ledger" "$out"
    touch "$ledger"
    whole_group "$g" >"$SCRATCH/now-$g.txt"
    merge_verdicts "$out" "$ledger" "$SCRATCH/now-$g.txt" # an interrupted run's verdicts are kept
    # What the ledger already settled, in the files cargo-mutants --iterate reads.
    rm -rf "$out/mutants.out" "$out/mutants.out.old"
    mkdir -p "$out/mutants.out"
    # A resumed run skips every mutant with a verdict; --recheck judges the missed and
    # timed-out ones again (after a new test).
    python3 "$LEDGER_PY" settled "$ledger" "$SCRATCH/now-$g.txt" "$recheck" "$out/mutants.out"
    : >"$out/mutants.out/previously_caught.txt"
    mapfile -t filters < <(group_filters "$g")
    # The test targets go to the build as well as to the run (`--cargo-arg`: every cargo
    # invocation; `--cargo-test-arg` would leave the build linking every test binary of
    # the packages, minutes a mutant), so that a mutant relinks only its judges.
    test_args=()
    for p in ${TESTS[$g]}; do test_args+=(--test-package "$p"); done
    for a in ${ARGS[$g]}; do test_args+=("--cargo-arg=$a"); done
    echo "== mutants.sh: group $g (tests: ${TESTS[$g]} ${ARGS[$g]})" >&2
    # The baseline: the judges pass on the unmutated copy (else every mutant would look
    # caught). Run here because cargo-mutants' own baseline tests the mutated package
    # only, where the judges' targets may not be. Its time sets the per-mutant limit.
    packages=()
    for p in ${TESTS[$g]}; do packages+=(-p "$p"); done
    started=$SECONDS
    if ! (cd "$TREE" && cargo test --profile mutants "${packages[@]}" ${ARGS[$g]} >"$SCRATCH/baseline-$g.log" 2>&1); then
        echo "mutants.sh: group $g: the unmutated copy fails its tests (see $SCRATCH/baseline-$g.log); skipped" >&2
        continue
    fi
    limit=${timeout:-$((SECONDS - started > 12 ? 5 * (SECONDS - started) : 60))}
    status=0
    (cd "$TREE" && cargo mutants --in-place --iterate --workspace --profile mutants \
        --output "$out" --baseline skip --timeout "$limit" --no-shuffle --cap-lints true \
        ${shard:+--shard "$shard"} \
        ${diff_file:+--in-diff "$diff_file"} \
        "${filters[@]}" "${extra[@]}" "${test_args[@]}") || status=$?
    # The files it mutated are back as they were, with their old mtimes: touched, so that
    # the next build does not take the last mutant's for theirs.
    (cd "$TREE" && for f in ${FILES[$g]}; do [[ -e $f ]] && touch "$f"; done)
    # cargo-mutants exits 2 when mutants were missed, 3 on timeouts: verdicts, not failures.
    case $status in 0 | 2 | 3) ;; *) echo "mutants.sh: cargo-mutants failed ($status) on group $g" >&2 ;; esac
    merge_verdicts "$out" "$ledger" "$SCRATCH/now-$g.txt"
    echo "== mutants.sh: group $g: $(cut -f2 "$ledger" | sort | uniq -c | tr '\n' ' ')" >&2
done
write_table
exit 0
}
