"""MakeAttemptProblem, from a scenario to the attempt problem that `plan`
and the reaction solve: x_f and x_d from the scenario, q_f (the tool at
x_f) as the reference and a ξ_0 candidate, and a task a run could not do
refused here, naming the field."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.math import RollPitchYaw

import incapability.diagrams.planning as mut
from incapability.diagrams.scene import UnreachableTarget
from incapability.models.scenario import LoadScenario, ScenarioError


@pytest.mark.parametrize("task", ["lift", "push"])
def test_the_problem_is_the_scenarios_at_q_f(task):
    scenario = LoadScenario(task)
    problem = mut.MakeAttemptProblem(scenario)
    np.testing.assert_array_equal(problem.target, scenario.x_f)
    np.testing.assert_allclose(problem.x_d, scenario.x_d)
    assert problem.base_free == scenario.base_free
    assert problem.hand_freedom == scenario.hand_freedom.AsProblemField()
    np.testing.assert_allclose(
        problem.R_WT.matrix(),
        RollPitchYaw(scenario.rpy_f).ToRotationMatrix().matrix(),
    )
    (candidate,) = problem.initial_configurations
    np.testing.assert_array_equal(candidate, problem.q_reference)
    scene = problem.planning_scene
    context = scene.plant.CreateDefaultContext()
    scene.plant.SetPositions(context, problem.q_reference)
    p_WT = scene.robot.ee_frame.CalcPoseInWorld(context).translation()
    np.testing.assert_allclose(p_WT, scenario.x_f, atol=1e-3)


def test_an_unreachable_x_f_is_refused_naming_the_field():
    scenario = dc.replace(LoadScenario("lift"), x_f=np.array([3.0, 0.0, 0.8]))
    with pytest.raises(UnreachableTarget, match="field 'x_f'") as e:
        mut.MakeAttemptProblem(scenario)
    assert isinstance(e.value, ScenarioError) and e.value.field == "x_f"
