"""The benchmark scripts (benchmarks/*.py) run as a user runs them: each in
a subprocess from the repository root, with its smallest meaningful
arguments (one task, one robot, one run), exits 0 and prints the table it
is meant to print, with a row of what was asked for. A script that no
longer runs (an argument removed while its loop still reads it, an import
that moved, a renamed function) fails here rather than at its next use.

The times beside the cases are their wall times on an idle 2-core
machine, two cases at a time (``-n 2``); the whole file takes about 160 s
of CPU (the cases' processes, their children and pytest's). A script
whose smallest run costs more than this file can spend in CI is run with
``--help`` only, which still imports everything it uses and builds its
parser; its comment says why. Every script has a case
(test_every_script_has_a_case)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest
from reaction_runs import DEFAULT_RUNS

from incapability.diagrams.outputs.io import WriteJson
from incapability.models.scenario import LoadScenario

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = REPO / "benchmarks"


def _Run(script: str, *args: str, tmp_path: Path, timeout: float = 600):
    """``python benchmarks/<script> args`` from the repository root, with
    the tests' environment; temporary files (tempfile's) go to tmp_path,
    and Drake's deprecation warnings are errors, as in the tests: Drake's
    own switch for its notebook tests (pydrake.common.deprecation; a
    PYTHONWARNINGS filter cannot name the category, which is imported
    before site-packages are on the path)."""
    env = dict(
        os.environ, TMPDIR=str(tmp_path), _DRAKE_DEPRECATION_IS_ERROR="1"
    )
    return subprocess.run(
        [sys.executable, f"benchmarks/{script}", *args],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def _AssertPrinted(result, expected):
    message = f"stdout:\n{result.stdout}\nstderr:\n{result.stderr}"
    assert result.returncode == 0, message
    for text in expected:
        assert text in result.stdout, f"{text!r} not printed\n{message}"


def _Help(script: str, phrase: str):
    """A --help case: the usage line and a phrase of the docstring."""
    return pytest.param(
        script, ["--help"], [f"usage: {script}", phrase], id=f"{script}-help"
    )


def _Smoke(script: str, args, expected, slow=True):
    """A smoke run; ``slow``: it simulates or plans for several seconds."""
    marks = [pytest.mark.slow] if slow else []
    return pytest.param(script, args, expected, marks=marks, id=script)


# (script, arguments, substrings of what it prints). "{tmp}" in an
# argument is the test's tmp_path.
CASES = [
    _Smoke(
        "attempt_starts.py",  # 9.3 s
        ["--robot", "pr2_like", "--tasks", "lift"],
        [
            "| robot | task | cost | d | status | moved mm |",
            "| pr2_like | lift | ",
            " of 9 rows stable",
        ],
    ),
    _Smoke(
        "bench_rates.py",  # 23 s
        [
            *("--n", "1", "--reaction-sample", "1", "--out", "{tmp}/bench"),
            *("--variants", "incapable", "--families", "cup_lift"),
        ],
        ["| rate | k/n = rate [95 % Wilson CI] | target |", "wrote "],
    ),
    # Plan jobs only: with the reaction jobs too (four simulations) its
    # smallest run took 42 s, more than a quarter of this file's budget.
    _Smoke(
        "bench_throughput.py",  # 12 s (16 s of CPU: two workers)
        [
            *("--tasks", "1", "--reaction-tasks", "1", "--repeats", "1"),
            *("--no-fresh", "--kinds", "plan"),
        ],
        [
            "1 generated tasks' plan jobs; 1 repeats; jobs/min",
            "| jobs | processes | 1 worker | min–max | 2 workers |",
            "| plan | pool | ",
            "pool start-up",
        ],
    ),
    _Smoke(
        "corpus_drift.py",  # 7.6 s
        ["--robot", "tests/robots/pedestal_arm.yaml"],
        [
            "| robot | task | verdict | stuck at s | drift mm (≤ 5) |",
            "| pedestal_arm | lift | ",
        ],
    ),
    _Smoke(
        "goal_clearance.py",  # 1.0 s
        ["lift"],
        ["old nearest pair", "\nlift ", "\n1 tasks, "],
        slow=False,
    ),
    _Smoke(
        "grasp_hold.py",  # 6.8 s
        ["--robot", "pr2_like", "--tasks", "lift"],
        [
            "| robot | task | variant | slip mm | object moved mm |",
            "| pr2_like | lift | incapable | ",
            "| pr2_like | lift | capable | ",
        ],
    ),
    _Smoke(
        "ik_iterations.py",  # 24 s
        ["--robot", "pr2_like", "--n", "1", "--cap", "50", "--relaxed"],
        [
            "| call site | solves | succeeded | 1–10 |",
            "changed at cap 50 |",
            "| all | ",
            "| ξ_0 seeds | relaxed IK infeasible (dropped) |",
        ],
    ),
    _Smoke(
        "mesh_speed.py",  # 2.4 s
        ["--runs", "1", "--tasks", "lift", "--restrict"],
        [
            "| task | pr2_like | meshed_pr2 | ratio meshes / primitives |",
            "| meshed_pr2 restricted |",
            "| lift | ",
        ],
        slow=False,
    ),
    _Smoke(
        "pd_stability.py",  # 0.6 s
        ["--robots", "pr2_like", "--steps", "2"],
        [
            "| robot | elbow joint | elbow position | spectral radius |",
            "| pr2_like | ",
        ],
        slow=False,
    ),
    _Smoke(
        "plan_endurance.py",  # 1.9 s
        ["--calls", "2", "--block", "1"],
        [
            "2 PlanAttempt calls on lift",
            "| calls | median ms | max ms | peak RSS MB |",
            "| 1–1 | ",
            "| 2–2 | ",
        ],
        slow=False,
    ),
    # Against HEAD: the same calls timed with HEAD's attempt_optimization.py
    # (ModuleAt), as the default --against main does, and with 2 seeds.
    _Smoke(
        "plan_speed.py",  # 1.8 s
        [
            *("--runs", "1", "--tasks", "lift", "--robot", "pr2_like"),
            *("--against", "HEAD", "--num-seeds", "2"),
        ],
        [
            "| robot | task | base | candidates | whole call | target |",
            "| whole call (HEAD) | ratio this / ref |",
            "| 2 seeds: whole call | ratio 2 seeds / defaults |",
            "| pr2_like | lift | fixed | ",
        ],
        slow=False,
    ),
    # It once lost --turn while its loop still read it.
    _Smoke(
        "push_drift.py",  # 9.8 s
        ["--tasks", "push", "--press", "0.015", "--turn", "0.01"],
        [
            "| task | press mm | turn rad | drift mm | fingertips moved mm |",
            "| push | 15 | 0.01 | ",
        ],
    ),
    _Smoke(
        "push_turn_speed.py",  # 1.7 s
        ["--tasks", "push", "--turns", "0.1", "0.01", "--runs", "1"],
        [
            "| task | 0.1 rad: ms (min–max) | objective |",
            "| 0.01 / 0.1 |",
            "| push | ",
        ],
        slow=False,
    ),
    # Its smallest run (--tasks lift) simulates lift three times (the
    # lift-vs-baseline recording is always made) and opens each recording
    # in Chromium: 52 s. (Chromium also fails in a TMPDIR as deep as
    # tmp_path: its singleton socket's path is too long.)
    _Help("recording_frames.py", "One frame of each README recording"),
    _Smoke(
        "repetition_drift.py",  # 8.9 s
        ["--repetitions", "3", "--runs", "1"],
        [
            "| N | at x_f after each rewind, mm | creep mm/rep |",
            "| 3 | ",
        ],
    ),
    _Smoke(
        "seed_count.py",  # 4 s
        ["--n", "2", "--seeds", "4", "2"],
        [
            "2 generated tasks of ",
            "| num_seeds | plans | success | observer top-1 | median ms |",
            "| 4 | 2 | 2 | ",
            "| 2 | 2 | 2 | ",
            "Per family, 2 seeds against 4:",
        ],
    ),
    _Smoke(
        "simulate_speed.py",  # 16 s (27 s on the PR2-like)
        ["--runs", "1", "--tasks", "lift", "--robot", "mobile_ur"],
        [
            "| robot | task | variant | simulated s | real-time factor |",
            "| mobile_ur | lift | incapable | ",
            "| mobile_ur | lift | capable | ",
        ],
    ),
    _Smoke(
        "study_make_speed.py",  # 10 s
        [
            *("--tasks", "lift", "--conditions", "expressive"),
            *("--jobs", "1", "--repeats", "1", "--size", "64", "36"),
            *("--fps", "2"),
        ],
        [
            "study make: 1 tasks × 1 conditions at 64x36",
            "| jobs | whole call s: median (min–max) | speed-up over 1 |",
            "| 1 | ",
        ],
    ),
    # Mutation testing: a test run per mutant, about 1,000 mutants (17 min
    # on two cores, its docstring); not run in CI.
    _Help("mutation.py", "Mutation score"),
]


@pytest.mark.parametrize("script, args, expected", CASES)
def test_script_runs_and_prints_its_table(script, args, expected, tmp_path):
    args = [a.format(tmp=tmp_path) for a in args]
    _AssertPrinted(_Run(script, *args, tmp_path=tmp_path), expected)


@pytest.mark.slow
def test_reaction_results_saves_then_compares(tmp_path):
    """--save records one run's results; --compare runs it again and
    prints a row of differences within the tolerances (exit 0). The
    capable lift: the cheapest run (8.5 s for both)."""
    saved = tmp_path / "results.json"
    common = ["--tasks", "lift", "--robots", "pr2_like"]
    common += ["--variants", "capable"]
    script = "reaction_results.py"
    result = _Run(script, *common, "--save", str(saved), tmp_path=tmp_path)
    _AssertPrinted(result, ["| robot | task | variant |", "pr2_like/lift/"])
    assert saved.is_file()
    result = _Run(script, *common, "--compare", str(saved), tmp_path=tmp_path)
    _AssertPrinted(
        result,
        [
            "| robot | task | variant | phases Δ ms | detection Δ ms |",
            "| pr2_like | lift | capable | ",
        ],
    )
    assert "FAIL" not in result.stdout


# The default lift run, which test_reaction.py and the robustness suite
# read too: on their xdist worker it is simulated once. 18 s with that run
# simulated here (alone); the script's own part is about 10 s.
@pytest.mark.xdist_group(DEFAULT_RUNS)
@pytest.mark.slow
def test_video_speed_renders_a_lift_log(tmp_path, reaction_runs):
    """From a lift log as `incapability simulate lift --log` writes it
    (the session's default run), a 0.2 s cut rendered once serially and
    once by one render worker; the study's videos (every task and
    condition, simulated when their logs are missing) are skipped."""
    logs = tmp_path / "logs"
    WriteJson(
        logs / "lift_attempt.json", reaction_runs.Log(LoadScenario("lift"))
    )
    result = _Run(
        "video_speed.py",
        *("--logs", str(logs), "--repeats", "1", "--seconds", "0.2"),
        *("--workers", "1", "--skip-study"),
        tmp_path=tmp_path,
    )
    _AssertPrinted(
        result,
        [
            "| path | frames/s median | min | max | CPU ms/frame median |",
            "| serial | ",
            "| 1 workers | ",
            "the two files are ",
        ],
    )


def test_mesh_bounds_compares_a_published_fixtures_meshes(tmp_path):
    """The published-style fixture's COLLADA visuals and STL collisions
    (tests/robot_corpus.py, the same boxes): every pair found, 0.0 mm."""
    from robot_corpus import PublishedMeshes

    PublishedMeshes(tmp_path / "published")
    meshes = tmp_path / "published" / "meshes"
    result = _Run("mesh_bounds.py", str(meshes), tmp_path=tmp_path)
    _AssertPrinted(
        result,
        [
            "| visual (COLLADA) | triangles | collision (STL) | triangles |",
            f"| {meshes}/torso_lift_link_torso_column.dae | 12 | ",
            "5 pairs: largest bounds difference median 0.00 mm, largest "
            "0.00 mm; 5 within 0.5 mm",
        ],
    )


def test_every_script_has_a_case():
    cased = {p.values[0] for p in CASES}
    cased |= {"reaction_results.py", "video_speed.py", "mesh_bounds.py"}
    scripts = {p.name for p in SCRIPTS.glob("*.py")}
    assert scripts == cased, f"without a case: {sorted(scripts - cased)}"
