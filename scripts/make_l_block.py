#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes an L-shaped block as an OFF mesh: the outline (0,0) (L,0) (L,W-D) (L-N,W-D)
(L-N,W) (0,W) extruded by H, i.e. an L x W x H block with an N x D notch taken out of one
corner, closed and wound outwards, centred at its bounding-box centre, in metres.

The block has 20 triangles (4 per cap, 2 per side face); every --subdivide level splits
each triangle into four at its edge midpoints (the shape does not change): 4 levels give
5,120 triangles.

  scripts/make_l_block.py OUT.off [--length 0.06] [--width 0.04] [--height 0.03]
                                  [--notch-length 0.03] [--notch-depth 0.02]
                                  [--subdivide 4]
"""
import argparse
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("--length", type=float, default=0.06)
    parser.add_argument("--width", type=float, default=0.04)
    parser.add_argument("--height", type=float, default=0.03)
    parser.add_argument("--notch-length", type=float, default=0.03)
    parser.add_argument("--notch-depth", type=float, default=0.02)
    parser.add_argument("--subdivide", type=int, default=4)
    args = parser.parse_args()
    if min(args.length, args.width, args.height, args.notch_length, args.notch_depth) <= 0 or \
            args.notch_length >= args.length or args.notch_depth >= args.width or \
            args.subdivide < 0:
        sys.exit("make_l_block.py: sizes must be positive, the notch smaller than the block, "
                 "--subdivide >= 0")
    vertices, triangles = l_block(args.length, args.width, args.height, args.notch_length,
                                  args.notch_depth)
    for _ in range(args.subdivide):
        vertices, triangles = subdivide(vertices, triangles)
    lo = [min(v[k] for v in vertices) for k in range(3)]
    hi = [max(v[k] for v in vertices) for k in range(3)]
    centre = [0.5 * (a + b) for a, b in zip(lo, hi)]
    with open(args.out, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(vertices), len(triangles)))
        for v in vertices:
            f.write("%.17g %.17g %.17g\n" % tuple(x - c for x, c in zip(v, centre)))
        for t in triangles:
            f.write("3 %d %d %d\n" % t)


if __name__ == "__main__":
    main()
