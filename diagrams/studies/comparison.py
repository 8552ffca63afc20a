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


def ComparisonCells(problems: dict) -> list[tuple[str, str, str]]:
    """The (task, cost, distance) that RunComparison plans, in order."""
    return list(itertools.product(problems, COSTS, DISTANCES))


def SweepCells() -> list[tuple[float, float]]:
    """The (λ, α) that RunSweep plans, in order."""
    return list(itertools.product(SWEEP_LAMBDAS, SWEEP_ALPHAS))


# The options of the paper's Section 4 comparisons: its Eq. 1 constrains
# the end-effector's position only (the reaction and `plan` also keep the
# hand's orientation within 0.1 rad, AttemptOptions' default, because a
# turning hand levers a grasped object).
SECTION_4 = AttemptOptions(orientation_tolerance=None)


def RunComparison(
    problems: dict[str, AttemptProblem], *, base=None, progress=None
):
    """Every task × cost × distance; returns (rows, results) where results
    maps (task, cost, distance) to the AttemptResult. ``progress``, if
    given, is called with "task cost distance" after each of the
    len(ComparisonCells(problems)) plans. ``base`` defaults to SECTION_4."""
    base = base or SECTION_4
    rows, results = [], {}
    for task, cost, distance in ComparisonCells(problems):
        problem = problems[task]
        options = dc.replace(base, cost=cost, distance=distance)
        result = PlanAttempt(problem, options)
        results[task, cost, distance] = result
        rows.append(MeasureAttempt(task, problem, options, result))
        if progress is not None:
            progress(f"{task} {cost} {distance}")
    return rows, results


def RunSweep(task: str, problem: AttemptProblem, *, base=None, progress=None):
    """The λ × α grid of the paper for one cost and distance. ``progress``,
    if given, is called with "task λ … α …" after each of the
    len(SweepCells()) plans. ``base`` defaults to SECTION_4."""
    base = base or SECTION_4
    rows = []
    for lam, alpha in SweepCells():
        options = dc.replace(base, lam=lam, alpha=alpha)
        rows.append(
            MeasureAttempt(
                task, problem, options, PlanAttempt(problem, options)
            )
        )
        if progress is not None:
            progress(f"{task} λ {lam:g} α {alpha:g}")
    return rows


@dc.dataclass
class SweepGrid:
    """A sweep as λ × α tables (row i is lambdas[i], column j alphas[j]),
    NaN where the plan failed or the cell was not planned."""

    task: str
    cost: str
    distance: str
    lambdas: list[float]
    alphas: list[float]
    # |mean body-point displacement| from ξ_0 to ξ_T, m.
    magnitude: np.ndarray
    # cos of the mean body-point displacement with x_d − x_f.
    alignment: np.ndarray


def MeanMotion(row: ComparisonRow) -> np.ndarray:
    """The mean of the body points' displacements (m, world): the vector
    whose cos with x_d − x_f is ``row.mean_alignment``."""
    return np.mean([row.motion[b] for b in BODY_POINTS], axis=0)


def MakeSweepGrid(rows: list[ComparisonRow]) -> SweepGrid:
    """Arranges RunSweep's rows (not empty; one task, cost and distance) by
    λ and α: per cell |m̄| and cos(m̄, x_d − x_f), m̄ = MeanMotion(row)."""
    lambdas = sorted({r.lam for r in rows})
    alphas = sorted({r.alpha for r in rows})
    magnitude = np.full((len(lambdas), len(alphas)), np.nan)
    alignment = np.full_like(magnitude, np.nan)
    for r in rows:
        if r.success:
            i, j = lambdas.index(r.lam), alphas.index(r.alpha)
            magnitude[i, j] = np.linalg.norm(MeanMotion(r))
            alignment[i, j] = r.mean_alignment
    first = rows[0]
    return SweepGrid(
        task=first.task,
        cost=first.cost,
        distance=first.distance,
        lambdas=lambdas,
        alphas=alphas,
        magnitude=magnitude,
        alignment=alignment,
    )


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
