"""Primitives that make simple geometry look like a photogrammetry scan.

Shared by assets/campus/generate.py and assets/corridor_l/generate.py.

Everything is deterministic and machine independent: the random numbers come
from our own splitmix64 on Python ints, and the floating point uses only
+ - * / and math.sqrt (all correctly rounded in IEEE double), never libm's
sin/cos/exp, so the PLY written is byte-identical on any machine.

What makes a surface look scanned:
  * subdivision into irregular triangles: grid lines spaced irregularly around
    a mean edge, then interior vertices jittered in the plane (edges of about
    0.15-0.45 m), the diagonal of each cell chosen at random;
  * noise of up to 2 cm along the normal (floors: smooth bumps + noise);
  * per-vertex colour: a base colour per material, low-frequency blotches
    (value noise at about 1.3 m and 0.4 m) and per-vertex noise;
  * small holes: a few of the small triangles (every edge under 0.28 m) are
    dropped, so a hole is never wider than 0.3 m.

Coordinates: metres, x east, y north, z up, floor at z = 0.
"""

import math
import struct

MASK64 = (1 << 64) - 1


def mix64(z):
    """The splitmix64 finaliser of a (masked) int."""
    z = (z + 0x9E3779B97F4A7C15) & MASK64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
    return z ^ (z >> 31)


class Rng:
    """splitmix64: a sequence of 64-bit ints from a seed."""

    def __init__(self, seed):
        self.state = seed & MASK64

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def uniform(self):
        """In [0, 1), 53 bits."""
        return (self.next() >> 11) * (1.0 / 9007199254740992.0)

    def range(self, a, b):
        return a + (b - a) * self.uniform()

    def tri(self):
        """Triangular in (-1, 1), mean 0."""
        return self.uniform() + self.uniform() - 1.0


class ValueNoise:
    """Smooth value noise in 2D/3D on an integer lattice, values in [-1, 1]."""

    def __init__(self, seed):
        self.seed = seed & MASK64
        self.cache = {}

    def lattice(self, ix, iy, iz):
        key = (ix, iy, iz)
        v = self.cache.get(key)
        if v is None:
            h = mix64(self.seed ^ ((ix & 0xFFFFF) << 40) ^ ((iy & 0xFFFFF) << 20) ^ (iz & 0xFFFFF))
            v = (h >> 11) * (2.0 / 9007199254740992.0) - 1.0
            self.cache[key] = v
        return v

    @staticmethod
    def smooth(t):
        return t * t * (3.0 - 2.0 * t)

    def at3(self, x, y, z):
        fx, fy, fz = math.floor(x), math.floor(y), math.floor(z)
        ix, iy, iz = int(fx), int(fy), int(fz)
        tx, ty, tz = self.smooth(x - fx), self.smooth(y - fy), self.smooth(z - fz)
        L = self.lattice
        a = L(ix, iy, iz) + (L(ix + 1, iy, iz) - L(ix, iy, iz)) * tx
        b = L(ix, iy + 1, iz) + (L(ix + 1, iy + 1, iz) - L(ix, iy + 1, iz)) * tx
        c = L(ix, iy, iz + 1) + (L(ix + 1, iy, iz + 1) - L(ix, iy, iz + 1)) * tx
        d = L(ix, iy + 1, iz + 1) + (L(ix + 1, iy + 1, iz + 1) - L(ix, iy + 1, iz + 1)) * tx
        e = a + (b - a) * ty
        f = c + (d - c) * ty
        return e + (f - e) * tz

    def at2(self, x, y):
        return self.at3(x, y, 0.0)


# Base colours (r, g, b) of the materials, as a scan of them would look.
MATERIALS = {
    "floor": (148, 138, 122),
    "floor_room": (128, 118, 104),
    "wall": (204, 198, 186),
    "wall_outer": (188, 180, 166),
    "ceiling": (222, 222, 216),
    "door": (122, 86, 56),
    "frame": (90, 90, 92),
    "glass": (150, 192, 208),
    "railing": (110, 112, 118),
    "pillar": (172, 170, 162),
    "desk": (146, 104, 70),
    "reception": (90, 60, 44),
    "bench": (98, 78, 58),
    "bin": (58, 92, 60),
    "stair": (158, 152, 146),
    "slab": (120, 118, 112),
    "exit": (40, 158, 72),
}


