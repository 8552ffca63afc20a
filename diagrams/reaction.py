"""The reaction diagram: the robot tries the task in physics, notices that
it is stuck, plans an expressive attempt and performs it (paper Fig. 2).

    sequencer ──desired_state──► controller ──actuation──► plant
        ▲  ▲                                                 │
     plan  stuck ◄── detector ◄── contact_results, state ────┤
        │              │ x_f                                 │
     planner ◄─────────┴──────────── robot state ◄───────────┘

Everything the robot decides is a System in this Diagram. What the
environment does is applied by ``SimulateReaction`` between steps: the grasp
constraint holds the object while the closed gripper is at x_f (see
AddTaskPlant), and an optional ``give_way_time`` unlocks the object (or
makes the cup light).
"""

import dataclasses as dc
import logging

import numpy as np
from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role
from pydrake.math import RollPitchYaw
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from incapability.diagrams.io import FiniteOrNone
from incapability.diagrams.scene import (
    ApplyObjectVariant,
    MakePlanningScene,
    ObjectPose,
)
from incapability.diagrams.task_execution import (
    AddRobotController,
    AddTaskPlant,
    MakeNominalTask,
)
from incapability.models.scenario import Scenario
from incapability.systems.attempt_optimization import AttemptOptions
from incapability.systems.expressive_attempt_planner import (
    ExpressiveAttemptPlanner,
)
from incapability.systems.stuck_detection import DetectorConfig, SensorNoise
from incapability.systems.stuck_object_detector import (
    DIAGNOSTICS,
    StuckObjectDetector,
)
from incapability.systems.task_sequencer import TaskSequencer
from incapability.systems.task_sequencing import NominalTask, SequencerOptions

log = logging.getLogger(__name__)


@dc.dataclass
class ReactionOptions:
    """Everything that shapes a reaction run (defaults: the paper's)."""

    # Timing, repetitions and baseline.
    sequencer: SequencerOptions = dc.field(default_factory=SequencerOptions)
    # Thresholds of the stuck-object detector.
    detector: DetectorConfig = dc.field(default_factory=DetectorConfig)
    # Gaussian noise on what the detector measures (positions, object
    # velocity, contact force).
    noise: SensorNoise = dc.field(default_factory=SensorNoise)
    # Hyperparameters of the attempt optimization. The robot holds the
    # object, so the hand may turn by at most 0.1 rad (a turning hand
    # levers a grasped cup across the table).
    attempt: AttemptOptions = dc.field(
        default_factory=lambda: AttemptOptions(orientation_tolerance=0.1)
    )
    # How far beyond x_f the attempt keeps pressing toward x_d, m.
    press_distance: float = 0.015
    # When the object gives way (unlocks, or the cup turns light), s.
    give_way_time: float | None = None
    # How long to simulate after the reaction (or the task) is done, s.
    settle_time: float = 1.0
    # Longest simulated time, s.
    max_duration: float = 40.0
    # Period of the logged signals, s (50 Hz).
    log_period: float = 0.02


@dc.dataclass
class Reaction:
    """The built diagram and the handles a driver needs."""

    diagram: object
    plant: object
    scene_graph: object
    task_plant: object
    planning_scene: object
    nominal: NominalTask
    sequencer: TaskSequencer
    detector: StuckObjectDetector
    planner: ExpressiveAttemptPlanner
    state_logger: object
    command_logger: object
    diagnostics_logger: object
    stuck_logger: object
    visualizer: object | None
    X_WO: object
    # The options the diagram was built with, and the variant.
    options: ReactionOptions
    capable: bool


