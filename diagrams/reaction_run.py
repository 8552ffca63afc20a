"""Running the reaction diagram, and the typed record of a run.

``SimulateReaction(diagram)`` runs a ReactionDiagram with a plain
``Simulator`` whose monitor ends the run once the reaction (or the task) is
done and ``settle_time`` has passed, and polls ``should_stop`` (Ctrl-C).
What happened is read afterwards from the context alone: the loggers'
samples, the sequencer's phase log, the detector's memory, the planner's
plans and the lock's release time, into a ``ReactionRun``;
``JudgeRun(run)`` then says whether the run did what it was built to do
(a ``RunVerdict``, whose ``exit_code`` ``incapability simulate`` returns).
"""

import dataclasses as dc
import enum
import logging
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus

from incapability.diagrams import approach
from incapability.diagrams.reaction import (
    MakeReactionDiagram,
    ReactionDiagram,
    VerdictConfig,
)
from incapability.models import InputError
from incapability.models.robot import RobotConfig
from incapability.systems.kinematics import PointsInBody, PoseVector
from incapability.systems.reaction_planning import AttemptPlan
from incapability.systems.task_sequencing import REACTING, Phase, PhaseRecord

_log = logging.getLogger(__name__)


class SimulationFailed(InputError):
    """Drake stopped the simulation (a model it cannot step: a massless
    link, a solver failure); the message names the time and the cause."""


def FiniteOrNone(x) -> float | None:
    """``x`` as a float, or None if it is None or not finite (a log
    writes an unset time, NaN in a port, as null)."""
    return None if x is None or not np.isfinite(x) else float(x)