class Mesh:
    """A triangle soup with per-vertex colour, built from scan-like patches."""

    def __init__(self, seed):
        self.rng = Rng(seed)
        self.blotch = ValueNoise(seed ^ 0x5DEECE66D)
        self.fine = ValueNoise(seed ^ 0xB5297A4D)
        self.bump = ValueNoise(seed ^ 0x68E31DA4)
        self.vx = []  # x, y, z floats
        self.vc = []  # r, g, b ints
        self.faces = []  # (a, b, c)
        self.hole_p = 0.0015
        self.holes = 0

    # -- colour ---------------------------------------------------------
    def colour(self, material, x, y, z):
        base = MATERIALS[material]
        b = self.blotch.at3(x * 0.75, y * 0.75, z * 0.75)
        f = self.fine.at3(x * 2.5, y * 2.5, z * 2.5)
        shade = 1.0 + 0.14 * b + 0.06 * f
        out = []
        for ch in base:
            v = ch * shade + 9.0 * self.rng.tri()
            v = int(v + 0.5)
            out.append(0 if v < 0 else (255 if v > 255 else v))
        return out

    def floor_height(self, x, y):
        """Smooth bumps of the floor, |dz| <= 0.028 m."""
        return 0.028 * (0.65 * self.bump.at2(x * 0.25, y * 0.25) + 0.35 * self.bump.at2(x * 0.9 + 17.0, y * 0.9))

    # -- irregular grid -------------------------------------------------
    def _lines(self, n):
        """n + 1 parameters in [0, 1], irregularly spaced, ends exact."""
        ts = [0.0]
        for i in range(1, n):
            ts.append((i + 0.32 * self.rng.tri()) / n)
        ts.append(1.0)
        return ts

    def patch(self, origin, U, V, normal, material, edge=0.32, noise=0.02,
              floor=False, holes=True, hole_ok=None):
        """A subdivided parallelogram origin + s U + t V, s, t in [0, 1].

        normal: unit outward normal (U x V points along it). floor: the
        vertices' z is the floor height at (x, y) plus noise, not the plane's.
        hole_ok(x, y): whether a hole may be cut there (None: anywhere).
        """
        lu = math.sqrt(U[0] * U[0] + U[1] * U[1] + U[2] * U[2])
        lv = math.sqrt(V[0] * V[0] + V[1] * V[1] + V[2] * V[2])
        nu = max(1, int(lu / edge + 0.5))
        nv = max(1, int(lv / edge + 0.5))
        ss = self._lines(nu)
        ts = self._lines(nv)
        rng = self.rng
        base = len(self.vx)
        ox, oy, oz = origin
        nx, ny, nz = normal
        for j in range(nv + 1):
            for i in range(nu + 1):
                s = ss[i]
                t = ts[j]
                if 0 < i < nu:
                    s += 0.12 * rng.tri() / nu
                if 0 < j < nv:
                    t += 0.12 * rng.tri() / nv
                x = ox + s * U[0] + t * V[0]
                y = oy + s * U[1] + t * V[1]
                z = oz + s * U[2] + t * V[2]
                if floor:
                    z = oz + self.floor_height(x, y) + 0.011 * rng.tri()
                else:
                    d = noise * rng.tri()
                    x += d * nx
                    y += d * ny
                    z += d * nz
                self.vx.append((x, y, z))
                self.vc.append(self.colour(material, x, y, z))
        row = nu + 1
        vx = self.vx
        hole_p = self.hole_p
        for j in range(nv):
            for i in range(nu):
                a = base + j * row + i
                b = a + 1
                c = a + row + 1
                d = a + row
                if rng.uniform() < 0.5:
                    tris = ((a, b, c), (a, c, d))
                else:
                    tris = ((a, b, d), (b, c, d))
                for tri in tris:
                    r = rng.uniform()
                    if holes and r < hole_p and self._small(tri):
                        p = vx[tri[0]]
                        if hole_ok is None or hole_ok(p[0], p[1]):
                            self._hole(tri)
                            continue
                    self.faces.append(tri)

    def _small(self, tri):
        """Whether the triangle's midpoint triangle has every edge < 0.28 m."""
        p = [self.vx[k] for k in tri]
        for m in range(3):
            a, b = p[m], p[(m + 1) % 3]
            dx, dy, dz = a[0] - b[0], a[1] - b[1], a[2] - b[2]
            if dx * dx + dy * dy + dz * dz >= 0.56 * 0.56:
                return False
        return True

    def _hole(self, tri):
        """Split the triangle at its edges' midpoints and leave out the
        middle one: a hole under 0.3 m across."""
        mids = []
        for m in range(3):
            a, b = tri[m], tri[(m + 1) % 3]
            pa, pb = self.vx[a], self.vx[b]
            ca, cb = self.vc[a], self.vc[b]
            self.vx.append(((pa[0] + pb[0]) * 0.5, (pa[1] + pb[1]) * 0.5, (pa[2] + pb[2]) * 0.5))
            self.vc.append([(ca[k] + cb[k]) // 2 for k in range(3)])
            mids.append(len(self.vx) - 1)
        a, b, c = tri
        ab, bc, ca = mids
        self.faces.append((a, ab, ca))
        self.faces.append((ab, b, bc))
        self.faces.append((ca, bc, c))
        self.holes += 1

    # -- solids ---------------------------------------------------------
    def box(self, x0, x1, y0, y1, z0, z1, material, skip=(), **kw):
        """An axis-aligned box; skip: faces left out ('-x', '+x', ..., '-z')."""
        lx, ly, lz = x1 - x0, y1 - y0, z1 - z0
        if "+x" not in skip:
            self.patch((x1, y0, z0), (0.0, ly, 0.0), (0.0, 0.0, lz), (1.0, 0.0, 0.0), material, **kw)
        if "-x" not in skip:
            self.patch((x0, y1, z0), (0.0, -ly, 0.0), (0.0, 0.0, lz), (-1.0, 0.0, 0.0), material, **kw)
        if "+y" not in skip:
            self.patch((x1, y1, z0), (-lx, 0.0, 0.0), (0.0, 0.0, lz), (0.0, 1.0, 0.0), material, **kw)
        if "-y" not in skip:
            self.patch((x0, y0, z0), (lx, 0.0, 0.0), (0.0, 0.0, lz), (0.0, -1.0, 0.0), material, **kw)
        if "+z" not in skip:
            self.patch((x0, y0, z1), (lx, 0.0, 0.0), (0.0, ly, 0.0), (0.0, 0.0, 1.0), material, **kw)
        if "-z" not in skip:
            self.patch((x0, y1, z0), (lx, 0.0, 0.0), (0.0, -ly, 0.0), (0.0, 0.0, -1.0), material, **kw)

    def octagon_pillar(self, cx, cy, r, z0, z1, material, **kw):
        """A regular octagonal prism of inradius r (corners from sqrt(2) only)."""
        t = r * (math.sqrt(2.0) - 1.0)
        corners = [(r, -t), (r, t), (t, r), (-t, r), (-r, t), (-r, -t), (-t, -r), (t, -r)]
        h = z1 - z0
        for k in range(8):
            ax, ay = corners[k]
            bx, by = corners[(k + 1) % 8]
            ex, ey = bx - ax, by - ay
            le = math.sqrt(ex * ex + ey * ey)
            # Outward normal of a counter-clockwise polygon's edge: (ey, -ex).
            self.patch((cx + ax, cy + ay, z0), (ex, ey, 0.0), (0.0, 0.0, h),
                       (ey / le, -ex / le, 0.0), material, **kw)
        # The top as a square plus four trapezoids would be neater; a square
        # cap on the inner square and the rest left open is enough for a scan.
        self.patch((cx - t, cy - t, z1), (2.0 * t, 0.0, 0.0), (0.0, 2.0 * t, 0.0), (0.0, 0.0, 1.0), material, **kw)

    def wall(self, axis, c, a0, a1, t, h, material, openings=(), z0=-0.05, **kw):
        """A wall of thickness t centred on x = c (axis 'x') or y = c (axis
        'y'), from a0 to a1 along the other axis, z from z0 to h (both faces,
        the ends and the top). openings: (b0, b1, top) cut from the floor up
        to top, with a header above (its underside modelled)."""
        def piece(p0, p1, q0, q1, skip):
            if axis == "y":
                self.box(p0, p1, c - t * 0.5, c + t * 0.5, q0, q1, material, skip=skip, **kw)
            else:
                self.box(c - t * 0.5, c + t * 0.5, p0, p1, q0, q1, material,
                         skip=tuple(s.replace("x", "Y").replace("y", "x").replace("Y", "y") for s in skip), **kw)
        cur = a0
        for b0, b1, top in sorted(openings):
            if b0 > cur:
                piece(cur, b0, z0, h, ("-z",))
            piece(b0, b1, top, h, ("-x", "+x"))
            cur = b1
        if a1 > cur:
            piece(cur, a1, z0, h, ("-z",))

    # -- output ---------------------------------------------------------
    def write_ply(self, path, comment=""):
        nv = len(self.vx)
        nf = len(self.faces)
        header = ["ply", "format binary_little_endian 1.0"]
        if comment:
            header.append("comment " + comment)
        header += [
            "element vertex %d" % nv,
            "property float x",
            "property float y",
            "property float z",
            "property uchar red",
            "property uchar green",
            "property uchar blue",
            "element face %d" % nf,
            "property list uchar int vertex_indices",
            "end_header",
        ]
        vs = struct.Struct("<fffBBB")
        fs = struct.Struct("<Biii")
        parts = [("\n".join(header) + "\n").encode("ascii")]
        parts += [vs.pack(p[0], p[1], p[2], c[0], c[1], c[2]) for p, c in zip(self.vx, self.vc)]
        parts += [fs.pack(3, f[0], f[1], f[2]) for f in self.faces]
        with open(path, "wb") as out:
            out.write(b"".join(parts))
        return nv, nf


def subtract_rects(rect, holes):
    """rect minus the holes (all [x0, y0, x1, y1]) as a list of rectangles."""
    x0, y0, x1, y1 = rect
    xs = sorted({x0, x1} | {h[0] for h in holes if x0 < h[0] < x1} | {h[2] for h in holes if x0 < h[2] < x1})
    ys = sorted({y0, y1} | {h[1] for h in holes if y0 < h[1] < y1} | {h[3] for h in holes if y0 < h[3] < y1})
    out = []
    for j in range(len(ys) - 1):
        run = None
        for i in range(len(xs) - 1):
            cx = (xs[i] + xs[i + 1]) * 0.5
            cy = (ys[j] + ys[j + 1]) * 0.5
            inside = any(h[0] <= cx <= h[2] and h[1] <= cy <= h[3] for h in holes)
            if inside:
                if run is not None:
                    out.append(run)
                    run = None
            elif run is None:
                run = [xs[i], ys[j], xs[i + 1], ys[j + 1]]
            else:
                run[2] = xs[i + 1]
        if run is not None:
            out.append(run)
    return out


def seg_dist(px, py, ax, ay, bx, by):
    """Distance from (px, py) to the segment a-b."""
    ex, ey = bx - ax, by - ay
    ll = ex * ex + ey * ey
    t = 0.0 if ll == 0.0 else ((px - ax) * ex + (py - ay) * ey) / ll
    t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
    dx, dy = px - (ax + t * ex), py - (ay + t * ey)
    return math.sqrt(dx * dx + dy * dy)


def polyline_length(pts):
    total = 0.0
    for k in range(len(pts) - 1):
        dx = pts[k + 1][0] - pts[k][0]
        dy = pts[k + 1][1] - pts[k][1]
        total += math.sqrt(dx * dx + dy * dy)
    return total


def main(build, name, description, pathways):
    """A generator's command line: `generate.py OUT.ply` builds the mesh and
    writes it, with its counts and the pathways' lengths on stderr."""
    import sys
    import time
    if len(sys.argv) != 2:
        sys.stderr.write("usage: generate.py OUT.ply\n")
        return 2
    t0 = time.time()
    m = build()
    nv, nf = m.write_ply(sys.argv[1], description)
    sys.stderr.write("%s: %d vertices, %d triangles, %d holes, %.1f s\n"
                     % (name, nv, nf, m.holes, time.time() - t0))
    for k, pts in enumerate(pathways):
        sys.stderr.write("pathway %d: %.1f m\n" % (k + 1, polyline_length(pts)))
    return 0
