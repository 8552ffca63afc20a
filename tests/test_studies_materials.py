"""The study's stimuli: each condition names the sequencer's baseline it
plays, and bad conditions or tasks are refused before anything is
simulated or written. (Making the materials, ten simulated runs, is
tested in tests/integration/test_study_stimuli.py.)"""

import pytest
from log_compare import Timeless

import incapability.diagrams.studies.materials as mut
from incapability.models import InputError
from incapability.systems.task_sequencing import BASELINES


def test_each_condition_is_a_baseline_the_sequencer_knows():
    assert mut.ConditionBaseline("expressive") is None
    assert mut.ConditionBaseline("repeated-failure") in BASELINES
    with pytest.raises(
        InputError, match="'mimed'.*expressive, repeated-failure"
    ):
        mut.ConditionBaseline("mimed")


@pytest.mark.parametrize(
    "tasks, conditions, words",
    [
        (["lift"], ["expressive", "mimed"], "unknown condition 'mimed'"),
        (["no_such_task"], ["expressive"], "no_such_task"),
    ],
)
def test_bad_input_is_refused_before_anything_is_written(
    tmp_path, tasks, conditions, words
):
    out = tmp_path / "study"
    with pytest.raises(InputError, match=words):
        mut.MakeStudyMaterials(tasks=tasks, conditions=conditions, out=out)
    assert not out.exists()


@pytest.mark.slow
def test_worker_processes_make_the_same_study_as_this_one(tmp_path):
    """``jobs`` = 2 (spawned workers, each simulating and rendering) and
    ``jobs`` = 1 (this process) write the same logs and the same number of
    video frames, and the workers leave no private folder behind. Runs cut
    at 0.4 s of simulated time keep it cheap; the code path is the whole
    one."""
    import dataclasses as dc
    import json

    import av

    from incapability.diagrams.reaction import ReactionOptions

    options = dc.replace(ReactionOptions(), max_duration=0.4)
    made = {}
    for jobs in (1, 2):
        out = tmp_path / f"jobs{jobs}"
        mut.MakeStudyMaterials(
            tasks=["push"],
            conditions=["expressive", "repeated-failure"],
            out=out,
            options=options,
            fps=5.0,
            size=(64, 48),
            jobs=jobs,
        )
        assert sorted(p.name for p in out.iterdir()) == [
            "index.html",
            "logs",
            "study.json",
            "videos",
        ]
        made[jobs] = {}
        for c in ("expressive", "repeated-failure"):
            log = json.loads((out / "logs" / f"push_{c}.json").read_text())
            with av.open(str(out / "videos" / f"push_{c}.mp4")) as video:
                frames = sum(1 for _ in video.decode(video=0))
            made[jobs][c] = (Timeless(log), frames)
    assert made[1] == made[2]
    assert made[1]["expressive"][1] >= 2
