"""Counterbalance: the passive mechanism that carries part of an arm's own
weight (PR2's spring counterbalance), as a generalized force."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class Counterbalance(LeafSystem):
    """The counterbalance's generalized force τ_cb = −s ⊙ τ_g(q) on the
    robot's velocities (RobotModel.CounterbalanceForce): s is the share of
    each joint's gravity torque it carries (RobotConfig.counterbalance),
    τ_g the gravity of the robot alone. It depends on q only, as a spring
    does, and is applied directly to the plant, so it is not drawn from the
    actuators' effort limits.

    .. pydrake_system::

        name: Counterbalance
        input_ports:
        - state
        output_ports:
        - generalized_force

    ``state`` is the robot's [q; v]; ``generalized_force`` has one entry per
    robot velocity (0 where nothing is carried).

    Args:
        robot_model: the robot's description bound to a plant of the robot
            alone (MakeRobotOnlyModel).
    """

    def __init__(self, *, robot_model):
        LeafSystem.__init__(self)
        self._robot_model = robot_model
        plant = robot_model.plant
        self._context = plant.CreateDefaultContext()
        self._num_positions = plant.num_positions()
        self._state_input = self.DeclareVectorInputPort(
            name="state",
            size=plant.num_positions() + plant.num_velocities(),
        )
        self._force_output = self.DeclareVectorOutputPort(
            name="generalized_force",
            size=plant.num_velocities(),
            calc=self._CalcForce,
            prerequisites_of_calc={self._state_input.ticket()},
        )

    def get_state_input_port(self):
        return self._state_input

    def get_generalized_force_output_port(self):
        return self._force_output

    def _CalcForce(self, context, output: BasicVector):
        x = self._state_input.Eval(context)
        plant = self._robot_model.plant
        plant.SetPositions(self._context, x[: self._num_positions])
        output.SetFromVector(
            np.asarray(self._robot_model.CounterbalanceForce(self._context))
        )
