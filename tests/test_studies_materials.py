"""The study's stimuli: each condition names the sequencer's baseline it
plays, and bad conditions or tasks are refused before anything is
simulated or written. (Making the materials, ten simulated runs, is
tested in tests/integration/test_study_stimuli.py.)"""

import pytest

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
