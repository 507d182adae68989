#!/usr/bin/env python3
"""Compare geo-planner's visibility graph with the PyPI planners `extremitypathfinder`
and `pyvisgraph` on the same generated maps, in one run.

    python3 geo-planner/benches/compare.py [--sizes 10 100 1000] [--pyvisgraph-max 2500]

It creates a venv under /tmp (once), installs extremitypathfinder, pyvisgraph and tqdm
there, re-runs itself inside it, builds the `compare_maps` example in release mode,
exports the maps (seeded generator, point robot, 20 random queries per map), times the
three planners on them and prints a Markdown table of build and query times and ratios.
Path lengths are cross-checked (max relative difference to extremitypathfinder).
All planners run single-threaded.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time
import venv
import warnings

VENV = "/tmp/geo-planner-compare-venv"
MAPS = "/tmp/geo-planner-compare-maps"
HERE = os.path.dirname(os.path.abspath(__file__))
WORKSPACE = os.path.abspath(os.path.join(HERE, "..", ".."))


def ensure_venv():
    py = os.path.join(VENV, "bin", "python")
    if os.path.realpath(sys.prefix) == os.path.realpath(VENV):
        return
    if not os.path.exists(py):
        print(f"creating venv {VENV} ...", file=sys.stderr)
        venv.create(VENV, with_pip=True)
    subprocess.run(
        [py, "-m", "pip", "install", "-q", "extremitypathfinder", "pyvisgraph", "tqdm"],
        check=True,
    )
    os.execv(py, [py] + sys.argv)


def cargo_example():
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(WORKSPACE, "target"))
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "geo-planner", "--example", "compare_maps"],
        cwd=WORKSPACE,
        check=True,
    )
    return os.path.join(target, "release", "examples", "compare_maps")


def length(path):
    return sum(math.dist(a, b) for a, b in zip(path, path[1:]))


def time_ext(doc):
    from extremitypathfinder import PolygonEnvironment

    env = PolygonEnvironment()
    t = time.perf_counter()
    env.store(doc["boundary"], doc["holes"], validate=False)
    env.prepare()
    build = time.perf_counter() - t
    lengths = []
    t = time.perf_counter()
    for q in doc["queries"]:
        _, l = env.find_shortest_path(q[:2], q[2:])
        lengths.append(l)
    query = (time.perf_counter() - t) / max(1, len(doc["queries"]))
    return build, query, lengths


def time_pvg(doc):
    import pyvisgraph as vg

    g = vg.VisGraph()
    t = time.perf_counter()
    g.build([[vg.Point(x, y) for x, y in h] for h in doc["holes"]], workers=1, status=False)
    build = time.perf_counter() - t
    lengths = []
    t = time.perf_counter()
    for q in doc["queries"]:
        p = g.shortest_path(vg.Point(q[0], q[1]), vg.Point(q[2], q[3]))
        lengths.append(length([(pt.x, pt.y) for pt in p]))
    query = (time.perf_counter() - t) / max(1, len(doc["queries"]))
    return build, query, lengths


def fmt(s):
    if s is None:
        return "–"
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.2f} ms"
    return f"{s * 1e6:.1f} µs"


def ratio(a, b):
    if a is None or b is None or b <= 0:
        return "–"
    return f"{a / b:,.0f}×"


def max_rel_diff(ours, theirs):
    worst = 0.0
    for a, b in zip(ours, theirs):
        if a is None or b is None or not math.isfinite(b):
            if (a is None) != (b is None or not math.isfinite(b)):
                return float("inf")
            continue
        worst = max(worst, abs(a - b) / max(1e-9, abs(b)))
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 500, 1000, 2500, 5000])
    ap.add_argument("--pyvisgraph-max", type=int, default=2500,
                    help="skip pyvisgraph above this many vertices (it is slow)")
    args = ap.parse_args()
    ensure_venv()
    warnings.filterwarnings("ignore")
    exe = cargo_example()
    os.makedirs(MAPS, exist_ok=True)
    subprocess.run([exe, "export", MAPS] + [str(n) for n in args.sizes], check=True, stdout=subprocess.DEVNULL)
    docs = {}
    ours = {}
    for n in args.sizes:
        path = os.path.join(MAPS, f"map_{n}.json")
        with open(path) as f:
            docs[n] = json.load(f)
        out = subprocess.run([exe, "time", path], check=True, capture_output=True, text=True).stdout
        ours[n] = json.loads(out)
        print(f"[{n}] geo-planner build {fmt(ours[n]['build_s'])}, query {fmt(ours[n]['query_s'])}", file=sys.stderr)
    rows = []
    for n in args.sizes:
        doc, o = docs[n], ours[n]
        eb, eq, el = time_ext(doc)
        print(f"[{n}] extremitypathfinder build {fmt(eb)}, query {fmt(eq)}", file=sys.stderr)
        if n <= args.pyvisgraph_max:
            pb, pq, pl = time_pvg(doc)
            print(f"[{n}] pyvisgraph build {fmt(pb)}, query {fmt(pq)}", file=sys.stderr)
        else:
            pb = pq = pl = None
        diff = max_rel_diff(o["lengths"], el)
        rows.append((doc["n"], o, eb, eq, pb, pq, diff, pl))
    print()
    print("| obstacle vertices | geo-planner build | extremitypathfinder build | ratio | pyvisgraph build | ratio "
          "| geo-planner query | extremitypathfinder query | ratio | pyvisgraph query | ratio | max rel. length diff |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for vn, o, eb, eq, pb, pq, diff, _ in rows:
        print(f"| {vn} | {fmt(o['build_s'])} | {fmt(eb)} | {ratio(eb, o['build_s'])} | {fmt(pb)} | {ratio(pb, o['build_s'])} "
              f"| {fmt(o['query_s'])} | {fmt(eq)} | {ratio(eq, o['query_s'])} | {fmt(pq)} | {ratio(pq, o['query_s'])} | {diff:.1e} |")
    ok = all(eb / o["build_s"] >= 10 and eq / o["query_s"] >= 10 for _, o, eb, eq, *_ in rows)
    print()
    print("target (>= 10x faster than extremitypathfinder, build and query, every size):", "met" if ok else "NOT met")


if __name__ == "__main__":
    main()
