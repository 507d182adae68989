"""Scores OR-Tools' routing solver and PyVRP on the fleet example's exported point-visit
instances, beside our own routes; prints a Markdown table and writes an SVG plot.

Run by benches/fleet_vs_routing.sh (which makes the venv and the instances); by hand:

    python fleet_vs_routing.py --out DIR [--short 10] [--long 60] [--pyvrp 10] INSTANCE_DIR...

Each INSTANCE_DIR holds instance.json, ours.json and ours.txt (the fleet example's
output, for its times). Every makespan and total duration below is recomputed here from
instance.json's float matrix, ours included, so all sides are scored alike; the solvers
are given the matrix in integer milliseconds.
"""

import argparse
import json
import math
import re
import sys
import time
from pathlib import Path

SCALE = 1000  # seconds to integer milliseconds for the solvers


def finishes(inst, routes):
    """Per robot, when it is done with its route (open: it ends at its last task)."""
    out = []
    for robot, tasks in zip(inst["robots"], routes):
        at, t = robot["depot"], 0.0
        for v in tasks:
            t += inst["time"][at][v] + inst["service"][v]
            at = v
        out.append(t)
    return out


def check(inst, routes, who):
    visited = sorted(v for r in routes for v in r)
    if visited != sorted(inst["tasks"]):
        sys.exit(f"{who}: the routes do not visit every task exactly once")


def ortools(inst, seconds):
    """Min-max makespan: a global span cost on time (100 per second of the longest
    route, beside 1 per second of every route), parallel cheapest insertion first, then
    guided local search; open routes (a dummy end reached from anywhere at no cost)."""
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2

    nodes = len(inst["nodes"])
    end = nodes  # a dummy end node: reached from anywhere at no cost (open routes)
    starts = [r["depot"] for r in inst["robots"]]
    ends = [end] * len(starts)
    manager = pywrapcp.RoutingIndexManager(nodes + 1, len(starts), starts, ends)
    routing = pywrapcp.RoutingModel(manager)
    depots = set(starts)
    # The transit from a to b: a's service, then the drive (to the dummy end: the
    # service only), in integer milliseconds, as a matrix the solver reads in C++.
    service = [round(s * SCALE) for s in inst["service"]]
    matrix = [[service[a] + round(t * SCALE) for t in row] + [service[a]] for a, row in enumerate(inst["time"])]
    matrix.append([0] * (nodes + 1))
    cb = routing.RegisterTransitMatrix(matrix)
    routing.SetArcCostEvaluatorOfAllVehicles(cb)
    routing.AddDimension(cb, 0, 10**12, True, "time")
    routing.GetDimensionOrDie("time").SetGlobalSpanCostCoefficient(100)
    # Nodes that are neither tasks nor depots (none in our instances) may be skipped.
    for v in range(nodes):
        if v not in depots and v not in set(inst["tasks"]):
            routing.AddDisjunction([manager.NodeToIndex(v)], 0)
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PARALLEL_CHEAPEST_INSERTION
    params.local_search_metaheuristic = routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    params.time_limit.FromSeconds(seconds)
    found = []
    started = time.monotonic()

    def at_solution():
        found.append((time.monotonic() - started, routing.CostVar().Value()))

    routing.AddAtSolutionCallback(at_solution)
    solution = routing.SolveWithParameters(params)
    elapsed = time.monotonic() - started
    if solution is None:
        return None
    routes = []
    for k in range(len(starts)):
        index, route = routing.Start(k), []
        while not routing.IsEnd(index):
            node = manager.IndexToNode(index)
            if node != starts[k]:
                route.append(node)
            index = solution.Value(routing.NextVar(index))
        routes.append(route)
    return routes, elapsed, found


def pyvrp_solve(inst, seconds):
    """Total duration (travel plus service), open routes, one vehicle per robot."""
    import pyvrp
    from pyvrp.stop import MaxRuntime

    m = pyvrp.Model()
    nodes = len(inst["nodes"])
    loc = [m.add_location(x=0, y=0, name=str(v)) for v in range(nodes)]
    end_loc = m.add_location(x=0, y=0, name="end")
    depot_of = {}
    for r in inst["robots"]:
        depot_of[r["depot"]] = m.add_depot(loc[r["depot"]], name=r["name"])
    end = m.add_depot(end_loc, name="end")
    clients = [m.add_client(loc[v], service_duration=round(inst["service"][v] * SCALE)) for v in inst["tasks"]]
    for r in inst["robots"]:
        m.add_vehicle_type(
            num_available=1,
            start_depot=depot_of[r["depot"]],
            end_depot=end,
            unit_distance_cost=0,
            unit_duration_cost=1,
            name=r["name"],
        )
    for a in range(nodes):
        for b in range(nodes):
            if a != b:
                t = round(inst["time"][a][b] * SCALE)
                m.add_edge(loc[a], loc[b], distance=t, duration=t)
        m.add_edge(loc[a], end_loc, distance=0, duration=0)
        m.add_edge(end_loc, loc[a], distance=10**9, duration=10**9)
    started = time.monotonic()
    result = m.solve(stop=MaxRuntime(seconds), display=False)
    elapsed = time.monotonic() - started
    routes = [[] for _ in inst["robots"]]
    for route in result.best.routes():
        visits = [a.idx for a in route if flag(a.is_client)]
        routes[route.vehicle_type()] = visits
    # A client's index counts the clients (from 0), or every location (depots first).
    if any(v >= len(clients) for r in routes for v in r):
        depots = len(inst["robots"]) + 1
        routes = [[v - depots for v in r] for r in routes]
    return [[inst["tasks"][v] for v in r] for r in routes], elapsed


