"""The JSON log of a reaction run (``incapability simulate --log``).

Schema version 2 (README, "The simulate log"): written from a ReactionRun
(``ReactionRunToJson``) and read back into one (``LoadReactionRun``): JSON
is only the file format, every reader takes the run. Version 1 logs
(written before the run became one Diagram) are still read; they lack the
robot's description (they are of the PR2-like), the object's poses and the
slip.
"""

import json
import math
from pathlib import Path

import numpy as np

from incapability.diagrams.reaction_run import FiniteOrNone, ReactionRun
from incapability.models import InputError
from incapability.models.robot import LoadRobotConfig
from incapability.systems.kinematics import PointsInBody
from incapability.systems.reaction_planning import AttemptPlan
from incapability.systems.task_sequencing import PhaseRecord

LOG_SCHEMA_VERSION = 2
READABLE_VERSIONS = (1, 2)


def _List(a) -> list:
    return np.asarray(a, dtype=float).tolist()


def ReactionRunToJson(run: ReactionRun) -> dict:
    """The documented JSON of a run (schema version 2)."""
    return {
        "schema_version": LOG_SCHEMA_VERSION,
        "task": run.task,
        "variant": run.variant,
        "baseline": run.baseline,
        **run.robot_fields,
        "times": _List(run.times),
        "positions": _List(run.positions),
        "commanded_positions": _List(run.commanded_positions),
        "object_positions": _List(run.object_positions),
        "object_poses": _List(run.object_poses),
        "ee_positions": _List(run.ee_positions),
        "detector": {
            "names": list(run.diagnostic_names),
            "values": _List(run.diagnostics),
            "stuck": [bool(v) for v in run.stuck],
        },
        "detection_time": FiniteOrNone(run.detection_time),
        "detection_reason": run.detection_reason,
        "release_time": FiniteOrNone(run.release_time),
        "x_f": None if run.x_f is None else _List(run.x_f),
        "x_f_scenario": _List(run.x_f_scenario),
        "x_d": _List(run.x_d),
        "finished": run.finished,
        "plans": [
            {
                "plan_id": p.plan_id,
                "repetition": p.repetition,
                "success": p.success,
                "fallback": p.fallback,
                "status": p.status,
                "xi_0_source": p.xi_0_source,
                "planning_time_s": p.planning_time_s,
                "knots": _List(p.knots),
            }
            for p in run.plans
        ],
        "phases": [
            {"name": p.name, "start": p.start, "end": p.end} for p in run.phases
        ],
        "lock_release_time": FiniteOrNone(run.lock_release_time),
        "max_ee_drift_attempt": FiniteOrNone(run.max_ee_drift_attempt()),
        "max_slip_attempt": FiniteOrNone(run.max_slip_attempt()),
        "max_object_displacement": run.max_object_displacement(),
        "max_object_displacement_attempt": run.max_object_displacement(
            attempts_only=True
        ),
        "final_ee_error": run.final_ee_error(),
        "sim_time": run.sim_time,
        "wall_time_s": run.wall_time,
        "scene_changes": list(run.scene_changes),
        "warnings": list(run.warnings),
    }


# What a reader of a log needs, by version: key -> check of its value.
def _IsNumberList(n=None):
    def Check(v):
        return (
            isinstance(v, list)
            and (n is None or len(v) == n)
            and all(
                isinstance(x, (int, float))
                and not isinstance(x, bool)
                and math.isfinite(x)
                for x in v
            )
        )

    return Check


def _IsRows(width=None):
    """A list of number lists of one width (``width`` if given)."""

    def Check(v):
        if not isinstance(v, list):
            return False
        first = len(v[0]) if v and isinstance(v[0], list) else width
        return all(_IsNumberList(width or first)(row) for row in v)

    return Check


def _IsNames(v):
    return isinstance(v, list) and all(isinstance(n, str) for n in v)


