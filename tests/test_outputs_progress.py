"""The progress line of `report`, `compare` and `sweep`: its format against
hand-computed values, and how it is written to a terminal and to a file."""

import io
import math

import pytest

import incapability.diagrams.outputs.progress as mut
from incapability.diagrams.studies.report import ReportSteps
from incapability.models.scenario import BuiltinTaskNames


@pytest.mark.parametrize(
    "seconds, text",
    [
        (0.0, "0:00"),
        (4.4, "0:04"),
        (59.6, "1:00"),
        (754.0, "12:34"),
        (3725.0, "1:02:05"),
        (math.nan, "-:--"),
        (math.inf, "-:--"),
        (-1.0, "-:--"),
    ],
)
def test_format_duration(seconds, text):
    assert mut.FormatDuration(seconds) == text


def test_format_progress():
    # 3 of 9 in 6 s: 2 s a step, 6 steps left, 12 s; 3/9 is 33 %.
    assert (
        mut.FormatProgress(3, 9, 6.0, "lift q l2")
        == "[3/9]  33% ETA 0:12 lift q l2"
    )
    # 3 of 18 in 1.2 s: 0.4 s a step, 15 left, 6 s; 3/18 is 16.7 %.
    assert mut.FormatProgress(3, 18, 1.2, "x") == "[ 3/18]  16% ETA 0:06 x"
    # 25 of 40 in 100 s: 4 s a step, 15 left, 60 s.
    assert mut.FormatProgress(25, 40, 100.0, "") == "[25/40]  62% ETA 1:00"
    assert mut.FormatProgress(0, 4, 0.0, "a") == "[0/4]   0% ETA -:-- a"
    assert mut.FormatProgress(9, 9, 30.0, "b") == "[9/9] 100% ETA 0:00 b"


class _Clock:
    """Seconds that advance by ``step`` at every call after the first."""

    def __init__(self, step):
        self.t, self.step = -step, step

    def __call__(self):
        self.t += self.step
        return self.t


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_one_line_per_step_when_not_a_terminal():
    stream = io.StringIO()
    dut = mut.Progress(3, "sweep", stream=stream, clock=_Clock(2.0))
    dut.Step("a")
    dut("bb")
    dut.Step("c")
    assert stream.getvalue().splitlines() == [
        "sweep [1/3]  33% ETA 0:04 a",
        "sweep [2/3]  66% ETA 0:02 bb",
        "sweep [3/3] 100% ETA 0:00 c",
    ]


def test_one_rewritten_line_on_a_terminal(monkeypatch):
    monkeypatch.setenv("COLUMNS", "120")
    stream = _Terminal()
    with mut.Progress(2, "", stream=stream, clock=_Clock(1.0)) as dut:
        dut.Step("longer")
        dut.Step("x")
    # The second line covers the first one's tail; the last step ends it.
    first = "[1/2]  50% ETA 0:01 longer"
    second = "[2/2] 100% ETA 0:00 x"
    assert stream.getvalue() == (
        "\r" + first + "\r" + second.ljust(len(first)) + "\n"
    )


def test_a_line_fits_the_terminal(monkeypatch):
    monkeypatch.setenv("COLUMNS", "20")
    stream = _Terminal()
    mut.Progress(4, "compare", stream=stream).Step("lift ee proj")
    # One column is left free, so that the cursor does not wrap.
    assert stream.getvalue() == "\rcompare [1/4]  25% "


def test_an_interrupted_line_is_ended(monkeypatch):
    monkeypatch.setenv("COLUMNS", "120")
    stream = _Terminal()
    with pytest.raises(KeyboardInterrupt):
        with mut.Progress(5, "report", stream=stream) as dut:
            dut.Step("a")
            raise KeyboardInterrupt
    assert stream.getvalue().startswith("\rreport [1/5]  20% ETA")
    assert stream.getvalue().endswith(" a\n")


def test_report_steps():
    # Section 1: 2 kinematics × (1 task (quick) or 2) × 3 costs × 3
    # distances, and a c_ee plan per task; section 2: 2 runs per task;
    # 3: 2 or 4 conditions; 4: a speed measurement per task.
    assert ReportSteps(quick=True) == 2 * 9 + 2 * (1 + 2 + 1) + 2
    tasks = len(BuiltinTaskNames())
    assert ReportSteps(quick=False) == 2 * 18 + tasks * (1 + 2 + 1) + 4
