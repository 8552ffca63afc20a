"""The exit codes and the signal policy of every command (cli/exits.py),
through ``main`` with a command replaced by a test double of its ``Run``."""

import logging
import os
import signal

import pytest

import incapability.diagrams.cli.exits as mut
import incapability.diagrams.cli.robots as robots
from incapability.diagrams.cli.main import main
from incapability.models import InputError


def _Use(monkeypatch, run):
    monkeypatch.setattr(robots, "Run", run)
    return main(["robots"])


def test_a_command_returns_its_own_code(monkeypatch):
    assert _Use(monkeypatch, lambda args: mut.EXIT_FAILED) == mut.EXIT_FAILED


def test_bad_input_is_exit_2_and_one_line(monkeypatch, capsys):
    def Run(args):
        raise InputError("robot.yaml: gripper.open: expected a number")

    assert _Use(monkeypatch, Run) == mut.EXIT_USAGE
    err = capsys.readouterr().err
    assert err == (
        "incapability: error: robot.yaml: gripper.open: expected a number\n"
    )


def test_a_bug_is_not_hidden(monkeypatch):
    with pytest.raises(ZeroDivisionError):
        _Use(monkeypatch, lambda args: 1 / 0)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_is_128_plus_it(monkeypatch, capsys, signum):
    def Run(args):
        os.kill(os.getpid(), signum)
        raise AssertionError("the signal did not interrupt the command")

    assert _Use(monkeypatch, Run) == 128 + signum
    err = capsys.readouterr().err
    assert signal.Signals(signum).name in err and "no output" in err


def test_an_interruption_that_a_solver_swallows_is_still_reported(
    monkeypatch, caplog
):
    """A solver's callback turns the KeyboardInterrupt into its own error,
    and a planner logs that as a failure with a traceback (issue 24: SIGINT
    inside `report`'s reaction plan). The command still ends with 130, and
    nothing is logged after the signal."""
    log = logging.getLogger("incapability.systems.reaction_planning")

    def Run(args):
        log.warning("before the signal")
        try:
            os.kill(os.getpid(), signal.SIGINT)
        except KeyboardInterrupt:
            try:
                raise RuntimeError("solver callback raised")
            except RuntimeError:
                log.exception("planning raised")
        return 0

    with caplog.at_level(logging.WARNING):
        assert _Use(monkeypatch, Run) == 130
    messages = [r.getMessage() for r in caplog.records]
    assert "before the signal" in messages
    assert "planning raised" not in messages


def test_polling_sets_a_flag_instead_of_raising():
    run = mut.CommandRun()
    with run.Polling() as should_stop:
        assert not should_stop()
        os.kill(os.getpid(), signal.SIGTERM)
        assert should_stop()
    assert run.received == [signal.SIGTERM]
    # The handlers are restored.
    assert signal.getsignal(signal.SIGTERM) is not None
    run.Forget()
    assert run.received == []
