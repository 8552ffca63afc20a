"""The plan as JSON (diagrams/outputs/plan_json.py), against the result it
is written from: the README's schema, nothing non-finite."""

import json
import math

import numpy as np

import incapability.diagrams.outputs.plan_json as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import LoadScenario
from incapability.systems.attempt_optimization import (
    AttemptOptions,
    PlanAttempt,
)


def test_the_json_is_the_result():
    scenario = LoadScenario("lift")
    problem = MakeAttemptProblem(scenario)
    options = AttemptOptions(num_steps=4, num_seeds=1)
    result = PlanAttempt(problem, options)
    plan = mut.AttemptToJson(scenario, problem, options, result)
    text = json.dumps(plan, allow_nan=False)
    plan = json.loads(text)
    assert plan["schema_version"] == mut.PLAN_SCHEMA_VERSION
    assert plan["task"] == "lift" and plan["success"] == result.success
    np.testing.assert_array_equal(plan["knots"], result.knots)
    assert len(plan["knots"]) == options.num_steps + 1
    np.testing.assert_array_equal(plan["x_f"], problem.target)
    assert plan["lambda"] == options.lam and plan["cost"] == options.cost
    for name, d in result.displacements.items():
        np.testing.assert_array_equal(plan["displacements"][name], d)
    assert math.isclose(plan["objective"], result.objective)
