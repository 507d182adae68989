"""Writes warehouse.png, the example's own small occupancy map (ROS map_server
conventions: 254 free, 0 occupied, 205 unknown; row 0 is the top of the map).

A 24 m x 16 m hall at 0.05 m per cell: outer walls with two doors, four rows of
shelves, pillars, a fenced charging corner, an unmapped office (unknown cells) and
a sprinkle of SLAM speckles. Deterministic: `python3 make_warehouse.py`."""
import random
import grey_png

RES = 0.05
W, H = 480, 320
FREE, OCC, UNK = 254, 0, 205
img = [[FREE] * W for _ in range(H)]


def box(x0, y0, x1, y1, v=OCC):
    """Fills the cells of [x0, x1] x [y0, y1] (metres, y up)."""
    for r in range(H):
        y = (H - 1 - r + 0.5) * RES
        if y0 <= y <= y1:
            row = img[r]
            for c in range(int(x0 / RES), min(W, int(x1 / RES + 0.999))):
                row[c] = v


def disk(cx, cy, rad):
    for r in range(H):
        y = (H - 1 - r + 0.5) * RES
        for c in range(W):
            x = (c + 0.5) * RES
            if (x - cx) ** 2 + (y - cy) ** 2 <= rad * rad:
                img[r][c] = OCC


# Outer walls (0.2 m), doors on the west and south sides.
box(0, 0, 24, 0.2)
box(0, 15.8, 24, 16)
box(0, 0, 0.2, 16)
box(23.8, 0, 24, 16)
box(0, 6.5, 0.2, 8.0, FREE)
box(15.0, 0, 16.5, 0.2, FREE)
# Shelf rows: 0.9 m deep, with a cross aisle in the middle.
for x in (4.0, 7.5, 11.0, 14.5):
    box(x, 2.0, x + 0.9, 6.8)
    box(x, 8.2, x + 0.9, 13.5)
# Pillars, clear of the aisles.
for y in (4.0, 9.0, 12.5):
    disk(17.2, y, 0.25)
# Charging corner: a fence with an opening.
box(18.5, 11.0, 23.8, 11.15)
box(18.5, 11.0, 18.65, 14.2)
# Unmapped office: unknown cells behind a wall.
box(18.5, 2.0, 23.8, 2.15)
box(18.5, 0.2, 18.65, 2.0)
box(18.65, 0.2, 23.8, 2.0, UNK)
# Pallets, one of them slanted by a staircase of cells.
box(19.5, 5.0, 20.7, 6.2)
for k in range(12):
    box(20.0 + 0.1 * k, 8.0 + 0.05 * k, 20.6 + 0.1 * k, 8.4 + 0.05 * k)
# SLAM speckles.
rng = random.Random(14)
for _ in range(60):
    img[rng.randrange(H)][rng.randrange(W)] = OCC

grey_png.write("warehouse.png", img)