@dc.dataclass
class ReactionRun:
    """What one run of the reaction diagram did (world frame, SI units).
    Samples are at the loggers' period. Every output (the simulate log,
    plots, recordings, videos, the report, study materials, bench jobs)
    reads a run through this record; ``LoadReactionRun``
    (diagrams/outputs/reaction_log.py) reads one back from its JSON log,
    without the fields a log does not keep (``plant_states``)."""

    task: str
    # "incapable" or "capable".
    variant: str
    # None, or the baseline played ("repeated-failure").
    baseline: str | None
    # The robot's resolved description (its model, frames, packages).
    robot: RobotConfig
    # What a log records of the robot so that a reader can rebuild it
    # (RobotModel.LogFields; a log of schema 1 has none: the PR2-like).
    robot_fields: dict
    # Sample times, s.
    times: np.ndarray
    # The whole plant's state per sample, (N, nq + nv); None for a run read
    # from its log (a log keeps the robot's positions and object's poses).
    plant_states: np.ndarray | None
    # The robot's positions and commanded positions per sample, (N, nq_r).
    positions: np.ndarray
    commanded_positions: np.ndarray
    # The end-effector, and the object point that started at x_f, (N, 3).
    ee_positions: np.ndarray
    object_positions: np.ndarray
    # The object body's pose per sample, [qw qx qy qz x y z], (N, 7); None
    # for a log of schema 1.
    object_poses: np.ndarray | None
    # The end-effector in the object's frame, (N, 3): its change is slip;
    # None for a log of schema 1.
    ee_in_object: np.ndarray | None
    # The detector's diagnostics (DIAGNOSTICS) and stuck flag per sample.
    diagnostic_names: list[str]
    diagnostics: np.ndarray
    stuck: np.ndarray
    # The sequencer's phases (the last one ends at sim_time).
    phases: list[PhaseRecord]
    # Every plan the planner made, in order.
    plans: list[AttemptPlan]
    detection_time: float | None
    release_time: float | None
    # The measured failure point (None if never stuck), and the scenario's.
    x_f: np.ndarray | None
    x_f_scenario: np.ndarray
    x_d: np.ndarray
    # When the object's lock let go (None if it did not, or there is none).
    lock_release_time: float | None
    sim_time: float
    wall_time: float
    # Whether the reaction (or the task) was done when the run ended; False:
    # it reached options.max_duration first and was cut short.
    finished: bool = True
    # What the scene was given so that the grasp holds, one sentence each
    # (diagrams/scene.py, GiveGraspContactProperties).
    scene_changes: list[str] = dc.field(default_factory=list)
    # What is wrong with the task though it was simulated, one sentence each
    # (an approach that runs into the object: diagrams/approach.py).
    warnings: list[str] = dc.field(default_factory=list)
    # Why the detector fired: each signal against its threshold (empty if
    # it did not; systems/stuck_detection.py, ExplainDetection).
    detection_reason: str = ""

    def Windows(self, kinds=REACTING) -> list[tuple[float, float]]:
        """(start, end) of the phases of ``kinds`` (a Phase or a tuple of
        them; the attempts and rewinds by default), adjacent ones merged,
        in order."""
        kinds = (kinds,) if isinstance(kinds, Phase) else tuple(kinds)
        windows = []
        for p in self.phases:
            if p.kind not in kinds:
                continue
            if windows and abs(windows[-1][1] - p.start) < 1e-9:
                windows[-1] = (windows[-1][0], p.end)
            else:
                windows.append((p.start, p.end))
        return windows

    def InWindows(self, kinds=REACTING) -> np.ndarray:
        """Mask of the samples inside the phases of ``kinds`` (Windows)."""
        mask = np.zeros(len(self.times), dtype=bool)
        for start, end in self.Windows(kinds):
            mask |= (self.times >= start) & (self.times <= end)
        return mask

    def reacting(self) -> np.ndarray:
        """Mask of the samples during attempt and rewind phases."""
        return self.InWindows(REACTING)

    def PositionsAt(self, t: float) -> np.ndarray:
        """The robot's positions at the sample nearest to time ``t``."""
        return self.positions[int(np.argmin(np.abs(self.times - t)))]

    def FailurePoint(self) -> np.ndarray:
        """The x_f an output shows: the measured one (where the detector
        found the hand stuck), or the scenario's if it never was."""
        return self.x_f_scenario if self.x_f is None else self.x_f

    def max_ee_drift_attempt(self) -> float | None:
        """Largest distance of the end-effector from the measured x_f during
        the attempts and rewinds, m (None without them)."""
        mask = self.reacting()
        if self.x_f is None or not mask.any() or self.baseline is not None:
            return None
        return float(
            np.max(np.linalg.norm(self.ee_positions[mask] - self.x_f, axis=1))
        )

    def max_slip_attempt(self) -> float | None:
        """Largest motion of the end-effector in the object's frame during
        the attempts and rewinds, from where it was when they began, m."""
        mask = self.reacting()
        if (
            self.ee_in_object is None
            or not mask.any()
            or self.baseline is not None
        ):
            return None
        inside = self.ee_in_object[mask]
        return float(np.max(np.linalg.norm(inside - inside[0], axis=1)))

    def max_object_displacement(self, *, attempts_only=False) -> float:
        """Largest displacement of the object point that started at x_f,
        over the run (or only during the attempts and rewinds), m."""
        p = self.object_positions
        if attempts_only and self.reacting().any():
            p = p[self.reacting()]
        return float(
            np.max(np.linalg.norm(p - self.object_positions[0], axis=1))
        )

    def final_ee_error(self) -> float:
        """Distance of the end-effector from x_d at the end, m."""
        return float(np.linalg.norm(self.ee_positions[-1] - self.x_d))


# How often (simulated time, s) SimulateReaction looks at the sequencer
# while the run's end is not yet in sight.
CHECK_PERIOD = 0.1


def ReactionDoneTime(diagram: ReactionDiagram, context) -> float | None:
    """When the run can end if the sequencer stays in its current phase:
    ``settle_time`` after the hold began (or the resumed task's end); None
    while it neither holds nor has resumed."""
    sequencer = diagram.sequencer()
    s = sequencer.sequencer_state(sequencer.GetMyContextFromRoot(context))
    if s.kind not in (Phase.HOLD, Phase.RESUMED):
        return None
    done_at = (
        s.trajectory.end_time() if s.kind is Phase.RESUMED else s.log[-1].start
    )
    return done_at + diagram.options.settle_time


def ReactionDone(diagram: ReactionDiagram, context) -> bool:
    """Whether the run can end: the sequencer holds (or has resumed and
    finished the task) and ``settle_time`` has passed since."""
    done_at = ReactionDoneTime(diagram, context)
    return done_at is not None and context.get_time() >= done_at


