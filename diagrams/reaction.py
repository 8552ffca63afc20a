"""The reaction diagram: the robot tries the task in physics, notices that
it is stuck, plans an expressive attempt and performs it (paper Fig. 2).

    sequencer ──player─────────► controller ──actuation──► plant ◄── lock
        ▲  ▲                                                 │         ▲
     plan  stuck ◄── detector ◄── contact_results, state ────┤  release │
        │              │ x_f                                 │  (input)
     planner ◄─────────┴──────────── robot state ◄───────────┘

The sequencer's trajectory reaches the controller through its player, C++
TrajectorySources it hands each new trajectory (TaskSequencer.AddPlayer):
between phase changes no Python runs on the plant's 1 ms step.

Everything is a System of this one Diagram: the grasp is contact and
friction, the "stuck" object is held by its Lock, and the Diagram's default
context is the experiment's start (the robot at q_s, the object's variant
chosen at build time). ``Simulator(MakeReactionDiagram(scenario))
.AdvanceTo(T)`` runs the same experiment as ``incapability simulate``; see
diagrams/reaction_run.py for the run that stops when the reaction is done
and for its record.

The planner ↔ sequencer handshake, at the ports: when ``detector.stuck``
rises, the planner plans from the measured configuration and publishes an
AttemptPlan on ``plan`` (plan_id 1, repetition 1); the sequencer, in its
``plan`` phase, adopts it (or, if ``fallback``, plays the repeated-failure
motion instead). Before repetition k > 1 the sequencer raises
``replan_request`` to k; the planner re-plans from the measured state,
warm-started from the last successful plan's ξ_T, and answers with a plan
whose ``repetition`` is k, success or not; the sequencer waits in
``rewind_{k-1}``'s end for it and keeps the previous knots if it failed.
"""

import dataclasses as dc
import logging

import numpy as np
from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role
from pydrake.math import RollPitchYaw
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from incapability.diagrams.approach import PathWarnings
from incapability.diagrams.scene import MakePlanningScene
from incapability.diagrams.task_execution import (
    AddRobotController,
    AddTaskPlant,
    DefaultPlantConfig,
    MakeNominalTask,
)
from incapability.models import InputError
from incapability.models.scenario import Scenario
from incapability.models.yaml_input import (
    CheckValues,
    LoadTyped,
    LoadYamlText,
    Range,
)
from incapability.systems.attempt_optimization import (
    AttemptOptions,
)
from incapability.systems.expressive_attempt_planner import (
    ExpressiveAttemptPlanner,
)
from incapability.systems.object_point import ObjectPoint
from incapability.systems.stuck_detection import DetectorConfig, SensorNoise
from incapability.systems.stuck_object_detector import StuckObjectDetector
from incapability.systems.task_sequencer import TaskSequencer
from incapability.systems.task_sequencing import (
    NominalTask,
    SequencerOptions,
)

_log = logging.getLogger(__name__)


@dc.dataclass
class VerdictConfig:
    """Tolerances of the run's verdict (reaction_run.JudgeRun), m."""

    # The hand reached x_f if it came this close to it.
    reach_tolerance: float = dc.field(default=0.02, metadata=Range(1e-4, 1.0))
    # A detected x_f this far from the scenario's is "far".
    x_f_tolerance: float = dc.field(default=0.05, metadata=Range(1e-4, 1.0))
    # A capable run must end with the hand this close to x_d.
    goal_tolerance: float = dc.field(default=0.03, metadata=Range(1e-4, 1.0))


