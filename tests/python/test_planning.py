# SPDX-License-Identifier: BSD-3-Clause
# Planner, Result, Plan (arrays, JSON), validate_plan and the viewer from Python.
import json
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import dexplan
from conftest import PROBLEMS


def test_plan_from_python_equals_the_cli(sphere, cli, tmp_path):
    out = tmp_path / "cli.json"
    subprocess.run([cli, "plan", str(PROBLEMS / "sphere_reorientation.yaml"), "--seed", "3",
                    "--quiet", "--no-timings", "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL)
    result = dexplan.Planner(sphere, "dmp", seed=3).solve()
    assert result.solved and result.status == "solved" and result.message == ""
    assert result.plan.to_json(timings=False) == out.read_text()


def test_same_seed_same_plan_and_solve_repeats(sphere):
    planner = dexplan.Planner(sphere, seed=5)
    first = planner.solve().plan.to_json(timings=False)
    assert planner.solve().plan.to_json(timings=False) == first
    assert dexplan.plan(sphere, seed=5).plan.to_json(timings=False) == first
    assert dexplan.plan(sphere, seed=6).plan.to_json(timings=False) != first


def test_goal_region_and_any_grasp():
    # The sphere turned by pi about x to within 10 degrees and 5 mm, in any grasp.
    problem = dexplan.load_problem(PROBLEMS / "sphere_reorientation_region.yaml")
    region = problem.goal_region
    result = dexplan.plan(problem, seed=1)
    assert result.solved and dexplan.validate_plan(problem, result.plan).passed
    final, goal = result.plan.object_poses[-1], problem.goal_pose
    assert np.linalg.norm(final[:3, 3] - goal[:3, 3]) <= region["position_tolerance"] + 1e-9
    cos = (np.trace(goal[:3, :3].T @ final[:3, :3]) - 1) / 2
    assert np.arccos(np.clip(cos, -1, 1)) <= region["orientation_tolerance"] + 1e-9
    assert json.loads(result.plan.to_json())["goal"]["region"]


def test_plan_arrays(sphere, sphere_plan):
    plan = sphere_plan
    N = plan.num_waypoints
    assert plan.object_poses.shape == (N, 4, 4)
    assert [j.shape for j in plan.joints] == [(N, 3)] * 4
    starts = plan.step_starts
    assert starts[0] == 0 and starts[-1] == N and len(starts) == plan.num_steps + 1
    assert np.all(np.diff(starts) >= 2)
    types = plan.step_types
    assert types.count("regrasp") == plan.num_regrasps == plan.statistics["regrasps"]
    fingers = plan.regrasp_fingers
    assert all((f >= 0) == (t == "regrasp") for f, t in zip(fingers, types))
    np.testing.assert_allclose(plan.object_poses[0], sphere.start_pose, atol=1e-9)
    np.testing.assert_allclose(plan.object_poses[-1], sphere.goal_pose, atol=1e-9)
    # Consecutive steps meet: a step's last waypoint is the next one's first.
    for i in range(1, plan.num_steps):
        np.testing.assert_allclose(plan.object_poses[starts[i] - 1], plan.object_poses[starts[i]],
                                   atol=1e-9)
    # A regrasp keeps the object still and moves only its finger.
    for i, t in enumerate(types):
        rows = slice(starts[i], starts[i + 1])
        if t != "regrasp":
            continue
        assert (plan.object_poses[rows] == plan.object_poses[starts[i]]).all()
        for f, q in enumerate(plan.joints):
            if f != fingers[i]:
                assert (q[rows] == q[starts[i]]).all()
            else:
                assert not (q[rows] == q[starts[i]]).all()


def test_transfer_fingertips_stay_on_their_contacts(sphere, sphere_plan):
    # Forward kinematics of the plan's joints puts every holding fingertip on X_WO * p_OC
    # at every waypoint of a transfer (the validator's waypoint tolerance is 1e-5 m).
    plan, hand = sphere_plan, sphere.hand
    starts = plan.step_starts
    checked = 0
    for i, t in enumerate(plan.step_types):
        if t != "transfer":
            continue
        step = plan.step(i)
        assert step["type"] == "transfer" and step["finger"] is None
        for name, contact in step["contacts"].items():
            f = hand.finger_names.index(name)
            tips = hand.forward_kinematics(f, plan.joints[f][starts[i]:starts[i + 1]])["fingertip"]
            X = plan.object_poses[starts[i]:starts[i + 1]]
            expected = X[:, :3, :3] @ contact["point"] + X[:, :3, 3]
            np.testing.assert_allclose(tips, expected, atol=1e-5)
            checked += len(tips)
    assert checked > 0


def test_json_round_trip(sphere, sphere_plan, tmp_path):
    text = sphere_plan.to_json()
    again = dexplan.Plan.from_json(text, sphere)
    assert again.to_json() == text
    path = tmp_path / "plan.json"
    sphere_plan.save(path, timings=False)
    loaded = dexplan.load_plan(path, sphere)
    assert loaded.to_json(timings=False) == sphere_plan.to_json(timings=False)
    assert "time_total" not in json.loads(loaded.to_json(timings=False))["statistics"]
    np.testing.assert_array_equal(loaded.object_poses, sphere_plan.object_poses)


def test_result_statistics(sphere):
    result = dexplan.plan(sphere, seed=2)
    stats = result.statistics
    assert stats == result.plan.statistics
    assert stats["nodes"] >= 2 and stats["time_total"] > 0
    assert stats["regrasps"] == result.plan.num_regrasps
    assert "solved" in result.report()
    assert bool(result)


def test_validate_plan_finds_every_failure(sphere, sphere_plan):
    report = dexplan.validate_plan(sphere, sphere_plan)
    assert report.passed and bool(report) and report.failures == []
    assert report.steps == sphere_plan.num_steps and report.samples > report.waypoints
    # The plan with one finger's joints pushed past its upper limit at one waypoint.
    data = json.loads(sphere_plan.to_json())
    upper = sphere.hand.upper_limits("east")
    data["steps"][0]["waypoints"][1]["q"]["east"][1] = float(upper[1]) + 0.3
    bad = dexplan.Plan.from_json(json.dumps(data), sphere)
    report = dexplan.validate_plan(sphere, bad)
    assert not report.passed
    checks = {f.check for f in report.failures}
    assert "joint_limits" in checks
    failure = next(f for f in report.failures if f.check == "joint_limits")
    assert failure.step == 0 and "east" in str(failure)


def test_classic_planner(sphere):
    assert dexplan.planner_names() == ["dmp", "classic"]
    box = dexplan.load_problem(PROBLEMS / "box_reorientation.yaml")
    planner = dexplan.Planner(box, "classic", seed=1)
    assert planner.name == "classic"
    result = planner.solve(time_limit=60)
    assert result.solved
    assert dexplan.validate_plan(box, result.plan).passed
    assert result.plan.planner == "classic"
    assert repr(result).startswith("<dexplan.Result solved")
    assert type(result).__module__ == "dexplan" and dexplan.Result is type(result)


def test_options_as_keywords_and_dict(sphere):
    defaults = dexplan.default_options()
    assert "validity" in defaults and "alpha_start" in defaults
    planner = dexplan.Planner(sphere, seed=1, options={"validity": {"contact": {"mu": 0.6}}},
                              max_nodes=5000)
    assert planner.options["validity"]["contact"]["mu"] == 0.6
    assert planner.options["max_nodes"] == 5000
    assert dexplan.default_options(max_nodes=5000)["max_nodes"] == 5000
    # Floats stay floats, ints ints, whatever their value; numpy scalars and 0-d arrays
    # are their values.
    assert isinstance(defaults["regrasp_weight"], float) and defaults["regrasp_weight"] == 1.0
    assert isinstance(defaults["max_nodes"], int) and not isinstance(defaults["max_nodes"], bool)
    assert dexplan.default_options(max_nodes=np.int64(7))["max_nodes"] == 7
    assert dexplan.default_options(alpha_start=np.array(0.25))["alpha_start"] == 0.25
    assert dexplan.default_options(regrasp_weight=2)["regrasp_weight"] == 2.0
    with pytest.raises(dexplan.InputError, match="max_nodes"):
        dexplan.default_options(max_nodes=np.array(2.9))
    with pytest.raises(dexplan.InputError, match="unknown key 'no_such_option'") as e:
        dexplan.Planner(sphere, no_such_option=1)
    assert e.value.key == "no_such_option"
    assert e.value.file is None and e.value.line is None  # keywords are not a file
    with pytest.raises(dexplan.InputError) as e:
        dexplan.Planner(sphere, validity={"contact": {"mu": -1.0}})
    assert e.value.key == "validity.contact.mu"
    with pytest.raises(dexplan.InputError, match="both"):
        dexplan.Planner(sphere, options={"max_nodes": 10}, max_nodes=20)
    with pytest.raises(TypeError):
        dexplan.Planner(sphere, max_nodes={1, 2})
    with pytest.raises(TypeError):
        dexplan.Planner(sphere, options=[1, 2])
    with pytest.raises(dexplan.InputError):
        dexplan.Planner(sphere, max_nodes="many")
    with pytest.raises(dexplan.InputError, match="planner"):
        dexplan.Planner(sphere, "rrt")


def test_options_change_the_plan(sphere):
    base = dexplan.plan(sphere, seed=1).plan.to_json(timings=False)
    # The seed's sampler draws other contacts, so the roadmap and the plan differ.
    other = dexplan.plan(sphere, seed=1, options={"contact_sampling": "facing_bases"})
    assert other.solved and other.plan.to_json(timings=False) != base


def test_bad_termination(sphere):
    planner = dexplan.Planner(sphere)
    with pytest.raises(dexplan.InputError, match="time_limit"):
        planner.solve(time_limit=0)
    with pytest.raises(dexplan.InputError, match="optimise_time"):
        planner.solve(optimise_time=-1)
    with pytest.raises(dexplan.InputError, match="optimise_rounds"):
        planner.solve(optimise_rounds=-1)
    with pytest.raises(TypeError):
        planner.solve(60)  # keyword-only
    with pytest.raises(TypeError):
        planner.solve(progress=3)


def test_anytime_improvement_is_reproducible_with_rounds(sphere):
    a = dexplan.plan(sphere, seed=4, optimise_time=600, optimise_rounds=3)
    b = dexplan.plan(sphere, seed=4, optimise_time=600, optimise_rounds=3)
    assert a.statistics["optimise_rounds"] == 3
    assert a.statistics["final_cost"] <= a.statistics["first_cost"]
    assert a.plan.to_json(timings=False) == b.plan.to_json(timings=False)


def test_progress_callback_and_its_exception(sphere):
    seen = []
    result = dexplan.Planner(sphere, seed=1).solve(progress=seen.append, progress_interval=1e-3)
    assert result.solved
    assert seen and set(seen[0]) == {"elapsed", "nodes", "edges", "components"}
    assert all(a["elapsed"] <= b["elapsed"] for a, b in zip(seen, seen[1:]))

    def fail(progress):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        dexplan.Planner(sphere, seed=1).solve(progress=fail, progress_interval=1e-3)
    with pytest.raises(dexplan.InputError, match="progress_interval"):
        dexplan.Planner(sphere, seed=1).solve(progress_interval=0)


def test_solve_releases_the_gil(sphere):
    pencil = dexplan.load_problem(PROBLEMS / "pencil_inverting.yaml")
    planner = dexplan.Planner(pencil, seed=2)
    done = threading.Event()
    # The anytime improvement keeps the solve going to its limit (about 1.45 s), however
    # soon the first plan comes: a solve of a few tenths of a second on a loaded machine
    # left too few ticks.
    worker = threading.Thread(
        target=lambda: (planner.solve(time_limit=1.5, optimise_time=1.5), done.set()))
    worker.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    # With the GIL held through the solve, this thread could not run until it returned.
    assert ticks > 100


def test_ctrl_c_interrupts_solve(tmp_path):
    script = tmp_path / "long_solve.py"
    script.write_text(textwrap.dedent(f"""
        import sys, time
        import dexplan
        problem = dexplan.load_problem({str(PROBLEMS / "pencil_inverting.yaml")!r})
        print("solving", flush=True)
        start = time.monotonic()
        try:
            dexplan.plan(problem, seed=1, time_limit=300, optimise_time=300)
        except KeyboardInterrupt:
            print(f"interrupted after {{time.monotonic() - start:.2f}} s", flush=True)
            sys.exit(7)
        sys.exit(0)
    """))
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "solving"
    time.sleep(1.0)
    sent = time.monotonic()
    proc.send_signal(2)  # SIGINT
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 7, out
    assert "interrupted after" in out
    assert time.monotonic() - sent < 10


def test_plan_to_html(sphere, sphere_plan, tmp_path):
    path = tmp_path / "plan.html"
    html = dexplan.plan_to_html(sphere, sphere_plan, path, max_frames=50)
    assert html.lstrip().lower().startswith("<!doctype html")
    assert path.read_text() == html
    with pytest.raises(dexplan.InputError):
        dexplan.plan_to_html(sphere, sphere_plan, max_frames=1)


def test_queries_from_threads_take_turns(sphere):
    # Ipopt 3.11 with MUMPS cannot run two queries at once: the module serialises them, so
    # queries from several threads (one planner each, or one shared) all finish and give the
    # plans they give alone.
    alone = {seed: dexplan.plan(sphere, seed=seed).plan.to_json(timings=False)
             for seed in (1, 2, 3)}
    shared = dexplan.Planner(sphere, seed=1)
    results = {}

    def solve(key, planner):
        results[key] = planner.solve().plan.to_json(timings=False)

    threads = [threading.Thread(target=solve, args=(seed, dexplan.Planner(sphere, seed=seed)))
               for seed in (1, 2, 3)]
    threads += [threading.Thread(target=solve, args=(f"shared{i}", shared)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert {seed: results[seed] for seed in (1, 2, 3)} == alone
    assert results["shared0"] == results["shared1"] == alone[1]


def test_python_inside_a_query_cannot_deadlock_it(sphere):
    # The progress callback runs while the query holds the solver lock: freeing a planner
    # there defers its destruction, and making or solving one raises instead of waiting.
    spare = [dexplan.Planner(sphere, seed=2)]
    result = dexplan.Planner(sphere, seed=1).solve(progress=lambda _: spare.clear(),
                                                   progress_interval=1e-3)
    assert result.solved and spare == []

    def make(_):
        dexplan.Planner(sphere, seed=3)

    with pytest.raises(RuntimeError, match="while this thread's query runs"):
        dexplan.Planner(sphere, seed=1).solve(progress=make, progress_interval=1e-3)
    assert dexplan.Planner(sphere, seed=1).solve().solved  # the lock was let go


def test_none_is_not_a_problem(sphere, sphere_plan):
    for call in (lambda: dexplan.Planner(None), lambda: dexplan.plan(None),
                 lambda: dexplan.validate_plan(None, sphere_plan),
                 lambda: dexplan.validate_plan(sphere, None),
                 lambda: dexplan.Plan.from_json("{}", None),
                 lambda: dexplan.load_plan("plan.json", None),
                 lambda: dexplan.plan_to_html(None, sphere_plan)):
        with pytest.raises(TypeError):
            call()
