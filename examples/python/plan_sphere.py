#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Plans the seed paper's sphere reorientation from Python, validates the plan, prints its
steps and writes the plan file and the viewer page (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/plan_sphere.py [PROBLEM] [--seed N] [--out DIR]
"""
import argparse
import pathlib
import sys

import numpy as np

import dexplan

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problem", nargs="?",
                        default=ROOT / "configs" / "problems" / "sphere_reorientation.yaml")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."),
                        help="folder for plan.json and plan.html")
    args = parser.parse_args()

    problem = dexplan.load_problem(args.problem)
    print(f"problem  {problem.name}: hand {problem.hand.name} "
          f"({', '.join(problem.hand.finger_names)}), object {problem.object.name}")
    result = dexplan.Planner(problem, "dmp", seed=args.seed).solve(time_limit=60)
    if not result.solved:
        print(f"no plan: {result.status} {result.message}", file=sys.stderr)
        return 1
    plan = result.plan
    stats = result.statistics
    print(f"solved   {plan.num_steps} steps, {plan.num_regrasps} regrasps in "
          f"{stats['time_total']:.2f} s ({stats['nodes']} nodes)")

    report = dexplan.validate_plan(problem, plan)
    print(f"valid    {report.passed} ({report.samples} configurations checked)")
    for failure in report.failures:
        print(f"  {failure}")

    # The arrays: every waypoint's object pose and joints, cut into steps by step_starts.
    poses, starts = plan.object_poses, plan.step_starts
    for i, kind in enumerate(plan.step_types):
        first, last = poses[starts[i]], poses[starts[i + 1] - 1]
        turn = np.degrees(np.arccos(np.clip((np.trace(first[:3, :3].T @ last[:3, :3]) - 1) / 2,
                                            -1, 1)))
        finger = plan.step(i)["finger"]
        what = f"finger {finger}" if kind == "regrasp" else f"object turns {turn:5.1f} deg"
        print(f"  step {i:2d} {kind:8s} {starts[i + 1] - starts[i]:3d} waypoints, {what}")

    args.out.mkdir(parents=True, exist_ok=True)
    plan.save(args.out / "plan.json")
    dexplan.plan_to_html(problem, plan, args.out / "plan.html")
    print(f"written  {args.out / 'plan.json'}, {args.out / 'plan.html'}")
    return 0 if report.passed else 1


if __name__ == "__main__":
    sys.exit(main())