def _IsOptional(check):
    return lambda v: v is None or check(v)


def _IsPhases(v):
    return isinstance(v, list) and all(
        isinstance(p, dict)
        and isinstance(p.get("name"), str)
        and all(
            isinstance(p.get(k), (int, float))
            and not isinstance(p.get(k), bool)
            and math.isfinite(p.get(k))
            for k in ("start", "end")
        )
        for p in v
    )


# The detector columns a reader (``plot``) uses.
_DETECTOR_COLUMNS = ("contact_force", "lead")


def _IsDetector(v):
    return (
        isinstance(v, dict)
        and _IsNames(v.get("names"))
        and all(c in v["names"] for c in _DETECTOR_COLUMNS)
        and _IsRows(len(v["names"]))(v.get("values"))
        and isinstance(v.get("stuck"), list)
        and all(isinstance(s, bool) for s in v["stuck"])
    )


_CHECKS = {
    "task": lambda v: isinstance(v, str),
    "variant": lambda v: v in ("capable", "incapable"),
    "times": _IsNumberList(),
    "phases": _IsPhases,
    "detector": _IsDetector,
    "object_positions": _IsRows(3),
    "ee_positions": _IsRows(3),
    "positions": _IsRows(),
    "x_d": _IsNumberList(3),
    "x_f": _IsOptional(_IsNumberList(3)),
    "x_f_scenario": _IsNumberList(3),
    "plans": lambda v: isinstance(v, list),
    "baseline": _IsOptional(lambda v: isinstance(v, str)),
}
# Keys a version-2 log has that version 1 did not.
_CHECKS_V2 = {
    "robot": lambda v: isinstance(v, str),
    "robot_file": _IsOptional(lambda v: isinstance(v, str)),
}


def ValidateLog(log, where: str) -> dict:
    """Raises InputError naming the first key of a simulate log that is
    missing or malformed; returns the log."""
    if not isinstance(log, dict):
        raise InputError(f"{where}: not a simulate log (a JSON object)")
    version = log.get("schema_version")
    if version not in READABLE_VERSIONS:
        raise InputError(
            f"{where}: schema_version {version!r}; this version of "
            f"incapability reads simulate logs of version "
            f"{', '.join(map(str, READABLE_VERSIONS))}"
        )
    checks = dict(_CHECKS, **(_CHECKS_V2 if version >= 2 else {}))
    for key, check in checks.items():
        if key not in log:
            raise InputError(f"{where}: not a simulate log (missing {key!r})")
        if not check(log[key]):
            raise InputError(f"{where}: key {key!r} is malformed")
    n = len(log["times"])
    for key in ("object_positions", "ee_positions", "positions"):
        if len(log[key]) != n:
            raise InputError(
                f"{where}: key {key!r} has {len(log[key])} samples, 'times' "
                f"has {n}"
            )
    if (
        len(log["detector"]["values"]) != n
        or len(log["detector"]["stuck"]) != n
    ):
        raise InputError(f"{where}: key 'detector' does not match 'times'")
    if n == 0:
        raise InputError(f"{where}: the log has no samples")
    if not all(math.isfinite(t) for t in log["times"]) or any(
        b < a for a, b in zip(log["times"], log["times"][1:], strict=False)
    ):
        raise InputError(f"{where}: key 'times' is not finite and increasing")
    return log


