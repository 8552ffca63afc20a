"""`incapability bench generate`: a folder of generated incompletable tasks.

Task i (0 ≤ i < n) belongs to family i mod |FAMILIES| and draws from its own
random generator ``numpy.random.default_rng([seed, i])``: the same seed
gives the same folder, and a task does not change when n does. A draw is
kept when the robot reaches it: IK finds q_f (tool at x_f in orientation
rpy_f, collision-free), the approach point and x_d (MakeNominalTask, the
checks ``incapability simulate`` makes), and the approach and the task
motion the sequencer plays stay clear of the object and the scene
(diagrams/approach.py); otherwise the family draws again, up to
``max_draws`` times.

The folder::

    bench.json          the manifest: seed, robot, and every task
    tasks/<id>.yaml     one Scenario (scene: ../scenes/<id>.sdf)
    scenes/<id>.sdf     its scene

The five built-in tasks are added as the family ``builtin``.
"""

import dataclasses as dc
import json
import logging
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump

from incapability.diagrams.bench.families import BUILTIN_FAMILY, FAMILIES
from incapability.diagrams.outputs.io import WriteAtomically, WriteJson
from incapability.models import InputError
from incapability.models.robot import (
    BuiltinRobotNames,
    LoadRobotConfig,
    RobotConfig,
)
from incapability.models.scenario import (
    BuiltinTaskNames,
    LoadScenario,
    ScenarioError,
)

MANIFEST = "bench.json"
MANIFEST_VERSION = 1
DEFAULT_ROBOT = "pr2_like"

_log = logging.getLogger(__name__)


@dc.dataclass
class BenchTask:
    """One task of the manifest."""

    task_id: str
    family: str
    direction: str
    # What LoadScenario takes: a built-in name, or tasks/<id>.yaml relative
    # to the bench folder.
    task: str
    # The generator's seed ([seed, i]); empty for a built-in task.
    seed: list[int] = dc.field(default_factory=list)
    # Draws until a reachable one (0 for a built-in task).
    draws: int = 0
    # Whether IK reached it (False only when every draw failed).
    reachable: bool = True
    # The sampled parameters of the family.
    params: dict = dc.field(default_factory=dict)
    # "task"; tests add jobs of kind "hang", "raise" or "exit" (jobs.py).
    kind: str = "task"


@dc.dataclass
class Manifest:
    seed: int
    robot: str
    tasks: list[BenchTask]
    schema_version: int = MANIFEST_VERSION


def ReachCenter(config: RobotConfig) -> np.ndarray:
    """Where the generator centres its tasks: the robot's shoulder body
    point at its start pose (else its end-effector), world frame, m."""
    from incapability.diagrams.scene import DefaultRobotPositions
    from incapability.systems.robot_model import MakeRobotOnlyModel

    model = MakeRobotOnlyModel(config)
    context = model.plant.CreateDefaultContext()
    q = DefaultRobotPositions(
        model.plant,
        model.instance,
        config.start_positions,
        config.held_positions,
    )
    model.plant.SetPositions(context, model.FollowMimics(q))
    frame = model.body_point_frames.get("shoulder", model.ee_frame)
    return frame.CalcPoseInWorld(context).translation()


def Reachable(task: str, robot: str | None) -> str | None:
    """None when the robot reaches the task's approach point, x_f and x_d,
    and its approach and task motion stay clear of the object and the
    scene (CheckApproach, CheckTaskMotion, margin APPROACH_MARGIN); else
    why not."""
    from incapability.diagrams.approach import CheckApproach, CheckTaskMotion
    from incapability.diagrams.scene import MakePlanningScene
    from incapability.diagrams.task_execution import MakeNominalTask

    try:
        scenario = LoadScenario(task, robot=robot)
        planning_scene = MakePlanningScene(scenario)
        nominal = MakeNominalTask(planning_scene, scenario)
    except ScenarioError as e:
        return str(e)
    for check in (CheckApproach, CheckTaskMotion):
        found = check(planning_scene, nominal)
        if found.hits:
            return f"scenario {scenario.name!r}: {found}"
    return None


def _RobotField(robot: str) -> str:
    if robot in BuiltinRobotNames():
        return robot
    return str(Path(robot).resolve())


