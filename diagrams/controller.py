"""The robot's joint controller: PD plus inverse-dynamics feedforward.

    τ = M(q) a_d + C(q, v) v − τ_g(q) + K (q_d − q) + D (v_d − v),
    u = clip(Bᵀ τ, ±effort)

K is a joint stiffness (N·m/rad, N/m) per joint: the robot description's
``gains`` (``gripper.stiffness`` for the gripper's joints when it is
given), or effort limit / ``gain_error`` for a joint it does not list, so
that every actuated joint is controlled. D gives each joint critical
damping for its own inertia at the start configuration. The gravity model
is a robot-only plant: the controller knows nothing of the task object, so
whether the robot can do the task is decided by physics and by the effort
limits (``<effort>`` in the model file, or the description's
``effort_limits``).

Where the PD runs. The feedforward, M a_d + C v − τ_g less the
counterbalance's share, is this Diagram's ``actuation``; the PD of every
actuated joint is SAP's implicit PD on the plant's actuator
(``ActuatorPdGains``, installed by diagrams/task_execution.py's
AddRobotController, with ``actuator_desired_state`` on the plant's desired
state input), and the plant clips the sum at the effort limit. An explicit
PD, computed from the state at the start of each 1 ms step and held over
it, is unstable where the arm's inertia is much smaller than at the start
configuration that set D: with the PR2-like's elbow nearly straight
(its limit is −0.15 rad) the upper-arm roll and forearm roll become
nearly collinear, their counter-rotation moves almost no mass, and the
explicit loop's spectral radius reaches 2.2 (benchmarks/pd_stability.py).
The benchmark's open-hand pushes whose attempts straightened the arm shook
free of the face there and slid 15 to 18 mm. SAP's PD is solved at the end
of the step and is stable at any inertia.

Only a base whose joints have no actuator (a PlanarJoint) keeps an explicit
PD here, as generalized forces limited by the description's
``base.effort`` (``base_force``): the whole robot's mass moves with it.

A counterbalance (the description's ``counterbalance``, systems/
counterbalance.py) carries its share of the robot's own gravity τ_cb
outside the actuators: the actuators are asked for τ − τ_cb, and τ_cb is
an output of its own, applied to the plant as a generalized force.

Actuators are matched to joints through the plant's own actuator list
(their names need not match).

The feedforward (Drake's InverseDynamics of the robot-only plant, with the
desired acceleration a_d of the commanded trajectory) lets the robot track
fast attempts; the feedback is a joint stiffness. An inverse dynamics
controller whose feedback is M(q)(kp e + kd ė) was tried first: its
stiffness M(q)·kp is tiny at the wrist (a 0.25 kg cup bent it by 0.3 rad at
kp = 100 s⁻²) and large at the shoulder.
"""

import logging

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, MatrixGain, Saturation

from incapability.models.robot import RobotConfig
from incapability.systems.counterbalance import Counterbalance
from incapability.systems.robot_model import MakeRobotOnlyModel, RobotModel

log = logging.getLogger(__name__)


def JointStiffness(robot_model: RobotModel) -> np.ndarray:
    """K per velocity of the robot-only plant (see module docstring): every
    actuated joint's, and an unactuated base's; 0 elsewhere."""
    config = robot_model.config
    plant = robot_model.plant
    K = np.zeros(plant.num_velocities())
    for joint, actuator in robot_model.ActuatedJoints():
        gripper = config.gripper
        if joint.name() in gripper.joints and gripper.stiffness > 0:
            stiffness = gripper.stiffness
        else:
            stiffness = config.gains.get(
                joint.name(), actuator.effort_limit() / config.gain_error
            )
        K[joint.velocity_start()] = stiffness
    if (
        robot_model.has_base()
        and not np.isfinite(
            robot_model.EffortLimits()[robot_model.base_velocities]
        ).all()
    ):
        K[robot_model.base_velocities] = (
            np.asarray(config.base.effort) / config.gain_error
        )
        for name in config.base.joints:
            if name in config.gains:
                joint = plant.GetJointByName(name, robot_model.instance)
                K[
                    joint.velocity_start() : joint.velocity_start()
                    + joint.num_velocities()
                ] = config.gains[name]
    return K


def JointDamping(
    robot_model: RobotModel, q_nominal: np.ndarray, K: np.ndarray
) -> np.ndarray:
    """D = 2 √(K M_ii(q_nominal)) per velocity: critical damping for each
    joint's own inertia at q_nominal."""
    plant = robot_model.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q_nominal)
    return 2.0 * np.sqrt(K * np.diag(plant.CalcMassMatrix(context)))


