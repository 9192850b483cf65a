#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Says whether two --no-timings plans of the same query differ only where commit 2ff9cf4
changed them on purpose: in the last waypoint of regrasp steps, where the holding fingers'
joints (by < 1e-7 rad) and the object pose (by < 1e-9) may differ, the new plan's being
equal to the step's first waypoint. Every other byte must be the same.

    scripts/explain_plan_diff.py NEW.json OLD.json

Prints "explained NEW K steps" (exit 0) or "UNEXPLAINED NEW: where" (exit 1).
docs/BENCHMARKS.md, "The refactor of issue N keeps every plan"."""
import json
import sys


def flat(t):
    if isinstance(t, (int, float)):
        return [t]
    return sum((flat(e) for e in (t.values() if isinstance(t, dict) else t)), [])


def main(new_file, old_file):
    new, old = json.load(open(new_file)), json.load(open(old_file))

    def fail(where):
        print("UNEXPLAINED", new_file + ":", where)
        sys.exit(1)

    if set(new) != set(old):
        fail("top-level keys")
    for key in new:
        if key != "steps" and new[key] != old[key]:
            fail("field " + key)
    if len(new["steps"]) != len(old["steps"]):
        fail("step count")
    changed = 0
    for k, (x, y) in enumerate(zip(new["steps"], old["steps"])):
        if x == y:
            continue
        if x["type"] != "regrasp":
            fail(f"step {k} is a {x['type']}")
        for key in x:
            if key != "waypoints" and x[key] != y[key]:
                fail(f"step {k} {key}")
        wx, wy = x["waypoints"], y["waypoints"]
        if len(wx) != len(wy) or wx[:-1] != wy[:-1]:
            fail(f"step {k}: waypoints before the last")
        u, v = wx[-1], wy[-1]
        for key in u:
            if key not in ("q", "X_WO") and u[key] != v[key]:
                fail(f"step {k}: last waypoint {key}")
        if u["X_WO"] != wx[0]["X_WO"]:
            fail(f"step {k}: the object moves during the new regrasp")
        if max(abs(a - b) for a, b in zip(flat(u["X_WO"]), flat(v["X_WO"]))) >= 1e-9:
            fail(f"step {k}: object pose by >= 1e-9")
        for finger in u["q"]:
            if finger == x["finger"]:
                if u["q"][finger] != v["q"][finger]:
                    fail(f"step {k}: the regrasping finger {finger}")
                continue
            if u["q"][finger] != wx[0]["q"][finger]:
                fail(f"step {k}: {finger} moves during the new regrasp")
            if max(abs(a - b) for a, b in zip(u["q"][finger], v["q"][finger])) >= 1e-7:
                fail(f"step {k}: {finger} by >= 1e-7 rad")
        changed += 1
    print("explained", new_file, changed, "steps")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