def MakeReactionDiagram(
    scenario: Scenario,
    *,
    capable: bool = False,
    options: ReactionOptions | None = None,
    baseline: str | None = None,
    meshcat=None,
    visualizer_prefix: str = "visualizer",
    plan_function=None,
) -> Reaction:
    """Builds the reaction diagram for ``scenario``.

    Args:
        capable: simulate the capable variant (the task succeeds).
        options: see ReactionOptions.
        baseline: None or "repeated-failure" (overrides options).
        meshcat: a Meshcat to visualize in (None in tests).
        plan_function: replaces the planner's PlanReaction (fault tests).
    """
    options = options or ReactionOptions()
    if baseline is not None:
        options = dc.replace(
            options, sequencer=dc.replace(options.sequencer, baseline=baseline)
        )
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    X_WO = ObjectPose(planning_scene, scenario)

    builder = DiagramBuilder()
    task_plant = AddTaskPlant(builder, scenario, capable=capable, X_WO=X_WO)
    plant, handles = task_plant.plant, task_plant.handles
    robot = handles.robot
    controller = AddRobotController(builder, plant, handles, nominal.q_s)
    sequencer = builder.AddNamedSystem(
        "sequencer",
        TaskSequencer(
            nominal=nominal,
            velocity_limits=_RobotVelocityLimits(plant, robot),
            options=options.sequencer,
        ),
    )
    detector = builder.AddNamedSystem(
        "detector",
        StuckObjectDetector(
            robot_model=handles.robot_model,
            object_body=plant.GetBodyByName(
                handles.object_body_name, handles.scene
            ),
            p_WO0=scenario.x_f,
            x_f=scenario.x_f,
            x_d=scenario.x_d,
            config=options.detector,
            noise=options.noise,
        ),
    )
    planner_kwargs = {}
    if plan_function is not None:
        planner_kwargs["plan_function"] = plan_function
    planner = builder.AddNamedSystem(
        "planner",
        ExpressiveAttemptPlanner(
            planning_scene=planning_scene,
            x_d=scenario.x_d,
            base_free=scenario.base_free,
            options=options.attempt,
            press_distance=options.press_distance,
            R_WT=RollPitchYaw(scenario.rpy_f).ToRotationMatrix(),
            **planner_kwargs,
        ),
    )
    robot_state = plant.get_state_output_port(robot)
    desired = sequencer.GetOutputPort("desired_state")
    builder.Connect(desired, controller.GetInputPort("desired_state"))
    builder.Connect(
        sequencer.GetOutputPort("desired_acceleration"),
        controller.GetInputPort("desired_acceleration"),
    )
    builder.Connect(robot_state, sequencer.GetInputPort("robot_state"))
    builder.Connect(robot_state, planner.GetInputPort("robot_state"))
    builder.Connect(
        plant.get_contact_results_output_port(),
        detector.GetInputPort("contact_results"),
    )
    builder.Connect(
        plant.get_state_output_port(), detector.GetInputPort("plant_state")
    )
    builder.Connect(desired, detector.GetInputPort("commanded_state"))
    stuck = detector.GetOutputPort("stuck")
    builder.Connect(stuck, planner.GetInputPort("stuck"))
    builder.Connect(stuck, sequencer.GetInputPort("stuck"))
    builder.Connect(detector.GetOutputPort("x_f"), planner.GetInputPort("x_f"))
    builder.Connect(
        sequencer.GetOutputPort("replan_request"),
        planner.GetInputPort("replan_request"),
    )
    builder.Connect(
        planner.GetOutputPort("plan"), sequencer.GetInputPort("plan")
    )

    builder.ExportOutput(robot_state, "robot.state")
    builder.ExportOutput(plant.get_state_output_port(), "plant.state")
    builder.ExportOutput(desired, "sequencer.desired_state")
    builder.ExportOutput(sequencer.GetOutputPort("phase"), "sequencer.phase")
    builder.ExportOutput(stuck, "detector.stuck")
    builder.ExportOutput(detector.GetOutputPort("x_f"), "detector.x_f")
    builder.ExportOutput(planner.GetOutputPort("plan"), "planner.plan")

    period = options.log_period
    state_logger = LogVectorOutput(
        plant.get_state_output_port(), builder, period
    )
    command_logger = LogVectorOutput(desired, builder, period)
    diagnostics_logger = LogVectorOutput(
        detector.GetOutputPort("diagnostics"), builder, period
    )
    stuck_logger = LogVectorOutput(stuck, builder, period)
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
    diagram = builder.Build()
    diagram.set_name(f"reaction_{scenario.name}")
    return Reaction(
        diagram=diagram,
        plant=plant,
        scene_graph=task_plant.scene_graph,
        task_plant=task_plant,
        planning_scene=planning_scene,
        nominal=nominal,
        sequencer=sequencer,
        detector=detector,
        planner=planner,
        state_logger=state_logger,
        command_logger=command_logger,
        diagnostics_logger=diagnostics_logger,
        stuck_logger=stuck_logger,
        visualizer=visualizer,
        X_WO=X_WO,
        options=options,
        capable=capable,
    )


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


# Version of the JSON written by `incapability simulate --log`; see README.
LOG_SCHEMA_VERSION = 1
# The grasp holds while the closed gripper's tool frame is this close to
# the object's grasp point, m.
_GRASP_RADIUS = 0.008


