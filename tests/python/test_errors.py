# SPDX-License-Identifier: BSD-3-Clause
# InputError: a ValueError that keeps the file, line and key of the message.
import pytest

import dexplan
from conftest import PROBLEMS, SOURCE_DIR


def test_input_error_is_a_value_error_with_file_line_and_key():
    path = SOURCE_DIR / "tests" / "data" / "problems" / "unknown_key.yaml"
    with pytest.raises(dexplan.InputError) as e:
        dexplan.load_problem(path)
    error = e.value
    assert isinstance(error, ValueError)
    assert error.file.endswith("unknown_key.yaml")
    assert error.line == 7
    assert error.key == "start.grasps"
    assert "unknown key 'grasps'" in str(error)


def test_missing_file():
    with pytest.raises(dexplan.InputError, match="cannot open") as e:
        dexplan.load_problem(PROBLEMS / "no_such_problem.yaml")
    assert e.value.file.endswith("no_such_problem.yaml")
    assert e.value.line is None


def test_bad_plan_json(sphere):
    with pytest.raises(dexplan.InputError) as e:
        dexplan.Plan.from_json("{", sphere, source="mine.json")
    assert e.value.file == "mine.json"
    with pytest.raises(dexplan.InputError, match="missing key") as e:
        dexplan.Plan.from_json('{"problem": "x"}', sphere)  # source "<string>": not a file
    assert e.value.file is None and e.value.key == "format"
    with pytest.raises(dexplan.InputError, match="missing key") as e:
        dexplan.Plan.from_json('{"problem": "x"}', sphere, source="mine.json")
    assert e.value.file == "mine.json" and e.value.key == "format"


def test_wrong_argument_types():
    with pytest.raises(TypeError):
        dexplan.load_problem(42)
    with pytest.raises(TypeError):
        dexplan.Planner("not a problem")


def test_bad_problem_files_raise_or_fail_their_check():
    # Each bad problem file raises InputError on loading, naming a file, except those whose
    # start or goal fails a validity check: they load, and the planner says which.
    planner_checks = {"goal_out_of_reach.yaml": "invalid_goal",
                      "start_not_force_closure.yaml": "invalid_start",
                      "start_two_fingers.yaml": "invalid_start"}
    bad = sorted((SOURCE_DIR / "tests" / "data" / "bad" / "problems").glob("*.yaml"))
    assert len(bad) >= 40
    for path in bad:
        if path.name in planner_checks:
            result = dexplan.plan(dexplan.load_problem(path), time_limit=10)
            assert result.status == planner_checks[path.name], path
            assert result.plan is None and result.message
            continue
        with pytest.raises(dexplan.InputError) as e:
            dexplan.load_problem(path)
        assert e.value.file is not None, path
