"""The paper's Section 4 comparison and hyperparameter grid, as tables.

Every row is one PlanAttempt on one task with one (cost, distance, λ, α)
and one kinematics setting, measured by the same metrics: the motion of
each body point from ξ_0 to ξ_T (vector, magnitude, and its alignment cos
with x_d − x_f), the largest end-effector drift, the objective and the wall
time. Both settings are planned: ``full`` forward kinematics, and
``fixed_base``, the paper's (its footnote 3: the non-base body points are
computed with the base held at ξ_0's pose, so that a moving base does not
move them in the cost). The paper's contrasts on lift and push are judged
on both (``Contrasts``).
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
    FinalKnotAtBounds,
    PlanAttempt,
    SimilarityTargets,
)
from incapability.systems.similarity import DISTANCES

BODY_POINTS = ("base", "shoulder", "elbow")
# The kinematics settings of the comparison, and the paper's (footnote 3).
KINEMATICS = ("full", "fixed_base")
PAPER_KINEMATICS = "fixed_base"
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
    # "full" or "fixed_base" forward kinematics in the cost (KINEMATICS).
    kinematics: str = "full"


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
    direction = np.asarray(problem.x_d) - np.asarray(problem.target)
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
        kinematics=KinematicsName(options),
    )


def KinematicsName(options: AttemptOptions) -> str:
    return "fixed_base" if options.fixed_base_fk else "full"


def WithKinematics(options: AttemptOptions, kinematics: str):
    if kinematics not in KINEMATICS:
        raise ValueError(
            f"unknown kinematics {kinematics!r}: expected one of "
            f"{', '.join(KINEMATICS)}"
        )
    return dc.replace(options, fixed_base_fk=kinematics == "fixed_base")


def ComparisonCells(
    problems: dict, kinematics=KINEMATICS
) -> list[tuple[str, str, str, str]]:
    """The (kinematics, task, cost, distance) that RunComparison plans, in
    order."""
    return list(itertools.product(kinematics, problems, COSTS, DISTANCES))


def SweepCells(kinematics=KINEMATICS) -> list[tuple[str, float, float]]:
    """The (kinematics, λ, α) that RunSweep plans, in order."""
    return list(itertools.product(kinematics, SWEEP_LAMBDAS, SWEEP_ALPHAS))


# The options of the paper's Section 4 comparisons: its Eq. 1 constrains
# the end-effector's position only (the reaction and `plan` also keep the
# hand's orientation within 0.1 rad, AttemptOptions' default, because a
# turning hand levers a grasped object).
SECTION_4 = AttemptOptions(orientation_tolerance=None)


def RunComparison(
    problems: dict[str, AttemptProblem],
    *,
    base=None,
    progress=None,
    kinematics=KINEMATICS,
):
    """Every kinematics setting × task × cost × distance; returns (rows,
    results) where results maps (task, cost, distance, kinematics) to the
    AttemptResult, and (task, cost, distance) to that of the first
    setting. ``progress``, if given, is called with "task cost distance"
    (and the setting, after the first) after each of the
    len(ComparisonCells(problems, kinematics)) plans. ``base`` defaults to
    SECTION_4; its fixed_base_fk is replaced by each setting's."""
    base = base or SECTION_4
    rows, results = [], {}
    for kin, task, cost, distance in ComparisonCells(problems, kinematics):
        problem = problems[task]
        options = WithKinematics(
            dc.replace(base, cost=cost, distance=distance), kin
        )
        result = PlanAttempt(problem, options)
        results[task, cost, distance, kin] = result
        if kin == kinematics[0]:
            results[task, cost, distance] = result
        rows.append(MeasureAttempt(task, problem, options, result))
        if progress is not None:
            suffix = "" if kin == kinematics[0] else f" ({kin})"
            progress(f"{task} {cost} {distance}{suffix}")
    return rows, results


