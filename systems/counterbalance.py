"""Counterbalance: the passive mechanism that carries part of an arm's own
weight (PR2's spring counterbalance), as a generalized force."""

import numpy as np
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain


class Counterbalance(Diagram):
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

    It is Drake's own systems, evaluated in C++ at every plant step:
    InverseDynamics in gravity-compensation mode gives −τ_g(q), and a
    diagonal gain s scales it.

    Args:
        robot_model: the robot's description bound to a plant of the robot
            alone (MakeRobotOnlyModel); it must outlive this system.
    """

    def __init__(self, *, robot_model):
        Diagram.__init__(self)
        plant = robot_model.plant
        builder = DiagramBuilder()
        gravity = builder.AddNamedSystem(
            "gravity_compensation",
            InverseDynamics(
                plant,
                InverseDynamics.InverseDynamicsMode.kGravityCompensation,
            ),
        )
        share = builder.AddNamedSystem(
            "share", MatrixGain(np.diag(robot_model.counterbalance))
        )
        builder.Connect(
            gravity.get_output_port_generalized_force(),
            share.get_input_port(),
        )
        builder.ExportInput(gravity.get_input_port_estimated_state(), "state")
        builder.ExportOutput(share.get_output_port(), "generalized_force")
        builder.BuildInto(self)
        self._robot_model = robot_model
        self._state_input = self.GetInputPort("state")
        self._force_output = self.GetOutputPort("generalized_force")

    def get_state_input_port(self):
        return self._state_input

    def get_generalized_force_output_port(self):
        return self._force_output