@dc.dataclass
class ReactionOptions:
    """Everything that shapes a reaction run (defaults: the paper's).
    Loadable from YAML (``LoadReactionOptions``)."""

    # Timing, repetitions and baseline.
    sequencer: SequencerOptions = dc.field(default_factory=SequencerOptions)
    # Thresholds of the stuck-object detector.
    detector: DetectorConfig = dc.field(default_factory=DetectorConfig)
    # Gaussian noise on what the detector measures (positions, object
    # velocity, contact force).
    noise: SensorNoise = dc.field(default_factory=SensorNoise)
    # Hyperparameters of the attempt optimization (the same defaults as
    # `incapability plan`).
    attempt: AttemptOptions = dc.field(default_factory=AttemptOptions)
    # The simulated plant: time step, contact model, contact solver.
    plant: MultibodyPlantConfig = dc.field(default_factory=DefaultPlantConfig)
    # The seed of every random draw of the run (sensor noise, IK seeds).
    random_seed: int = dc.field(default=0, metadata=Range(0, 2**31 - 1))
    # How far beyond x_f the attempt keeps pressing toward x_d, m.
    press_distance: float = dc.field(default=0.015, metadata=Range(0.0, 0.2))
    # The same for an open-hand push (no grasp), m: the open hand rests on
    # its fingertips, and a deeper press rocks and slides them on the face
    # (AttemptPressDistance).
    push_press_distance: float = dc.field(
        default=0.005, metadata=Range(0.0, 0.2)
    )
    # How far an open-hand push's attempt may turn the hand, rad (at most
    # attempt.orientation_tolerance): the turn is about the tool point, 2 cm
    # behind the fingertips, so it moves them on the face. At the other
    # tasks' 0.1 rad, 6 of 145 generated pushes crept 5.4-8.4 mm; at 0.01
    # rad the same six drift 1.0-3.5 mm (AttemptOptionsFor).
    push_orientation_tolerance: float = dc.field(
        default=0.01, metadata=Range(0.0, 3.2)
    )
    # When the object's lock gives way by itself, s (None: never).
    give_way_time: float | None = dc.field(
        default=None, metadata=Range(0.0, 1e4)
    )
    # How long to simulate after the reaction (or the task) is done, s.
    settle_time: float = dc.field(default=1.0, metadata=Range(0.0, 60.0))
    # Longest simulated time, s.
    max_duration: float = dc.field(default=40.0, metadata=Range(0.1, 3600.0))
    # Period of the logged signals, s (100 Hz: a run's record, and the
    # plots, recordings and videos made from it; the loggers are C++).
    log_period: float = dc.field(default=0.01, metadata=Range(1e-3, 1.0))
    # When the run did what its variant was built to do (simulate's verdict
    # and exit status).
    verdict: VerdictConfig = dc.field(default_factory=VerdictConfig)


@dc.dataclass(frozen=True)
class ReactionParts:
    """The subsystems of a reaction diagram that its readers reach."""

    plant: object
    sequencer: TaskSequencer
    detector: StuckObjectDetector
    # The object point that started at x_f (the detector's input, logged).
    object_point: ObjectPoint
    planner: ExpressiveAttemptPlanner
    # The object's Lock, or None for a free object.
    lock: object | None
    # The VectorLogSinks of "state", "command", "diagnostics", "stuck" and
    # "object_point".
    loggers: dict
    # The MeshcatVisualizer, or None without a Meshcat.
    visualizer: object | None


@dc.dataclass(frozen=True)
class ReactionTask:
    """What the reaction diagram was built for."""

    scenario: Scenario
    # The capable variant (the task succeeds).
    capable: bool
    options: ReactionOptions
    # The nominal task's configurations.
    nominal: NominalTask
    # The planning scene (object welded) the planner plans in.
    planning_scene: object
    # The task plant and its handles (incapability.diagrams.task_execution).
    task_plant: object
    # What is wrong with the task but does not stop it from being simulated
    # (an approach or a task motion that runs into the object or the
    # scene: diagrams/approach.py).
    warnings: list[str] = dc.field(default_factory=list)


