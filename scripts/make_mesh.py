#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes a closed test mesh as an OFF file (metres, wound outwards, see docs/object-format.md).

  scripts/make_mesh.py l-block OUT.off [--length 0.06] [--width 0.04] [--height 0.03]
                                       [--notch-length 0.04] [--notch-depth 0.02]
                                       [--subdivide 4]
  scripts/make_mesh.py torus OUT.off [--major 0.03] [--minor 0.012]
                                     [--segments-major 64] [--segments-minor 32]
  scripts/make_mesh.py sphere OUT.off [--radius 0.035] [--frequency 8]

l-block: the outline (0,0) (L,0) (L,W-D) (L-N,W-D) (L-N,W) (0,W) extruded by H, i.e. an
  L x W x H block with an N x D notch taken out of one corner, centred at its bounding-box
  centre. It has 20 triangles (4 per cap, 2 per side face); every --subdivide level splits
  each triangle into four at its edge midpoints (the shape does not change): 4 levels give
  5,120 triangles. The default 4 x 2 cm notch leaves two arms 2 cm wide, and the block is not
  star-shaped about its centroid (a 3 x 2 cm notch still is).
torus: a ring about the z axis through the origin, tube radius --minor about a circle of
  radius --major, 2 x segments-major x segments-minor triangles (64 x 32: 4,096).
sphere: a geodesic sphere, the icosahedron's faces each cut into frequency^2 triangles on a
  barycentric grid and the vertices pushed onto the sphere: 20 frequency^2 triangles
  (7: 980, 16: 5,120, 50: 50,000), for meshes of any size between the icosphere levels.
