# SPDX-License-Identifier: BSD-3-Clause
# The Python examples run and print what they claim.
import json
import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run(script, *args, cwd=None):
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], check=True,
                          capture_output=True, text=True, env=os.environ, cwd=cwd).stdout


def test_plan_sphere(tmp_path):
    out = run("plan_sphere.py", "--seed", "2", "--out", str(tmp_path))
    assert re.search(r"solved +\d+ steps, \d+ regrasps", out)
    assert "valid    True" in out
    plan = json.loads((tmp_path / "plan.json").read_text())
    assert plan["seed"] == 2 and plan["problem"] == "sphere_reorientation"
    assert len(re.findall(r"step +\d+ (transfer|regrasp)", out)) == len(plan["steps"])
    assert (tmp_path / "plan.html").stat().st_size > 100000


def test_quality_batch():
    out = run("quality_batch.py", "--grasps", "500")
    fc = int(re.search(r"500 grasps of 3 contacts, mu 0.5: (\d+) force closure", out).group(1))
    assert 0 < fc < 500
    shares = [float(s) for s in re.findall(r"mu \d\.\d: +([\d.]+) % force closure", out)]
    # More friction never loses force closure: the share grows with mu.
    assert len(shares) == 5 and shares == sorted(shares) and shares[0] < shares[-1]