class ReactionDiagram(Diagram):
    """The reaction diagram (see the module docstring).

    .. pydrake_system::

        name: ReactionDiagram
        input_ports:
        - lock.release (optional)
        output_ports:
        - robot.state
        - plant.state
        - plant.contact_results
        - sequencer.desired_state
        - sequencer.phase
        - detector.stuck
        - detector.x_f
        - detector.diagnostics
        - object_point.point
        - object_point.velocity
        - planner.plan
        - lock.engaged

    ``lock.release`` (a jointed object only) releases the object's lock
    when above 0.5; leave it unconnected for none. The task's data (the
    scenario, its nominal configurations, the options) are attributes, and
    the subsystems have accessors, for readers of a run's context.
    """

    def __init__(
        self,
        builder: DiagramBuilder,
        *,
        parts: ReactionParts,
        task: ReactionTask,
    ):
        Diagram.__init__(self)
        builder.BuildInto(self)
        self._parts = parts
        self.scenario: Scenario = task.scenario
        self.capable: bool = task.capable
        self.options: ReactionOptions = task.options
        self.nominal: NominalTask = task.nominal
        self.planning_scene = task.planning_scene
        self.task_plant = task.task_plant
        self.warnings: list[str] = list(task.warnings)

    def plant(self):
        return self._parts.plant

    def sequencer(self) -> TaskSequencer:
        return self._parts.sequencer

    def detector(self) -> StuckObjectDetector:
        return self._parts.detector

    def planner(self) -> ExpressiveAttemptPlanner:
        return self._parts.planner

    def object_point(self) -> ObjectPoint:
        return self._parts.object_point

    def lock(self):
        """The object's Lock, or None for a free object."""
        return self._parts.lock

    def logger(self, name: str):
        """The VectorLogSink of ``state``, ``command``, ``diagnostics``,
        ``stuck`` or ``object_point``."""
        return self._parts.loggers[name]

    def visualizer(self):
        return self._parts.visualizer


def _RobotVelocityLimits(plant, robot) -> np.ndarray:
    limits = plant.GetVelocityUpperLimits()
    mask = np.zeros(plant.num_velocities(), dtype=bool)
    for index in plant.GetJointIndices(robot):
        joint = plant.get_joint(index)
        mask[
            joint.velocity_start() : joint.velocity_start()
            + joint.num_velocities()
        ] = True
    return limits[mask]


def MakeReactionDiagram(
    scenario: Scenario,
    *,
    capable: bool = False,
    options: ReactionOptions | None = None,
    baseline: str | None = None,
    meshcat=None,
    visualizer_prefix: str = "visualizer",
    plan_function=None,
) -> ReactionDiagram:
    """Builds the reaction diagram for ``scenario``.

    Args:
        capable: simulate the capable variant (the task succeeds).
        options: see ReactionOptions.
        baseline: None or "repeated-failure" (overrides options).
        meshcat: a Meshcat to visualize in (None in tests).
        plan_function: replaces the planner's PlanReaction (fault tests).
    """
    options = _CheckedOptions(scenario, options, baseline)
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    findings = PathWarnings(
        planning_scene,
        nominal,
        scenario_name=scenario.name,
        options=options.sequencer,
    )
    for finding in findings:
        _log.warning("%s", finding)
    builder = DiagramBuilder()
    # The plant, its scene and the object's lock; the experiment starts at
    # q_s with the gripper open.
    task_plant = AddTaskPlant(
        builder,
        scenario,
        capable=capable,
        plant_config=options.plant,
        give_way_time=options.give_way_time,
    )
    plant, handles = task_plant.plant, task_plant.handles
    plant.SetDefaultPositions(handles.robot, nominal.Opened(nominal.q_s))
    # The robot's controller, and the three systems of the method.
    controller = AddRobotController(builder, plant, handles, nominal.q_s)
    sequencer = _AddSequencer(builder, plant, handles, nominal, options)
    detector = _AddDetector(builder, plant, handles, scenario, options)
    object_point = _AddObjectPoint(builder, plant, handles, scenario, detector)
    planner = _AddPlanner(
        builder, planning_scene, scenario, options, plan_function
    )
    _Connect(builder, plant, handles, controller, sequencer, detector, planner)
    _ExportPorts(builder, plant, handles, sequencer, detector, planner)
    lock = task_plant.lock
    if lock is not None:
        builder.ExportInput(lock.get_release_input_port(), "lock.release")
        builder.ExportOutput(lock.get_engaged_output_port(), "lock.engaged")
    # What a run's record reads, and what a viewer sees.
    loggers = _AddLoggers(builder, plant, sequencer, detector, options)
    loggers["object_point"] = _LogObjectPoint(builder, object_point, options)
    visualizer = None
    if meshcat is not None:
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder,
            task_plant.scene_graph,
            meshcat,
            MeshcatVisualizerParams(
                role=Role.kIllustration, prefix=visualizer_prefix
            ),
        )
    diagram = ReactionDiagram(
        builder,
        parts=ReactionParts(
            plant=plant,
            sequencer=sequencer,
            detector=detector,
            object_point=object_point,
            planner=planner,
            lock=lock,
            loggers=loggers,
            visualizer=visualizer,
        ),
        task=ReactionTask(
            scenario=scenario,
            capable=capable,
            options=options,
            nominal=nominal,
            planning_scene=planning_scene,
            task_plant=task_plant,
            warnings=findings,
        ),
    )
    diagram.set_name(f"reaction_{scenario.name}")
    return diagram


