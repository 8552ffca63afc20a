"""Simulated participants fill the real page; the analysis of the CSVs
equals the numbers computed directly from the participants and the
observer."""

import numpy as np
import pytest
from study_browser import LaunchOrSkip
from test_study_questionnaire import WriteTinyVideos

from incapability.diagrams.studies.analysis import AnalyzeResponses
from incapability.diagrams.studies.fill import FillQuestionnaire
from incapability.diagrams.studies.goal_observer import CANDIDATES, InferGoal
from incapability.diagrams.studies.participant import (
    ParticipantOptions,
    SimulateAnswers,
)
from incapability.diagrams.studies.questionnaire import (
    StudyAssignment,
    WriteStudy,
)

TASKS = ["lift", "push"]
CONDITIONS = ["attempt", "repeated_failure"]
# Observed mean displacements (base, shoulder, elbow, ee), m: the attempt
# moves along the task's direction, the repeated failure a little, mostly
# along another one (no ties for the correct goal).
DISPLACEMENTS = {
    "lift": {
        "attempt": np.array(
            [[0, 0, 0.0], [0, 0, 0.06], [0, 0, 0.1], [0, 0, 0.02]]
        ),
        "repeated_failure": np.tile([0.01, 0.0, 0.005], (4, 1)),
    },
    "push": {
        "attempt": np.array(
            [[0.05, 0, 0], [0.06, 0, 0], [0.08, 0, 0.01], [0, 0, 0]]
        ),
        "repeated_failure": np.tile([0.005, 0.0, 0.01], (4, 1)),
    },
}
PIDS = [str(k) for k in range(4)]


def _Seed(pid, task):
    return 1000 * int(pid) + TASKS.index(task)


def _Run(tmp_path, options):
    videos = {(t, c): f"{t}_{c}.mp4" for t in TASKS for c in CONDITIONS}
    WriteTinyVideos(tmp_path / "study", videos)
    page = WriteStudy(tasks=TASKS, videos=videos, out_dir=tmp_path / "study")
    answers = {}
    with LaunchOrSkip() as browser:
        for pid in PIDS:

            def Answer(task, condition, rated, pid=pid):
                a = SimulateAnswers(
                    task=task,
                    condition=condition,
                    displacements=DISPLACEMENTS[task],
                    rated_conditions=rated,
                    seed=_Seed(pid, task),
                    options=options,
                )
                answers[pid, task] = (condition, a)
                return a

            text = FillQuestionnaire(
                browser=browser, page_path=page, pid=pid, answer=Answer
            )
            out = tmp_path / "responses" / f"{pid}.csv"
            out.parent.mkdir(exist_ok=True)
            out.write_bytes(text.encode())
    results = AnalyzeResponses(
        tmp_path / "responses", conditions=CONDITIONS, seed=0
    )
    return page, answers, results


@pytest.mark.slow
def test_noisy_participants_end_to_end(tmp_path):
    page, answers, results = _Run(tmp_path, ParticipantOptions(noise=0.5))
    # The page showed what the Python assignment says.
    from incapability.diagrams.studies.questionnaire import LoadStudy

    study = LoadStudy(page.parent)
    for pid in PIDS:
        for b in StudyAssignment(study, pid).blocks:
            assert answers[pid, b.task][0] == b.condition
    for c in CONDITIONS:
        mine = [a for cond, a in answers.values() if cond == c]
        goal = [a.goal_ranking.index(0) + 1 for a in mine]
        cause = [a.cause_ranking.index(0) + 1 for a in mine]
        e = results.estimates
        assert e["goal_rank"][c].mean == pytest.approx(np.mean(goal))
        assert e["goal_top1"][c].mean == pytest.approx(
            np.mean(np.equal(goal, 1))
        )
        assert e["cause_rank"][c].mean == pytest.approx(np.mean(cause))
        assert e["goal_rating"][c].mean == pytest.approx(
            np.mean([a.goal_ratings[0] for a in mine])
        )
        rated = [a.perception[c][0] for _, a in answers.values()]
        assert results.perception["goal_easy"][c].mean == pytest.approx(
            np.mean(rated)
        )


@pytest.mark.slow
def test_noiseless_participants_rank_as_the_observer(tmp_path):
    _, answers, results = _Run(tmp_path, ParticipantOptions(noise=0.0))
    for c in CONDITIONS:
        ranks = [
            InferGoal(list(DISPLACEMENTS[task][cond]), CANDIDATES[task]).ranks[
                0
            ]
            for (_, task), (cond, _) in answers.items()
            if cond == c
        ]
        e = results.estimates
        assert e["goal_rank"][c].mean == pytest.approx(np.mean(ranks))
        assert e["goal_top1"][c].mean == pytest.approx(
            np.mean(np.equal(ranks, 1))
        )
    # The displacements make the attempt readable and the baseline not.
    assert results.estimates["goal_top1"]["attempt"].mean == 1.0
    assert results.estimates["goal_rank"]["repeated_failure"].mean == 2.0
