"""The installed entry point: a signal while Drake is still loading ends
the process at once with 128 + the signal and one line, no traceback;
afterwards the command line's own policy takes over."""

import signal
import subprocess
import sys

import incapability.diagrams.cli.launch as mut


def test_a_signal_while_starting_is_one_line_and_128_plus_it():
    code = (
        "import signal, incapability.diagrams.cli.launch as m\n"
        "m._ExitNow(signal.SIGTERM, None)\n"
        "print('not reached')\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 128 + signal.SIGTERM
    assert done.stdout == ""
    assert done.stderr == (
        "incapability: interrupted by SIGTERM while starting; no output was "
        "written\n"
    )


def test_main_guards_the_start_then_runs_the_command(capsys):
    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        assert mut.main(["tasks"]) == 0
        # Installed before the command line was imported; the command's
        # own policy (exits.CommandRun) puts back what it found.
        for s in saved:
            assert signal.getsignal(s) is mut._ExitNow
    finally:
        for s, handler in saved.items():
            signal.signal(s, handler)
    assert capsys.readouterr().out.startswith("lift ")