def _CheckedOptions(scenario, options, baseline) -> ReactionOptions:
    """``options`` (default ReactionOptions()) with ``baseline``, checked
    against their bounds and against the scenario."""
    options = options or ReactionOptions()
    if baseline is not None:
        options = dc.replace(
            options, sequencer=dc.replace(options.sequencer, baseline=baseline)
        )
    ValidateReactionOptions(options)
    if (
        options.give_way_time is not None
        and scenario.task_object.joint == "free"
    ):
        raise InputError(
            f"give-way: the {scenario.task_object.body!r} of task "
            f"{scenario.name!r} is free and has no lock to give way (its "
            "capable variant is a different object: --capable)"
        )
    return options


def _AddSequencer(builder, plant, handles, nominal, options) -> TaskSequencer:
    return builder.AddNamedSystem(
        "sequencer",
        TaskSequencer(
            nominal=nominal,
            velocity_limits=_RobotVelocityLimits(plant, handles.robot),
            options=options.sequencer,
        ),
    )


def _AddDetector(
    builder, plant, handles, scenario, options
) -> StuckObjectDetector:
    return builder.AddNamedSystem(
        "detector",
        StuckObjectDetector(
            robot_model=handles.robot_model,
            object_body=plant.GetBodyByName(
                handles.object_body_name, handles.scene
            ),
            x_f=scenario.x_f,
            x_d=scenario.x_d,
            config=options.detector,
            noise=dc.replace(options.noise, seed=options.random_seed),
        ),
    )


def _AddObjectPoint(builder, plant, handles, scenario, detector) -> ObjectPoint:
    """The object point that started at x_f, from the plant's body poses
    and velocities, into the detector."""
    object_point = builder.AddNamedSystem(
        "object_point",
        ObjectPoint(
            plant=plant,
            body=plant.GetBodyByName(handles.object_body_name, handles.scene),
            p_WO0=scenario.x_f,
        ),
    )
    builder.Connect(
        plant.get_body_poses_output_port(),
        object_point.get_body_poses_input_port(),
    )
    builder.Connect(
        plant.get_body_spatial_velocities_output_port(),
        object_point.get_body_spatial_velocities_input_port(),
    )
    builder.Connect(
        object_point.get_point_output_port(),
        detector.get_object_point_input_port(),
    )
    builder.Connect(
        object_point.get_velocity_output_port(),
        detector.get_object_velocity_input_port(),
    )
    builder.ExportOutput(
        object_point.get_point_output_port(), "object_point.point"
    )
    builder.ExportOutput(
        object_point.get_velocity_output_port(), "object_point.velocity"
    )
    return object_point


def _LogObjectPoint(builder, object_point, options):
    """The object point's VectorLogSink, at ``options.log_period`` (as the
    other signals a run's record reads)."""
    logger = LogVectorOutput(
        object_point.get_point_output_port(), builder, options.log_period
    )
    logger.set_name("log_object_point")
    return logger


def _AddPlanner(
    builder, planning_scene, scenario, options, plan_function
) -> ExpressiveAttemptPlanner:
    planner_kwargs = {}
    if plan_function is not None:
        planner_kwargs["plan_function"] = plan_function
    return builder.AddNamedSystem(
        "planner",
        ExpressiveAttemptPlanner(
            planning_scene=planning_scene,
            x_d=scenario.x_d,
            base_free=scenario.base_free,
            options=AttemptOptionsFor(scenario, options),
            press_distance=AttemptPressDistance(scenario, options),
            R_WT=RollPitchYaw(scenario.rpy_f).ToRotationMatrix(),
            hand_freedom=scenario.hand_freedom.AsProblemField(),
            **planner_kwargs,
        ),
    )


