"""A ReactionRun made by hand, for the outputs' tests that need a run of a
given shape rather than a simulated one (a video of a robot moving one
joint, a log whose attempt plays given knots)."""

import numpy as np

from incapability.diagrams.reaction_run import ReactionRun
from incapability.models.robot import LoadRobotConfig
from incapability.systems.task_sequencing import PhaseRecord


def SyntheticRun(
    *,
    times,
    positions,
    phases,
    x_f,
    x_d,
    task="lift",
    robot="pr2_like",
    object_poses=None,
    baseline=None,
    variant="incapable",
) -> ReactionRun:
    """A run of ``robot`` with these samples and phases ((name, start,
    end) tuples, names as a log writes them); the hand and the object stay
    at x_f, nothing detected."""
    times = np.asarray(times, dtype=float)
    positions = np.asarray(positions, dtype=float)
    n = len(times)
    x_f = np.asarray(x_f, dtype=float)
    still = np.tile(x_f, (n, 1))
    return ReactionRun(
        task=task,
        variant=variant,
        baseline=baseline,
        robot=LoadRobotConfig(robot),
        robot_fields={"robot": robot},
        times=times,
        plant_states=None,
        positions=positions,
        commanded_positions=positions,
        ee_positions=still,
        object_positions=still,
        object_poses=(
            None if object_poses is None else np.asarray(object_poses, float)
        ),
        ee_in_object=None,
        diagnostic_names=[],
        diagnostics=np.zeros((n, 0)),
        stuck=np.zeros(n, dtype=bool),
        phases=[PhaseRecord.FromName(*p) for p in phases],
        plans=[],
        detection_time=None,
        release_time=None,
        x_f=x_f,
        x_f_scenario=x_f,
        x_d=np.asarray(x_d, dtype=float),
        lock_release_time=None,
        sim_time=float(times[-1]),
        wall_time=0.0,
    )
