#!/usr/bin/env python3
"""The campus floor of the paper (Sec. IV-C), 110 m x 40 m, as a scan-like mesh.

    python3 assets/campus/generate.py OUT.ply

Deterministic: the same bytes on any machine (see assets/scan_mesh.py); the
committed assets/campus/campus.ply is its output, checked by tests/assets.

Layout (x east, y north, z up, metres; the outer walls' inner faces at
x = 0.3, x = 109.7, y = 0.3, y = 39.7):
  * west hall x < 12: the start (3, 3) at its south end, a reception desk and
    two pillars; east hall x > 96: the exit (108.5, 20) at the east wall,
    two pillars and benches;
  * four corridors from hall to hall, each a pathway: S (y 0.3-4), M1
    (y 12-15), M2 (y 25-28), N (y 36-39.7); each has a fire door (a 2 m x
    2.5 m opening in a cross wall) and 2.5 m lintels at its ends;
  * blocks of rooms between them (R1 y 4-12 and R4 y 28-36 over x 12-96,
    R2 x 12-30 and R3 x 76-96 in y 15-25), with 0.95 m room doors, some
    glass fronts and a desk in each room;
  * the atrium x 30-64, y 15-25 between M1 and M2: a void x 38-56, y 17.5-22.5
    (no floor) behind a glass balustrade, six pillars and benches, no ceiling;
  * a stair core x 66-74, y 16-24 (walls, a 1 m door, two flights);
  * a ceiling at 3.0 m elsewhere; inner walls 3.0 m, outer 3.2 m.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import scan_mesh  # noqa: E402

SEED = 0xE7AC5111C0FFEE

START = (3.0, 3.0, 0.0)
GOAL = (108.5, 20.0)

# The four pathways, start to exit, as centre polylines.
PATHWAYS = [
    [(3.0, 3.0), (12.0, 2.15), (96.0, 2.15), (102.0, 2.15), (106.0, 17.0), (108.5, 20.0)],
    [(3.0, 3.0), (10.0, 13.5), (96.0, 13.5), (101.0, 13.5), (108.5, 20.0)],
    [(3.0, 3.0), (8.0, 8.0), (8.0, 24.0), (11.0, 26.5), (96.0, 26.5), (101.0, 26.5), (108.5, 20.0)],
    [(3.0, 3.0), (2.5, 5.0), (2.5, 36.0), (5.0, 37.9), (96.0, 37.9), (102.0, 37.9), (106.0, 23.0), (108.5, 20.0)],
]

# For scenes/campus.yaml: one block per pathway, same order, each spanning
# its corridor wall to wall where no other pathway runs (closing it closes
# that pathway alone), and the zones along the pathways where furniture may
# stand. Not used for the mesh.
BLOCKS = [
    [(20.0, 0.2), (21.5, 4.1)],      # corridor S
    [(89.0, 11.9), (90.5, 15.1)],    # corridor M1, beside R3 (east of the atrium, as for M2:
                                     # the atrium and the stair core join M1 and M2)
    [(80.0, 24.9), (81.5, 28.1)],    # corridor M2, beside R3
    [(70.0, 35.9), (71.5, 39.8)],    # corridor N
]
ZONES = [
    [(14.0, 0.4), (58.0, 3.8)],      # corridor S, west of its fire door
    [(62.0, 0.4), (94.0, 3.8)],      # corridor S, east of it
    [(14.0, 12.2), (83.0, 14.8)],    # corridor M1
    [(30.5, 15.0), (63.5, 17.2)],    # the atrium's south edge
    [(30.5, 22.8), (63.5, 25.0)],    # the atrium's north edge
    [(22.0, 25.2), (94.0, 27.8)],    # corridor M2
    [(14.0, 36.2), (48.0, 39.5)],    # corridor N, west of its fire door
    [(52.0, 36.2), (94.0, 39.5)],    # corridor N, east of it
    [(1.0, 6.0), (11.5, 16.0)],      # west hall, south
    [(1.0, 24.0), (11.5, 35.0)],     # west hall, north
    [(97.0, 4.0), (108.0, 14.0)],    # east hall, south
    [(97.0, 26.0), (108.0, 36.0)],   # east hall, north
]

VOID = (38.0, 17.5, 56.0, 22.5)
ATRIUM = (30.0, 15.0, 64.0, 25.0)
STAIR = (66.0, 16.0, 74.0, 24.0)

H_IN = 3.0
H_OUT = 3.2
CEIL = 3.0
LINTEL = 2.5
DOOR_TOP = 2.1


def near_pathway(x, y, d):
    for pts in PATHWAYS:
        for k in range(len(pts) - 1):
            if scan_mesh.seg_dist(x, y, pts[k][0], pts[k][1], pts[k + 1][0], pts[k + 1][1]) < d:
                return True
    return False


def build():
    m = scan_mesh.Mesh(SEED)
    rng = m.rng

    def thick():
        return rng.range(0.1, 0.3)

    # Floor: the whole building but the void, an open edge round the void
    # with the slab's thickness showing.
    for r in scan_mesh.subtract_rects((0.0, 0.0, 110.0, 40.0), [VOID]):
        m.patch((r[0], r[1], 0.0), (r[2] - r[0], 0.0, 0.0), (0.0, r[3] - r[1], 0.0), (0.0, 0.0, 1.0),
                "floor", edge=0.36, floor=True,
                hole_ok=lambda x, y: not near_pathway(x, y, 1.5))
    vx0, vy0, vx1, vy1 = VOID
    # The void's edge faces point into the void.
    m.patch((vx0, vy0, -0.35), (0.0, vy1 - vy0, 0.0), (0.0, 0.0, 0.35), (1.0, 0.0, 0.0), "slab", holes=False)
    m.patch((vx1, vy1, -0.35), (0.0, vy0 - vy1, 0.0), (0.0, 0.0, 0.35), (-1.0, 0.0, 0.0), "slab", holes=False)
    m.patch((vx1, vy0, -0.35), (vx0 - vx1, 0.0, 0.0), (0.0, 0.0, 0.35), (0.0, 1.0, 0.0), "slab", holes=False)
    m.patch((vx0, vy1, -0.35), (vx1 - vx0, 0.0, 0.0), (0.0, 0.0, 0.35), (0.0, -1.0, 0.0), "slab", holes=False)

    # Ceiling over all but the atrium and the stair core.
    a, s = ATRIUM, STAIR
    for r in scan_mesh.subtract_rects((0.0, 0.0, 110.0, 40.0), [a, s]):
        m.patch((r[0], r[3], CEIL), (r[2] - r[0], 0.0, 0.0), (0.0, r[1] - r[3], 0.0), (0.0, 0.0, -1.0),
                "ceiling", edge=0.46, noise=0.015)

    # Outer walls (their inner faces at 0.3 from the edge), the exit door in
    # the east wall.
    m.wall("y", 0.15, 0.0, 110.0, 0.3, H_OUT, "wall_outer")
    m.wall("y", 39.85, 0.0, 110.0, 0.3, H_OUT, "wall_outer")
    m.wall("x", 0.15, 0.3, 39.7, 0.3, H_OUT, "wall_outer")
    m.wall("x", 109.85, 0.3, 39.7, 0.3, H_OUT, "wall_outer")
    m.box(109.64, 109.7, 18.8, 21.2, 0.0, 2.3, "exit", skip=("-z", "+x"))

    def door_wall(y_door, r0, r1, into):
        """A room's wall along y_door from r0 to r1 with an ordinary door, its
        leaf open at 90 degrees into the room (the +y side when into > 0)."""
        t = thick()
        d0 = r0 + rng.range(0.8, 1.6)
        m.wall("y", y_door, r0, r1, t, H_IN, "wall", openings=[(d0, d0 + 0.95, DOOR_TOP)])
        face = y_door + into * t * 0.5
        ya, yb = (face, face + 0.9) if into > 0 else (face - 0.9, face)
        m.box(d0 + 0.02, d0 + 0.07, ya, yb, 0.0, 2.05, "door", skip=("-z",))

    def room_row(y_lo, y_hi, door_side, glass_side):
        """Rooms x 12-96 between walls y = y_lo and y = y_hi; doors on the
        door_side wall ('lo' or 'hi'), some glass fronts on the other."""
        xs = [12.0]
        while xs[-1] < 96.0 - 11.0:
            xs.append(xs[-1] + rng.range(6.0, 9.0))
        xs.append(96.0)
        y_door = y_lo if door_side == "lo" else y_hi
        y_glass = y_hi if door_side == "lo" else y_lo
        into = 1.0 if door_side == "lo" else -1.0
        for k in range(len(xs) - 1):
            r0, r1 = xs[k], xs[k + 1]
            door_wall(y_door, r0, r1, into)
            glass = rng.uniform() < 0.4
            m.wall("y", y_glass, r0, r1, 0.1 if glass else thick(), H_IN, "glass" if glass else "wall")
            if k > 0:
                m.wall("x", r0, y_lo, y_hi, thick(), H_IN, "wall")
            # A desk in the room, away from the door.
            cx = (r0 + r1) * 0.5 + 0.8
            cy = (y_lo + y_hi) * 0.5
            m.box(cx - 0.8, cx + 0.8, cy - 0.4, cy + 0.4, 0.0, 0.75, "desk", skip=("-z",))
        m.wall("x", 12.0, y_lo, y_hi, thick(), H_IN, "wall")
        m.wall("x", 96.0, y_lo, y_hi, thick(), H_IN, "wall")

    room_row(4.0, 12.0, "lo", "hi")     # R1: doors on corridor S
    room_row(28.0, 36.0, "hi", "lo")    # R4: doors on corridor N

    def room_block(x0, x1, glass_end):
        """Four rooms in x0-x1, y 15-25: the south ones open on M1, the
        north ones on M2; glass_end ('x0' or 'x1') is a glass wall."""
        xm = (x0 + x1) * 0.5
        for (r0, r1) in ((x0, xm), (xm, x1)):
            for y_door, into in ((15.0, 1.0), (25.0, -1.0)):
                door_wall(y_door, r0, r1, into)
                cy = 17.5 if into > 0 else 22.5
                m.box(xm - 0.8 if r0 == x0 else xm + 1.0, xm - 0.8 + 1.6 if r0 == x0 else xm + 2.6,
                      cy - 0.4, cy + 0.4, 0.0, 0.75, "desk", skip=("-z",))
        m.wall("y", 20.0, x0, x1, thick(), H_IN, "wall")
        m.wall("x", xm, 15.0, 25.0, thick(), H_IN, "wall")
        m.wall("x", x0, 15.0, 25.0, 0.1 if glass_end == "x0" else thick(), H_IN,
               "glass" if glass_end == "x0" else "wall")
        m.wall("x", x1, 15.0, 25.0, 0.1 if glass_end == "x1" else thick(), H_IN,
               "glass" if glass_end == "x1" else "wall")

    room_block(12.0, 30.0, "x1")   # R2, glass on the atrium
    room_block(76.0, 96.0, "x0")   # R3

    # Lintels over the corridors' ends (2.5 m openings as wide as the corridor).
    for x in (12.0, 96.0):
        for y0, y1 in ((0.3, 4.0), (12.0, 15.0), (25.0, 28.0), (36.0, 39.7)):
            m.box(x - 0.12, x + 0.12, y0, y1, LINTEL, H_IN, "wall")

    # Fire doors: a cross wall with a 2.0 m x 2.5 m opening, the frame in the
    # door colour.
    def fire_door(x, y0, y1, c):
        t = 0.2
        m.wall("x", x, y0, y1, t, H_IN, "wall", openings=[(c - 1.0, c + 1.0, LINTEL)])
        for yy in (c - 1.0 - 0.06, c + 1.0):
            m.box(x - t * 0.5 - 0.02, x + t * 0.5 + 0.02, yy, yy + 0.06, 0.0, LINTEL, "frame", skip=("-z",))

    fire_door(60.0, 0.3, 4.0, 2.15)
    fire_door(85.0, 12.0, 15.0, 13.5)
    fire_door(20.0, 25.0, 28.0, 26.5)
    fire_door(50.0, 36.0, 39.7, 37.9)

    # The atrium: glass balustrade round the void, posts and a handrail.
    g = 0.04
    m.box(vx0 - g, vx1 + g, vy0 - g, vy0, 0.0, 1.05, "glass", skip=("-z",))
    m.box(vx0 - g, vx1 + g, vy1, vy1 + g, 0.0, 1.05, "glass", skip=("-z",))
    m.box(vx0 - g, vx0, vy0, vy1, 0.0, 1.05, "glass", skip=("-z",))
    m.box(vx1, vx1 + g, vy0, vy1, 0.0, 1.05, "glass", skip=("-z",))
    for (ax0, ay0, ax1, ay1) in ((vx0 - 0.06, vy0 - 0.06, vx1 + 0.06, vy0 + 0.02),
                                 (vx0 - 0.06, vy1 - 0.02, vx1 + 0.06, vy1 + 0.06),
                                 (vx0 - 0.06, vy0, vx0 + 0.02, vy1),
                                 (vx1 - 0.02, vy0, vx1 + 0.06, vy1)):
        m.box(ax0, ax1, ay0, ay1, 1.05, 1.1, "railing", noise=0.004, holes=False)
    k = 0
    while vx0 + 1.5 * k <= vx1 + 1e-9:
        x = vx0 + 1.5 * k
        for y in (vy0 - 0.02, vy1 + 0.02):
            m.box(x - 0.03, x + 0.03, y - 0.03, y + 0.03, 0.0, 1.05, "railing", skip=("-z",), noise=0.003, holes=False)
        k += 1
    for y in (18.75, 20.0, 21.25):
        for x in (vx0 - 0.02, vx1 + 0.02):
            m.box(x - 0.03, x + 0.03, y - 0.03, y + 0.03, 0.0, 1.05, "railing", skip=("-z",), noise=0.003, holes=False)
    # Pillars beside the void, and in the halls.
    for (px, py) in ((36.0, 17.0), (36.0, 23.0), (58.0, 17.0), (58.0, 23.0), (47.0, 16.3), (47.0, 23.7),
                     (5.5, 11.0), (5.5, 29.0), (100.0, 8.0), (100.0, 32.0)):
        m.octagon_pillar(px, py, 0.3, -0.05, H_IN, "pillar")
    # Benches in the atrium and the east hall.
    for (bx0, by0, bx1, by1) in ((41.0, 15.6, 43.0, 16.05), (51.0, 23.95, 53.0, 24.4),
                                 (32.0, 23.9, 34.0, 24.35), (109.05, 8.0, 109.5, 10.0),
                                 (109.05, 30.0, 109.5, 32.0)):
        m.box(bx0, bx1, by0, by1, 0.0, 0.45, "bench", skip=("-z",))
    # The reception desk in the west hall (an L: counter and return).
    m.box(4.5, 5.2, 17.0, 22.0, 0.0, 1.1, "reception", skip=("-z",))
    m.box(5.2, 6.0, 21.3, 22.0, 0.0, 1.1, "reception", skip=("-z",))
    m.box(5.2, 6.0, 17.0, 17.7, 0.0, 0.75, "reception", skip=("-z",))
    # Bins against the corridor walls.
    for (cx, cy) in ((30.0, 0.55), (70.0, 3.65), (40.0, 12.4), (88.0, 14.6), (14.0, 25.45),
                     (66.0, 27.6), (26.0, 36.45), (74.0, 39.3), (10.5, 39.3), (10.5, 0.6),
                     (98.0, 0.6), (98.0, 39.3), (62.0, 15.5)):
        m.box(cx - 0.2, cx + 0.2, cy - 0.2, cy + 0.2, 0.0, 0.7, "bin", skip=("-z",), edge=0.2)

    # The stair core: walls with a 1 m door on the west, two flights.
    sx0, sy0, sx1, sy1 = STAIR
    t = 0.25
    m.wall("x", sx0, sy0, sy1, t, H_IN, "wall", openings=[(19.5, 20.5, DOOR_TOP)])
    m.wall("x", sx1, sy0, sy1, t, H_IN, "wall")
    m.wall("y", sy0, sx0 - t * 0.5, sx1 + t * 0.5, t, H_IN, "wall")
    m.wall("y", sy1, sx0 - t * 0.5, sx1 + t * 0.5, t, H_IN, "wall")
    for k in range(10):
        x0 = 68.5 + 0.3 * k
        m.box(x0, x0 + 0.3, 16.15, 17.5, 0.0, 0.15 * (k + 1), "stair", skip=("-z",), edge=0.3)
        x1 = 71.5 - 0.3 * k
        m.box(x1 - 0.3, x1, 22.5, 23.85, 0.0, 1.5 + 0.15 * (k + 1), "stair", skip=("-z",), edge=0.3)
    m.box(71.5, 73.85, 16.15, 23.85, 0.0, 1.5, "stair", skip=("-z",), edge=0.3)
    return m


def main():
    return scan_mesh.main(build, "campus", "evacsim campus floor, 110 m x 40 m, metres, z up",
                          PATHWAYS)


if __name__ == "__main__":
    sys.exit(main())
