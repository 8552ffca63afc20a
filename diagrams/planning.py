"""From a scenario to an attempt problem (the offline planning path)."""

import numpy as np
from pydrake.math import RollPitchYaw

from incapability.diagrams.scene import MakePlanningScene
from incapability.diagrams.task_execution import MakeNominalTask
from incapability.models.scenario import Scenario
from incapability.systems.attempt_optimization import AttemptProblem
from incapability.systems.task_sequencing import NominalTask


def MakeAttemptProblem(scenario: Scenario) -> AttemptProblem:
    """The attempt problem of a task: x_f and x_d from the scenario, the
    failure configuration q_f as reference and as a supplied ξ_0 candidate,
    the gripper orientation of the scenario for the IK candidates."""
    planning_scene = MakePlanningScene(scenario)
    # Everything a run will need is checked here, not only x_f: the
    # approach pose and x_d must be reachable too (MakeNominalTask raises
    # a ScenarioError naming the field), so that `plan` and `show` refuse
    # what `simulate` would.
    nominal = MakeNominalTask(planning_scene, scenario)
    return AttemptProblemFor(planning_scene, scenario, nominal=nominal)


def AttemptProblemFor(
    planning_scene, scenario: Scenario, *, nominal: NominalTask
) -> AttemptProblem:
    """MakeAttemptProblem on a planning scene and nominal task already
    made (MakePlanningScene, MakeNominalTask), for a caller that also
    checks the nominal task's paths (``plan``: PathWarnings)."""
    q_f = nominal.q_f
    return AttemptProblem(
        planning_scene=planning_scene,
        target=np.asarray(scenario.x_f, dtype=float),
        x_d=scenario.x_d,
        q_reference=q_f,
        base_free=scenario.base_free,
        R_WT=RollPitchYaw(scenario.rpy_f).ToRotationMatrix(),
        initial_configurations=[q_f],
        hand_freedom=scenario.hand_freedom.AsProblemField(),
    )
