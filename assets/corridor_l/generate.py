#!/usr/bin/env python3
"""The L-shaped corridor of the paper's real-world experiment (Sec. IV-D).

    python3 assets/corridor_l/generate.py OUT.ply

The test area is 5 m x 24 m with one 90-degree turn. Free space (x east,
y north, z up, metres): the long leg x 0-24, y 0-2.4; the short leg
x 21.6-24, y 0-5, ending at the exit door in the wall y = 5. Walls 3.0 m
(0.2 m thick, outside the free space), a ceiling at 2.9 m, closed office
doors along the long leg. Deterministic like the campus (assets/scan_mesh.py);
the committed assets/corridor_l/corridor_l.ply is its output.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import scan_mesh  # noqa: E402

SEED = 0x1C0881D0E5

START = (1.0, 1.2, 0.0)
GOAL = (22.8, 4.0)
PATHWAYS = [[(1.0, 1.2), (22.8, 1.2), (22.8, 4.0)]]

H = 3.0
CEIL = 2.9
T = 0.2


def build():
    m = scan_mesh.Mesh(SEED)
    # Floor and ceiling: the long leg and the short leg, walls' footprint included.
    for (x0, y0, x1, y1) in ((-T, -T, 24.0 + T, 2.4), (21.6 - T, 2.4, 24.0 + T, 5.0 + T)):
        m.patch((x0, y0, 0.0), (x1 - x0, 0.0, 0.0), (0.0, y1 - y0, 0.0), (0.0, 0.0, 1.0),
                "floor", edge=0.3, floor=True, holes=False)
        m.patch((x0, y1, CEIL), (x1 - x0, 0.0, 0.0), (0.0, y0 - y1, 0.0), (0.0, 0.0, -1.0),
                "ceiling", edge=0.35, noise=0.015)
    m.wall("y", -T * 0.5, -T, 24.0 + T, T, H, "wall")               # south
    m.wall("y", 2.4 + T * 0.5, -T, 21.6, T, H, "wall")              # north of the long leg
    m.wall("x", -T * 0.5, 0.0, 2.4, T, H, "wall")                   # west end
    m.wall("x", 24.0 + T * 0.5, 0.0, 5.0 + T, T, H, "wall")         # east
    m.wall("x", 21.6 - T * 0.5, 2.4 + T, 5.0 + T, T, H, "wall")     # west of the short leg
    m.wall("y", 5.0 + T * 0.5, 21.6, 24.0, T, H, "wall")            # the end, with the exit door
    m.box(22.3, 23.3, 4.94, 5.0, 0.0, 2.1, "exit", skip=("-z", "+y"))
    # Closed office doors along the long leg, flush on the walls.
    for x in (4.0, 9.5, 15.0):
        m.box(x, x + 0.95, 2.36, 2.4, 0.0, 2.1, "door", skip=("-z", "+y"))
    for x in (6.5, 12.5, 18.5):
        m.box(x, x + 0.95, 0.0, 0.04, 0.0, 2.1, "door", skip=("-z", "-y"))
    return m


def main():
    return scan_mesh.main(build, "corridor_l", "evacsim L corridor, 5 m x 24 m, metres, z up",
                          PATHWAYS)


if __name__ == "__main__":
    sys.exit(main())