def AttemptPressDistance(scenario: Scenario, options: ReactionOptions) -> float:
    """How far beyond x_f the attempt's tool point is commanded toward x_d,
    m: ``options.press_distance`` when the hand holds the object, the
    smaller ``options.push_press_distance`` for an open-hand push (no
    grasp: the gripper's command is its arrival value, as in
    diagrams/scene.py's GiveGraspContactProperties).

    Why a push presses less: the press is a position inside a rigid face,
    held by the joints' PD, so the face pushes back with f and every joint
    yields by K⁻¹ Jᵀ f. A grasp holds the hand in place against that; an
    open hand is held only by friction at its fingertips, 2 cm in front
    of the tool point, so the yield turns the hand about them and creeps
    them along the face. On the built-in push (PR2-like) the 15 mm press
    gave 25-30 N at the face and the hand yawed by up to 7° (wrist flex 0.15
    rad off its command): 7.5 mm of drift, 2.6 mm of it the fingertips'
    slide. Pressing 5 mm keeps 9-14 N on the face, enough to feel a
    give-way, and the drift is 3.2 mm (README, "What a push needs")."""
    if scenario.gripper_command == scenario.gripper_open:
        return min(options.press_distance, options.push_press_distance)
    return options.press_distance


def AttemptOptionsFor(
    scenario: Scenario, options: ReactionOptions
) -> AttemptOptions:
    """The attempt optimization's options in the reaction: the run's seed,
    and for an open-hand push (see AttemptPressDistance) the hand's turn
    held within ``options.push_orientation_tolerance``. The attempt turns
    the hand about the tool point; a grasp turns with it, but an open hand
    touches the face 2 cm ahead of it, so a turn of θ moves the fingertips
    (or, pinned by friction, the tool point) by about 2 cm · θ, and the
    creep grows with each repetition. On the built-in push the 0.1 rad
    allowed commanded turns of up to 6.5° and the drift was 3.1 mm; held
    within 0.01 rad, 1.7 mm (push_sideways: 3.5 → 0.7 mm). Over the
    benchmark's generated pushes (seed 0, ``benchmarks/bench_rates.py``),
    0.1 rad left 6 of 145 above 5 mm (5.4-8.4 mm, the fingertips moving
    5.1-9.0 mm down the face); 0.01 rad brings those six to 1.0-3.5 mm and
    the median drift of all 145 from 3.3 to 1.4 mm. The cost is the
    planning: up to 2.2 times as long on pushes
    (``benchmarks/push_turn_speed.py``; README, "What a push needs")."""
    attempt = dc.replace(options.attempt, random_seed=options.random_seed)
    if scenario.gripper_command != scenario.gripper_open:
        return attempt
    tolerance = attempt.orientation_tolerance
    tight = options.push_orientation_tolerance
    return dc.replace(
        attempt,
        orientation_tolerance=tight
        if tolerance is None
        else min(tolerance, tight),
    )


def _Connect(builder, plant, handles, controller, sequencer, detector, planner):
    """The wiring of the module docstring's figure."""
    robot_state = plant.get_state_output_port(handles.robot)
    desired = sequencer.get_desired_state_output_port()
    stuck = detector.get_stuck_output_port()
    # The controller reads the sequencer's trajectory from its C++ player
    # (no Python on the plant's step); the detector its Python port.
    played_state, played_acceleration = sequencer.AddPlayer(builder)
    builder.Connect(played_state, controller.get_desired_state_input_port())
    builder.Connect(
        played_acceleration, controller.get_desired_acceleration_input_port()
    )
    builder.Connect(robot_state, sequencer.get_robot_state_input_port())
    builder.Connect(robot_state, planner.get_robot_state_input_port())
    builder.Connect(
        plant.get_contact_results_output_port(),
        detector.get_contact_results_input_port(),
    )
    builder.Connect(
        plant.get_state_output_port(), detector.get_plant_state_input_port()
    )
    builder.Connect(desired, detector.get_commanded_state_input_port())
    builder.Connect(stuck, planner.get_stuck_input_port())
    builder.Connect(stuck, sequencer.get_stuck_input_port())
    builder.Connect(
        detector.get_x_f_output_port(), planner.get_x_f_input_port()
    )
    builder.Connect(
        sequencer.get_replan_request_output_port(),
        planner.get_replan_request_input_port(),
    )
    builder.Connect(
        planner.get_plan_output_port(), sequencer.get_plan_input_port()
    )


