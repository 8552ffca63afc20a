"""Mutation score of the pure decision modules of systems/ (issue 12).

Runs cosmic-ray (``pip install cosmic-ray``; tested with 8.7.0) over each
module in MODULES with the fast unit tests that cover it, and prints, per
module: mutants, killed, survived, timeout, equivalent and the score
(killed + equivalent) / mutants. A mutant is one small change to the code
(``<`` to ``<=``, ``+`` to ``-``, a number plus one, ``and`` to ``or``, …);
it is *killed* when the tests fail on it. A survivor is a missing test,
unless it cannot change behaviour: those are listed in EQUIVALENT below,
each with the reason, judged by hand: most are exact (no input tells
them apart), a few only "in effect" (they differ below any tolerance that
matters, e.g. at the exact boundary of a tolerance), and those say so.
Operators whose mutants only crash (EXCLUDED_OPERATORS) are not run. Not
run in CI: one test run per mutant, about 1,000 mutants, 17 minutes on
two shared cores (one worker, at nice 10).

cosmic-ray mutates the file on disk, so everything happens in a copy: the
package folders are copied to ``<tmp>/src/incapability/``, which comes
before the editable install on PYTHONPATH, and the tests run there. The
working tree is never written (its sources are hashed before and after),
and the copy is removed at the end, on Ctrl-C and on SIGTERM.

A test run per mutant would spend most of its time importing pydrake and
pytest, so cosmic-ray's test command is a small client of a server (this
script, ``--serve``) that has imported them once and forks a pytest run
per mutant; the fork has never imported the package, so it imports the
mutated file. The client prints the first failing test, which tells the
mutants killed only by tests not yet committed (the "before" table).

Usage (from the repository root)::

    .venv/bin/python benchmarks/mutation.py --survivors
    .venv/bin/python benchmarks/mutation.py --modules timing --survivors
    # After adding a test: keep the session, then re-run its survivors.
    .venv/bin/python benchmarks/mutation.py --keep /tmp/mut
    .venv/bin/python benchmarks/mutation.py --keep /tmp/mut --again
"""

import argparse
import contextlib
import dataclasses as dc
import hashlib
import json
import os
import re
import shlex
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

_ROOT = Path(__file__).resolve().parent.parent

# Module of systems/ → the unit tests that cover it.
MODULES = {
    "stuck_detection": ["tests/test_stuck_detection.py"],
    "task_sequencing": ["tests/test_task_sequencing.py"],
    "similarity": ["tests/test_similarity.py"],
    "timing": ["tests/test_timing.py"],
    "lock": ["tests/test_lock.py"],
    # The Systems around two of them, with the tests written for their
    # survivors (named by the behaviour they pin).
    "stuck_object_detector": [
        "tests/test_stuck_object_detector.py",
        "tests/integration/test_detector_observation_and_timing.py",
    ],
    "task_sequencer": [
        "tests/test_task_sequencer.py",
        "tests/integration/test_sequencer_commands_and_timing.py",
    ],
}

# Operators not run. Each turns arithmetic on floats and arrays into a
# TypeError at the first call (a shift, a bitwise operator, ``~`` on a
# float), or compares a number by identity, or is a mere variant of
# another (``//``, ``%`` for ``/``), so its mutants are killed by any test
# that executes the line and would only inflate the score. ``|`` in type
# annotations (``float | None``) is not code.
EXCLUDED_OPERATORS = [
    r"core/ReplaceBinaryOperator_\w+_(FloorDiv|Mod|RShift|LShift|BitOr"
    r"|BitAnd|BitXor)$",
    r"core/ReplaceBinaryOperator_(FloorDiv|Mod|RShift|LShift|BitOr|BitAnd"
    r"|BitXor)_\w+$",
    r"core/ReplaceComparisonOperator_(Eq|NotEq|Lt|LtE|Gt|GtE)_(Is|IsNot)$",
    r"core/ReplaceComparisonOperator_(Is|IsNot)_(Lt|LtE|Gt|GtE)$",
    r"core/ReplaceUnaryOperator_\w*Invert\w*$",
]