class _Environment:
    """What the world does between steps: the grasp constraint and the
    object giving way."""

    def __init__(self, reaction: Reaction, scenario, capable, options):
        self._r = reaction
        self._scenario = scenario
        self._variant = scenario.variant(capable)
        self._give_way_time = options.give_way_time
        self._gave_way = False
        self._grasp_active = False
        plant = reaction.plant
        handles = reaction.task_plant.handles
        self._tool = handles.robot_model.ee_frame
        self._object = plant.GetBodyByName(
            handles.object_body_name, handles.scene
        )
        self._p_BG = reaction.X_WO.inverse() @ np.asarray(scenario.x_f)
        self.grasp_changes: list[tuple[float, bool]] = []
        self.give_way_at: float | None = None
        self._approach_end = reaction.sequencer.initial_trajectory().end_time()

    def Start(self, context):
        r = self._r
        plant_context = r.plant.GetMyMutableContextFromRoot(context)
        r.plant.SetPositions(
            plant_context,
            r.task_plant.handles.robot,
            r.nominal.Opened(r.nominal.q_s),
        )
        ApplyObjectVariant(
            r.plant, plant_context, r.task_plant.handles, self._variant
        )
        if r.task_plant.grasp_constraint is not None:
            r.plant.SetConstraintActiveStatus(
                plant_context, r.task_plant.grasp_constraint, False
            )

    def Step(self, context):
        r = self._r
        t = context.get_time()
        plant_context = r.plant.GetMyMutableContextFromRoot(context)
        if r.task_plant.grasp_constraint is not None:
            phase = r.diagram.GetOutputPort("sequencer.phase").Eval(context)
            q_cmd = r.diagram.GetOutputPort("sequencer.desired_state").Eval(
                context
            )
            closed = np.all(
                np.abs(q_cmd[r.nominal.fingers] - r.nominal.gripper_command)
                < 1e-3
            )
            p_WT = self._tool.CalcPoseInWorld(plant_context).translation()
            p_WG = self._object.EvalPoseInWorld(plant_context) @ self._p_BG
            near = np.linalg.norm(p_WT - p_WG) < _GRASP_RADIUS
            active = phase != "approach" and closed and near
            if phase == "approach" and closed and near:
                # The gripper has closed at x_f: the grasp holds from here.
                active = t >= self._approach_end - 1e-9
            if active != self._grasp_active:
                r.plant.SetConstraintActiveStatus(
                    plant_context, r.task_plant.grasp_constraint, active
                )
                self._grasp_active = active
                self.grasp_changes.append((t, active))
        if (
            self._give_way_time is not None
            and not self._gave_way
            and t >= self._give_way_time
        ):
            self._gave_way = True
            self.give_way_at = t
            handles = r.task_plant.handles
            if handles.object_joint_name is not None:
                r.plant.GetJointByName(handles.object_joint_name).Unlock(
                    plant_context
                )
            if self._scenario.capable.mass is not None:
                self._object.SetMass(plant_context, self._scenario.capable.mass)
            log.info(
                "t = %.3f s: the %s gives way", t, handles.object_body_name
            )


def SimulateReaction(
    scenario: Scenario,
    *,
    capable: bool = False,
    options: ReactionOptions | None = None,
    baseline: str | None = None,
    meshcat=None,
    visualizer_prefix: str = "visualizer",
    plan_function=None,
    step: float = 0.01,
    realtime_rate: float = 0.0,
    should_stop=None,
):
    """Builds and runs the reaction diagram until the reaction (or the task)
    is done and ``settle_time`` has passed. Returns (reaction, context,
    environment). With ``meshcat``, the run is shown there (and recorded if
    the Meshcat is recording, see diagrams/recording.py); ``realtime_rate``
    paces the simulation for live viewing (0: as fast as possible).
    ``should_stop()`` is polled between steps; when it returns True the run
    ends with KeyboardInterrupt (a Ctrl-C that lands inside a solver could
    otherwise be taken for a solver failure)."""
    options = options or ReactionOptions()
    reaction = MakeReactionDiagram(
        scenario,
        capable=capable,
        options=options,
        baseline=baseline,
        meshcat=meshcat,
        visualizer_prefix=visualizer_prefix,
        plan_function=plan_function,
    )
    simulator = Simulator(reaction.diagram)
    simulator.set_target_realtime_rate(realtime_rate)
    context = simulator.get_mutable_context()
    environment = _Environment(reaction, scenario, capable, reaction.options)
    environment.Start(context)
    simulator.Initialize()
    sequencer_context = reaction.sequencer.GetMyContextFromRoot(context)
    t = 0.0
    while t < options.max_duration:
        if should_stop is not None and should_stop():
            raise KeyboardInterrupt
        t = min(t + step, options.max_duration)
        simulator.AdvanceTo(t)
        environment.Step(context)
        s = reaction.sequencer.sequencer_state(sequencer_context)
        done_at = s.log[-1].start
        if s.phase == "resumed":
            done_at = s.trajectory.end_time()
        if (
            s.phase in ("hold", "resumed")
            and t >= done_at + options.settle_time
        ):
            break
    return reaction, context, environment


