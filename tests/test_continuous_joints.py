"""Continuous joints (no position limits) are treated as such: IK, the
task's configurations and the attempt never swing a roll by a full turn."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.math import RollPitchYaw, RotationMatrix

from incapability.diagrams.planning import MakeAttemptProblem
from incapability.diagrams.scene import MakePlanningScene
from incapability.diagrams.task_execution import MakeNominalTask
from incapability.models.scenario import LoadScenario
from incapability.systems.attempt_optimization import PlanAttempt


def _RollIndex(planning_scene):
    robot = planning_scene.robot
    (indices,) = np.nonzero(robot.continuous)
    # The last continuous joint of the arm: the wrist roll, whose axis is the
    # end-effector's x axis.
    return int(indices[-1])


@pytest.fixture(scope="module")
def wrapped():
    """The push task (closed fingers against the shelf) with the wrist roll
    starting at +3.1 rad and x_f's orientation turned about the tool's x
    axis so that the roll it needs is −3.1 rad (mod 2π): 0.083 rad away the
    short way, 6.2 rad the long."""
    scenario = LoadScenario("push")
    planning_scene = MakePlanningScene(scenario)
    roll = _RollIndex(planning_scene)
    q_f = MakeNominalTask(planning_scene, scenario).q_f
    delta = -3.1 - q_f[roll]
    R_f = RollPitchYaw(scenario.rpy_f).ToRotationMatrix()
    R_new = R_f @ RotationMatrix.MakeXRotation(delta)
    name = planning_scene.plant.get_joint(
        [
            j.index()
            for j in planning_scene.robot.robot_joints
            if j.position_start() == roll
        ][0]
    ).name()
    scenario = dc.replace(
        scenario,
        start_positions={**scenario.start_positions, name: 3.1},
        rpy_f=list(RollPitchYaw(R_new).vector()),
    )
    return scenario, planning_scene, roll


def test_the_roll_is_continuous(wrapped):
    _, planning_scene, roll = wrapped
    plant = planning_scene.plant
    assert plant.GetPositionLowerLimits()[roll] == -np.inf
    assert plant.GetPositionUpperLimits()[roll] == np.inf


def test_task_configurations_take_the_short_way(wrapped):
    scenario, planning_scene, roll = wrapped
    nominal = MakeNominalTask(planning_scene, scenario)
    assert nominal.q_s[roll] == pytest.approx(3.1)
    for q in (nominal.q_pre, nominal.q_f, nominal.q_goal):
        # −3.1 + 2π = 3.183: within 0.3 rad of the start, not 6 rad.
        assert abs(q[roll] - 3.1) < 0.3, q[roll]
    np.testing.assert_allclose(
        np.cos(nominal.q_f[roll]), np.cos(-3.1), atol=0.05
    )


def test_the_attempt_takes_the_short_way(wrapped):
    scenario, _, roll = wrapped
    problem = MakeAttemptProblem(scenario)
    result = PlanAttempt(problem)
    assert result.success, result.status
    steps = np.abs(np.diff(result.knots[:, roll]))
    assert steps.max() < 0.5
    assert abs(result.knots[0, roll] - 3.1) < 0.3


def test_unwrap_moves_only_continuous_joints_by_whole_turns(wrapped):
    _, planning_scene, roll = wrapped
    robot = planning_scene.robot
    q_ref = np.zeros(planning_scene.plant.num_positions())
    q_ref[roll] = 3.1
    q = q_ref.copy()
    q[roll] = -3.1
    bounded = int(np.nonzero(~robot.continuous)[0][0])
    q[bounded] = q_ref[bounded] + 4.0
    dut = robot.Unwrap(q, q_ref)
    assert dut[roll] == pytest.approx(-3.1 + 2 * np.pi)
    assert dut[bounded] == q[bounded]