@dc.dataclass(frozen=True)
class Equivalent:
    """A surviving mutant that cannot change behaviour (or, if its reason
    starts with _NEAR, changes it only below any tolerance that matters),
    judged by hand."""

    # The module (a key of MODULES).
    module: str
    # The source line, and the line as the mutant has it (both stripped).
    line: str
    mutated: str
    # Why no input can tell the two apart.
    reason: str


_NEAR = "Equivalent in effect, not to the last bit: "
_K_AT_MOST_N = (
    "The repetition k never exceeds options.repetitions N: it starts at 1 "
    "and grows by one only while k < N (N >= 1 is validated)."
)

EQUIVALENT: list[Equivalent] = [
    # --- timing.py ---------------------------------------------------------
    Equivalent(
        "timing",
        "*,",
        "/,",
        "TimeScaledPath's bare * becomes /: the first three arguments turn "
        "positional-only and t0, min_duration positional-or-keyword. Every "
        "call passes the first three by position and the rest by keyword, "
        "which both signatures accept and treat alike.",
    ),
    Equivalent(
        "timing",
        "if len(knots) == 1:",
        "if len(knots) <= 1:",
        "_Dedupe always keeps the first knot, so len(knots) >= 1.",
    ),
    Equivalent(
        "timing",
        "for q in knots[1:]:",
        "for q in knots[ 0:]:",
        "The first knot is then compared with itself (difference 0 <= 1e-9) "
        "and dropped: the same knots come out.",
    ),
    Equivalent(
        "timing",
        "[t0, t0 + min_duration], np.stack([knots[0], knots[0]], axis=1)",
        "[t0, t0 + min_duration], np.stack([knots[ -1], knots[0]], axis=1)",
        "In the single-knot branch knots[-1] is knots[0].",
    ),
    Equivalent(
        "timing",
        "[t0, t0 + min_duration], np.stack([knots[0], knots[0]], axis=1)",
        "[t0, t0 + min_duration], np.stack([knots[0], knots[ -1]], axis=1)",
        "In the single-knot branch knots[-1] is knots[0].",
    ),
    Equivalent(
        "timing",
        "if np.max(np.abs(q - out[-1])) > 1e-9:",
        "if np.max(np.abs(q - out[-1])) >= 1e-9:",
        _NEAR + "the boundary of a tolerance; only a knot step of exactly "
        "1e-9 rad tells them apart, and either answer is right there.",
    ),
    Equivalent(
        "timing",
        "times = np.concatenate([[0.0], np.cumsum(np.maximum(seg, 1e-6))])",
        "times = np.concatenate([[0.0], np.cumsum(np.maximum(seg, "
        "-0.999999))])",
        _NEAR + "removes the 1 µs floor of a segment's time at the limits. "
        "After _Dedupe every seg > 0, so only segments shorter than 1 µs "
        "change, and only by less than 1 µs of unscaled time.",
    ),
    Equivalent(
        "timing",
        "samples = np.linspace(0.0, times[-1], 200)",
        "samples = np.linspace(0.0, times[-1], 201)",
        _NEAR + "the resolution of the sampled peak velocity (1e-4 "
        "relative on a cubic segment, the tests allow 1 %).",
    ),
    Equivalent(
        "timing",
        "samples = np.linspace(0.0, times[-1], 200)",
        "samples = np.linspace(0.0, times[-1], 199)",
        _NEAR + "the resolution of the sampled peak velocity (1e-4 "
        "relative on a cubic segment, the tests allow 1 %).",
    ),
    Equivalent(
        "timing",
        "def Hold(q, t0: float, duration: float = 1e3) -> PiecewisePolynomial:",
        "def Hold(q, t0: float, duration: float = 1001.0) -> "
        "PiecewisePolynomial:",
        "The default only has to outlast any run (tens of seconds); Commanded "
        "clamps to the end, so a longer hold is the same command.",
    ),
    Equivalent(
        "timing",
        "def Hold(q, t0: float, duration: float = 1e3) -> PiecewisePolynomial:",
        "def Hold(q, t0: float, duration: float = 999.0) -> "
        "PiecewisePolynomial:",
        "The default only has to outlast any run (tens of seconds).",
    ),
    # --- stuck_detection.py ------------------------------------------------
    Equivalent(
        "stuck_detection",
        "np.linalg.norm(obs.v_WO + rng.normal(0.0, v_std, 3))",
        "np.linalg.norm(obs.v_WO - rng.normal(0.0, v_std, 3))",
        _NEAR + "n and −n are the same zero-mean Gaussian: the mutant draws "
        "another, equally likely, noise (still repeatable by seed and "
        "index).",
    ),
    Equivalent(
        "stuck_detection",
        "0.0, obs.contact_force + rng.normal(0.0, noise.force_std)",
        "0.0, obs.contact_force - rng.normal(0.0, noise.force_std)",
        _NEAR + "n and −n are the same zero-mean Gaussian (see v_WO).",
    ),
    Equivalent(
        "stuck_detection",
        "p_WE=obs.p_WE + rng.normal(0.0, p_std, 3),",
        "p_WE=obs.p_WE - rng.normal(0.0, p_std, 3),",
        _NEAR + "n and −n are the same zero-mean Gaussian (see v_WO).",
    ),
    Equivalent(
        "stuck_detection",
        "p_WO=obs.p_WO + rng.normal(0.0, p_std, 3),",
        "p_WO=obs.p_WO - rng.normal(0.0, p_std, 3),",
        _NEAR + "n and −n are the same zero-mean Gaussian (see v_WO).",
    ),
    Equivalent(
        "stuck_detection",
        "seed: int = 0",
        "seed: int = 1",
        _NEAR + "the default seed picks which noise a run draws; no "
        "behaviour depends on its value, only on its being fixed.",
    ),
    Equivalent(
        "stuck_detection",
        "if obs.time - m.since >= config.dwell_time - 1e-9:",
        "if obs.time - m.since > config.dwell_time - 1e-9:",
        _NEAR + "the boundary of a tolerance on a float sum of periods; "
        "only a dwell of exactly dwell_time − 1e-9 s tells them apart.",
    ),
    Equivalent(
        "stuck_detection",
        "if previous is None or config.filter_time_constant <= 0:",
        "if previous is None or config.filter_time_constant == 0:",
        "Differs only for a negative time constant, which "
        "ValidateReactionOptions rejects (every number in [0, 1e6]).",
    ),
    # --- lock.py -----------------------------------------------------------
    Equivalent(
        "lock",
        "def __init__(self, *, parameters: LockParameters, period: float = "
        "0.01):",
        "def __init__(self, /, parameters: LockParameters, period: float = "
        "0.01):",
        "Lock's bare * becomes /: parameters and period may then also be "
        "passed by position; every keyword call behaves the same.",
    ),
    Equivalent(
        "lock",
        "_OMEGA_DT = 0.5",
        "_OMEGA_DT = -0.5",
        "Used only squared: (time_step / _OMEGA_DT) ** 2.",
    ),
    Equivalent(
        "lock",
        "[1.0 if parameters.engaged else 0.0, math.nan]",
        "[ 2.0 if parameters.engaged else 0.0, math.nan]",
        "The engaged state is only ever compared with 0.5.",
    ),
    Equivalent(
        "lock",
        "[1.0 if parameters.engaged else 0.0, math.nan]",
        "[1.0 if parameters.engaged else -1.0, math.nan]",
        "The engaged state is only ever compared with 0.5.",
    ),
    Equivalent(
        "lock",
        "engaged = 0.0",
        "engaged = -1.0",
        "The engaged state is only ever compared with 0.5.",
    ),
    Equivalent(
        "lock",
        "and self._release_port.Eval(context)[0] > 0.5",
        "and self._release_port.Eval(context)[ -1] > 0.5",
        "The release port has size 1: [-1] is [0].",
    ),
    Equivalent(
        "lock",
        "return engaged > 0.5 and (t is None or context.get_time() < t)",
        "return engaged >= 0.5 and (t is None or context.get_time() < t)",
        "The engaged state is 0 or 1, never 0.5.",
    ),
    Equivalent(
        "lock",
        "if engaged > 0.5 and (asked or not self.Engaged(context)):",
        "if engaged >= 0.5 and (asked or not self.Engaged(context)):",
        "The engaged state is 0 or 1, never 0.5.",
    ),
    # --- task_sequencing.py ------------------------------------------------
    Equivalent(
        "task_sequencing",
        "return np.array([self.nominal.Closed(q) for q in knots]).reshape(-1, "
        "n)",
        "return np.array([self.nominal.Closed(q) for q in knots]).reshape(- "
        "2, n)",
        "NumPy takes any negative size as the one to infer.",
    ),
    Equivalent(
        "task_sequencing",
        "else seq.Closed(plan.transition.reshape(-1, n))",
        "else seq.Closed(plan.transition.reshape(- 2, n))",
        "NumPy takes any negative size as the one to infer.",
    ),
    Equivalent(
        "task_sequencing",
        "repetition: int = 0",
        "repetition: int = 1",
        "SequencerState's: _StartMotion writes the repetition before "
        "anything reads it; PhaseRecord's: only attempts and rewinds show "
        "it, and they are always given it.",
    ),
    Equivalent(
        "task_sequencing",
        "repetition: int = 0",
        "repetition: int = -1",
        "SequencerState's: _StartMotion writes the repetition before "
        "anything reads it; PhaseRecord's: only attempts and rewinds show "
        "it, and they are always given it.",
    ),
    Equivalent(
        "task_sequencing",
        "return _AdoptFirstPlan(s, x, seq) if x.plan.plan_id > 0 else s",
        "return _AdoptFirstPlan(s, x, seq) if x.plan.plan_id != 0 else s",
        "Plan ids are 0 (none yet) or count up from 1.",
    ),
    Equivalent(
        "task_sequencing",
        "if k >= o.repetitions:",
        "if k == o.repetitions:",
        _K_AT_MOST_N,
    ),
    Equivalent(
        "task_sequencing",
        "if s.repetition < seq.options.repetitions:",
        "if s.repetition != seq.options.repetitions:",
        _K_AT_MOST_N,
    ),
    Equivalent(
        "task_sequencing",
        "if s.replan_request < k + 1:",
        "if s.replan_request != k + 1:",
        "The request is set only here, to k + 1, and k only grows: it never "
        "exceeds k + 1, so < is !=.",
    ),
    # --- stuck_object_detector.py, task_sequencer.py -----------------------
    Equivalent(
        "stuck_object_detector",
        "*,",
        "/,",
        "The constructor's bare * becomes /: its arguments may then also be "
        "passed by position; every keyword call behaves the same.",
    ),
    Equivalent(
        "task_sequencer",
        "*,",
        "/,",
        "The constructor's bare * becomes /: its arguments may then also be "
        "passed by position; every keyword call behaves the same.",
    ),
    Equivalent(
        "task_sequencer",
        "stuck=self._stuck_port.Eval(context)[0] > 0.5,",
        "stuck=self._stuck_port.Eval(context)[ -1] > 0.5,",
        "The stuck port has size 1: [-1] is [0].",
    ),
    # --- similarity.py -----------------------------------------------------
    Equivalent(
        "similarity",
        "dck = (k - 1.0) * abs(c) ** (k - 2.0) * np.sign(c) if k != 1.0 "
        "else 0.0",
        "dck = (k - 1.0) * abs(c) ** (k - 2.0) * np.sign(c) if k > 1.0 "
        "else 0.0",
        "Differs only for k < 1, which AttemptOptions and --k reject (k >= 1).",
    ),
    Equivalent(
        "similarity",
        "n1 = np.sqrt(v1 @ v1 + _EPS**2)",
        "n1 = np.sqrt(v1 @ v1 + _EPS** 3)",
        _NEAR + "smooths ||v1|| at 3e-14 instead of 1e-9 m; both keep n1 > 0 "
        "at v1 = 0 and differ only for motions below a nanometre.",
    ),
    Equivalent(
        "similarity",
        "n2 = np.sqrt(v2 @ v2 + _EPS**2)",
        "n2 = np.sqrt(v2 @ v2 + _EPS** 3)",
        _NEAR + "as for n1: smooths ||v2|| at 3e-14 instead of 1e-9 m.",
    ),
]


