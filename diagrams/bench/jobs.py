"""One benchmark job, run in this process: plan a task, or simulate one of
its variants, and measure it.

A job is plain data (a dict, JSON-ready) and so is its result, so that it
can cross a process or a Dask cluster; each job builds its own plants.
``RunJob`` raises on a broken task; worker.py turns that into a failed row.
"""

import dataclasses as dc
import time

import numpy as np

from incapability.diagrams.bench.results import EmptyRow
from incapability.diagrams.studies.goal_observer import (
    CANDIDATES,
    Candidate,
    InferGoal,
)
from incapability.diagrams.studies.legibility_observer import (
    Legibility,
    SeenPath,
)
from incapability.models.scenario import LoadScenario

# A capable run succeeds when the hand ends this close to x_d, m, ...
CAPABLE_TOLERANCE = 0.03
# ... and the object followed by at least this fraction of |x_d − x_f|.
CAPABLE_MIN_FRACTION = 0.5
# An incapable run fails in physics when the object moved less than this
# fraction of |x_d − x_f|.
INCAPABLE_MAX_FRACTION = 0.25
# Job kinds that only tests use: a job that hangs, raises, or kills its
# process (the runner must turn each into a row).
TEST_KINDS = ("hang", "raise", "exit")


def _Unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def ObserverCandidates(task: str, attempt: str, displacement) -> list:
    """The goal observer's candidates for a task, the true goal first: the
    paper's Table 1 for a built-in task; for a generated one, its attempt
    (direction u = x_d − x_f), the opposite motion, the two motions across
    it (either way) and "no intended motion", in the spirit of Table 1."""
    if task in CANDIDATES:
        return CANDIDATES[task]
    u = _Unit(displacement)
    helper = np.array([0.0, 0.0, 1.0])
    if abs(u @ helper) > 0.9:
        helper = np.array([1.0, 0.0, 0.0])
    a = _Unit(np.cross(helper, u))
    b = np.cross(u, a)
    return [
        Candidate(attempt, [u]),
        Candidate("the opposite motion", [-u]),
        Candidate("a motion across it", [a, -a]),
        Candidate("a motion across it, the other way", [b, -b]),
        Candidate("sense the object", []),
    ]


def JobScenario(job: dict):
    return LoadScenario(job["task"], robot=job.get("robot"))


def RunPlanJob(job: dict) -> dict:
    """``incapability plan`` on the task (its options: the reaction's rule,
    so an open-hand push holds its hand's turn as ``simulate`` does),
    measured like the paper's Sec. 4 comparison (MeasureAttempt) and read
    by the goal observer."""
    from incapability.diagrams.outputs.plan_json import AttemptToJson
    from incapability.diagrams.planning import MakeAttemptProblem
    from incapability.diagrams.reaction import (
        AttemptOptionsFor,
        ReactionOptions,
    )
    from incapability.diagrams.studies.comparison import MeasureAttempt
    from incapability.systems.attempt_optimization import PlanAttempt

    scenario = JobScenario(job)
    options = AttemptOptionsFor(scenario, ReactionOptions())
    problem = MakeAttemptProblem(scenario)
    result = PlanAttempt(problem, options)
    measure = MeasureAttempt(scenario.name, problem, options, result)
    row = EmptyRow(job)
    row.update(
        plan_success=bool(result.success),
        plan_status=result.status,
        plan_time_s=float(result.solve_time_s),
        base_motion_m=measure.magnitude["base"],
        shoulder_motion_m=measure.magnitude["shoulder"],
        elbow_motion_m=measure.magnitude["elbow"],
        mean_cos=measure.mean_alignment,
        plan_ee_drift_m=measure.max_ee_drift,
    )
    if result.success:
        candidates = ObserverCandidates(
            job["builtin"] or "", scenario.attempt, scenario.displacement
        )
        inference = InferGoal(result.displacements, candidates)
        legible = Legibility(
            SeenPath(problem.planning_scene.robot.PointPaths(result.knots)),
            candidates,
            reach=float(np.linalg.norm(scenario.displacement)),
        )
        row.update(
            observer_top1=bool(inference.ranks[0] == 1),
            observer_p=float(inference.probabilities[0]),
            legibility_top1=bool(legible.ranks[0] == 1),
            legibility_p=float(legible.probabilities[0]),
        )
    return {
        "row": row,
        "plan": AttemptToJson(scenario, problem, options, result),
    }


def RunReactionJob(job: dict) -> dict:
    """``incapability simulate`` of the task's variant, measured."""
    from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
    from incapability.diagrams.reaction import ReactionOptions
    from incapability.diagrams.reaction_run import FiniteOrNone, RunReaction
    from incapability.diagrams.studies.report import (
        ObservedDisplacements,
        ObservedLegibility,
    )
    from incapability.systems.task_sequencing import Phase

    scenario = JobScenario(job)
    capable = job["variant"] == "capable"
    options = dc.replace(
        ReactionOptions(), max_duration=job.get("max_duration", 40.0)
    )
    run = RunReaction(scenario, capable=capable, options=options)
    row = EmptyRow(job)
    detected = run.detection_time is not None
    task_start = next(
        (p.start for p in run.phases if p.kind is Phase.TASK), None
    )
    approach_error = None
    if task_start is not None:
        i = int(np.argmin(np.abs(run.times - task_start)))
        approach_error = float(
            np.linalg.norm(run.ee_positions[i] - np.asarray(scenario.x_f))
        )
    span = float(np.linalg.norm(scenario.displacement))
    moved = run.max_object_displacement()
    row.update(
        detected=detected,
        latency_s=(
            run.detection_time - task_start
            if detected and task_start is not None
            else None
        ),
        approach_error_m=approach_error,
        object_moved_m=moved,
        final_error_m=run.final_ee_error(),
        sim_time_s=run.sim_time,
    )
    if capable:
        row["physics_ok"] = bool(
            not detected
            and moved >= CAPABLE_MIN_FRACTION * span
            and run.final_ee_error() <= CAPABLE_TOLERANCE
        )
    else:
        row.update(
            hand_drift_m=FiniteOrNone(run.max_ee_drift_attempt()),
            slip_m=FiniteOrNone(run.max_slip_attempt()),
            physics_ok=bool(moved < INCAPABLE_MAX_FRACTION * span),
        )
        if run.Windows(Phase.ATTEMPT):
            candidates = ObserverCandidates(
                job["builtin"] or "",
                scenario.attempt,
                scenario.displacement,
            )
            inference = InferGoal(list(ObservedDisplacements(run)), candidates)
            row.update(
                observer_top1=bool(inference.ranks[0] == 1),
                observer_p=float(inference.probabilities[0]),
                legibility_p=ObservedLegibility(
                    run, scenario.name, candidates=candidates
                ),
            )
    # The log is the run's file format, written by the worker.
    return {"row": row, "log": ReactionRunToJson(run)}


def RunJob(job: dict) -> dict:
    """Runs one job in this process; returns {"row": ..., and "plan" or
    "log"}. Raises whatever the task raises."""
    kind = job.get("kind", "task")
    if kind == "hang":
        time.sleep(1e6)
    if kind == "raise":
        raise RuntimeError("injected failure (a test job of kind 'raise')")
    if kind == "exit":
        import os

        os._exit(3)
    start = time.perf_counter()
    if job["variant"] == "plan":
        result = RunPlanJob(job)
    else:
        result = RunReactionJob(job)
    result["row"]["wall_time_s"] = time.perf_counter() - start
    return result
