"""The paper's Section 4 comparison and hyperparameter grid, as tables.

Every row is one PlanAttempt on one task with one (cost, distance, λ, α),
measured by the same metrics: the motion of each body point from ξ_0 to ξ_T
(vector, magnitude, and its alignment cos with x_d − x_f), the largest
end-effector drift, the objective and the wall time.
"""

import csv
import dataclasses as dc
import io
import itertools

import numpy as np

from incapability.systems.attempt_optimization import (
    COSTS,
    AttemptOptions,
    AttemptProblem,
    AttemptResult,
    PlanAttempt,
)
from incapability.systems.similarity import DISTANCES

BODY_POINTS = ("base", "shoulder", "elbow")
# The paper's grid (Sec. 4.1, footnote 2).
SWEEP_LAMBDAS = (10.0, 20.0, 40.0, 80.0, 160.0)
SWEEP_ALPHAS = (0.0, 0.3, 0.6, 1.0, 2.0)


@dc.dataclass
class ComparisonRow:
    task: str
    cost: str
    distance: str
    lam: float
    alpha: float
    success: bool
    status: str
    # Per body point: displacement (m, world), |displacement|, cos with d.
    motion: dict[str, list[float]]
    magnitude: dict[str, float]
    alignment: dict[str, float]
    # cos of the mean body-point displacement with x_d − x_f.
    mean_alignment: float
    max_ee_drift: float
    objective: float
    solve_time_s: float


# Motions shorter than this have no direction worth reporting, m.
MIN_MOTION = 1e-3


def Alignment(v: np.ndarray, direction: np.ndarray) -> float:
    """cos of the angle between v and direction (0 when |v| < 1 mm)."""
    n = np.linalg.norm(v)
    if not n >= MIN_MOTION:
        return 0.0
    return float(v @ direction / (n * np.linalg.norm(direction)))


def MeasureAttempt(
    task: str,
    problem: AttemptProblem,
    options: AttemptOptions,
    result: AttemptResult,
) -> ComparisonRow:
    direction = np.asarray(problem.x_d) - np.asarray(problem.x_f)
    if result.success:
        motion = {b: result.displacements[b] for b in BODY_POINTS}
        mean = np.mean(list(motion.values()), axis=0)
    else:
        motion = {b: np.full(3, np.nan) for b in BODY_POINTS}
        mean = np.full(3, np.nan)
    return ComparisonRow(
        task=task,
        cost=options.cost,
        distance=options.distance,
        lam=options.lam,
        alpha=options.alpha,
        success=result.success,
        status=result.status,
        motion={b: [float(x) for x in v] for b, v in motion.items()},
        magnitude={b: float(np.linalg.norm(v)) for b, v in motion.items()},
        alignment={b: Alignment(v, direction) for b, v in motion.items()},
        mean_alignment=Alignment(mean, direction) if result.success else np.nan,
        max_ee_drift=float(result.max_ee_drift),
        objective=float(result.objective),
        solve_time_s=float(result.solve_time_s),
    )


def RunComparison(problems: dict[str, AttemptProblem], *, base=None):
    """Every task × cost × distance; returns (rows, results) where results
    maps (task, cost, distance) to the AttemptResult."""
    base = base or AttemptOptions()
    rows, results = [], {}
    for task, problem in problems.items():
        for cost, distance in itertools.product(COSTS, DISTANCES):
            options = dc.replace(base, cost=cost, distance=distance)
            result = PlanAttempt(problem, options)
            results[task, cost, distance] = result
            rows.append(MeasureAttempt(task, problem, options, result))
    return rows, results


def RunSweep(task: str, problem: AttemptProblem, *, base=None):
    """The λ × α grid of the paper for one cost and distance."""
    base = base or AttemptOptions()
    rows = []
    for lam, alpha in itertools.product(SWEEP_LAMBDAS, SWEEP_ALPHAS):
        options = dc.replace(base, lam=lam, alpha=alpha)
        rows.append(
            MeasureAttempt(
                task, problem, options, PlanAttempt(problem, options)
            )
        )
    return rows


def _Flat(row: ComparisonRow) -> dict:
    out = {
        k: getattr(row, k)
        for k in ("task", "cost", "distance", "lam", "alpha", "success")
    }
    for b in BODY_POINTS:
        for axis, value in zip("xyz", row.motion[b], strict=True):
            out[f"{b}_d{axis}"] = value
        out[f"{b}_norm"] = row.magnitude[b]
        out[f"{b}_cos"] = row.alignment[b]
    out.update(
        mean_cos=row.mean_alignment,
        max_ee_drift=row.max_ee_drift,
        objective=row.objective,
        solve_time_s=row.solve_time_s,
        status=row.status,
    )
    return out


def RowsToCsv(rows: list[ComparisonRow]) -> str:
    flat = [_Flat(r) for r in rows]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(flat[0]))
    writer.writeheader()
    for r in flat:
        writer.writerow(
            {k: f"{v:.4g}" if isinstance(v, float) else v for k, v in r.items()}
        )
    return buffer.getvalue()


def RowsToMarkdown(rows: list[ComparisonRow]) -> str:
    """A table: per body point |motion| (m) and cos with x_d − x_f."""
    head = ["task", "cost", "d", "λ", "α"]
    for b in BODY_POINTS:
        head += [f"{b} m", f"{b} cos"]
    head += ["mean cos", "ee drift mm", "objective", "time s"]
    lines = [
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for r in rows:
        cells = [r.task, r.cost, r.distance, f"{r.lam:g}", f"{r.alpha:g}"]
        if not r.success:
            cells += ["failed"] + [""] * (len(head) - len(cells) - 1)
        else:
            for b in BODY_POINTS:
                cells += [f"{r.magnitude[b]:.3f}", f"{r.alignment[b]:+.2f}"]
            cells += [
                f"{r.mean_alignment:+.2f}",
                f"{1000 * r.max_ee_drift:.2f}",
                f"{r.objective:.3f}",
                f"{r.solve_time_s:.3f}",
            ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
