# SPDX-License-Identifier: BSD-3-Clause
# Grasp quality from numpy: one grasp, batches, and the wrench matrix, checked against
# `dexplan quality` and against scipy's LP solver.
import csv
import importlib.util
import json
import subprocess

import numpy as np
import pytest

import dexplan
from conftest import SOURCE_DIR


def random_sphere_grasps(count, k, seed, radius=0.03):
    """`count` grasps of k contacts on a sphere about the origin, inward normals."""
    rng = np.random.default_rng(seed)
    directions = rng.normal(size=(count, k, 3))
    directions /= np.linalg.norm(directions, axis=2, keepdims=True)
    return radius * directions, -directions


def three_finger_grasp():
    angles = np.radians([90, 210, 330])
    points = 0.03 * np.stack([np.cos(angles), np.sin(angles), np.zeros(3)], axis=1)
    return points, -points / 0.03


def test_one_grasp_equals_the_cli(cli, tmp_path):
    points, normals = three_finger_grasp()
    path = tmp_path / "grasp.json"
    path.write_text(json.dumps({"points": points.tolist(), "normals": normals.tolist(), "mu": 0.5,
                                "edges": 6}))
    out = subprocess.run([cli, "quality", "--contacts", str(path), "--json"], check=True,
                         capture_output=True, text=True).stdout
    expected = json.loads(out)
    q = dexplan.quality(points, normals, mu=0.5, edges=6, eps_linf=True)
    assert q["force_closure"] is True and q["status"] == "ok"
    for key in ("force_closure", "rank"):
        assert q[key] == expected[key]
    for key in ("d_star", "eps_l1", "eps_linf", "volume", "rho"):
        assert q[key] == pytest.approx(expected[key], rel=1e-12, abs=1e-15)


def test_batch_equals_the_cli_csv(cli, tmp_path):
    points, normals = random_sphere_grasps(120, 4, seed=1)
    k = points.shape[1]
    header = ["id", "model", "mu", "edges", "gamma", "rho", "cx", "cy", "cz"]
    for i in range(1, k + 1):
        header += [f"p{i}x", f"p{i}y", f"p{i}z", f"n{i}x", f"n{i}y", f"n{i}z"]
    rows = [",".join(header)]
    for b in range(len(points)):
        fields = [f"g{b}", "pcwf", "0.4", "8", "", "", "0", "0", "0"]
        for i in range(k):
            fields += [repr(float(x)) for x in points[b, i]] + [repr(float(x)) for x in normals[b, i]]
        rows.append(",".join(fields))
    grasps = tmp_path / "grasps.csv"
    grasps.write_text("\n".join(rows) + "\n")
    out = tmp_path / "quality.csv"
    subprocess.run([cli, "quality", "--csv", str(grasps), "--out", str(out), "--no-eps-linf"],
                   check=True, capture_output=True)
    expected = list(csv.DictReader(out.open()))
    q = dexplan.quality_batch(points, normals, mu=0.4, edges=8)
    assert len(expected) == len(points)
    fc = q["force_closure"]
    assert 0 < fc.sum() < len(points)  # both verdicts occur
    for b, row in enumerate(expected):
        assert row["status"] == q["status"][b] == "ok"
        assert int(row["force_closure"]) == fc[b]
        assert int(row["rank"]) == q["rank"][b]
        for key in ("d_star", "eps_l1", "volume", "rho"):
            # The CSV writes 9 significant digits.
            assert float(row[key]) == pytest.approx(q[key][b], rel=1e-8, abs=1e-12)
    assert np.all(np.isnan(q["eps_linf"]))


def test_lp_only_and_threads_give_the_same_verdicts():
    points, normals = random_sphere_grasps(300, 4, seed=2)
    full = dexplan.quality_batch(points, normals, mu=0.5)
    fast = dexplan.quality_batch(points, normals, mu=0.5, hull=False)
    np.testing.assert_array_equal(full["force_closure"], fast["force_closure"])
    np.testing.assert_array_equal(full["rank"], fast["rank"])
    np.testing.assert_array_equal(full["d_star"], fast["d_star"])
    assert np.all(np.isnan(fast["eps_l1"])) and np.all(np.isnan(fast["volume"]))
    for measures in ({}, {"hull": False}):
        one = dexplan.quality_batch(points, normals, mu=0.5, **measures)
        two = dexplan.quality_batch(points, normals, mu=0.5, threads=2, **measures)
        for key in ("force_closure", "rank", "d_star", "eps_l1", "volume", "rho"):
            np.testing.assert_array_equal(one[key], two[key])
    single = [dexplan.quality(points[b], normals[b], mu=0.5, hull=False) for b in range(20)]
    assert [s["d_star"] for s in single] == list(fast["d_star"][:20])


