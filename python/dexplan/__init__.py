# SPDX-License-Identifier: BSD-3-Clause
"""dexplan: dexterous manipulation planning with probabilistic roadmaps in continuous grasp
subspaces, from Python (docs/python.md).

    import dexplan
    problem = dexplan.load_problem("configs/problems/sphere_reorientation.yaml")
    result = dexplan.plan(problem, seed=1)
    report = dexplan.validate_plan(problem, result.plan)
"""
from ._core import (  # noqa: F401  (the package's API)
    Hand,
    InputError,
    Object,
    Plan,
    Planner,
    Problem,
    Result,
    ValidationFailure,
    ValidationReport,
    __version__,
    default_options,
    load_plan,
    load_problem,
    plan,
    plan_to_html,
    planner_names,
    primitive_wrenches,
    quality,
    quality_batch,
    validate_plan,
)

# The classes print as dexplan.X, where users find them, not as the compiled dexplan._core.X.
for _cls in (Hand, InputError, Object, Plan, Planner, Problem, Result, ValidationFailure,
             ValidationReport):
    _cls.__module__ = __name__
del _cls

__all__ = [
    "Hand",
    "InputError",
    "Object",
    "Plan",
    "Planner",
    "Problem",
    "Result",
    "ValidationFailure",
    "ValidationReport",
    "__version__",
    "default_options",
    "load_plan",
    "load_problem",
    "plan",
    "plan_to_html",
    "planner_names",
    "primitive_wrenches",
    "quality",
    "quality_batch",
    "validate_plan",
]
