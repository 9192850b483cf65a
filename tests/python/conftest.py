# SPDX-License-Identifier: BSD-3-Clause
# Shared fixtures of the Python module's tests. CTest (tests/CMakeLists.txt) sets
# PYTHONPATH to the build tree's package and DEXPLAN_CLI to the dexplan executable.
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
PROBLEMS = SOURCE_DIR / "configs" / "problems"


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("DEXPLAN_CLI")
    if not path:
        pytest.fail("DEXPLAN_CLI is not set (CTest sets it to the dexplan executable)")
    return path


@pytest.fixture(scope="session")
def sphere():
    import dexplan

    return dexplan.load_problem(PROBLEMS / "sphere_reorientation.yaml")


@pytest.fixture(scope="session")
def sphere_plan(sphere):
    import dexplan

    result = dexplan.plan(sphere, seed=1)
    assert result.solved, result.report()
    return result.plan
