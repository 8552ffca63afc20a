"""The run record's own parts: its time windows, the x_f it shows,
FiniteOrNone, and the verdict of a run (JudgeRun) on synthetic records."""

import numpy as np
import pytest
from synthetic_run import SyntheticRun

from incapability.diagrams.reaction_run import (
    FiniteOrNone,
    JudgeRun,
    Outcome,
    ReactionRun,
    VerdictConfig,
)
from incapability.models import InputError
from incapability.systems.task_sequencing import Phase


def _Run(**fields) -> ReactionRun:
    """A synthetic run record: the hand goes from 0.3 m away to x_f."""
    n = 50
    x_f = np.array([0.6, -0.2, 0.8])
    ee = x_f + np.linspace(0.3, 0.0, n)[:, None] * np.array([[-1, 0, 0]])
    base = dict(
        task="toy",
        variant="incapable",
        baseline=None,
        robot=None,
        robot_fields={},
        times=np.linspace(0, 1, n),
        plant_states=np.zeros((n, 1)),
        positions=np.zeros((n, 1)),
        commanded_positions=np.zeros((n, 1)),
        ee_positions=ee,
        object_positions=np.tile(x_f, (n, 1)),
        object_poses=np.zeros((n, 7)),
        ee_in_object=np.zeros((n, 3)),
        diagnostic_names=[],
        diagnostics=np.zeros((n, 0)),
        stuck=np.zeros(n, dtype=bool),
        phases=[],
        plans=[],
        detection_time=0.5,
        release_time=None,
        x_f=x_f.copy(),
        x_f_scenario=x_f,
        x_d=x_f + [0, 0, 0.2],
        lock_release_time=None,
        sim_time=1.0,
        wall_time=1.0,
        finished=True,
    )
    base.update(fields)
    return ReactionRun(**base)


def test_verdicts_tell_the_outcomes_apart():
    x_f = np.array([0.6, -0.2, 0.8])
    assert JudgeRun(_Run()).outcome is Outcome.AS_DESIGNED
    assert JudgeRun(_Run()).exit_code == 0
    far = JudgeRun(_Run(x_f=x_f + [0, 0, -0.52]))
    assert far.outcome is Outcome.X_F_FAR and "520 mm" in far.Describe()
    assert JudgeRun(_Run(detection_time=None)).outcome is Outcome.NOT_STUCK
    short = JudgeRun(_Run(finished=False))
    assert short.outcome is Outcome.CUT_SHORT and short.exit_code == 7
    sagged = _Run(
        ee_positions=np.tile(x_f + [0, 0, -0.075], (50, 1)),
        detection_time=None,
        x_f=None,
        finished=False,
    )
    verdict = JudgeRun(sagged)
    assert verdict.outcome is Outcome.NEVER_REACHED_X_F
    assert verdict.problems == [
        Outcome.NEVER_REACHED_X_F,
        Outcome.NOT_STUCK,
        Outcome.CUT_SHORT,
    ]
    assert "within 75 mm" in verdict.Describe()
    capable = _Run(variant="capable", detection_time=None, x_f=None)
    away = JudgeRun(capable)
    assert away.outcome is Outcome.AWAY_FROM_X_D
    assert "200 mm from x_d" in away.Describe()
    assert JudgeRun(capable, VerdictConfig(goal_tolerance=0.3)).exit_code == 0
    # Every outcome has its own exit status, none of them 1, 2 or 128+.
    codes = [o.exit_code for o in Outcome]
    assert len(set(codes)) == len(codes)
    assert not {1, 2} & set(codes) and max(codes) < 128


def test_the_verdict_tolerances_are_reaction_options(tmp_path):
    """simulate judges with ReactionOptions.verdict, loadable from its
    --options YAML and checked like every other option."""
    from incapability.diagrams.reaction import LoadReactionOptions

    path = tmp_path / "options.yaml"
    path.write_text("verdict: {goal_tolerance: 0.3}\n")
    options = LoadReactionOptions(str(path))
    assert options.verdict == VerdictConfig(goal_tolerance=0.3)
    capable = _Run(variant="capable", detection_time=None, x_f=None)
    assert JudgeRun(capable, options.verdict).exit_code == 0
    path.write_text("verdict: {reach_tolerance: -0.01}\n")
    with pytest.raises(InputError, match="verdict.reach_tolerance"):
        LoadReactionOptions(str(path))


def test_windows_merge_adjacent_phases_and_mask_the_samples():
    dut = SyntheticRun(
        times=np.arange(7.0),
        positions=np.zeros((7, 2)),
        phases=[
            ("task", 0.0, 1.0),
            ("attempt_1", 1.0, 2.0),
            ("rewind_1", 2.0, 3.0),
            ("hold", 3.0, 4.0),
            ("attempt_2", 4.0, 5.0),
            ("hold", 5.0, 6.0),
        ],
        x_f=[0, 0, 0],
        x_d=[1, 0, 0],
    )
    assert dut.Windows() == [(1.0, 3.0), (4.0, 5.0)]
    assert dut.Windows(Phase.ATTEMPT) == [(1.0, 2.0), (4.0, 5.0)]
    assert dut.reacting().tolist() == [0, 1, 1, 1, 1, 1, 0]
    assert dut.InWindows(Phase.HOLD).tolist() == [0, 0, 0, 1, 1, 1, 1]


def test_the_shown_x_f_is_the_measured_one():
    kw = dict(
        times=[0.0, 1.0],
        positions=np.zeros((2, 2)),
        phases=[("task", 0.0, 1.0)],
        x_d=[1, 0, 0],
    )
    dut = SyntheticRun(x_f=[0.1, 0.2, 0.3], **kw)
    dut.x_f_scenario = np.array([0.0, 0.2, 0.3])
    np.testing.assert_array_equal(dut.FailurePoint(), [0.1, 0.2, 0.3])
    dut.x_f = None
    np.testing.assert_array_equal(dut.FailurePoint(), [0.0, 0.2, 0.3])


def test_finite_or_none():
    assert FiniteOrNone(None) is None
    assert FiniteOrNone(float("nan")) is None
    assert FiniteOrNone(float("inf")) is None
    assert FiniteOrNone(np.float64(2.5)) == 2.5
    assert type(FiniteOrNone(np.float64(2.5))) is float
