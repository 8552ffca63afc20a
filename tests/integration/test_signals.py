"""SIGINT and SIGTERM at seeded random moments of real commands.

Each case starts ``incapability`` as a subprocess (the installed entry
point) in a folder holding an older version of the command's output, sends
the signal after a delay drawn from a seeded generator, and checks: exit
code 130 (SIGINT) or 143 (SIGTERM), or 0 if the command had finished; no
traceback; no temporary file left; the older output intact unless the
message says the command wrote it (and then it is complete).
"""

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ENTRY = Path(sys.executable).parent / "incapability"
# (command, the output file that exists before, how long the command
# takes here at most, s): the delay is drawn in [0, that].
COMMANDS = {
    "plan": (["plan", "lift", "--json", "out/plan.json"], "plan.json", 6.0),
    "simulate": (
        ["simulate", "lift", "--repetitions", "1", "--log", "out/run.json"],
        "run.json",
        15.0,
    ),
    "compare": (
        ["compare", "--tasks", "lift", "push", "--out", "out"],
        "comparison.csv",
        15.0,
    ),
    "report": (["report", "--quick", "--out", "out"], "REPORT.md", 20.0),
}
OLD = '{"older": "output"}\n'


def _Case(name, signum, delay, tmp_path):
    argv, existing, _ = COMMANDS[name]
    out = tmp_path / "out"
    out.mkdir()
    (out / existing).write_text(OLD)
    process = subprocess.Popen(
        [str(ENTRY), *argv],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(delay)
    process.send_signal(signum)
    try:
        stdout, stderr = process.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        process.kill()
        pytest.fail(f"{name}: still running 120 s after {signum!r}")
    return process.returncode, stdout, stderr, out / existing


def _Check(name, signum, delay, tmp_path):
    rc, stdout, stderr, existing = _Case(name, signum, delay, tmp_path)
    where = f"{name} with {signal.Signals(signum).name} after {delay:.2f} s"
    assert "Traceback" not in stderr, (where, stderr)
    assert rc in (0, 128 + signum), (where, rc, stderr)
    if rc:
        assert signal.Signals(signum).name in stderr, (where, stderr)
    leftovers = [p for p in tmp_path.rglob("*") if p.name.startswith(".")]
    assert not leftovers, (where, leftovers)
    text = existing.read_text()
    if rc == 0 or str(existing) in stderr:
        # Written completely by this run.
        assert text != OLD, where
        if existing.suffix == ".json":
            json.loads(text)
    else:
        assert text == OLD, (where, text[:200])
    return rc


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(COMMANDS))
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_at_a_random_moment(tmp_path, name, signum):
    rng = random.Random(f"{name}-{int(signum)}-{os.environ.get('SEED', 0)}")
    delay = rng.uniform(0.0, COMMANDS[name][2])
    _Check(name, signum, delay, tmp_path)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_while_drake_loads(tmp_path, signum):
    """The first moments: the entry point is still importing Drake."""
    rc = _Check("plan", signum, 0.3, tmp_path)
    assert rc == 128 + signum


@pytest.mark.slow
@pytest.mark.parametrize(
    "name, signum, delay",
    [
        ("compare", signal.SIGINT, 3.0),
        ("simulate", signal.SIGTERM, 3.5),
        ("report", signal.SIGTERM, 6.0),
    ],
)
def test_signal_in_the_middle_of_the_work(tmp_path, name, signum, delay):
    """Moments when the command is surely still working (the random ones
    above may land after it has finished)."""
    assert _Check(name, signum, delay, tmp_path) == 128 + signum


def test_a_closed_stdout_ends_quietly():
    """``incapability tasks | head -1`` when the reader has gone away: no
    BrokenPipeError traceback, exit 141 (128 + SIGPIPE). The pipe's read
    end is closed before the command writes, so its first write fails."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        process = subprocess.run(
            [str(ENTRY), "tasks"],
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
        )
    finally:
        os.close(write_end)
    assert "Traceback" not in process.stderr, process.stderr
    assert "BrokenPipe" not in process.stderr, process.stderr
    assert process.returncode == 128 + signal.SIGPIPE
