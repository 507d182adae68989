"""Writes random missions on the narrow-aisle warehouse: aisles.toml's map, robots and
places, with 6 to 10 samples, each by a robot and at a place drawn at random (seeds 0 to
N - 1), as DIR/mNN.toml. `python3 random_aisles.py [N] [DIR]` (default 30,
target/aisles-random); then run the mission example on each (docs/time.md)."""
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
n = int(sys.argv[1]) if len(sys.argv) > 1 else 30
out = sys.argv[2] if len(sys.argv) > 2 else "target/aisles-random"
base = open(os.path.join(HERE, "..", "aisles.toml")).read()
head = base[: base.index("tasks = [")]
head = head.replace('"maps/aisles.yaml"', '"%s"' % os.path.join(HERE, "aisles.yaml"))
places = ["a1_west", "a1_mid_west", "a1_mid_east", "a1_east", "a2_west", "a2_east", "bay", "a3_west", "a3_east"]
robots = ["west1", "west2", "east1", "east2"]
os.makedirs(out, exist_ok=True)
for k in range(n):
    rng = random.Random(k)
    tasks = ['["sample", "%s", "%s"]' % (rng.choice(robots), rng.choice(places)) for _ in range(rng.randint(6, 10))]
    with open(os.path.join(out, "m%02d.toml" % k), "w") as f:
        f.write(head + "tasks = [\n    " + ",\n    ".join(tasks) + ",\n]\n")