def ReactionLog(
    scenario: Scenario, reaction: Reaction, context, environment: _Environment
) -> dict:
    """The documented JSON of a reaction run (schema in the README)."""
    plant = reaction.plant
    handles = reaction.task_plant.handles
    robot = handles.robot
    states = reaction.state_logger.FindLog(context)
    commands = reaction.command_logger.FindLog(context)
    diagnostics = reaction.diagnostics_logger.FindLog(context)
    times = states.sample_times()
    scratch = plant.CreateDefaultContext()
    body = plant.GetBodyByName(handles.object_body_name, handles.scene)
    tool = handles.robot_model.ee_frame
    plant.SetPositionsAndVelocities(scratch, states.data()[:, 0])
    p_BG = body.EvalPoseInWorld(scratch).inverse() @ np.asarray(scenario.x_f)
    positions, object_positions, tool_positions = [], [], []
    for i in range(len(times)):
        plant.SetPositionsAndVelocities(scratch, states.data()[:, i])
        positions.append(plant.GetPositions(scratch, robot))
        object_positions.append(body.EvalPoseInWorld(scratch) @ p_BG)
        tool_positions.append(tool.CalcPoseInWorld(scratch).translation())
    object_positions = np.array(object_positions)
    tool_positions = np.array(tool_positions)
    sequencer = reaction.sequencer.sequencer_state(
        reaction.sequencer.GetMyContextFromRoot(context)
    )
    memory = reaction.detector.memory(
        reaction.detector.GetMyContextFromRoot(context)
    )
    plans = reaction.planner.plans(
        reaction.planner.GetMyContextFromRoot(context)
    )[1:]
    end = context.get_time()
    phases = [
        {
            "name": p.name,
            "start": p.start,
            "end": end if p.end is None else p.end,
        }
        for p in sequencer.log
    ]
    reacting = np.zeros(len(times), dtype=bool)
    for p in phases:
        if p["name"].startswith(("attempt", "rewind")):
            reacting |= (times >= p["start"]) & (times <= p["end"])
    x_f = memory.x_f
    drift = None
    if x_f is not None and reacting.any():
        drift = float(
            np.max(np.linalg.norm(tool_positions[reacting] - x_f, axis=1))
        )
    return {
        "schema_version": LOG_SCHEMA_VERSION,
        "task": scenario.name,
        "variant": "capable" if reaction.capable else "incapable",
        "baseline": reaction.options.sequencer.baseline,
        **reaction.planning_scene.robot.LogFields(),
        "object_body": handles.object_body_name,
        "times": [float(t) for t in times],
        "positions": [[float(v) for v in q] for q in positions],
        "commanded_positions": [
            [float(v) for v in x[: plant.num_positions(robot)]]
            for x in commands.data().T
        ],
        "object_positions": [[float(v) for v in p] for p in object_positions],
        "ee_positions": [[float(v) for v in p] for p in tool_positions],
        "detector": {
            "names": list(DIAGNOSTICS),
            "values": [[float(v) for v in d] for d in diagnostics.data().T],
            "stuck": [
                bool(v > 0.5)
                for v in reaction.stuck_logger.FindLog(context).data()[0]
            ],
        },
        "detection_time": FiniteOrNone(memory.detection_time),
        "release_time": FiniteOrNone(memory.release_time),
        "x_f": None if x_f is None else [float(v) for v in x_f],
        "x_f_scenario": [float(v) for v in scenario.x_f],
        "x_d": [float(v) for v in scenario.x_d],
        "plans": [
            {
                "plan_id": p.plan_id,
                "repetition": p.repetition,
                "success": p.success,
                "fallback": p.fallback,
                "status": p.status,
                "xi_0_source": p.xi_0_source,
                "planning_time_s": p.planning_time_s,
                "knots": [[float(v) for v in q] for q in p.knots],
            }
            for p in plans
        ],
        "phases": phases,
        "give_way_time": FiniteOrNone(
            np.nan
            if environment.give_way_at is None
            else environment.give_way_at
        ),
        "grasp_changes": [[t, bool(a)] for t, a in environment.grasp_changes],
        "max_ee_drift_attempt": drift,
        "max_object_displacement": float(
            np.max(
                np.linalg.norm(object_positions - object_positions[0], axis=1)
            )
        ),
        "final_ee_error": float(
            np.linalg.norm(tool_positions[-1] - scenario.x_d)
        ),
        "sim_time": end,
    }