def LoadLog(path) -> dict:
    """Reads and checks the JSON of a simulate log of version 1 or 2
    (``LoadReactionRun`` makes the run of it)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot be read ({e})") from None
    try:
        log = json.loads(text)
    except (json.JSONDecodeError, RecursionError) as e:
        raise InputError(f"{path}: not JSON ({e})") from None
    return ValidateLog(log, str(path))


def LoadReactionRun(path) -> ReactionRun:
    """The run a simulate log (version 1 or 2) records; InputError naming
    the file and the key if it is not one."""
    return ReactionRunFromJson(LoadLog(path), where=str(path))


# The robot description's keys of a version-2 log (RobotModel.LogFields).
_ROBOT_KEYS = (
    "robot",
    "robot_file",
    "model_file",
    "package_xmls",
    "position_names",
    "ee_frame",
    "body_frames",
)


def _Array(v, width=None) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    return a.reshape(-1, width) if width else a


def _Phases(phases, where) -> list[PhaseRecord]:
    try:
        return [
            PhaseRecord.FromName(p["name"], float(p["start"]), float(p["end"]))
            for p in phases
        ]
    except InputError as e:
        raise InputError(f"{where}: key 'phases': {e}") from None


def ReactionRunFromJson(log: dict, *, where: str = "log") -> ReactionRun:
    """The ReactionRun of a checked simulate log (``ValidateLog``): the
    robot resolved from its ``robot_file`` (or name; a version-1 log is of
    the PR2-like), the slip recomputed from the object's poses. A log does
    not keep the whole plant's state: ``plant_states`` is None."""
    log = ValidateLog(log, where)
    name = log.get("robot_file") or log.get("robot") or "pr2_like"
    try:
        robot = LoadRobotConfig(name)
    except InputError as e:
        raise InputError(f"{where}: its robot: {e}") from None
    robot_fields = {k: log[k] for k in _ROBOT_KEYS if k in log}
    if "robot" not in robot_fields:
        robot_fields = {"robot": robot.name, "robot_file": robot.source_file}
    ee = _Array(log["ee_positions"], 3)
    poses = _Array(log["object_poses"], 7) if log.get("object_poses") else None
    n = len(log["times"])
    if poses is not None and len(poses) != n:
        raise InputError(f"{where}: key 'object_poses' does not match 'times'")
    detector = log["detector"]
    return ReactionRun(
        task=log["task"],
        variant=log["variant"],
        baseline=log["baseline"],
        robot=robot,
        robot_fields=robot_fields,
        times=_Array(log["times"]),
        plant_states=None,
        positions=_Array(log["positions"]).reshape(n, -1),
        commanded_positions=_Array(
            log.get("commanded_positions", log["positions"])
        ).reshape(n, -1),
        ee_positions=ee,
        object_positions=_Array(log["object_positions"], 3),
        object_poses=poses,
        ee_in_object=None if poses is None else PointsInBody(ee, poses),
        diagnostic_names=list(detector["names"]),
        diagnostics=_Array(detector["values"]).reshape(
            n, len(detector["names"])
        ),
        stuck=np.array(detector["stuck"], dtype=bool),
        phases=_Phases(log["phases"], where),
        plans=[
            AttemptPlan(
                plan_id=p.get("plan_id", 0),
                repetition=p.get("repetition", 0),
                success=bool(p.get("success", False)),
                fallback=bool(p.get("fallback", False)),
                status=p.get("status", ""),
                xi_0_source=p.get("xi_0_source", ""),
                planning_time_s=float(p.get("planning_time_s", 0.0)),
                knots=_Array(p["knots"])
                if p.get("knots")
                else np.zeros((0, 0)),
            )
            for p in log["plans"]
        ],
        detection_time=FiniteOrNone(log.get("detection_time")),
        detection_reason=log.get("detection_reason", ""),
        release_time=FiniteOrNone(log.get("release_time")),
        x_f=None if log["x_f"] is None else _Array(log["x_f"]),
        x_f_scenario=_Array(log["x_f_scenario"]),
        x_d=_Array(log["x_d"]),
        lock_release_time=FiniteOrNone(log.get("lock_release_time")),
        sim_time=float(log.get("sim_time", log["times"][-1])),
        wall_time=float(log.get("wall_time_s", 0.0)),
        finished=bool(log.get("finished", True)),
        scene_changes=list(log.get("scene_changes", [])),
        warnings=list(log.get("warnings", [])),
    )
