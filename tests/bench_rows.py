"""Shared by the benchmark's tests: a results row with every column."""

from incapability.diagrams.bench.results import COLUMNS


def Row(**cells) -> dict:
    """A plan row of task "t" with every column empty but its identity,
    then ``cells``."""
    row = dict.fromkeys(COLUMNS)
    row.update(
        task_id="t",
        family="f",
        direction="up",
        variant="plan",
        status="ok",
        reason="",
        plan_status="",
        plan_json="",
        log_json="",
        command="",
    )
    row.update(cells)
    return row
