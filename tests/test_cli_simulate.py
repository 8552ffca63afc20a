"""`incapability simulate`'s command on a run made by hand: what it prints
of a run, its verdict, the log written with the verdict; and what it
refuses before simulating (exit 2 naming it). (Simulating through the
command: tests/integration/test_cli.py.)"""

import argparse
import json

import numpy as np
import pytest
from synthetic_run import SyntheticRun

import incapability.diagrams.cli.simulate as mut
from incapability.diagrams.cli.main import main
from incapability.diagrams.reaction_run import JudgeRun, Outcome
from incapability.models.scenario import LoadScenario

X_F = [0.65, -0.2, 0.76]


@pytest.fixture(scope="module")
def run():
    n = 7
    return SyntheticRun(
        times=np.arange(n) * 0.5,
        positions=np.zeros((n, 13)),
        phases=[("task", 0, 1), ("attempt_1", 1, 2), ("rewind_1", 2, 3)],
        x_f=X_F,
        x_d=[0.65, -0.2, 0.96],
        object_poses=np.tile([1, 0, 0, 0, *X_F], (n, 1)),
    )


def test_a_run_is_printed_phase_by_phase(run, capsys):
    mut._PrintRun(LoadScenario("lift"), run)
    assert capsys.readouterr().out.splitlines() == [
        "lift (incapable): simulated 3.00 s; not stuck; phases: task, "
        "attempt_1, rewind_1",
        "  measured x_f [0.65, -0.2, 0.76] (0 mm from the scenario's)",
        "  end-effector drift during the attempts: 0.0 mm",
        "  object moved at most 0.0 mm",
    ]


def test_the_verdict_is_printed_and_the_log_carries_it(run, tmp_path, capsys):
    verdict = mut._Judge(run, None)
    assert verdict.outcome is Outcome.NOT_STUCK
    assert "never detected as stuck" in capsys.readouterr().out
    args = argparse.Namespace(log=str(tmp_path / "run.json"), record=None)
    mut._Write(args, run, verdict, None)
    log = json.loads((tmp_path / "run.json").read_text())
    assert log["verdict"] == JudgeRun(run).ToJson()
    assert log["verdict"]["exit_code"] == Outcome.NOT_STUCK.exit_code
    assert log["task"] == "lift"
    assert capsys.readouterr().out == f"wrote {tmp_path / 'run.json'}\n"


@pytest.mark.parametrize(
    "argv, words",
    [
        (
            ["simulate", "lift", "--compare-baseline"],
            "needs --record or --meshcat",
        ),
        (["simulate", "no_such_task"], "unknown task 'no_such_task'"),
        (["simulate", "lift", "--options", "{tmp}/none.yaml"], "none.yaml"),
    ],
)
def test_what_it_cannot_run_is_exit_2_before_simulating(
    tmp_path, capsys, argv, words
):
    argv = [a.format(tmp=tmp_path) for a in argv]
    assert main([*argv, "--log", str(tmp_path / "run.json")]) == 2
    assert words in capsys.readouterr().err
    assert not (tmp_path / "run.json").exists()