def _ExportPorts(builder, plant, handles, sequencer, detector, planner):
    """The dotted output ports of ReactionDiagram's docstring."""
    exported = {
        "robot.state": plant.get_state_output_port(handles.robot),
        "plant.state": plant.get_state_output_port(),
        "plant.contact_results": plant.get_contact_results_output_port(),
        "sequencer.desired_state": sequencer.get_desired_state_output_port(),
        "sequencer.phase": sequencer.get_phase_output_port(),
        "detector.stuck": detector.get_stuck_output_port(),
        "detector.x_f": detector.get_x_f_output_port(),
        "detector.diagnostics": detector.get_diagnostics_output_port(),
        "planner.plan": planner.get_plan_output_port(),
    }
    for name, port in exported.items():
        builder.ExportOutput(port, name)


def _AddLoggers(builder, plant, sequencer, detector, options) -> dict:
    """The signals a run's record reads, at ``options.log_period``."""
    signals = {
        "state": plant.get_state_output_port(),
        "command": sequencer.get_desired_state_output_port(),
        "diagnostics": detector.get_diagnostics_output_port(),
        "stuck": detector.get_stuck_output_port(),
    }
    loggers = {}
    for name, port in signals.items():
        loggers[name] = LogVectorOutput(port, builder, options.log_period)
        loggers[name].set_name(f"log_{name}")
    return loggers


def LoadReactionOptions(filename: str) -> ReactionOptions:
    """ReactionOptions from a YAML file (any subset of the fields; the rest
    keep their defaults), e.g. ``plant: {time_step: 0.002}`` or
    ``random_seed: 3``. Errors name the file."""
    text = LoadYamlText(filename)
    options = LoadTyped(ReactionOptions, text, filename, error=InputError)
    ValidateReactionOptions(options, filename)
    return options


# The ranges and choices of ReactionOptions' fields are declared beside
# each field (models/yaml_input.Range and OneOf, in ReactionOptions,
# VerdictConfig, SequencerOptions, SpeedSettings, DetectorConfig,
# SensorNoise and AttemptOptions) and checked by one walk (CheckValues).
# These are for what cannot carry metadata (pydrake's MultibodyPlantConfig)
# and, under "*", every other number: wider than any sensible run, narrow
# enough that a typo (a time step of 1 s, 10^6 repetitions, 10^4 knots)
# is refused before it runs for hours or exhausts memory.
OPTION_BOUNDS = {
    "*": (0.0, 1e6),
    "plant.time_step": (1e-5, 0.01),
    "plant.penetration_allowance": (1e-6, 0.1),
    "plant.stiction_tolerance": (1e-7, 0.1),
    "plant.sap_near_rigid_threshold": (0.0, 1e3),
}
OPTION_CHOICES = {
    "plant.contact_model": (
        "point",
        "hydroelastic",
        "hydroelastic_with_fallback",
    ),
    # Not "tamsi": it ignores the actuators' PD (diagrams/controller.py).
    "plant.discrete_contact_approximation": (
        "",
        "sap",
        "similar",
        "lagged",
    ),
    "plant.contact_surface_representation": ("polygon", "triangle"),
}


def ValidateReactionOptions(options: ReactionOptions, where="options"):
    """Raises InputError naming the first field of ``options`` that is not
    finite, out of its range (its field's Range, or OPTION_BOUNDS), or not
    one of its choices (its field's OneOf, or OPTION_CHOICES)."""
    CheckValues(
        options,
        where,
        bounds=OPTION_BOUNDS,
        choices=OPTION_CHOICES,
        error=InputError,
    )