def SimulateReaction(
    diagram: ReactionDiagram,
    *,
    should_stop=None,
    realtime_rate: float = 0.0,
) -> ReactionRun:
    """Runs ``diagram`` with a plain Simulator until the reaction is done
    (see ReactionDone) or ``options.max_duration``; returns its record.

    The run ends at the first plant step at which ReactionDone holds, as a
    monitor called after every step would end it, but the monitor is only
    installed once the end is less than CHECK_PERIOD away: before, the
    sequencer is looked at every CHECK_PERIOD of simulated time (no run can
    end between two looks, since ``settle_time`` ≥ CHECK_PERIOD; a shorter
    settle time keeps the monitor on throughout).

    Args:
        should_stop: polled after every step near the end and every
            CHECK_PERIOD before; when it returns True the run ends with
            KeyboardInterrupt (a Ctrl-C that lands inside a solver could
            otherwise be taken for a solver failure).
        realtime_rate: paces the run for live viewing (0: at full speed).
    """
    simulator = Simulator(diagram)
    simulator.set_target_realtime_rate(realtime_rate)
    context = simulator.get_context()
    max_duration = diagram.options.max_duration
    check = min(CHECK_PERIOD, diagram.options.settle_time)
    stopped = []

    def Stop() -> bool:
        if should_stop is not None and should_stop():
            stopped.append(True)
        return bool(stopped)

    def Monitor(expected_done_at):
        def Check(context):
            if Stop():
                return EventStatus.ReachedTermination(diagram, "interrupted")
            if ReactionDone(diagram, context):
                return EventStatus.ReachedTermination(diagram, "reaction done")
            if ReactionDoneTime(diagram, context) != expected_done_at:
                return EventStatus.ReachedTermination(diagram, "look again")
            return EventStatus.Succeeded()

        return Check

    start = time.perf_counter()
    try:
        simulator.Initialize()
        while not (Stop() or ReactionDone(diagram, context)):
            t = context.get_time()
            if t >= max_duration:
                break
            done_at = ReactionDoneTime(diagram, context)
            if check < 1e-3 or (done_at is not None and done_at <= t + check):
                # The end is near (or the settle time too short to look
                # less often): look after every step.
                simulator.set_monitor(Monitor(done_at))
                simulator.AdvanceTo(max_duration)
                simulator.clear_monitor()
            else:
                simulator.AdvanceTo(min(t + check, max_duration))
    except RuntimeError as e:
        if stopped:
            raise KeyboardInterrupt from None
        t = simulator.get_context().get_time()
        first = str(e).strip().splitlines()[0] if str(e).strip() else ""
        raise SimulationFailed(
            f"{diagram.scenario.name}: the simulation failed at t = "
            f"{t:.3f} s (robot "
            f"{diagram.planning_scene.robot.config.name!r}): "
            f"{first or type(e).__name__}"
        ) from e
    if stopped:
        raise KeyboardInterrupt
    return MakeReactionRun(
        diagram,
        simulator.get_context(),
        wall_time=time.perf_counter() - start,
    )


def RunReaction(scenario, **kwargs) -> ReactionRun:
    """MakeReactionDiagram(scenario, **kwargs) then SimulateReaction; the
    keywords ``should_stop`` and ``realtime_rate`` go to the run."""
    run_kwargs = {
        k: kwargs.pop(k)
        for k in ("should_stop", "realtime_rate")
        if k in kwargs
    }
    try:
        diagram = MakeReactionDiagram(scenario, **kwargs)
    except RuntimeError as e:
        first = str(e).strip().splitlines()[0] if str(e).strip() else ""
        raise SimulationFailed(
            f"{scenario.name}: Drake could not build the reaction diagram "
            f"(robot {scenario.robot}): {first or type(e).__name__}"
        ) from e
    return SimulateReaction(diagram, **run_kwargs)


