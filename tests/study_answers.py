"""Shared by the study's tests: a complete, valid answers CSV of one
participant, written in Python from the study's own assignment (what the
page would download after a participant answered everything); and the
analysis's small set of answers (FIXTURE) as CSV rows."""

import csv
import io

from incapability.diagrams.studies.questionnaire import (
    CSV_COLUMNS,
    StudyAssignment,
)


def AnswersCsv(study, pid: str, *, value: int = 3) -> str:
    """Every question of ``pid`` answered with ``value`` (ratings), the
    order shown (rankings), "a cup" (open text), the attention checks as
    instructed, every video watched."""
    rows = [dict(pid=pid, question="meta", item="started", value="t0")]
    for k, b in enumerate(StudyAssignment(study, pid).blocks):
        q = study.questions[b.task]
        base = dict(
            pid=pid,
            block=k,
            task=b.task,
            condition=b.condition,
            rated_condition=b.condition,
            t_shown="2026-01-01T00:00:00Z",
            t_answered="2026-01-01T00:01:00Z",
        )
        for c in b.rated_conditions:
            rows.append(
                base | dict(rated_condition=c, question="video_ended", value=1)
            )
        for kind, order in (("goal", b.goal_order), ("cause", b.cause_order)):
            statements = q[f"{kind}s"]
            rows.append(base | dict(question=f"{kind}_text", value="a cup"))
            for pos, i in enumerate(order):
                rows.append(
                    base
                    | dict(
                        question=f"{kind}_rating",
                        item_index=i,
                        item=statements[i],
                        shown_position=pos + 1,
                        value=value,
                    )
                )
                rows.append(
                    base
                    | dict(
                        question=f"{kind}_rank",
                        item_index=i,
                        item=statements[i],
                        shown_position=pos + 1,
                        value=pos + 1,
                    )
                )
        for page, (_, point) in study.attention_checks.items():
            rows.append(
                base
                | dict(
                    question="attention",
                    item=page,
                    item_index=point,
                    value=point,
                )
            )
        for c in b.rated_conditions:
            for i, (item, _) in enumerate(q["perception"]):
                rows.append(
                    base
                    | dict(
                        rated_condition=c,
                        question="perception",
                        item_index=i,
                        item=item,
                        shown_position=i + 1,
                        value=value,
                    )
                )
    out = io.StringIO()
    w = csv.DictWriter(out, fieldnames=list(CSV_COLUMNS), lineterminator="\r\n")
    w.writeheader()
    w.writerows(rows)
    return out.getvalue()


# The analysis's test answers: per condition, per participant, (rank of
# the correct goal, rank of the true cause, rating of the correct goal,
# perception item 0 of the participant's own robot, of the other robot).
FIXTURE = {
    "attempt": [
        (1, 1, 5, 5, 2),
        (1, 2, 4, 4, 2),
        (1, 1, 5, 5, 3),
        (2, 3, 3, 4, 4),
    ],
    "repeated_failure": [
        (1, 3, 3, 2, 4),
        (2, 4, 2, 1, 5),
        (3, 2, 4, 3, 4),
        (2, 3, 3, 2, 5),
    ],
}


OTHER = {"attempt": "repeated_failure", "repeated_failure": "attempt"}


def Rows() -> list[dict]:
    """The FIXTURE's answers as the rows of answers CSVs."""
    rows = []
    for condition, people in FIXTURE.items():
        for k, (goal, cause, rating, mine, theirs) in enumerate(people):
            pid = f"{condition[0]}{k}"
            base = dict(
                pid=pid,
                block=0,
                task="lift",
                condition=condition,
                rated_condition=condition,
                item="",
                shown_position=1,
                t_shown="2026-01-01T00:00:00Z",
                t_answered="2026-01-01T00:01:00Z",
            )
            rows.append(
                base | dict(question="video_ended", item_index="", value=1)
            )
            rows.append(
                base | dict(question="goal_rank", item_index=0, value=goal)
            )
            rows.append(
                base | dict(question="goal_rank", item_index=1, value=5 - goal)
            )
            rows.append(
                base | dict(question="cause_rank", item_index=0, value=cause)
            )
            rows.append(
                base | dict(question="goal_rating", item_index=0, value=rating)
            )
            rows.append(
                base
                | dict(question="goal_text", item_index="", value='a "b", c')
            )
            rows.append(
                base | dict(question="perception", item_index=0, value=mine)
            )
            rows.append(
                base
                | dict(
                    question="perception",
                    item_index=0,
                    value=theirs,
                    rated_condition=OTHER[condition],
                )
            )
    return rows


def WriteRows(path, rows, columns=CSV_COLUMNS):
    """``rows`` as an answers CSV at ``path``."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(columns), extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    return path


def Analyzed(tmp_path, analysis):
    """``analysis.AnalyzeResponses`` of the FIXTURE's answers, written as
    two CSV files in ``tmp_path``."""
    rows = Rows()
    WriteRows(tmp_path / "a.csv", rows[: len(rows) // 2])
    WriteRows(tmp_path / "b.csv", rows[len(rows) // 2 :])
    return analysis.AnalyzeResponses(
        tmp_path, conditions=["attempt", "repeated_failure"], seed=1
    )