def load_benchmark():
    # The benchmark's scipy formulation of the force-closure LP, shared with this test.
    spec = importlib.util.spec_from_file_location(
        "quality_throughput", SOURCE_DIR / "bench" / "python" / "quality_throughput.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_d_star_against_scipy_linprog():
    # The same LP solved by HiGHS (scipy) on the module's wrench matrix: an LP solver
    # independent of dexplan's dense simplex.
    linprog = pytest.importorskip("scipy.optimize").linprog
    bench = load_benchmark()
    points, normals = random_sphere_grasps(40, 4, seed=3)
    q = dexplan.quality_batch(points, normals, mu=0.5, edges=6, hull=False)
    assert 0 < q["force_closure"].sum() < 40
    for b in range(len(points)):
        W = dexplan.primitive_wrenches(points[b], normals[b], mu=0.5, edges=6)
        assert W.shape == (6, 24)
        assert q["force_closure"][b] == bench.scipy_force_closure(W, linprog)
        if q["force_closure"][b]:
            assert q["d_star"][b] == pytest.approx(bench.scipy_d_star(W, linprog), abs=1e-9)


def test_contact_models():
    points, normals = three_finger_grasp()
    assert dexplan.quality(points, normals, model="frictionless")["force_closure"] is False
    soft = dexplan.quality(points, normals, model="sfc", gamma=0.005)
    assert soft["force_closure"] is True
    W = dexplan.primitive_wrenches(points, normals, model="sfc", gamma=0.005, edges=4)
    assert W.shape == (6, 3 * 8)
    q = dexplan.quality(points, normals, rho=0.1, center=[0.0, 0.0, 0.0])
    assert q["rho"] == 0.1


def test_bad_grasps_raise_before_any_work():
    points, normals = random_sphere_grasps(10, 3, seed=4)
    normals[6, 1] *= 2.0
    with pytest.raises(dexplan.InputError, match=r"grasp 6: normals\[1\]: expected a unit vector") as e:
        dexplan.quality_batch(points, normals)
    assert e.value.key == "normals[1]" and e.value.file is None
    points[2, 0, 0] = np.nan
    with pytest.raises(dexplan.InputError, match="grasp 2: contact 0: expected finite"):
        dexplan.quality_batch(points, normals)
    good_p, good_n = three_finger_grasp()
    with pytest.raises(ValueError, match=r"expected shape \(B, k, 3\)"):
        dexplan.quality_batch(good_p, good_n)
    with pytest.raises(ValueError, match=r"normals: expected shape \(3, 3\)"):
        dexplan.quality(good_p, good_n[:2])
    with pytest.raises(TypeError):
        dexplan.quality("points", good_n)
    with pytest.raises(dexplan.InputError, match="model"):
        dexplan.quality(good_p, good_n, model="soft")
    with pytest.raises(dexplan.InputError, match="gamma: only used with model 'sfc'"):
        dexplan.quality(good_p, good_n, gamma=0.01)
    with pytest.raises(dexplan.InputError, match="mu"):
        dexplan.quality(good_p, good_n, mu=-1)
    with pytest.raises(dexplan.InputError, match="edges"):
        dexplan.quality(good_p, good_n, edges=2)
    with pytest.raises(dexplan.InputError, match="rho"):
        dexplan.quality(good_p, good_n, rho=0)
    with pytest.raises(dexplan.InputError, match="threads"):
        dexplan.quality_batch(good_p[None], good_n[None], threads=0)
    with pytest.raises(dexplan.InputError, match="every contact is at the center"):
        dexplan.quality(np.zeros((3, 3)), good_n)
