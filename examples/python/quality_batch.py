#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Force closure and eps_L1 of random fingertip grasps of a sphere in one call, then the
best grasps and the share of force-closure grasps by friction coefficient (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/quality_batch.py [--grasps N] [--seed S]
"""
import argparse
import sys

import numpy as np

import dexplan


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grasps", type=int, default=2000)
    parser.add_argument("--contacts", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    # Contacts uniform on a 3 cm sphere about the origin; the normals point into it.
    rng = np.random.default_rng(args.seed)
    directions = rng.normal(size=(args.grasps, args.contacts, 3))
    directions /= np.linalg.norm(directions, axis=2, keepdims=True)
    points, normals = 0.03 * directions, -directions

    q = dexplan.quality_batch(points, normals, mu=0.5, edges=8)
    fc = q["force_closure"]
    print(f"{args.grasps} grasps of {args.contacts} contacts, mu 0.5: "
          f"{fc.sum()} force closure ({100 * fc.mean():.1f} %)")
    best = np.argsort(-q["eps_l1"])[:3]
    for rank, b in enumerate(best, 1):
        print(f"  best {rank}: grasp {b}, eps_l1 {q['eps_l1'][b]:.4f}, d* {q['d_star'][b]:.4g}")

    # The force-closure test alone (no hull) is the fast path for a friction sweep.
    for mu in (0.2, 0.4, 0.6, 0.8, 1.0):
        share = dexplan.quality_batch(points, normals, mu=mu, hull=False)["force_closure"].mean()
        print(f"  mu {mu:.1f}: {100 * share:5.1f} % force closure")
    return 0


if __name__ == "__main__":
    sys.exit(main())
