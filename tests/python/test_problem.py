# SPDX-License-Identifier: BSD-3-Clause
# load_problem, the problem's parts, and the hand's forward kinematics.
import math

import numpy as np
import pytest

import dexplan
from conftest import PROBLEMS, SOURCE_DIR


def test_sphere_problem_parts(sphere):
    assert sphere.name == "sphere_reorientation"
    assert isinstance(sphere.source, str) and sphere.source.endswith("sphere_reorientation.yaml")
    assert sphere.hand.num_fingers == 4
    assert sphere.hand.finger_names == ["east", "north", "west", "south"]
    assert sorted(sphere.start_grasp) == sorted(sphere.hand.finger_names)
    assert sphere.goal_grasp is not None and sorted(sphere.goal_grasp) == sorted(sphere.start_grasp)
    assert sphere.goal_region is None
    assert sphere.object.num_triangles == 1280
    assert sphere.object.vertices.shape[1] == 3
    assert sphere.object.triangles.shape == (1280, 3)
    # Every vertex of the radius-35 mm icosphere lies on the sphere.
    centre = sphere.object.vertices.mean(axis=0)
    np.testing.assert_allclose(np.linalg.norm(sphere.object.vertices - centre, axis=1), 0.035,
                               rtol=1e-9)
    for pose in (sphere.start_pose, sphere.goal_pose):
        assert pose.shape == (4, 4)
        np.testing.assert_allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-12)
        np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])
    # The start contacts are on the surface, their normals unit and outward.
    for contact in sphere.start_grasp.values():
        point = contact["point"]
        assert abs(np.linalg.norm(point - centre) - 0.035) < 1e-3
        assert abs(np.linalg.norm(contact["normal"]) - 1) < 1e-12
        assert np.dot(contact["normal"], point - centre) > 0


def test_goal_forms():
    any_grasp = dexplan.load_problem(PROBLEMS / "sphere_reorientation_any_grasp.yaml")
    assert any_grasp.goal_grasp is None
    region = dexplan.load_problem(PROBLEMS / "sphere_reorientation_region.yaml").goal_region
    assert region is not None
    assert region["orientation_tolerance"] == pytest.approx(math.radians(10))
    assert region["position_tolerance"] == pytest.approx(0.005)
    can = dexplan.load_problem(PROBLEMS / "can_upright.yaml").goal_region
    assert can["free_axis"] is not None
    assert np.linalg.norm(can["free_axis"]) == pytest.approx(1.0)


def test_forward_kinematics_matches_the_published_geometry():
    # The test problem's start joints put every fingertip on the analytic sphere, 20 degrees
    # below its equator (its header derives them by planar two-link IK).
    problem = dexplan.load_problem(
        SOURCE_DIR / "tests" / "data" / "problems" / "sphere_joint_start_world_goal.yaml")
    q = problem.start_q
    assert sorted(q) == sorted(problem.hand.finger_names)
    east = problem.hand.forward_kinematics("east", q["east"])
    np.testing.assert_allclose(east["fingertip"], [0.035 * math.cos(math.radians(20)), 0,
                                                   0.085 - 0.035 * math.sin(math.radians(20))],
                               atol=1e-6)
    centre = np.array([0, 0, 0.085])
    for name in problem.hand.finger_names:
        tip = problem.hand.forward_kinematics(name, q[name])["fingertip"]
        assert np.linalg.norm(tip - centre) == pytest.approx(0.035, abs=1e-6)


def test_forward_kinematics_batch_equals_single(sphere):
    hand = sphere.hand
    rng = np.random.default_rng(4)
    for finger in range(hand.num_fingers):
        lo, hi = hand.lower_limits(finger), hand.upper_limits(finger)
        assert len(hand.joint_names(finger)) == hand.num_joints(finger) == len(lo)
        qs = rng.uniform(lo, hi, size=(20, len(lo)))
        batch = hand.forward_kinematics(finger, qs)
        assert batch["links"].shape == (20, len(lo), 4, 4)
        assert batch["fingertip"].shape == (20, 3)
        for b in range(20):
            one = hand.forward_kinematics(finger, qs[b])
            np.testing.assert_array_equal(one["links"], batch["links"][b])
            np.testing.assert_array_equal(one["fingertip"], batch["fingertip"][b])
            for X in one["links"]:
                np.testing.assert_allclose(X[:3, :3] @ X[:3, :3].T, np.eye(3), atol=1e-12)


def test_forward_kinematics_jacobian_against_finite_differences(sphere):
    # The fingertip moves with the joints as a smooth map: a central difference predicts a
    # small step's motion to second order.
    hand = sphere.hand
    q = (hand.lower_limits(0) + hand.upper_limits(0)) / 2
    h = 1e-6
    J = np.column_stack([
        (hand.forward_kinematics(0, q + h * e)["fingertip"] -
         hand.forward_kinematics(0, q - h * e)["fingertip"]) / (2 * h)
        for e in np.eye(len(q))
    ])
    dq = np.array([1e-4, -2e-4, 1.5e-4])
    moved = hand.forward_kinematics(0, q + dq)["fingertip"] - hand.forward_kinematics(0, q)["fingertip"]
    np.testing.assert_allclose(moved, J @ dq, rtol=0, atol=5e-9)  # |dq|^2 x reach
    assert np.linalg.matrix_rank(J) == 3


def test_closest_point(sphere):
    centre = sphere.object.vertices.mean(axis=0)
    c = sphere.object.closest_point(centre + [0.1, 0, 0])
    assert c["distance"] == pytest.approx(0.065, abs=1e-3)
    assert c["normal"][0] > 0.99


def test_finger_arguments(sphere):
    hand = sphere.hand
    assert hand.num_joints("north") == hand.num_joints(1)
    with pytest.raises(ValueError, match="unknown finger 'thumb'"):
        hand.num_joints("thumb")
    with pytest.raises(IndexError, match="out of range"):
        hand.num_joints(7)
    with pytest.raises(TypeError):
        hand.num_joints(1.5)
    with pytest.raises(TypeError):
        hand.num_joints(np.array(1.7))
    assert hand.num_joints(np.int32(1)) == hand.num_joints(1)
    with pytest.raises(ValueError, match=r"expected shape \(3,\) or \(B, 3\)"):
        hand.forward_kinematics(0, [0.0, 0.1])
    with pytest.raises(ValueError, match="finite"):
        hand.forward_kinematics(0, [0.0, math.nan, 0.0])
    with pytest.raises(TypeError):
        hand.forward_kinematics(0, "abc")