def DrawTask(
    *, out, family: str, seed: int, i: int, p_WS, robot_field: str, max_draws
) -> BenchTask:
    """Task i of ``family``: draws from ``default_rng([seed, i])`` until
    Reachable keeps one (at most ``max_draws`` times), writing its files to
    ``out`` (the last draw's when none is kept)."""
    task_id = f"{family}_{i:04d}"
    rng = np.random.default_rng([seed, i])
    yaml_path = Path(out) / "tasks" / f"{task_id}.yaml"
    why = None
    for draw in range(1, max_draws + 1):
        draft = FAMILIES[family](rng, p_WS)
        WriteAtomically(Path(out) / "scenes" / f"{task_id}.sdf", draft.sdf)
        scenario = {
            "name": task_id,
            "robot": robot_field,
            "scene": f"../scenes/{task_id}.sdf",
            **draft.scenario,
        }
        WriteAtomically(
            yaml_path,
            f"# {family}, seed [{seed}, {i}], draw {draw} "
            "(incapability bench generate)\n" + yaml_dump(scenario),
        )
        why = Reachable(str(yaml_path), None)
        if why is None:
            break
        _log.debug("%s draw %d unreachable: %s", task_id, draw, why)
    return BenchTask(
        task_id=task_id,
        family=family,
        direction=draft.direction,
        task=f"tasks/{task_id}.yaml",
        seed=[seed, i],
        draws=draw,
        reachable=why is None,
        params=draft.params,
    )


def GenerateBench(
    *,
    n: int,
    seed: int,
    out,
    robot: str = DEFAULT_ROBOT,
    builtin: bool = True,
    max_draws: int = 30,
    progress=None,
) -> Manifest:
    """Writes n generated tasks (plus the built-in ones) to ``out``;
    returns the manifest (also written to out/bench.json)."""
    if n < 0:
        raise InputError(f"--n: expected a number of tasks >= 0, got {n}")
    config = LoadRobotConfig(robot)
    robot_field = _RobotField(robot)
    out = Path(out)
    p_WS = ReachCenter(config)
    names = list(FAMILIES)
    tasks = []
    for i in range(n):
        task = DrawTask(
            out=out,
            family=names[i % len(names)],
            seed=seed,
            i=i,
            p_WS=p_WS,
            robot_field=robot_field,
            max_draws=max_draws,
        )
        tasks.append(task)
        if progress is not None:
            progress(
                f"generated {i + 1}/{n}: {task.task_id} ({task.direction}) "
                f"after {task.draws} draw(s)"
                f"{'' if task.reachable else '; UNREACHABLE'}"
            )
    if builtin:
        from incapability.diagrams.bench.families import DirectionLabel

        for name in BuiltinTaskNames():
            scenario = LoadScenario(name, robot=robot)
            tasks.append(
                BenchTask(
                    task_id=f"builtin_{name}",
                    family=BUILTIN_FAMILY,
                    direction=DirectionLabel(scenario.displacement),
                    task=name,
                    reachable=Reachable(name, robot) is None,
                )
            )
    manifest = Manifest(seed=seed, robot=robot_field, tasks=tasks)
    WriteManifest(out, manifest)
    return manifest


def WriteManifest(out, manifest: Manifest):
    WriteJson(Path(out) / MANIFEST, dc.asdict(manifest))


def LoadManifest(folder) -> Manifest:
    """Reads folder/bench.json; raises InputError naming what is wrong."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"{folder}: no such bench folder")
    path = folder / MANIFEST
    if not path.is_file():
        raise InputError(
            f"{path}: missing; make the folder with `incapability bench "
            "generate --out FOLDER`"
        )
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise InputError(f"{path}: not a bench manifest ({e})") from None
    if not isinstance(raw, dict) or raw.get("schema_version") != (
        MANIFEST_VERSION
    ):
        raise InputError(
            f"{path}: field 'schema_version': expected {MANIFEST_VERSION}"
        )
    try:
        tasks = [BenchTask(**t) for t in raw["tasks"]]
        return Manifest(
            seed=int(raw["seed"]),
            robot=str(raw["robot"]),
            tasks=tasks,
            schema_version=MANIFEST_VERSION,
        )
    except (KeyError, TypeError, ValueError) as e:
        raise InputError(f"{path}: malformed manifest ({e})") from None