"""
import argparse
import math
import sys


def l_block(length, width, height, notch_length, notch_depth):
    outline = [(0, 0), (length, 0), (length, width - notch_depth),
               (length - notch_length, width - notch_depth), (length - notch_length, width),
               (0, width)]
    n = len(outline)
    vertices = [(x, y, 0.0) for x, y in outline] + [(x, y, height) for x, y in outline]
    triangles = []
    # Caps: a fan from the reflex corner (index 3), which sees every other corner.
    fan = [3, 4, 5, 0, 1, 2]
    for k in range(1, n - 1):
        a, b = fan[k], fan[k + 1]
        triangles.append((3, b, a))          # bottom, facing -z
        triangles.append((n + 3, n + a, n + b))  # top, facing +z
    # Sides: the outline is counter-clockwise seen from +z, so (i, j, j+n) faces outwards.
    for i in range(n):
        j = (i + 1) % n
        triangles.append((i, j, j + n))
        triangles.append((i, j + n, i + n))
    return vertices, triangles


def subdivide(vertices, triangles):
    vertices = list(vertices)
    midpoint = {}

    def mid(a, b):
        key = (min(a, b), max(a, b))
        if key not in midpoint:
            pa, pb = vertices[a], vertices[b]
            vertices.append(tuple(0.5 * (u + v) for u, v in zip(pa, pb)))
            midpoint[key] = len(vertices) - 1
        return midpoint[key]

    out = []
    for a, b, c in triangles:
        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return vertices, out


def centred(vertices):
    lo = [min(v[k] for v in vertices) for k in range(3)]
    hi = [max(v[k] for v in vertices) for k in range(3)]
    centre = [0.5 * (a + b) for a, b in zip(lo, hi)]
    return [tuple(x - c for x, c in zip(v, centre)) for v in vertices]


def torus(major, minor, n_major, n_minor):
    vertices = []
    for i in range(n_major):
        u = 2 * math.pi * i / n_major
        for j in range(n_minor):
            v = 2 * math.pi * j / n_minor
            r = major + minor * math.cos(v)
            vertices.append((r * math.cos(u), r * math.sin(u), minor * math.sin(v)))

    def idx(i, j):
        return (i % n_major) * n_minor + (j % n_minor)

    triangles = []
    # u turns counter-clockwise about +z and v about the tube's circle, outwards at v = 0:
    # (u, v) -> (u+1, v) -> (u+1, v+1) then winds with the outward normal d/du x d/dv.
    for i in range(n_major):
        for j in range(n_minor):
            triangles.append((idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)))
            triangles.append((idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)))
    return vertices, triangles


def icosahedron():
    t = (1 + math.sqrt(5)) / 2
    vertices = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    return vertices, faces


def geodesic_sphere(radius, frequency):
    corners, faces = icosahedron()
    vertices = []
    index = {}  # grid points shared by neighbouring faces, keyed by their exact position

    def vertex(a, b, c, i, j):
        # The grid point (i, j) of face (a, b, c): a + (i (b - a) + j (c - a)) / frequency,
        # in integers times the corners, so a point on a shared edge has one key.
        n = frequency
        w = {a: n - i - j, b: i, c: j}
        key = tuple(sorted((k, m) for k, m in w.items() if m))
        if key not in index:
            p = [sum(m * corners[k][d] for k, m in key) / n for d in range(3)]
            s = radius / math.sqrt(sum(x * x for x in p))
            vertices.append(tuple(x * s for x in p))
            index[key] = len(vertices) - 1
        return index[key]

    triangles = []
    n = frequency
    for a, b, c in faces:
        for i in range(n):
            for j in range(n - i):
                triangles.append((vertex(a, b, c, i, j), vertex(a, b, c, i + 1, j),
                                  vertex(a, b, c, i, j + 1)))
                if i + j < n - 1:
                    triangles.append((vertex(a, b, c, i + 1, j), vertex(a, b, c, i + 1, j + 1),
                                      vertex(a, b, c, i, j + 1)))
    return vertices, triangles


def write_off(path, vertices, triangles):
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(vertices), len(triangles)))
        for v in vertices:
            f.write("%.17g %.17g %.17g\n" % tuple(v))
        for t in triangles:
            f.write("3 %d %d %d\n" % t)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="kind", required=True)
    p = sub.add_parser("l-block")
    p.add_argument("out")
    p.add_argument("--length", type=float, default=0.06)
    p.add_argument("--width", type=float, default=0.04)
    p.add_argument("--height", type=float, default=0.03)
    p.add_argument("--notch-length", type=float, default=0.04)
    p.add_argument("--notch-depth", type=float, default=0.02)
    p.add_argument("--subdivide", type=int, default=4)
    p = sub.add_parser("torus")
    p.add_argument("out")
    p.add_argument("--major", type=float, default=0.03)
    p.add_argument("--minor", type=float, default=0.012)
    p.add_argument("--segments-major", type=int, default=64)
    p.add_argument("--segments-minor", type=int, default=32)
    p = sub.add_parser("sphere")
    p.add_argument("out")
    p.add_argument("--radius", type=float, default=0.035)
    p.add_argument("--frequency", type=int, default=8)
    args = parser.parse_args()

    if args.kind == "l-block":
        if min(args.length, args.width, args.height, args.notch_length, args.notch_depth) <= 0 \
                or args.notch_length >= args.length or args.notch_depth >= args.width \
                or args.subdivide < 0:
            sys.exit("make_mesh.py l-block: sizes must be positive, the notch smaller than the "
                     "block, --subdivide >= 0")
        vertices, triangles = l_block(args.length, args.width, args.height, args.notch_length,
                                      args.notch_depth)
        for _ in range(args.subdivide):
            vertices, triangles = subdivide(vertices, triangles)
        vertices = centred(vertices)
    elif args.kind == "torus":
        if not (0 < args.minor < args.major) or min(args.segments_major,
                                                    args.segments_minor) < 3:
            sys.exit("make_mesh.py torus: need 0 < --minor < --major and at least 3 segments "
                     "each way")
        vertices, triangles = torus(args.major, args.minor, args.segments_major,
                                    args.segments_minor)
    else:
        if not args.radius > 0 or args.frequency < 1:
            sys.exit("make_mesh.py sphere: need --radius > 0 and --frequency >= 1")
        vertices, triangles = geodesic_sphere(args.radius, args.frequency)
    write_off(args.out, vertices, triangles)
    print("%s: %d vertices, %d triangles" % (args.out, len(vertices), len(triangles)))


if __name__ == "__main__":
    main()