def MakeReactionRun(
    diagram: ReactionDiagram, context, *, wall_time: float = 0.0
) -> ReactionRun:
    """The record of the run that ``context`` (the diagram's root context)
    has reached."""
    plant = diagram.plant()
    handles = diagram.task_plant.handles
    robot_model = handles.robot_model
    scenario = diagram.scenario
    states = diagram.logger("state").FindLog(context)
    commands = diagram.logger("command").FindLog(context)
    diagnostics = diagram.logger("diagnostics").FindLog(context)
    stuck = diagram.logger("stuck").FindLog(context)
    # The object point that started at x_f, as the detector saw it.
    object_points = diagram.logger("object_point").FindLog(context)
    times = states.sample_times()
    data = states.data().T
    scratch = plant.CreateDefaultContext()
    body = plant.GetBodyByName(handles.object_body_name, handles.scene)
    positions, ee, poses = [], [], []
    for x in data:
        plant.SetPositionsAndVelocities(scratch, x)
        positions.append(plant.GetPositions(scratch, handles.robot))
        ee.append(robot_model.ee_frame.CalcPoseInWorld(scratch).translation())
        poses.append(PoseVector(body.EvalPoseInWorld(scratch)))
    sequencer = diagram.sequencer()
    s = sequencer.sequencer_state(sequencer.GetMyContextFromRoot(context))
    end = context.get_time()
    phases = [p if p.end is not None else dc.replace(p, end=end) for p in s.log]
    detector = diagram.detector()
    memory = detector.memory(detector.GetMyContextFromRoot(context))
    planner = diagram.planner()
    plans = planner.plans(planner.GetMyContextFromRoot(context))[1:]
    lock = diagram.lock()
    n_q = plant.num_positions(handles.robot)
    return ReactionRun(
        scene_changes=list(diagram.task_plant.contact_notes),
        warnings=list(diagram.warnings),
        task=scenario.name,
        variant="capable" if diagram.capable else "incapable",
        baseline=diagram.options.sequencer.baseline,
        robot=diagram.planning_scene.robot.config,
        robot_fields=diagram.planning_scene.robot.LogFields(),
        times=np.asarray(times),
        plant_states=data,
        positions=np.array(positions),
        commanded_positions=commands.data().T[:, :n_q],
        ee_positions=np.array(ee),
        object_positions=object_points.data().T.copy(),
        object_poses=np.array(poses),
        ee_in_object=PointsInBody(ee, poses),
        diagnostic_names=list(detector.diagnostic_names()),
        diagnostics=diagnostics.data().T,
        stuck=stuck.data()[0] > 0.5,
        phases=phases,
        plans=plans,
        detection_time=FiniteOrNone(memory.detection_time),
        detection_reason=memory.reason,
        release_time=FiniteOrNone(memory.release_time),
        x_f=None if memory.x_f is None else np.asarray(memory.x_f),
        x_f_scenario=np.asarray(scenario.x_f, dtype=float),
        x_d=np.asarray(scenario.x_d, dtype=float),
        lock_release_time=(
            None
            if lock is None
            else lock.ReleaseTime(lock.GetMyContextFromRoot(context))
        ),
        sim_time=end,
        wall_time=wall_time,
        finished=ReactionDone(diagram, context),
    )


class Outcome(enum.Enum):
    """What a run did, judged against what it was built to do (README,
    "What simulate reports"). The value is the exit status of
    ``incapability simulate``."""

    # Incapable: stuck at x_f, the attempts played, the reaction finished;
    # capable: the task done, the hand at x_d.
    AS_DESIGNED = 0
    # The hand never came within reach_tolerance of the scenario's x_f
    # (an arm that cannot hold itself up, or cannot get there).
    NEVER_REACHED_X_F = 3
    # The detector declared the task stuck, but at a point far from the
    # scenario's x_f (the hand lagging its command elsewhere).
    X_F_FAR = 4
    # Incapable: the hand reached x_f but the task was never detected as
    # stuck (the object moved, or nothing held it).
    NOT_STUCK = 5
    # Capable: the run ended with the hand away from x_d.
    AWAY_FROM_X_D = 6
    # The run reached options.max_duration before it was done.
    CUT_SHORT = 7

    @property
    def exit_code(self) -> int:
        return self.value


