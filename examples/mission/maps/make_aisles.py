"""Writes aisles.png, the narrow-aisle warehouse of examples/mission/aisles.toml (ROS
map_server conventions: 254 free, 0 occupied; row 0 is the top of the map).

An 18 m x 10 m hall at 0.05 m per cell: a cross aisle along the west wall (x 0.2 to 3 m)
and one along the east wall (x 13 to 17.8 m), joined by three aisles 10 m long and
1.1 m wide between shelf blocks. A robot of radius 0.3 m fits in an aisle (its centre
has 0.5 m of play) but two cannot pass each other there (they need 1.2 m side by side):
the aisles are one robot wide and two-way. The middle aisle has a bay (a notch 1.2 m
long and 1.5 m deep in the shelf to its north, at x 7.4 to 8.6 m), where a robot
standing leaves the aisle free. Deterministic: `python3 make_aisles.py`."""
import grey_png

RES = 0.05
W, H = 360, 200
FREE, OCC = 254, 0
img = [[FREE] * W for _ in range(H)]


def box(x0, y0, x1, y1, v=OCC):
    """Fills the cells whose centres lie in [x0, x1] x [y0, y1] (metres, y up)."""
    for r in range(H):
        y = (H - 1 - r + 0.5) * RES
        if y0 <= y <= y1:
            for c in range(W):
                x = (c + 0.5) * RES
                if x0 <= x <= x1:
                    img[r][c] = v


# Outer walls (0.2 m).
box(0, 0, 18, 0.2)
box(0, 9.8, 18, 10)
box(0, 0, 0.2, 10)
box(17.8, 0, 18, 10)
# Shelf blocks from x 3 to 13 m; the aisles between them are 1.1 m wide, centred at
# y 2.15, 4.65 and 7.95 m.
for y0, y1 in ((0.2, 1.6), (2.7, 4.1), (5.2, 7.4), (8.5, 9.8)):
    box(3.0, y0, 13.0, y1)
# The middle aisle's bay, 1.5 m deep: a robot standing in it keeps its disk out of the
# aisle.
box(7.4, 5.2, 8.6, 6.7, FREE)

grey_png.write("aisles.png", img)
