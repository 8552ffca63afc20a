"""The benchmark's result table: one row per task and variant.

``variant`` is ``plan`` (the offline attempt plan, as ``incapability
plan``), ``incapable`` or ``capable`` (a reaction run, as ``incapability
simulate``). Empty cells are values that do not apply to the variant or
were not measured (a failed job). ``COLUMNS`` documents every column; the
README's table is generated from it.
"""

import csv
import io
import math
from pathlib import Path

from incapability.models import InputError

# Column name -> what it holds (units: m, s).
COLUMNS = {
    "task_id": "the task's id (tasks/<task_id>.yaml)",
    "family": "the task family (builtin for the five built-in tasks)",
    "direction": "x_d − x_f as a word: up, down, forward, back-left, …",
    "variant": "plan, incapable or capable",
    "status": "ok; failed (the job raised), timeout or crashed",
    "reason": "why a job failed, or empty",
    "wall_time_s": "the job's wall time, s",
    "plan_success": "plan: the attempt optimization succeeded",
    "plan_status": "plan: the optimizer's status",
    "plan_time_s": "plan: solve time of PlanAttempt, s",
    "base_motion_m": "plan: ‖motion‖ of the base from ξ_0 to ξ_T, m",
    "shoulder_motion_m": "plan: ‖motion‖ of the shoulder, m",
    "elbow_motion_m": "plan: ‖motion‖ of the elbow, m",
    "mean_cos": "plan: cos(mean body-point motion, x_d − x_f)",
    "plan_ee_drift_m": "plan: largest end-effector drift from x_f, m",
    "observer_top1": "plan, incapable: the goal observer ranks the true "
    "goal first (plan: planned motion; incapable: the attempts seen)",
    "observer_p": "plan, incapable: the observer's P(true goal)",
    "legibility_top1": "plan: the legibility observer (Dragan and "
    "Srinivasa) ranks the true goal first for the planned path",
    "legibility_p": "plan, incapable: the legibility observer's "
    "P(true goal) (plan: the planned path; incapable: the attempts seen)",
    "detected": "reaction: the stuck detector fired",
    "latency_s": "reaction: detection time − start of the task phase, s",
    "hand_drift_m": "incapable: largest hand drift from x_f during the "
    "attempts, m",
    "slip_m": "incapable: largest hand motion in the object's frame, m",
    "approach_error_m": "reaction: ‖hand − x_f‖ when the task phase "
    "starts, m (large: the approach was blocked)",
    "object_moved_m": "reaction: largest displacement of the object point "
    "at x_f, m",
    "final_error_m": "reaction: ‖hand − x_d‖ at the end, m",
    "physics_ok": "incapable: the object stayed (moved < 25 % of "
    "‖x_d − x_f‖); capable: not detected, moved ≥ 50 % and ended within "
    "3 cm of x_d",
    "sim_time_s": "reaction: simulated time, s",
    "plan_json": "the plan JSON (plan --json schema), relative to the folder",
    "log_json": "the simulate log (simulate --log schema), relative",
    "command": "the one command that reproduces the row",
}
VARIANTS = ("plan", "incapable", "capable")
STATUSES = ("ok", "failed", "timeout", "crashed")
_BOOL = (
    "plan_success",
    "observer_top1",
    "legibility_top1",
    "detected",
    "physics_ok",
)
_TEXT = (
    "task_id",
    "family",
    "direction",
    "variant",
    "status",
    "reason",
    "plan_status",
    "plan_json",
    "log_json",
    "command",
)


def EmptyRow(job: dict) -> dict:
    """A row with the job's identity and every other cell empty."""
    row = dict.fromkeys(COLUMNS)
    for key in ("task_id", "family", "direction", "variant"):
        row[key] = job[key]
    row["status"] = "ok"
    row["reason"] = ""
    return row


def _Cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "" if not math.isfinite(value) else f"{value:.6g}"
    return str(value)


def RowsToCsv(rows: list[dict]) -> str:
    """The CSV text of rows, sorted by task and variant."""
    order = {v: i for i, v in enumerate(VARIANTS)}
    rows = sorted(
        rows, key=lambda r: (r["task_id"], order.get(r["variant"], 9))
    )
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(COLUMNS))
    writer.writeheader()
    for row in rows:
        writer.writerow({k: _Cell(row.get(k)) for k in COLUMNS})
    return buffer.getvalue()


def _Parse(name: str, text: str, where: str):
    if name in _TEXT:
        return text
    if text == "":
        return None
    if name in _BOOL:
        if text not in ("true", "false"):
            raise InputError(
                f"{where}: column {name!r}: expected true or false"
            )
        return text == "true"
    try:
        return float(text)
    except ValueError:
        raise InputError(
            f"{where}: column {name!r}: expected a number, got {text!r}"
        ) from None


def LoadResultsCsv(path) -> list[dict]:
    """Reads and checks a results.csv; raises InputError naming the file,
    the line and the column that is wrong."""
    path = Path(path)
    if not path.is_file():
        raise InputError(
            f"{path}: no results table (run `incapability bench run` first)"
        )
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot be read ({e})") from None
    reader = csv.DictReader(io.StringIO(text))
    if reader.fieldnames is None or set(reader.fieldnames) != set(COLUMNS):
        missing = sorted(set(COLUMNS) - set(reader.fieldnames or []))
        raise InputError(
            f"{path}: not a bench results table (missing columns: "
            f"{', '.join(missing) or 'none'}; unexpected: "
            f"{', '.join(sorted(set(reader.fieldnames or []) - set(COLUMNS)))}"
            ")"
        )
    rows = []
    for line, raw in enumerate(reader, start=2):
        where = f"{path}: line {line}"
        if None in raw or any(v is None for v in raw.values()):
            raise InputError(f"{where}: wrong number of cells")
        row = {k: _Parse(k, raw[k], where) for k in COLUMNS}
        if row["variant"] not in VARIANTS:
            raise InputError(
                f"{where}: column 'variant': expected one of "
                f"{', '.join(VARIANTS)}, got {row['variant']!r}"
            )
        if row["status"] not in STATUSES:
            raise InputError(
                f"{where}: column 'status': expected one of "
                f"{', '.join(STATUSES)}, got {row['status']!r}"
            )
        if not row["task_id"]:
            raise InputError(f"{where}: column 'task_id' is empty")
        rows.append(row)
    return rows


def ColumnsMarkdown() -> str:
    """The documentation of the columns as a Markdown table."""
    lines = ["| column | meaning |", "|---|---|"]
    lines += [f"| `{k}` | {v} |" for k, v in COLUMNS.items()]
    return "\n".join(lines) + "\n"