@dc.dataclass
class RunVerdict:
    """JudgeRun's verdict: the outcome first in Outcome's order of
    diagnosis, every outcome that applies, and the numbers behind them."""

    outcome: Outcome
    # Every outcome that applies (empty: as designed), most telling first.
    problems: list[Outcome]
    # Closest approach of the hand to the scenario's x_f, m.
    closest_to_x_f: float
    # Detected x_f minus the scenario's, m (None: never stuck).
    x_f_error: float | None
    # Distance of the hand from x_d at the end, m.
    final_ee_error: float
    # One line per problem, saying by how much.
    messages: list[str]

    @property
    def exit_code(self) -> int:
        return self.outcome.exit_code

    def Describe(self) -> str:
        if not self.problems:
            return "verdict: as designed"
        return f"verdict: {self.outcome.name.lower()}: " + "; ".join(
            self.messages
        )

    def ToJson(self) -> dict:
        return {
            "outcome": self.outcome.name.lower(),
            "exit_code": self.exit_code,
            "problems": [p.name.lower() for p in self.problems],
            "closest_to_x_f": self.closest_to_x_f,
            "x_f_error": self.x_f_error,
            "final_ee_error": self.final_ee_error,
            "messages": list(self.messages),
        }


def JudgeRun(
    run: ReactionRun, config: VerdictConfig | None = None
) -> RunVerdict:
    """Whether ``run`` (simulated, or read back with LoadReactionRun) did
    what its variant was built to do, and if not, what went wrong
    (Outcome), each with its number. Problems are listed in the order of
    Outcome: a hand that never reached x_f explains a far x_f, which
    explains no reaction, and so on."""
    config = config or VerdictConfig()
    ee = np.asarray(run.ee_positions, dtype=float).reshape(-1, 3)
    x_f_scenario = np.asarray(run.x_f_scenario, dtype=float)
    x_d = np.asarray(run.x_d, dtype=float)
    x_f = None if run.x_f is None else np.asarray(run.x_f, dtype=float)
    closest = float(np.min(np.linalg.norm(ee - x_f_scenario, axis=1)))
    x_f_error = (
        None if x_f is None else float(np.linalg.norm(x_f - x_f_scenario))
    )
    final = float(np.linalg.norm(ee[-1] - x_d))
    found = {}
    if closest > config.reach_tolerance:
        # An approach that runs into the object (diagrams/approach.py) is
        # the likelier cause when the run was warned of one.
        hint = (
            "its approach runs into the scene (see the warning above)"
            if any(approach.FINDING in w for w in run.warnings)
            else "can the arm hold itself there? (incapability tasks "
            "--strength)"
        )
        found[Outcome.NEVER_REACHED_X_F] = (
            f"the hand never reached x_f: it came within "
            f"{1000 * closest:.0f} mm of it (tolerance "
            f"{1000 * config.reach_tolerance:.0f} mm); {hint}"
        )
    incapable = run.variant == "incapable"
    if x_f_error is not None and x_f_error > config.x_f_tolerance:
        found[Outcome.X_F_FAR] = (
            f"stuck detected at {np.round(x_f, 3).tolist()}, "
            f"{1000 * x_f_error:.0f} mm from the scenario's x_f "
            f"{np.round(x_f_scenario, 3).tolist()}"
        )
    if incapable and run.detection_time is None:
        found[Outcome.NOT_STUCK] = (
            "never detected as stuck (the object moved at most "
            f"{1000 * run.max_object_displacement():.0f} mm)"
        )
    if not incapable and final > config.goal_tolerance:
        found[Outcome.AWAY_FROM_X_D] = (
            f"the capable run ended {1000 * final:.0f} mm from x_d "
            f"(tolerance {1000 * config.goal_tolerance:.0f} mm)"
        )
    if not run.finished:
        found[Outcome.CUT_SHORT] = (
            f"cut short at {run.sim_time:.1f} s of simulated time "
            "before the reaction (or the task) was done"
        )
    problems = [o for o in Outcome if o in found]
    verdict = RunVerdict(
        outcome=problems[0] if problems else Outcome.AS_DESIGNED,
        problems=problems,
        closest_to_x_f=closest,
        x_f_error=x_f_error,
        final_ee_error=final,
        messages=[found[o] for o in problems],
    )
    if problems:
        _log.warning("%s (%s): %s", run.task, run.variant, verdict.Describe())
    return verdict