def ActuatorPdGains(
    robot_model: RobotModel, K: np.ndarray, D: np.ndarray
) -> dict[str, PdControllerGains]:
    """SAP's PD gains for each actuated joint, by joint name (see the module
    docstring), from K and D per velocity (JointStiffness, JointDamping)."""
    return {
        joint.name(): PdControllerGains(
            p=K[joint.velocity_start()], d=D[joint.velocity_start()]
        )
        for joint, _ in robot_model.ActuatedJoints()
    }


def ActuatorStateSelector(robot_model: RobotModel) -> np.ndarray:
    """S with [q_a; v_a] = S [q; v]: the robot's state at each actuator's
    joint, in actuator order (the layout of the plant's desired-state input
    for PD-controlled actuators)."""
    plant = robot_model.plant
    actuated = robot_model.ActuatedJoints()
    n_a, n_q, n_v = len(actuated), plant.num_positions(), plant.num_velocities()
    S = np.zeros((2 * n_a, n_q + n_v))
    for i, (joint, _) in enumerate(actuated):
        S[i, joint.position_start()] = 1.0
        S[n_a + i, n_q + joint.velocity_start()] = 1.0
    return S


class RobotController(Diagram):
    """The robot's joint controller (see the module docstring).

    .. pydrake_system::

        name: RobotController
        input_ports:
        - estimated_state
        - desired_state
        - desired_acceleration
        output_ports:
        - actuation
        - base_force
        - actuator_desired_state
        - counterbalance_force

    ``estimated_state`` and ``desired_state`` are the robot's [q; v],
    ``desired_acceleration`` its v̇_d; ``actuation`` is the feedforward
    for the robot's actuators (in the plant's actuator order; the plant
    adds each actuator's PD, ``actuator_pd_gains``), ``base_force`` the
    generalized force on each robot velocity that no actuator drives (the
    base of a PlanarJoint robot, with its explicit PD; zero elsewhere),
    ``actuator_desired_state`` the desired state of the plant's actuators
    (the input of their PD), and ``counterbalance_force`` the
    counterbalance's generalized force on each robot velocity (zero without
    one).

    It owns its robot-only plant (the gravity model), which must live as
    long as the diagram.
    """

    def __init__(
        self,
        plant: MultibodyPlant,
        builder: DiagramBuilder,
        actuator_pd_gains: dict[str, PdControllerGains],
    ):
        Diagram.__init__(self)
        self._plant = plant
        self._actuator_pd_gains = actuator_pd_gains
        builder.BuildInto(self)
        self.set_name("controller")

    def actuator_pd_gains(self) -> dict[str, PdControllerGains]:
        """The PD gains of each actuated joint's actuator (by joint name),
        for the simulated plant's SAP PD (see the module docstring)."""
        return self._actuator_pd_gains

    def get_estimated_state_input_port(self):
        return self.GetInputPort("estimated_state")

    def get_desired_state_input_port(self):
        return self.GetInputPort("desired_state")

    def get_desired_acceleration_input_port(self):
        return self.GetInputPort("desired_acceleration")

    def get_actuation_output_port(self):
        return self.GetOutputPort("actuation")

    def get_base_force_output_port(self):
        return self.GetOutputPort("base_force")

    def get_actuator_desired_state_output_port(self):
        return self.GetOutputPort("actuator_desired_state")

    def get_counterbalance_force_output_port(self):
        return self.GetOutputPort("counterbalance_force")


