#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Force-closure throughput from numpy: dexplan.quality_batch on B random grasps against a
Python loop over dexplan.quality one grasp at a time and against scipy's linprog (HiGHS) on
the same grasps' wrench matrices. Prints a Markdown table (docs/BENCHMARKS.md, "Python").

    PYTHONPATH=build/python python3 bench/python/quality_throughput.py [--grasps 100000]

Each timing is the median of --repeats runs; the loops time a prefix of the grasps
(--loop-grasps, --scipy-grasps) and report grasps per second, so the rows compare rates.
"""
import argparse
import statistics
import time

import numpy as np

import dexplan


def random_grasps(count, k, seed):
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(count, k, 3))
    d /= np.linalg.norm(d, axis=2, keepdims=True)
    return 0.03 * d, -d


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def scipy_d_star(W, linprog):
    """d* = max d s.t. W lam = 0, sum(lam) = 1, lam_i >= d (DESIGN.md section 3) solved by
    HiGHS; None when the LP has no optimum (the origin is not in W's affine hull)."""
    N = W.shape[1]
    c = np.zeros(N + 1)
    c[-1] = -1.0
    A_eq = np.vstack([np.hstack([W, np.zeros((6, 1))]), np.append(np.ones(N), 0.0)])
    b_eq = np.append(np.zeros(6), 1.0)
    A_ub = np.hstack([-np.eye(N), np.ones((N, 1))])
    lp = linprog(c, A_ub=A_ub, b_ub=np.zeros(N), A_eq=A_eq, b_eq=b_eq,
                 bounds=[(None, None)] * (N + 1), method="highs")
    return -lp.fun if lp.status == 0 else None


def scipy_force_closure(W, linprog):
    """Force closure as dexplan decides it: d* > 1e-9 and rank(W) = 6 (singular values above
    1e-6 x the largest)."""
    d_star = scipy_d_star(W, linprog)
    rank = np.linalg.matrix_rank(W, tol=1e-6 * np.linalg.svd(W, compute_uv=False)[0])
    return d_star is not None and d_star > 1e-9 and rank == 6


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grasps", type=int, default=100000)
    parser.add_argument("--contacts", type=int, default=4)
    parser.add_argument("--edges", type=int, default=8)
    parser.add_argument("--mu", type=float, default=0.5)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--loop-grasps", type=int, default=20000)
    parser.add_argument("--scipy-grasps", type=int, default=1000)
    parser.add_argument("--hull-grasps", type=int, default=10000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    points, normals = random_grasps(args.grasps, args.contacts, args.seed)
    kw = dict(mu=args.mu, edges=args.edges)
    rows = []

    def add(name, grasps, seconds):
        rows.append((name, grasps, seconds, grasps / seconds))

    batch = dexplan.quality_batch(points, normals, hull=False, **kw)
    add("quality_batch(hull=False), 1 thread", args.grasps,
        median_time(lambda: dexplan.quality_batch(points, normals, hull=False, **kw), args.repeats))
    add("quality_batch(hull=False), 2 threads", args.grasps,
        median_time(lambda: dexplan.quality_batch(points, normals, hull=False, threads=2, **kw),
                    args.repeats))
    n = min(args.hull_grasps, args.grasps)
    add("quality_batch (LP + eps_L1 hull), 1 thread", n,
        median_time(lambda: dexplan.quality_batch(points[:n], normals[:n], **kw), args.repeats))

    n = min(args.loop_grasps, args.grasps)
    loop = lambda: [dexplan.quality(points[b], normals[b], hull=False, **kw) for b in range(n)]
    add("Python loop over quality(hull=False)", n, median_time(loop, args.repeats))

    disagree = None
    try:
        from scipy.optimize import linprog
    except ImportError:
        linprog = None
    if linprog is not None:
        n = min(args.scipy_grasps, args.grasps)
        walls = [dexplan.primitive_wrenches(points[b], normals[b], **kw) for b in range(n)]
        verdicts = []
        seconds = median_time(lambda: verdicts.__setitem__(slice(None), [
            scipy_force_closure(W, linprog) for W in walls]), max(1, args.repeats // 2))
        add("Python loop over scipy linprog (HiGHS), W given", n, seconds)
        disagree = int(sum(v != bool(f) for v, f in zip(verdicts, batch["force_closure"][:n])))

    base = rows[0][3]
    print(f"{args.grasps} random grasps, {args.contacts} contacts x {args.edges} edges, "
          f"mu {args.mu}: {int(batch['force_closure'].sum())} force closure "
          f"({100 * batch['force_closure'].mean():.1f} %)")
    print()
    print("| method | grasps timed | median s | grasps / s | µs per grasp | time / batch's (1 thread) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name, grasps, seconds, rate in rows:
        print(f"| {name} | {grasps} | {seconds:.4g} | {rate:,.0f} | {1e6 / rate:.3g} | "
              f"{base / rate:.3g} |")
    if disagree is not None:
        print()
        print(f"scipy and dexplan disagree on {disagree} of {min(args.scipy_grasps, args.grasps)} "
              "force-closure verdicts")


if __name__ == "__main__":
    main()