@dc.dataclass
class Counts:
    mutants: int = 0
    killed: int = 0
    survived: int = 0
    timeout: int = 0
    equivalent: int = 0
    # Mutants the tool could not run (should be 0).
    incompetent: int = 0
    # Of the equivalent ones, those equivalent only in effect.
    in_effect: int = 0

    @property
    def score(self) -> float:
        return (self.killed + self.equivalent) / max(self.mutants, 1)


@dc.dataclass
class Survivor:
    module: str
    line_number: int
    operator: str
    line: str
    mutated: str


# The test command's client: connects to the server, sends its arguments,
# prints what the server answers and exits with the server's exit code.
# Plain Python with -S (no site, no imports but the standard library).
_CLIENT = (
    "import json, socket, sys\n"
    "s = socket.socket(socket.AF_UNIX)\n"
    "s.connect(sys.argv[1])\n"
    "s.sendall(json.dumps(sys.argv[2:]).encode() + b'\\n')\n"
    "answer = json.loads(s.makefile().readline())\n"
    "print(answer['first_failure'])\n"
    "sys.exit(answer['returncode'])\n"
)


class _FirstFailure:
    """A pytest plugin that keeps the node id of the first failing test."""

    def __init__(self):
        self.nodeid = ""

    def pytest_runtest_logreport(self, report):
        if report.failed and not self.nodeid:
            self.nodeid = report.nodeid

    def pytest_collectreport(self, report):
        if report.failed and not self.nodeid:
            self.nodeid = f"collect:{report.nodeid}"