def RunSweep(
    task: str,
    problem: AttemptProblem,
    *,
    base=None,
    progress=None,
    kinematics=KINEMATICS,
):
    """The λ × α grid of the paper for one cost and distance, in each
    kinematics setting. ``progress``, if given, is called with
    "task λ … α …" (and the setting, after the first) after each of the
    len(SweepCells(kinematics)) plans. ``base`` defaults to SECTION_4."""
    base = base or SECTION_4
    rows = []
    for kin, lam, alpha in SweepCells(kinematics):
        options = WithKinematics(dc.replace(base, lam=lam, alpha=alpha), kin)
        rows.append(
            MeasureAttempt(
                task, problem, options, PlanAttempt(problem, options)
            )
        )
        if progress is not None:
            suffix = "" if kin == kinematics[0] else f" ({kin})"
            progress(f"{task} λ {lam:g} α {alpha:g}{suffix}")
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


def MakeSweepGrid(
    rows: list[ComparisonRow], kinematics: str | None = None
) -> SweepGrid:
    """Arranges RunSweep's rows (not empty; one task, cost and distance) of
    one kinematics setting (default: the first row's) by λ and α: per cell
    |m̄| and cos(m̄, x_d − x_f), m̄ = MeanMotion(row)."""
    kinematics = kinematics or rows[0].kinematics
    rows = [r for r in rows if r.kinematics == kinematics]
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
        for k in (
            "task",
            "kinematics",
            "cost",
            "distance",
            "lam",
            "alpha",
            "success",
        )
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
    head = ["task", "cost", "d", "λ", "α", "FK"]
    for b in BODY_POINTS:
        head += [f"{b} m", f"{b} cos"]
    head += ["mean cos", "ee drift mm", "objective", "time s"]
    lines = [
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for r in rows:
        cells = [
            r.task,
            r.cost,
            r.distance,
            f"{r.lam:g}",
            f"{r.alpha:g}",
            KinematicsLabel(r.kinematics),
        ]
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


def KinematicsLabel(kinematics: str) -> str:
    """ "full", or "fixed base (paper)" for the paper's setting."""
    name = kinematics.replace("_", " ")
    return f"{name} (paper)" if kinematics == PAPER_KINEMATICS else name


def SideBySideMarkdown(rows: list[ComparisonRow]) -> str:
    """One line per (task, cost, d): per kinematics setting the largest
    body-point motion (m, and which point) and the mean cos with x_d − x_f,
    the settings side by side (the paper's marked)."""
    settings = [k for k in KINEMATICS if any(r.kinematics == k for r in rows)]
    head = ["task", "cost", "d"]
    for k in settings:
        label = KinematicsLabel(k)
        head += [f"{label}: largest motion m", f"{label}: mean cos"]
    by_cell = {(r.task, r.cost, r.distance, r.kinematics): r for r in rows}
    cells = list(dict.fromkeys((r.task, r.cost, r.distance) for r in rows))
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for cell in cells:
        line = list(cell)
        for k in settings:
            r = by_cell.get((*cell, k))
            if r is None or not r.success:
                line += ["failed" if r else "", ""]
                continue
            mover = max(BODY_POINTS, key=lambda b: r.magnitude[b])
            line += [
                f"{r.magnitude[mover]:.3f} ({mover})",
                f"{r.mean_alignment:+.2f}",
            ]
        lines.append("| " + " | ".join(line) + " |")
    return "\n".join(lines) + "\n"


# The paper's contrasts (Sec. 4.2, Fig. 3–4) and what is taken to show each,
# fixed before measuring: "barely moves" is a largest body-point motion
# under 5 cm; "over-exaggerates" is more motion (by 10 %) at a mean cos
# lower by 0.1 than d_proj; "swings sideways" is a mean body-point motion
# across x_d − x_f of at least 5 cm and twice c_ee's; "moves the elbow
# down" is the elbow 5 cm lower under c_q while c_ee raises it 5 cm.
BARELY = 0.05
SIDEWAYS = 0.05


@dc.dataclass
class Contrast:
    """One of the paper's contrasts under one kinematics setting."""

    claim: str
    task: str
    kinematics: str
    # None: not planned (a task missing from the rows).
    reproduced: bool | None
    # The numbers the verdict rests on.
    measured: str
    # Where not reproduced: what decides it, measured.
    reason: str = ""


def _Largest(row: ComparisonRow) -> float:
    return max(row.magnitude[b] for b in BODY_POINTS)


def _Across(motion, direction) -> float:
    """|motion across direction| (a vector, or a row's mean body-point
    motion), m."""
    m = MeanMotion(motion) if isinstance(motion, ComparisonRow) else motion
    m = np.asarray(m, float)
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    return float(np.linalg.norm(m - (m @ d) * d))


def _Bounds(problems, results, task, cost, distance, kin) -> str:
    options = WithKinematics(
        dc.replace(SECTION_4, cost=cost, distance=distance), kin
    )
    at = FinalKnotAtBounds(
        problems[task], options, results[task, cost, distance, kin]
    )
    return ", ".join(at) if at else "none"


def Contrasts(rows, results, problems) -> list[Contrast]:
    """The paper's four contrasts on lift and push, judged on RunComparison's
    rows (with SECTION_4 as base) under each kinematics setting, each with
    the numbers and, where not reproduced, the measured reason."""
    by = {(r.task, r.cost, r.distance, r.kinematics): r for r in rows}
    out = []
    settings = [k for k in KINEMATICS if any(r.kinematics == k for r in rows)]
    for kin in settings:

        def Row(task, cost, distance, kin=kin):
            return by.get((task, cost, distance, kin))

        facts = (Row, results, problems, kin)
        out += [_DotExaggerates(task, *facts) for task in ("push", "lift")]
        out += [_L2BarelyMoves(*facts), _CbSideways(*facts)]
        out += [_CqElbowDown(*facts)]
    return out


def _DotExaggerates(task, Row, results, problems, kin) -> Contrast:
    """d_dot moves the body farther than d_proj, off the goal's direction
    (10 % more motion at a mean cos lower by 0.1)."""
    proj, dot = Row(task, "ee", "proj"), Row(task, "ee", "dot")
    claim = "d_dot over-exaggerates"
    if not (proj and dot and proj.success and dot.success):
        return Contrast(claim, task, kin, None, "not planned")
    ok = (
        _Largest(dot) > 1.1 * _Largest(proj)
        and dot.mean_alignment < proj.mean_alignment - 0.1
    )
    measured = (
        f"d_dot {_Largest(dot):.3f} m at cos "
        f"{dot.mean_alignment:+.2f}, d_proj {_Largest(proj):.3f} m "
        f"at {proj.mean_alignment:+.2f}"
    )
    reason = ""
    if not ok:
        bounds = _Bounds(problems, results, task, "ee", "dot", kin)
        reason = (
            "the motion is bounded by the arm with the hand at x_f "
            f"(positions at a bound at ξ_T under d_dot: {bounds}); "
            "d_dot's extra reward has nowhere to go"
        )
    return Contrast(claim, task, kin, ok, measured, reason)


def _L2BarelyMoves(Row, results, problems, kin) -> Contrast:
    """d_l2 barely moves on push (largest body-point motion under
    BARELY)."""
    proj, l2 = Row("push", "ee", "proj"), Row("push", "ee", "l2")
    claim = "d_l2 barely moves"
    if not (proj and l2 and proj.success and l2.success):
        return Contrast(claim, "push", kin, None, "not planned")
    ok = _Largest(l2) < BARELY
    target = np.linalg.norm(problems["push"].x_d - problems["push"].target)
    reason = (
        ""
        if ok
        else (
            "d_l2 = ‖v − (x_d − x_f)‖² is smallest where each "
            f"body point moves by x_d − x_f itself ({target:.3f} m), "
            f"and the base can: it moves {l2.magnitude['base']:.3f} m"
            f" (positions at a bound: "
            f"{_Bounds(problems, results, 'push', 'ee', 'l2', kin)})"
        )
    )
    return Contrast(
        claim,
        "push",
        kin,
        ok,
        f"d_l2 {_Largest(l2):.3f} m, d_proj {_Largest(proj):.3f} m",
        reason,
    )


def _CbSideways(Row, results, problems, kin) -> Contrast:
    """c_b swings sideways on push (a mean body-point motion across x_d −
    x_f of at least SIDEWAYS and twice c_ee's)."""
    ee, b = Row("push", "ee", "proj"), Row("push", "b", "proj")
    claim = "c_b swings sideways"
    if not (ee and b and ee.success and b.success):
        return Contrast(claim, "push", kin, None, "not planned")
    d = problems["push"].x_d - problems["push"].target
    across = {"b": _Across(b, d), "ee": _Across(ee, d)}
    ok = across["b"] >= SIDEWAYS and across["b"] >= 2 * across["ee"]
    reason = ""
    if not ok:
        options = WithKinematics(
            dc.replace(SECTION_4, cost="b", distance="proj"), kin
        )
        targets = SimilarityTargets(
            problems["push"], options, results["push", "b", "proj", kin]
        )
        reason = (
            "c_b follows φ'_b(q_d) − φ'_b(ξ_0): "
            + ", ".join(
                f"{p} {np.linalg.norm(t):.3f} m (across {_Across(t, d):.3f} m)"
                for p, t in targets.items()
            )
            + (
                "; with the base held in FK the arm's part of q_d "
                "is all it can follow"
                if kin == "fixed_base"
                else "; q_d (nearest IK at x_d) moves the body mostly forward"
            )
        )
    return Contrast(
        claim,
        "push",
        kin,
        ok,
        f"across x_d − x_f: c_b {across['b']:.3f} m, c_ee {across['ee']:.3f} m",
        reason,
    )


def _CqElbowDown(Row, results, problems, kin) -> Contrast:
    """c_q moves the elbow down on lift (by BARELY) while c_ee raises it."""
    ee, q = Row("lift", "ee", "proj"), Row("lift", "q", "proj")
    claim = "c_q moves the elbow down"
    if not (ee and q and ee.success and q.success):
        return Contrast(claim, "lift", kin, None, "not planned")
    down, up = q.motion["elbow"][2], ee.motion["elbow"][2]
    ok = down < -BARELY and up > BARELY
    reason = (
        ""
        if ok
        else (
            "positions at a bound under c_q: "
            + _Bounds(problems, results, "lift", "q", "proj", kin)
        )
    )
    return Contrast(
        claim,
        "lift",
        kin,
        ok,
        f"elbow z: c_q {down:+.3f} m, c_ee {up:+.3f} m",
        reason,
    )


def ContrastsToMarkdown(contrasts: list[Contrast]) -> str:
    """One line per claim and task: the verdict under each setting (the
    paper's marked), the numbers, and the reason where not reproduced."""
    head = [
        "the paper says",
        "task",
        "FK",
        "reproduced?",
        "measured",
        "why not",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c in contrasts:
        verdict = {True: "yes", False: "no", None: "not planned"}[c.reproduced]
        cells = [
            c.claim,
            c.task,
            KinematicsLabel(c.kinematics),
            verdict,
            c.measured,
            c.reason,
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def ComparisonMarkdown(rows, results, problems) -> str:
    """compare's comparison.md: both kinematics side by side, the paper's
    contrasts (when lift and push were planned) and every row."""
    settings = [k for k in KINEMATICS if any(r.kinematics == k for r in rows)]
    md = [
        "Largest body-point motion and mean cos with x_d − x_f, "
        + " and ".join(KinematicsLabel(k) for k in settings)
        + " kinematics (the paper's: fixed base, footnote 3):\n\n",
        SideBySideMarkdown(rows),
    ]
    if {"lift", "push"} <= set(problems):
        md += [
            "\nThe paper's contrasts:\n\n",
            ContrastsToMarkdown(Contrasts(rows, results, problems)),
        ]
    md += ["\nEvery row:\n\n", RowsToMarkdown(rows)]
    return "".join(md)
