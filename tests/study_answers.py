"""Shared by the study's tests: a complete, valid answers CSV of one
participant, written in Python from the study's own assignment (what the
page would download after a participant answered everything)."""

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