def flag(attribute):
    return attribute() if callable(attribute) else attribute


def time_within(found, fraction=0.01):
    """Seconds until the solver's objective came within `fraction` of its last one."""
    if not found:
        return math.nan
    last = found[-1][1]
    for t, cost in found:
        if cost <= last * (1 + fraction):
            return t
    return found[-1][0]


def ours(directory):
    text = (directory / "ours.txt").read_text()
    m = re.search(
        r"^fleet: (\d+) robots, (\d+) tasks, makespan ([\d.]+) s, first plan (\d+) ms, final (\d+) ms, overlaps (\d+)$",
        text,
        re.M,
    )
    if not m:
        sys.exit(f"{directory}/ours.txt: no `fleet:` line")
    first_makespan = re.search(r"^first plan makespan ([\d.]+) s$", text, re.M)
    return {
        "first_ms": int(m.group(4)),
        "final_ms": int(m.group(5)),
        "overlaps": int(m.group(6)),
        "first_makespan": float(first_makespan.group(1)) if first_makespan else math.nan,
    }


def svg(rows, path):
    """Makespan against robots (ours and the peers), and planning time, log scale."""
    width, height, pad = 900, 360, 60
    panel = (width - 3 * pad) / 2
    robots = sorted({r["robots"] for r in rows})
    xs = {n: i for i, n in enumerate(robots)}

    def x_of(n, left):
        return left + (xs[n] + 0.5) * panel / len(robots)

    series = [
        ("ours (final)", "makespan", "#d62728"),
        ("OR-Tools 10 s", "ort10_makespan", "#1f77b4"),
        ("OR-Tools 60 s", "ort60_makespan", "#17becf"),
        ("PyVRP 10 s", "pyvrp_makespan", "#2ca02c"),
    ]
    times = [
        ("ours: first plan", "first_s", "#ff9896"),
        ("ours: final", "final_s", "#d62728"),
        ("OR-Tools 60 s: within 1 % of its best", "ort60_within", "#17becf"),
        ("OR-Tools 60 s: limit", "ort60_s", "#1f77b4"),
    ]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height + 110}" font-family="sans-serif" font-size="12">']
    out.append(f'<rect width="{width}" height="{height + 110}" fill="white"/>')

    def mean(n, key):
        vals = [r[key] for r in rows if r["robots"] == n and not math.isnan(r[key])]
        return sum(vals) / len(vals) if vals else math.nan

    def axes(left, title, ylabel):
        out.append(f'<text x="{left + panel / 2}" y="20" text-anchor="middle" font-weight="bold">{title}</text>')
        out.append(f'<line x1="{left}" y1="{height}" x2="{left + panel}" y2="{height}" stroke="black"/>')
        out.append(f'<line x1="{left}" y1="{pad - 20}" x2="{left}" y2="{height}" stroke="black"/>')
        for n in robots:
            out.append(f'<text x="{x_of(n, left)}" y="{height + 16}" text-anchor="middle">{n}</text>')
        out.append(f'<text x="{left + panel / 2}" y="{height + 34}" text-anchor="middle">robots</text>')
        out.append(
            f'<text x="{left - 45}" y="{(height + pad) / 2}" text-anchor="middle" transform="rotate(-90 {left - 45} {(height + pad) / 2})">{ylabel}</text>'
        )

    def plot(left, lines, to_y, ticks):
        for t, label in ticks:
            y = to_y(t)
            out.append(f'<line x1="{left - 4}" y1="{y}" x2="{left + panel}" y2="{y}" stroke="#ddd"/>')
            out.append(f'<text x="{left - 6}" y="{y + 4}" text-anchor="end">{label}</text>')
        for _, key, colour in lines:
            pts = [(x_of(n, left), to_y(mean(n, key))) for n in robots if not math.isnan(mean(n, key))]
            if len(pts) > 1:
                out.append(
                    '<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>'
                    % (colour, " ".join(f"{x:.1f},{y:.1f}" for x, y in pts))
                )
            for x, y in pts:
                out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3.5" fill="{colour}"/>')

    left = pad
    axes(left, "Makespan (mean over seeds)", "makespan (s)")
    top = max(mean(n, k) for n in robots for _, k, _ in series if not math.isnan(mean(n, k))) * 1.1
    plot(left, series, lambda v: height - (v / top) * (height - pad), [(t, f"{t:.0f}") for t in range(0, int(top) + 1, max(1, int(top / 5) // 50 * 50 or 50))])
    left2 = 2 * pad + panel
    axes(left2, "Planning time (mean over seeds, log scale)", "seconds")
    lo, hi = -3, 2
    to_y = lambda v: height - ((math.log10(max(v, 1e-3)) - lo) / (hi - lo)) * (height - pad)
    plot(left2, times, to_y, [(10.0**e, f"{10.0 ** e:g}") for e in range(lo, hi + 1)])
    for k, (label, _, colour) in enumerate(series + times):
        col, row = divmod(k, 4)
        x, y = pad + col * (panel + pad), height + 52 + row * 14
        out.append(f'<rect x="{x}" y="{y - 9}" width="10" height="10" fill="{colour}"/>')
        out.append(f'<text x="{x + 14}" y="{y}">{label}</text>')
    out.append("</svg>")
    path.write_text("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("instances", nargs="+", type=Path)
    ap.add_argument("--short", type=int, default=10)
    ap.add_argument("--long", type=int, default=60)
    ap.add_argument("--pyvrp", type=int, default=10)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    rows = []
    print(
        "| robots | tasks | seed | ours: makespan (s) | first plan's (s) | total (s) | first plan (s) | final (s) "
        f"| OR-Tools {args.short} s: makespan | total | within 1 % at (s) "
        f"| OR-Tools {args.long} s: makespan | total | within 1 % at (s) "
        f"| PyVRP {args.pyvrp} s: makespan | total | ours / OR-Tools {args.long} s | ours total / PyVRP |"
    )
    print("|" + "---:|" * 18)
    for d in args.instances:
        inst = json.loads((d / "instance.json").read_text())
        our = json.loads((d / "ours.json").read_text())
        times = ours(d)
        our_routes = [r["tasks"] for r in our["routes"]]
        check(inst, our_routes, "ours")
        f = finishes(inst, our_routes)
        row = {
            "dir": str(d),
            "robots": len(inst["robots"]),
            "tasks": len(inst["tasks"]),
            "seed": int(d.name.split("-")[-1]),
            "makespan": max(f),
            "total": sum(f),
            "first_makespan": times["first_makespan"],
            "first_s": times["first_ms"] / 1e3,
            "final_s": times["final_ms"] / 1e3,
        }
        if abs(max(f) - our["makespan"]) > 1e-6 * max(1.0, max(f)):
            sys.exit(f"{d}: ours.json's makespan {our['makespan']} is not its routes' {max(f)}")
        for key, seconds in (("ort10", args.short), ("ort60", args.long)):
            got = ortools(inst, seconds)
            if got is None:
                row.update({f"{key}_makespan": math.nan, f"{key}_total": math.nan, f"{key}_s": seconds, f"{key}_within": math.nan})
                continue
            routes, elapsed, found = got
            check(inst, routes, "OR-Tools")
            g = finishes(inst, routes)
            row.update({f"{key}_makespan": max(g), f"{key}_total": sum(g), f"{key}_s": elapsed, f"{key}_within": time_within(found)})
        routes, elapsed = pyvrp_solve(inst, args.pyvrp)
        check(inst, routes, "PyVRP")
        g = finishes(inst, routes)
        row.update({"pyvrp_makespan": max(g), "pyvrp_total": sum(g), "pyvrp_s": elapsed})
        rows.append(row)
        r = row
        print(
            f"| {r['robots']} | {r['tasks']} | {r['seed']} | {r['makespan']:.1f} | {r['first_makespan']:.1f} | {r['total']:.1f} "
            f"| {r['first_s']:.3f} | {r['final_s']:.2f} "
            f"| {r['ort10_makespan']:.1f} | {r['ort10_total']:.1f} | {r['ort10_within']:.2f} "
            f"| {r['ort60_makespan']:.1f} | {r['ort60_total']:.1f} | {r['ort60_within']:.2f} "
            f"| {r['pyvrp_makespan']:.1f} | {r['pyvrp_total']:.1f} "
            f"| {r['makespan'] / r['ort60_makespan']:.3f} | {r['total'] / r['pyvrp_total']:.3f} |",
            flush=True,
        )
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "results.json").write_text(json.dumps(rows, indent=1))
    svg(rows, args.out / "fleet_vs_routing.svg")


if __name__ == "__main__":
    main()
