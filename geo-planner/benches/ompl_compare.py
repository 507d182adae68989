#!/usr/bin/env python3
"""Ours vs OMPL on the same pose-to-pose queries for Dubins and Reeds-Shepp vehicles.

The maps, start and goal poses and our lengths and times come from the Rust example
`dubins_queries` (run here unless a JSON file is given). For each query OMPL's
DubinsStateSpace / ReedsSheppStateSpace with RRT* (path-length objective) gets 1 s and
10 s; its validity checker tests the robot's disk against the raw polygons (clearance >=
robot radius) every ~0.03 m along motions.

Not part of CI (OMPL is not a dependency of the project). To run:

    python3 -m venv /work/venv-ompl && /work/venv-ompl/bin/pip install ompl
    /work/venv-ompl/bin/python geo-planner/benches/ompl_compare.py [queries.json] [--budgets 1,10]
"""

import json
import math
import os
import subprocess
import sys
import time

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou


def load_queries(argv):
    files = [a for a in argv if a.endswith(".json")]
    if files:
        with open(files[0]) as f:
            return json.load(f)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "geo-planner", "--example", "dubins_queries", "--", "20"],
        cwd=root, check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)


def make_checker(q):
    """Clearance >= robot radius from the raw polygons and the bounds."""
    r = q["robot_radius"]
    (x0, y0), (x1, y1) = q["bounds"]
    polys = []
    for ring in q["obstacles"]:
        xs = [p[0] for p in ring]
        ys = [p[1] for p in ring]
        edges = [(ring[i], ring[(i + 1) % len(ring)]) for i in range(len(ring))]
        polys.append((min(xs) - r, max(xs) + r, min(ys) - r, max(ys) + r, ring, edges))
    r2 = r * r

    def valid(s):
        x, y = s.getX(), s.getY()
        if x < x0 + r or x > x1 - r or y < y0 + r or y > y1 - r:
            return False
        for (ax, bx, ay, by, ring, edges) in polys:
            if x < ax or x > bx or y < ay or y > by:
                continue
            inside = False
            for (p, q2) in edges:
                if (p[1] > y) != (q2[1] > y) and x < (q2[0] - p[0]) * (y - p[1]) / (q2[1] - p[1]) + p[0]:
                    inside = not inside
                dx, dy = q2[0] - p[0], q2[1] - p[1]
                t = ((x - p[0]) * dx + (y - p[1]) * dy) / (dx * dx + dy * dy)
                t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
                ex, ey = p[0] + t * dx - x, p[1] + t * dy - y
                if ex * ex + ey * ey < r2:
                    return False
            if inside:
                return False
        return True

    return valid


def ompl_length(q, budget):
    space = ob.ReedsSheppStateSpace(q["turn_radius"]) if q["model"] == "reeds_shepp" else ob.DubinsStateSpace(q["turn_radius"])
    (x0, y0), (x1, y1) = q["bounds"]
    b = ob.RealVectorBounds(2)
    b.setLow(0, x0)
    b.setLow(1, y0)
    b.setHigh(0, x1)
    b.setHigh(1, y1)
    space.setBounds(b)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(make_checker(q))
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(0.03 / space.getMaximumExtent())
    st, gl = space.allocState(), space.allocState()
    for s, (x, y, h) in ((st, q["start"]), (gl, q["goal"])):
        s.setX(x)
        s.setY(y)
        s.setYaw(h)
    ss.setStartAndGoalStates(st, gl, 1e-3)
    ss.setPlanner(og.RRTstar(si))
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    solved = ss.solve(budget)
    if not solved or not ss.haveExactSolutionPath():
        return None
    return ss.getSolutionPath().length()


def main():
    ou.setLogLevel(ou.LOG_NONE) if hasattr(ou, "setLogLevel") and hasattr(ou, "LOG_NONE") else None
    budgets = [1.0, 10.0]
    for a in sys.argv[1:]:
        if a.startswith("--budgets="):
            budgets = [float(x) for x in a.split("=", 1)[1].split(",")]
    qs = load_queries(sys.argv[1:])
    fmt = lambda v: "   -   " if v is None else f"{v:7.2f}"
    print(f"{'query':>5} {'model':>11} {'ours m':>7} {'ours ms':>8} " + " ".join(f"{'OMPL ' + str(int(b)) + 's':>8}" for b in budgets) + f" {'ratio':>8}")
    rows = []
    for q in qs:
        lens = [ompl_length(q, b) for b in budgets]
        ratio = budgets[0] / q["our_time_s"] if q["our_length"] is not None and q["our_time_s"] > 0 else None
        rows.append((q, lens, ratio))
        print(f"{q['query']:>5} {q['model']:>11} {fmt(q['our_length'])} {q['our_time_s'] * 1e3:8.3f} "
              + " ".join(f"{fmt(v):>8}" for v in lens) + f" {('%8.0fx' % ratio) if ratio else '   -':>8}", flush=True)
    ours = [q for q, _, _ in rows if q["our_length"] is not None]
    last = [(q, l[-1]) for q, l, _ in rows if l[-1] is not None]
    both = [(q, l) for q, l in last if q["our_length"] is not None]
    le = sum(1 for q, l in both if q["our_length"] <= l + 1e-6)
    print()
    print(f"answered: ours {len(ours)}/{len(rows)}, OMPL {int(budgets[-1])} s {len(last)}/{len(rows)}")
    if both:
        print(f"ours <= OMPL {int(budgets[-1])} s length on {le}/{len(both)} queries ({100.0 * le / len(both):.0f} %)")
        gaps = sorted(q["our_length"] / l for q, l in both)
        print(f"length ours / OMPL {int(budgets[-1])} s: median {gaps[len(gaps) // 2]:.3f}, min {gaps[0]:.3f}, max {gaps[-1]:.3f}")
    ratios = sorted(r for _, _, r in rows if r)
    if ratios:
        print(f"speed: OMPL budget {budgets[0]:.0f} s / our time: median {ratios[len(ratios) // 2]:.0f}x, min {ratios[0]:.0f}x")


if __name__ == "__main__":
    main()
