"""The robot's joint controller: PD plus inverse-dynamics feedforward.

    τ = M(q) a_d + C(q, v) v − τ_g(q) + K (q_d − q) + D (v_d − v),
    u = clip(Bᵀ τ, ±effort)

K is a joint stiffness (N·m/rad, N/m) per joint group and D gives each
joint critical damping for its own inertia at the start configuration. The
gravity model is a robot-only plant: the controller knows nothing of the
task object, so whether the robot can do the task is decided by physics and
by the effort limits (``<effort>`` in the SDFormat file).

The feedforward (Drake's InverseDynamics of the robot-only plant, with the
desired acceleration a_d of the commanded trajectory) lets the robot track
fast attempts; the feedback is a joint stiffness. An inverse dynamics
controller whose feedback is M(q)(kp e + kd ė) was tried first: its
stiffness M(q)·kp is tiny at the wrist (a 0.25 kg cup bent it by 0.3 rad at
kp = 100 s⁻²) and large at the shoulder.
"""

import dataclasses as dc

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.controllers import InverseDynamics, PidController
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, MatrixGain, Saturation

from incapability.diagrams.scene import AddRobot
from incapability.models import (
    ARM_JOINTS,
    BASE_JOINTS,
    FINGER_JOINTS,
    TORSO_JOINT,
)


@dc.dataclass
class ControllerGains:
    """Joint stiffness per group (damping is critical per joint)."""

    # Base x and y, N/m.
    base_translation: float = 20000.0
    # Base yaw, N·m/rad.
    base_yaw: float = 5000.0
    # Torso lift, N/m.
    torso: float = 100000.0
    # Shoulder pan, shoulder lift, upper arm roll, N·m/rad.
    shoulder: float = 300.0
    # Elbow flex and forearm roll, N·m/rad.
    elbow: float = 150.0
    # Wrist flex and roll, N·m/rad.
    wrist: float = 40.0
    # Fingers, N/m: a command 2 cm inside an object squeezes with 70 N.
    fingers: float = 3500.0


def MakeControllerPlant() -> MultibodyPlant:
    """The robot alone, finalized: the controller's model of itself."""
    plant = MultibodyPlant(0.0)
    AddRobot(plant)
    plant.Finalize()
    return plant


def _Stiffness(plant, gains: ControllerGains) -> np.ndarray:
    groups = {
        BASE_JOINTS[0]: gains.base_translation,
        BASE_JOINTS[1]: gains.base_translation,
        BASE_JOINTS[2]: gains.base_yaw,
        TORSO_JOINT: gains.torso,
        **{j: gains.shoulder for j in ARM_JOINTS[:3]},
        **{j: gains.elbow for j in ARM_JOINTS[3:5]},
        **{j: gains.wrist for j in ARM_JOINTS[5:]},
        **{j: gains.fingers for j in FINGER_JOINTS},
    }
    K = np.zeros(plant.num_velocities())
    for name, k in groups.items():
        K[plant.GetJointByName(name).velocity_start()] = k
    return K


class RobotController(Diagram):
    """A Diagram with inputs ``estimated_state``, ``desired_state`` (the
    robot's [q; v]) and ``desired_acceleration``, and output ``actuation``
    (the robot's actuators).

    It owns its robot-only plant (the gravity model), which must live as
    long as the diagram.
    """

    def __init__(self, plant: MultibodyPlant, builder: DiagramBuilder):
        Diagram.__init__(self)
        self._plant = plant
        builder.BuildInto(self)
        self.set_name("controller")


def MakeRobotController(
    q_nominal: np.ndarray, *, gains: ControllerGains | None = None
) -> RobotController:
    """The controller; see RobotController for its ports.

    Args:
        q_nominal: configuration whose mass matrix sets the damping.
    """
    gains = gains or ControllerGains()
    plant = MakeControllerPlant()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q_nominal)
    inertia = np.diag(plant.CalcMassMatrix(context))
    K = _Stiffness(plant, gains)
    D = 2.0 * np.sqrt(K * inertia)
    n = plant.num_velocities()

    builder = DiagramBuilder()
    pid = builder.AddNamedSystem("pd", PidController(K, np.zeros(n), D))
    feedforward = builder.AddNamedSystem(
        "inverse_dynamics",
        InverseDynamics(
            plant, InverseDynamics.InverseDynamicsMode.kInverseDynamics
        ),
    )
    total = builder.AddNamedSystem("sum", Adder(2, n))
    B = plant.MakeActuationMatrix()
    to_actuation = builder.AddNamedSystem("to_actuation", MatrixGain(B.T))
    effort = np.array(
        [
            plant.get_joint_actuator(i).effort_limit()
            for i in plant.GetJointActuatorIndices()
        ]
    )
    saturation = builder.AddNamedSystem(
        "saturation", Saturation(-effort, effort)
    )
    builder.Connect(pid.get_output_port_control(), total.get_input_port(0))
    builder.Connect(
        feedforward.get_output_port_generalized_force(),
        total.get_input_port(1),
    )
    builder.Connect(total.get_output_port(), to_actuation.get_input_port())
    builder.Connect(to_actuation.get_output_port(), saturation.get_input_port())
    builder.ExportInput(pid.get_input_port_estimated_state(), "estimated_state")
    builder.ConnectInput(
        "estimated_state", feedforward.get_input_port_estimated_state()
    )
    builder.ExportInput(
        feedforward.get_input_port_desired_acceleration(),
        "desired_acceleration",
    )
    builder.ExportInput(pid.get_input_port_desired_state(), "desired_state")
    builder.ExportOutput(saturation.get_output_port(), "actuation")
    return RobotController(plant, builder)