def _RunForked(args, connection) -> dict:
    """pytest.main(args) in a fork; ends it if the client goes away (the
    client is killed at cosmic-ray's timeout)."""
    import select

    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read_end)
        code = 3
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.dup2(devnull, 2)
            import pytest

            recorder = _FirstFailure()
            code = int(pytest.main(args, plugins=[recorder]))
            os.write(write_end, recorder.nodeid.encode())
        finally:
            os._exit(code)
    os.close(write_end)
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        readable, _, _ = select.select([connection], [], [], 0.02)
        peek = socket.MSG_PEEK | socket.MSG_DONTWAIT
        if readable and not connection.recv(1, peek):
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            os.close(read_end)
            return {"returncode": 1, "first_failure": "timeout"}
    with os.fdopen(read_end, "rb") as pipe:
        first_failure = pipe.read().decode()
    code = os.waitstatus_to_exitcode(status)
    return {"returncode": code, "first_failure": first_failure}


def Serve(socket_path: str):
    """The test server: imports what the tests import (not the package),
    then runs one forked pytest per connection."""
    import numpy  # noqa: F401
    import pydrake.systems.analysis  # noqa: F401
    import pydrake.systems.framework  # noqa: F401
    import pydrake.trajectories  # noqa: F401
    import pytest  # noqa: F401

    # Never a stale .pyc of a mutated file.
    sys.dont_write_bytecode = True
    server = socket.socket(socket.AF_UNIX)
    server.bind(socket_path)
    server.listen(1)
    while True:
        connection, _ = server.accept()
        with connection:
            args = json.loads(connection.makefile().readline())
            answer = _RunForked(args, connection)
            try:
                connection.sendall(json.dumps(answer).encode() + b"\n")
            except OSError:
                pass


