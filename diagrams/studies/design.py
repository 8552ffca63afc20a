"""The study's design and the sample it needs (paper Sec. 7).

Design: motion condition between-subjects for the goal and cause blocks
and within-subjects for the perception block (each participant rates every
robot), task between-subjects when each participant sees one task (the
paper: 24 participants per task, 12 per condition), counterbalanced by the
participant id (``assignment.py``: conditions alternate over consecutive
ids, task orders follow a Williams square).

Power: the paper reports each between-subjects effect as F(1, 119); with
two groups F = t², so Cohen's d = 2 √(F / df_error) (the usual conversion
for equal groups). The participants needed per condition for 80 % power
at α = .05, two-sided, is statsmodels' ``TTestIndPower.solve_power`` for
that d, rounded up; a cell (task × condition) needs that number divided by
the number of tasks, rounded up, as the paper's tests pool the tasks.
"""

import dataclasses as dc
import math

# The paper's between-subjects F(1, 119) per measure (Sec. 7).
PAPER_F = {
    "goal_rating": 19.43,
    "goal_rank": 30.69,
    "cause_rating": 13.6,
    "cause_rank": 23.71,
}
PAPER_DF_ERROR = 119
POWER = 0.8
ALPHA = 0.05


@dc.dataclass(frozen=True)
class PowerRow:
    measure: str
    # The paper's F(1, 119) and the Cohen's d it implies.
    f: float
    d: float
    # Participants per condition (pooled over tasks) for POWER.
    per_condition: int


def CohensD(f: float, df_error: int = PAPER_DF_ERROR) -> float:
    """d of a two-group F(1, df_error) (module doc)."""
    return 2.0 * math.sqrt(f / df_error)


def PowerTable(power: float = POWER, alpha: float = ALPHA) -> list[PowerRow]:
    """Participants needed per condition for each of the paper's effects."""
    from statsmodels.stats.power import TTestIndPower

    rows = []
    for measure, f in PAPER_F.items():
        d = CohensD(f)
        n = TTestIndPower().solve_power(
            effect_size=d, alpha=alpha, power=power, alternative="two-sided"
        )
        rows.append(PowerRow(measure, f, d, int(math.ceil(n))))
    return rows


def NeededPerCondition(power: float = POWER) -> int:
    """The largest of ``PowerTable``: enough for every reported effect."""
    return max(r.per_condition for r in PowerTable(power))


def DesignText(
    *, tasks, conditions, every_task: bool = False, power: float = POWER
) -> str:
    """What ``study make`` prints: the design and the sample it needs."""
    rows = PowerTable(power)
    need = max(r.per_condition for r in rows)
    per_cell = math.ceil(need / len(tasks))
    n = len(tasks) * len(conditions)
    task_design = (
        "every task for each participant (within-subjects), in orders of a "
        "Williams square, conditions alternating over ids and tasks"
        if every_task
        else "one task per participant (between-subjects, as the paper); "
        f"ids 0 to {n - 1} fill every task x condition cell once, and so "
        "on for each next run of ids"
    )
    lines = [
        f"Design: {len(conditions)} motion conditions "
        f"({', '.join(conditions)}) between-subjects for the goal and cause "
        "questions, within-subjects for the perception questions; "
        f"{len(tasks)} task(s) ({', '.join(tasks)}): {task_design}.",
        f"Participants needed for {power:.0%} power (alpha = {ALPHA}, "
        "two-sided) at the paper's effect sizes (d from its F(1, 119)):",
    ]
    for r in rows:
        lines.append(
            f"  {r.measure:<13} F = {r.f:6.2f}  d = {r.d:.2f}  "
            f"{r.per_condition} per condition"
        )
    participants = (
        math.ceil(need * len(conditions) / len(tasks))
        if every_task
        else per_cell * len(tasks) * len(conditions)
    )
    lines.append(
        f"  => {need} blocks per condition, {per_cell} per cell (task x "
        f"condition): {participants} participants "
        "(the paper: 60 per condition, 12 per cell, 120 participants)."
    )
    return "\n".join(lines)