def MakeRobotController(
    q_nominal: np.ndarray, config: RobotConfig
) -> RobotController:
    """The controller; see RobotController for its ports.

    Args:
        q_nominal: robot configuration whose mass matrix sets the damping.
        config: the robot's description.
    """
    robot_model = MakeRobotOnlyModel(config)
    plant = robot_model.plant
    n = plant.num_velocities()
    effort = robot_model.EffortLimits()
    driven = np.isfinite(effort)
    _WarnPassiveJoints(robot_model, driven)
    # The explicit PD drives only what no actuator does (an unactuated
    # base); the actuators' PD is SAP's (ActuatorPdGains).
    actuated = np.zeros(n, dtype=bool)
    for joint, _ in robot_model.ActuatedJoints():
        actuated[joint.velocity_start()] = True
    K_all = JointStiffness(robot_model)
    D_all = JointDamping(robot_model, q_nominal, K_all)
    K = np.where(actuated, 0.0, K_all)
    D = np.where(actuated, 0.0, D_all)

    builder = DiagramBuilder()
    minus_estimated, error, pd = _AddPd(builder, K, D)
    feedforward = builder.AddNamedSystem(
        "inverse_dynamics",
        InverseDynamics(
            plant, InverseDynamics.InverseDynamicsMode.kInverseDynamics
        ),
    )
    total = builder.AddNamedSystem("sum", Adder(3, n))
    counterbalance = builder.AddNamedSystem(
        "counterbalance", Counterbalance(robot_model=robot_model)
    )
    # The actuators leave the counterbalance's share to it: τ − τ_cb.
    minus = builder.AddNamedSystem(
        "minus_counterbalance", MatrixGain(-np.eye(n))
    )
    B = plant.MakeActuationMatrix()
    to_actuation = builder.AddNamedSystem("to_actuation", MatrixGain(B.T))
    u_max = np.array(
        [
            plant.get_joint_actuator(i).effort_limit()
            for i in plant.GetJointActuatorIndices()
        ]
    )
    saturation = builder.AddNamedSystem("saturation", Saturation(-u_max, u_max))
    to_base, base_saturation = _AddBaseDrive(builder, robot_model, driven)
    builder.Connect(pd.get_output_port(), total.get_input_port(0))
    builder.Connect(
        feedforward.get_output_port_generalized_force(),
        total.get_input_port(1),
    )
    builder.Connect(
        counterbalance.get_generalized_force_output_port(),
        minus.get_input_port(),
    )
    builder.Connect(minus.get_output_port(), total.get_input_port(2))
    builder.Connect(total.get_output_port(), to_actuation.get_input_port())
    builder.Connect(to_actuation.get_output_port(), saturation.get_input_port())
    builder.Connect(total.get_output_port(), to_base.get_input_port())
    builder.Connect(to_base.get_output_port(), base_saturation.get_input_port())
    builder.ExportInput(minus_estimated.get_input_port(), "estimated_state")
    builder.ConnectInput(
        "estimated_state", feedforward.get_input_port_estimated_state()
    )
    builder.ConnectInput(
        "estimated_state", counterbalance.get_state_input_port()
    )
    builder.ExportInput(
        feedforward.get_input_port_desired_acceleration(),
        "desired_acceleration",
    )
    builder.ExportInput(error.get_input_port(0), "desired_state")
    to_actuators = builder.AddNamedSystem(
        "to_actuator_desired_state",
        MatrixGain(ActuatorStateSelector(robot_model)),
    )
    builder.ConnectInput("desired_state", to_actuators.get_input_port())
    builder.ExportOutput(
        to_actuators.get_output_port(), "actuator_desired_state"
    )
    builder.ExportOutput(saturation.get_output_port(), "actuation")
    builder.ExportOutput(base_saturation.get_output_port(), "base_force")
    builder.ExportOutput(
        counterbalance.get_generalized_force_output_port(),
        "counterbalance_force",
    )
    return RobotController(
        plant, builder, ActuatorPdGains(robot_model, K_all, D_all)
    )


def _WarnPassiveJoints(robot_model, driven: np.ndarray):
    """Warns of the robot's joints that no actuator drives (but the base,
    driven by generalized forces, and mimic followers)."""
    followers = [c.follower for c in robot_model.couplers]
    uncontrolled = [
        j.name()
        for j in robot_model.robot_joints
        if not driven[j.velocity_start()]
        and j.velocity_start() not in robot_model.base_velocities
        and j.position_start() not in followers
    ]
    if uncontrolled:
        log.warning(
            "robot %r: no actuator drives %s; they are passive",
            robot_model.config.name,
            ", ".join(uncontrolled),
        )


def _AddPd(builder, K: np.ndarray, D: np.ndarray):
    """The PD, K (q_d − q) + D (v_d − v), from stateless primitives:
    (−x, then x_d + (−x), then [K D]); returns those three systems. Drake's
    PidController keeps an integral state even with zero gain, and that one
    continuous state made the simulator integrate between the plant's steps
    (three evaluations of the desired state per step)."""
    n = len(K)
    minus_estimated = builder.AddNamedSystem(
        "minus_estimated_state", MatrixGain(-np.eye(2 * n))
    )
    error = builder.AddNamedSystem("state_error", Adder(2, 2 * n))
    builder.Connect(minus_estimated.get_output_port(), error.get_input_port(1))
    pd = builder.AddNamedSystem(
        "pd", MatrixGain(np.hstack([np.diag(K), np.diag(D)]))
    )
    builder.Connect(error.get_output_port(), pd.get_input_port())
    return minus_estimated, error, pd


def _AddBaseDrive(builder, robot_model, driven: np.ndarray):
    """The base's drive where no actuator is: a selector of those
    velocities, then a saturation at ``base.effort``; returns both."""
    n = robot_model.plant.num_velocities()
    base = np.zeros(n, dtype=bool)
    if robot_model.has_base():
        base[robot_model.base_velocities] = ~driven[robot_model.base_velocities]
    limit = np.zeros(n)
    if base.any():
        limit[robot_model.base_velocities] = robot_model.config.base.effort
    to_base = builder.AddNamedSystem(
        "to_base_force", MatrixGain(np.diag(base.astype(float)))
    )
    base_saturation = builder.AddNamedSystem(
        "base_saturation", Saturation(-limit, limit)
    )
    return to_base, base_saturation