def _Tool(name: str) -> str:
    path = Path(sys.executable).parent / name
    if not path.exists():
        sys.exit(
            f"{name} not found beside {sys.executable}: pip install cosmic-ray"
        )
    return str(path)


def _Digest(folder: Path) -> str:
    h = hashlib.sha256()
    for path in sorted(folder.rglob("*.py")):
        h.update(str(path.relative_to(folder)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def _Run(args, *, cwd, env, check=True) -> subprocess.CompletedProcess:
    """subprocess.run that ends the child before re-raising an interrupt."""
    proc = subprocess.Popen(
        args, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    try:
        out, err = proc.communicate()
    except BaseException:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
        raise
    result = subprocess.CompletedProcess(args, proc.returncode, out, err)
    if check and proc.returncode != 0:
        sys.exit(
            f"{shlex.join(map(str, args))} failed ({proc.returncode}):\n"
            f"{out.decode()}\n{err.decode()}"
        )
    return result


def MakeCopy(workdir: Path):
    """The package under ``workdir/src/incapability`` and the tests, with
    pyproject.toml for pytest's configuration."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for folder in ("systems", "models", "diagrams"):
        shutil.copytree(
            _ROOT / folder,
            workdir / "src" / "incapability" / folder,
            ignore=ignore,
        )
    shutil.copytree(_ROOT / "tests", workdir / "tests", ignore=ignore)
    shutil.copy(_ROOT / "pyproject.toml", workdir / "pyproject.toml")


def _PytestArgs(tests: list[str]) -> list[str]:
    return ["-x", "-q", "-p", "no:cacheprovider", *tests]


def _TestCommand(socket_path: Path, tests: list[str]) -> list[str]:
    return [sys.executable, "-S", "-c", _CLIENT, str(socket_path)] + (
        _PytestArgs(tests)
    )


def _Config(module: str, test_command: list[str], timeout: float) -> str:
    test_command = shlex.join(test_command)
    excluded = ",\n".join(f"  {json.dumps(e)}" for e in EXCLUDED_OPERATORS)
    return f"""[cosmic-ray]
module-path = "src/incapability/systems/{module}.py"
timeout = {timeout}
excluded-modules = []
test-command = {json.dumps(test_command)}

[cosmic-ray.distributor]
name = "local"

[cosmic-ray.filters.operators-filter]
exclude-operators = [
{excluded}
]
"""


def _Lines(diff: str) -> tuple[str, str]:
    """The removed and the added lines of a unified diff, each stripped,
    joined by newlines (one line each for most mutants)."""

    def Changed(sign):
        return "\n".join(
            line[1:].strip()
            for line in diff.splitlines()
            if line.startswith(sign) and not line.startswith(sign * 3)
        ).strip()

    return Changed("-"), Changed("+")


def _CommittedTests(tests: list[str]) -> set[str] | None:
    """Names of the test functions of ``tests`` at git HEAD (a file not
    there has none; None if git cannot tell)."""
    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], cwd=_ROOT, capture_output=True
    )
    if head.returncode != 0:
        return None
    names = set()
    for path in tests:
        shown = subprocess.run(
            ["git", "show", f"HEAD:{path}"],
            cwd=_ROOT,
            capture_output=True,
            text=True,
        )
        names |= set(re.findall(r"^def (test_\w+)", shown.stdout, re.M))
    return names


def TestsOf(module: str) -> list[str]:
    """MODULES[module]: the tests that run against the module's mutants."""
    return MODULES[module]


def _TestName(nodeid: str) -> str:
    """``tests/test_x.py::test_y[3]`` → ``test_y``."""
    return nodeid.rpartition("::")[2].partition("[")[0]


@dc.dataclass
class ModuleResult:
    counts: Counts
    # The counts had the tests been those committed at HEAD.
    committed: Counts | None
    survivors: list[Survivor]
    # EQUIVALENT entries that matched no survivor.
    stale: list[Equivalent]


def RunModule(
    module: str, workdir: Path, env, socket_path: Path, *, timeout, again
) -> ModuleResult:
    """Runs cosmic-ray on one module (``again``: only the survivors of the
    session kept in ``workdir``)."""
    tests = TestsOf(module)
    # The tests import the copy, not the working tree.
    where = f"import incapability.systems.{module} as m; print(m.__file__)"
    found = _Run([sys.executable, "-c", where], cwd=workdir, env=env)
    found = found.stdout.decode().strip()
    if not Path(found).resolve().is_relative_to(workdir.resolve()):
        sys.exit(f"the tests would import {found}, not the copy in {workdir}")
    test_command = _TestCommand(socket_path, tests)
    start = time.perf_counter()
    baseline = _Run(test_command, cwd=workdir, env=env, check=False)
    if baseline.returncode != 0:
        sys.exit(
            f"the tests of {module} fail unmutated: "
            f"{baseline.stdout.decode().strip()}"
        )
    seconds = time.perf_counter() - start
    timeout = timeout or max(30.0, 10.0 * seconds)
    config = workdir / f"{module}.toml"
    config.write_text(_Config(module, test_command, timeout))
    db = workdir / f"{module}.sqlite"
    if again and db.exists():
        with contextlib.closing(sqlite3.connect(db)) as connection:
            connection.execute(
                "DELETE FROM work_results WHERE test_outcome = 'SURVIVED'"
            )
            connection.commit()
    else:
        _Run([_Tool("cosmic-ray"), "init", config, db], cwd=workdir, env=env)
        _Run([_Tool("cr-filter-operators"), db, config], cwd=workdir, env=env)
    _Run([_Tool("cosmic-ray"), "exec", config, db], cwd=workdir, env=env)
    dump = _Run([_Tool("cosmic-ray"), "dump", db], cwd=workdir, env=env)
    equivalents = {
        (e.line, e.mutated): e for e in EQUIVALENT if e.module == module
    }
    committed_tests = _CommittedTests(tests)
    counts, committed = Counts(), Counts()
    survivors, matched = [], set()
    for row in dump.stdout.decode().splitlines():
        item, result = json.loads(row)
        if result is None or result["worker_outcome"] == "skipped":
            continue
        counts.mutants += 1
        committed.mutants += 1
        line, mutated = _Lines(result["diff"] or "")
        equivalent = (line, mutated) in equivalents
        if result["worker_outcome"] != "normal":
            outcome = committed_outcome = "incompetent"
        elif result["test_outcome"] == "killed":
            first_failure = result["output"].strip()
            if first_failure == "timeout":
                outcome = committed_outcome = "timeout"
            else:
                outcome = committed_outcome = "killed"
                name = _TestName(first_failure)
                if committed_tests is not None and (
                    name.startswith("test_") and name not in committed_tests
                ):
                    committed_outcome = "survived"
        elif result["test_outcome"] == "survived":
            outcome = committed_outcome = "survived"
        else:
            outcome = committed_outcome = "incompetent"
        for c, o in ((counts, outcome), (committed, committed_outcome)):
            if o == "survived" and equivalent:
                o = "equivalent"
            setattr(c, o, getattr(c, o) + 1)
        if outcome == "survived" and equivalent:
            matched.add((line, mutated))
            if equivalents[line, mutated].reason.startswith(_NEAR):
                counts.in_effect += 1
                committed.in_effect += 1
        elif outcome == "survived":
            mutation = item["mutations"][0]
            survivors.append(
                Survivor(
                    module=module,
                    line_number=mutation["start_pos"][0],
                    operator=mutation["operator_name"],
                    line=line,
                    mutated=mutated,
                )
            )
    stale = [e for key, e in equivalents.items() if key not in matched]
    return ModuleResult(
        counts=counts,
        committed=None if committed == counts else committed,
        survivors=survivors,
        stale=stale,
    )


def _Total(rows) -> Counts:
    total = Counts()
    for c in rows.values():
        for field in dc.fields(Counts):
            value = getattr(total, field.name) + getattr(c, field.name)
            setattr(total, field.name, value)
    return total


def PrintTable(rows: dict[str, Counts]):
    header = (
        f"{'module':<22} {'mutants':>7} {'killed':>6} {'survived':>8} "
        f"{'timeout':>7} {'equivalent':>10} {'score':>7}"
    )
    print(header)
    print("-" * len(header))
    total = _Total(rows)
    for name, c in [*rows.items(), ("total", total)]:
        print(
            f"{name:<22} {c.mutants:>7} {c.killed:>6} {c.survived:>8} "
            f"{c.timeout:>7} {c.equivalent:>10} {100 * c.score:>6.1f}%"
        )
    if total.equivalent:
        print(
            f"(equivalent: {total.equivalent - total.in_effect} exactly, "
            f"{total.in_effect} in effect; see EQUIVALENT in {__file__})"
        )
    if total.incompetent:
        print(f"({total.incompetent} mutants could not be run)")


class _Terminated(KeyboardInterrupt):
    """SIGTERM, handled like Ctrl-C (the copy is removed on the way out)."""


def _Terminate(signum, frame):
    raise _Terminated


def _StartServer(workdir: Path, env) -> tuple[subprocess.Popen, Path]:
    socket_path = workdir / "server.sock"
    # In its own process group (with the pytest runs it forks): Ctrl-C
    # reaches only this script, which then ends the whole group.
    server = subprocess.Popen(
        [sys.executable, __file__, "--serve", str(socket_path)],
        cwd=workdir,
        env=env,
        start_new_session=True,
    )
    deadline = time.monotonic() + 60.0
    while not socket_path.exists():
        if server.poll() is not None or time.monotonic() > deadline:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(server.pid, signal.SIGKILL)
            sys.exit("the test server did not start")
        time.sleep(0.05)
    return server, socket_path


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "--modules", nargs="+", choices=sorted(MODULES), default=list(MODULES)
    )
    parser.add_argument(
        "--survivors",
        action="store_true",
        help="list each surviving mutant (line and mutated line)",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=None,
        help="seconds per test run (default: 10 × the unmutated run, ≥ 30)",
    )
    parser.add_argument(
        "--keep",
        metavar="DIR",
        type=Path,
        help="work in DIR (a new folder, kept) instead of a temporary one",
    )
    parser.add_argument(
        "--again",
        action="store_true",
        help="with --keep DIR of an earlier run: copy the tests anew and "
        "run only the mutants that survived (the others stay killed, as "
        "long as tests were only added)",
    )
    parser.add_argument("--serve", metavar="SOCKET", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.serve:
        Serve(args.serve)
        return
    signal.signal(signal.SIGTERM, _Terminate)
    # Two cores are shared: run below the priority of interactive work.
    os.nice(10)
    before = _Digest(_ROOT / "systems")
    results: dict[str, ModuleResult] = {}
    with contextlib.ExitStack() as stack:
        if args.again:
            if not args.keep or not (args.keep / "systems.sha256").exists():
                sys.exit("--again needs --keep DIR of an earlier run")
            workdir = args.keep.resolve()
            if (workdir / "systems.sha256").read_text() != before:
                sys.exit(f"systems/ changed since the run in {workdir}")
            for folder in ("src", "tests"):
                shutil.rmtree(workdir / folder)
            (workdir / "server.sock").unlink(missing_ok=True)
        elif args.keep:
            workdir = args.keep.resolve()
            workdir.mkdir(parents=True)
        else:
            workdir = Path(
                stack.enter_context(
                    tempfile.TemporaryDirectory(prefix="mutation-")
                )
            )
        MakeCopy(workdir)
        (workdir / "systems.sha256").write_text(before)
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(
            [str(workdir / "src")]
            + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
        )
        server, socket_path = _StartServer(workdir, env)
        try:
            for module in args.modules:
                start = time.perf_counter()
                results[module] = RunModule(
                    module,
                    workdir,
                    env,
                    socket_path,
                    timeout=args.timeout,
                    again=args.again,
                )
                print(
                    f"{module}: {results[module].counts.mutants} mutants in "
                    f"{time.perf_counter() - start:.0f} s",
                    file=sys.stderr,
                )
        finally:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(server.pid, signal.SIGKILL)
            server.wait()
    if _Digest(_ROOT / "systems") != before:
        # Only the copy is ever mutated; this would be a bug of this script.
        sys.exit("systems/ changed during the run: check `git diff systems`")
    if any(r.committed is not None for r in results.values()):
        print("With the tests committed at HEAD:")
        PrintTable({m: r.committed or r.counts for m, r in results.items()})
        print("\nWith the tests of the working tree:")
    PrintTable({m: r.counts for m, r in results.items()})
    survivors = [s for r in results.values() for s in r.survivors]
    if args.survivors and survivors:
        print("\nSurviving mutants:")
        for s in survivors:
            print(f"  {s.module}.py:{s.line_number} {s.operator}")
            print(f"    - {s.line}\n    + {s.mutated}")
    for e in (e for r in results.values() for e in r.stale):
        print(
            f"warning: EQUIVALENT entry matched no survivor ({e.module}: "
            f"{e.line!r} → {e.mutated!r}): killed now, so not equivalent?",
            file=sys.stderr,
        )


if __name__ == "__main__":
    try:
        main()
    except KeyboardInterrupt as e:
        print(
            "interrupted: the copy is removed, the working tree was never "
            "written",
            file=sys.stderr,
        )
        sys.exit(143 if isinstance(e, _Terminated) else 130)
