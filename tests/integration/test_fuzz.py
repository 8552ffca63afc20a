"""Hostile input, generated (Hypothesis): mutated scenario YAML, robot
YAML, scene SDFormat, reaction options, simulate logs, study answers CSVs
(``study analyze``), POST bodies to ``study serve``, command lines, and a
published description's STL and COLLADA meshes (``robots convert``).

Each case runs one real command in-process (``main(argv)``) in a fresh
folder and must end with exit 0 or 2 (or, for ``plan``, 1 with a printed
failed status: the command ran and found no plan), never an exception,
never longer than ``CASE_TIMEOUT_S``, and never a file outside the
command's output folder or a temporary file left beside an output.

Every run tries ``EXAMPLES`` cases per kind (ten kinds: 400 by
default);
``INCAPABILITY_FUZZ_EXAMPLES=2000`` tries more, and
``INCAPABILITY_FUZZ_SEED`` draws other cases (the default is fixed so that
CI is repeatable).
"""

import contextlib
import copy
import io
import json
import math
import os
import shutil
import signal
import traceback
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, Phase, given, seed, settings
from hypothesis import strategies as st

from incapability.diagrams.cli.main import main
from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
from incapability.diagrams.reaction import (
    LoadReactionOptions,
    MakeReactionDiagram,
)
from incapability.diagrams.reaction_run import RunReaction
from incapability.models import InputError
from incapability.models.robot import ROBOTS_DIR
from incapability.models.scenario import LoadScenario, TasksFile

EXAMPLES = int(os.environ.get("INCAPABILITY_FUZZ_EXAMPLES", "40"))
SEED = int(os.environ.get("INCAPABILITY_FUZZ_SEED", "12"))
CASE_TIMEOUT_S = 30
MODELS = Path(TasksFile()).parent

FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    database=None,
    suppress_health_check=list(HealthCheck),
    # No shrinking: a case here takes 0.3 s, and the failing input is
    # printed as drawn.
    phases=(Phase.explicit, Phase.generate),
)

# Values a careless or hostile user writes where a number, a list or a
# name belongs.
HOSTILE = st.one_of(
    st.sampled_from(
        [
            math.nan,
            math.inf,
            -math.inf,
            1e308,
            -1e308,
            1e-320,
            0,
            -1,
            2**70,
            True,
            None,
            "",
            "x",
            "../x",
            "/etc/passwd",
            "a" * 5000,
            [],
            {},
            [1.0, 2.0],
            [1.0, 2.0, 3.0, 4.0],
            [[0.1, 0.2, 0.3]],
            {"a": 1},
            [math.nan, 0.0, 0.0],
        ]
    ),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**66), max_value=2**66),
    st.text(max_size=12),
)


class _CaseTimeout(Exception):
    pass


def _Alarm(signum, frame):
    raise _CaseTimeout(f"a case ran longer than {CASE_TIMEOUT_S} s")


def _Folder(tmp_path_factory) -> Path:
    """A fresh root/work folder; the command runs in root/work."""
    root = tmp_path_factory.mktemp("case")
    work = root / "work"
    (work / "inputs").mkdir(parents=True)
    return work


def _Files(root: Path) -> set[Path]:
    return {p for p in root.rglob("*") if p.is_file()}


def Run(argv, work: Path, *, allowed_rc=(0, 2)) -> tuple[int, str, str]:
    """Runs ``main(argv)`` in ``work``; fails on an exception, a timeout, a
    file written outside ``work/out`` or a temporary file left there."""
    root = work.parent
    before = _Files(root)
    out, err = io.StringIO(), io.StringIO()
    previous = signal.signal(signal.SIGALRM, _Alarm)
    cwd = os.getcwd()
    signal.alarm(CASE_TIMEOUT_S)
    try:
        os.chdir(work)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = main(argv)
            except SystemExit as e:
                rc = e.code
    except BaseException:
        pytest.fail(
            f"incapability {' '.join(map(str, argv))} raised:\n"
            f"{traceback.format_exc()}\nstderr: {err.getvalue()[-2000:]}"
        )
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
        os.chdir(cwd)
    stderr = err.getvalue()
    assert rc in allowed_rc, (argv, rc, stderr[-2000:])
    assert "Traceback" not in stderr, (argv, stderr[-2000:])
    if rc == 2:
        assert "error" in stderr, (argv, stderr)
    new = _Files(root) - before
    outside = [
        p
        for p in new
        if not p.is_relative_to(work / "out")
        and not p.is_relative_to(work / "inputs")
    ]
    assert not outside, (argv, outside)
    leftovers = [p for p in new if p.name.startswith(".")]
    assert not leftovers, (argv, leftovers)
    return rc, out.getvalue(), stderr


# ---------------------------------------------------------------------------
# Mutations of a YAML/JSON document: structure, then text.


def _Paths(value, prefix=()):
    """Every path to a node of a nested dict/list document."""
    yield prefix
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _Paths(v, (*prefix, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _Paths(v, (*prefix, i))


def _Replace(doc, path, op, value):
    if not path:
        return value if op == "set" else doc
    parent = doc
    for key in path[:-1]:
        parent = parent[key]
    key = path[-1]
    if op == "set":
        parent[key] = value
    elif op == "delete":
        del parent[key]
    elif op == "wrap":
        parent[key] = [parent[key]]
    elif op == "unknown" and isinstance(parent, dict):
        parent[f"{key}_typo"] = value
    return doc


@st.composite
def MutatedDocument(draw, doc, *, dump):
    """``doc`` with one to three structural edits, written by ``dump``, then
    possibly a text-level edit (truncation, random bytes, an alias, deep
    nesting, a huge size). Returns bytes."""
    doc = copy.deepcopy(doc)
    for _ in range(draw(st.integers(1, 3))):
        paths = list(_Paths(doc))
        path = draw(st.sampled_from(paths))
        op = draw(st.sampled_from(["set", "set", "delete", "wrap", "unknown"]))
        doc = _Replace(doc, path, op, draw(HOSTILE))
    text = dump(doc).encode("utf-8", "surrogatepass")
    edit = draw(
        st.sampled_from(
            ["none", "none", "truncate", "bytes", "alias", "nest", "big"]
        )
    )
    if edit == "truncate":
        text = text[: draw(st.integers(0, len(text)))]
    elif edit == "bytes":
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.binary(min_size=1, max_size=8)) + text[at:]
    elif edit == "alias":
        text = b"a: &x [1, 2]\nb: *x\n" + text
    elif edit == "nest":
        depth = draw(st.sampled_from([50, 5000, 100000]))
        text = b"[" * depth + b"]" * depth
    elif edit == "big":
        text = text + b"#" * (2 << 20)
    return text


def _DumpYaml(doc):
    return yaml.safe_dump(doc, allow_unicode=True, width=1 << 20)


def _DumpJson(doc):
    return json.dumps(doc)


def _BuiltinLift() -> dict:
    raw = yaml.safe_load(Path(TasksFile()).read_text())["lift"]
    raw["scene"] = str(MODELS / "scenes" / "lift.sdf")
    return raw


def _BuiltinRobot() -> dict:
    raw = yaml.safe_load((ROBOTS_DIR / "pr2_like.yaml").read_text())
    raw["model"] = str((ROBOTS_DIR / raw["model"]).resolve())
    raw["package_xmls"] = [
        str((ROBOTS_DIR / p).resolve()) for p in raw["package_xmls"]
    ]
    return raw


PLAN = ["--knots", "3", "--seeds", "1"]


def _PlanAllowed(rc, out):
    """A plan may fail (exit 1) only by saying so."""
    if rc == 1:
        assert "failed" in out or "infeasible" in out, out


@FUZZ
@seed(SEED)
@given(text=MutatedDocument(_BuiltinLift(), dump=_DumpYaml))
def test_mutated_scenario_yaml(tmp_path_factory, text):
    work = _Folder(tmp_path_factory)
    (work / "inputs" / "task.yaml").write_bytes(text)
    rc, out, _ = Run(
        ["plan", "inputs/task.yaml", *PLAN, "--json", "out/plan.json"],
        work,
        allowed_rc=(0, 1, 2),
    )
    _PlanAllowed(rc, out)


@FUZZ
@seed(SEED)
@given(text=MutatedDocument(_BuiltinRobot(), dump=_DumpYaml))
def test_mutated_robot_yaml(tmp_path_factory, text):
    work = _Folder(tmp_path_factory)
    (work / "inputs" / "robot.yaml").write_bytes(text)
    rc, out, _ = Run(
        ["plan", "lift", "--robot", "inputs/robot.yaml", *PLAN],
        work,
        allowed_rc=(0, 1, 2),
    )
    _PlanAllowed(rc, out)


# ---------------------------------------------------------------------------
# Scenes: SDFormat text with edits a hand-written scene file might have.

_SCENE = (MODELS / "scenes" / "lift.sdf").read_text()


@st.composite
def MutatedScene(draw):
    text = _SCENE
    for _ in range(draw(st.integers(1, 3))):
        edit = draw(
            st.sampled_from(
                [
                    "number",
                    "number",
                    "truncate",
                    "drop_tag",
                    "bytes",
                    "joint",
                    "rename",
                    "not_sdf",
                    "two_models",
                ]
            )
        )
        if edit == "number" and any(c.isdigit() for c in text[1:]):
            numbers = [
                i
                for i, c in enumerate(text)
                if i and c.isdigit() and not text[i - 1].isdigit()
            ]
            at = draw(st.sampled_from(numbers))
            end = at
            while end < len(text) and (text[end].isdigit() or text[end] in "."):
                end += 1
            new = draw(
                st.sampled_from(
                    ["nan", "inf", "-1", "0", "1e308", "-0.0", "x", "1e-300"]
                )
            )
            text = text[:at] + new + text[end:]
        elif edit == "truncate":
            text = text[: draw(st.integers(0, len(text)))]
        elif edit == "drop_tag":
            tags = ["<inertial>", "<mass>", '<link name="cup">', "<model"]
            tag = draw(st.sampled_from(tags))
            text = text.replace(tag, "", 1)
        elif edit == "bytes":
            at = draw(st.integers(0, len(text)))
            text = text[:at] + draw(st.text(max_size=6)) + text[at:]
        elif edit == "joint":
            text = text.replace(
                "</model>",
                '<joint name="cup_joint" type="fixed"><parent>world</parent>'
                "<child>cup</child></joint></model>",
                1,
            )
        elif edit == "rename":
            text = text.replace('name="cup"', 'name="mug"', 1)
        elif edit == "not_sdf":
            text = draw(st.sampled_from(["", "hello", "<robot/>", "{}"]))
        elif edit == "two_models":
            text = text.replace("</sdf>", '<model name="b"/></sdf>', 1)
    return text


@FUZZ
@seed(SEED)
@given(scene=MutatedScene())
def test_mutated_scene(tmp_path_factory, scene):
    """``plan`` parses the planning scene; the reaction diagram parses it
    again with the variant's mass written in."""
    work = _Folder(tmp_path_factory)
    (work / "inputs" / "scene.sdf").write_text(scene, errors="surrogatepass")
    task = _BuiltinLift()
    task["scene"] = "scene.sdf"
    (work / "inputs" / "task.yaml").write_text(_DumpYaml(task))
    rc, out, _ = Run(
        ["plan", "inputs/task.yaml", *PLAN], work, allowed_rc=(0, 1, 2)
    )
    _PlanAllowed(rc, out)
    if rc != 2:
        try:
            MakeReactionDiagram(LoadScenario(str(work / "inputs/task.yaml")))
        except InputError:
            pass


@FUZZ
@seed(SEED)
@given(
    text=MutatedDocument(
        {
            "random_seed": 3,
            "max_duration": 20.0,
            "plant": {"time_step": 0.001, "contact_model": "point"},
            "sequencer": {"repetitions": 2, "attempt_speed": "fast"},
            "detector": {"dwell_time": 0.1, "max_object_speed": 0.01},
            "attempt": {"lam": 20.0, "k": 3.0, "num_steps": 10},
            "noise": {"position": 0.0},
        },
        dump=_DumpYaml,
    )
)
def test_mutated_reaction_options(tmp_path_factory, text):
    """Options that load are valid: the reaction diagram builds with them
    (a simulation would take too long here)."""
    work = _Folder(tmp_path_factory)
    path = work / "inputs" / "options.yaml"
    path.write_bytes(text)
    try:
        options = LoadReactionOptions(str(path))
    except InputError as e:
        assert str(path) in str(e)
        return
    MakeReactionDiagram(LoadScenario("lift"), options=options)


# ---------------------------------------------------------------------------
# Simulate logs.


@pytest.fixture(scope="module")
def lift_log():
    """A real, short simulate log (one attempt)."""
    from incapability.diagrams.reaction import ReactionOptions
    from incapability.systems.task_sequencing import SequencerOptions

    options = ReactionOptions(sequencer=SequencerOptions(repetitions=1))
    return ReactionRunToJson(RunReaction(LoadScenario("lift"), options=options))


@FUZZ
@seed(SEED)
@given(data=st.data())
def test_mutated_simulate_log(tmp_path_factory, lift_log, data):
    work = _Folder(tmp_path_factory)
    text = data.draw(MutatedDocument(lift_log, dump=_DumpJson))
    (work / "inputs" / "log.json").write_bytes(text)
    Run(["plot", "inputs/log.json", "--out", "out"], work)


# ---------------------------------------------------------------------------
# The study's answers: mutated CSVs for `study analyze`, and mutated POST
# bodies for `study serve`'s endpoint.

_STUDY_TASKS = ["lift"]


def _WriteStudyManifest(folder: Path):
    from incapability.diagrams.studies.questionnaire import WriteStudy

    videos = {
        (t, c): f"videos/{t}_{c}.mp4"
        for t in _STUDY_TASKS
        for c in ("attempt", "repeated_failure")
    }
    WriteStudy(tasks=_STUDY_TASKS, videos=videos, out_dir=folder)


def _ValidAnswers(folder: Path, pid: str) -> bytes:
    from study_answers import AnswersCsv

    from incapability.diagrams.studies.questionnaire import LoadStudy

    return AnswersCsv(LoadStudy(folder), pid).encode()


@st.composite
def MutatedCsv(draw, data: bytes):
    """A CSV with cells replaced by hostile values, lines dropped,
    repeated or cut, and bytes that are not UTF-8."""
    lines = data.split(b"\r\n")
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["cell", "drop", "repeat", "cut", "bytes"]))
        i = draw(st.integers(0, max(0, len(lines) - 1)))
        if op == "cell" and lines:
            cells = lines[i].split(b",")
            j = draw(st.integers(0, max(0, len(cells) - 1)))
            value = draw(HOSTILE)
            cells[j] = (
                value if isinstance(value, str) else json.dumps(value)
            ).encode("utf-8", "surrogatepass")
            lines[i] = b",".join(cells)
        elif op == "drop" and lines:
            del lines[i]
        elif op == "repeat" and lines:
            lines.insert(i, lines[i])
        elif op == "cut" and lines:
            lines[i] = lines[i][: draw(st.integers(0, len(lines[i])))]
        else:
            lines.insert(i, draw(st.binary(max_size=40)))
    return b"\r\n".join(lines)


@FUZZ
@seed(SEED)
@given(data=st.data())
def test_mutated_answers_csv(tmp_path_factory, data):
    work = _Folder(tmp_path_factory)
    _WriteStudyManifest(work / "inputs" / "study")
    good = _ValidAnswers(work / "inputs" / "study", "p1")
    (work / "inputs" / "answers").mkdir()
    (work / "inputs" / "answers" / "p1.csv").write_bytes(
        data.draw(MutatedCsv(good))
    )
    Run(["study", "analyze", "inputs/answers", "--out", "out"], work)


@pytest.fixture(scope="module")
def study_server(tmp_path_factory):
    """A served study whose answers go to work/out/answers."""
    import threading

    from incapability.diagrams.studies.serve import MakeServer, ServeOptions

    work = _Folder(tmp_path_factory)
    _WriteStudyManifest(work / "inputs" / "study")
    server = MakeServer(
        work / "inputs" / "study",
        ServeOptions(port=0, answers=work / "out" / "answers"),
    )
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield work, server
    server.shutdown()
    server.server_close()
    thread.join()


@FUZZ
@seed(SEED)
@given(data=st.data())
def test_mutated_submissions_to_study_serve(study_server, data):
    """Every answer is 201 (a valid one, stored) or a 4xx; nothing is
    written but answers files, each a CSV that `study analyze` reads."""
    import http.client

    from incapability.diagrams.studies.analysis import ReadResponses

    work, server = study_server
    root = work.parent
    pid = data.draw(st.sampled_from(["p1", "p2", "x" * 64]))
    body = data.draw(MutatedCsv(_ValidAnswers(work / "inputs" / "study", pid)))
    before = _Files(root)
    c = http.client.HTTPConnection(*server.server_address[:2], timeout=10)
    try:
        c.request("POST", "/submit", body=body)
        r = c.getresponse()
        status = r.status
        r.read()
    finally:
        c.close()
    new = _Files(root) - before
    assert status == 201 or 400 <= status < 500, status
    if status == 201:
        assert len(new) == 1, new
        (path,) = new
        assert path.parent == work / "out" / "answers"
        assert path.suffix == ".csv" and not path.name.startswith(".")
        ReadResponses(path)
    else:
        assert not new, (status, new)


# ---------------------------------------------------------------------------
# Command lines: every command, options with hostile values and paths.

_PATHS = [
    "out/a",
    "out/a.json",
    "out",
    "",
    "inputs/file.txt/x",
    "/dev/full",
    "/proc/incapability_x",
    "out/../out/b",
]
_VALUES = [
    "nan",
    "inf",
    "-1",
    "0",
    "1",
    "3",
    "1e9",
    "x",
    "",
    "--",
    "lift",
    "-5",
    "0.5",
]
_COMMANDS = {
    "plan": (
        ["lift", "push", "nope", "inputs/file.txt", "inputs/file.txt:x"],
        {
            "--knots": _VALUES,
            "--seeds": ["1", "2", "0", "x", "nan"],
            "--k": _VALUES,
            "--lam": _VALUES,
            "--alpha": _VALUES,
            "--cost": ["q", "b", "ee", "zz", ""],
            "--distance": ["l2", "dot", "proj", "zz"],
            "--solver": ["snopt", "ipopt", "zz"],
            "--json": _PATHS,
            "--robot": ["pr2_like", "mobile_ur", "nope", "inputs/file.txt"],
        },
    ),
    "show": (
        ["lift", "pull_down", "nope"],
        {"--html": _PATHS, "--robot": ["pr2_like", "nope"]},
    ),
    "compare": (
        [],
        {
            "--tasks": ["lift", "nope", "inputs/file.txt"],
            "--out": _PATHS,
            "--knots": ["3", "1", "x"],
            "--seeds": ["1", "0"],
        },
    ),
    "plot": (
        ["inputs/file.txt", "inputs/missing.json", "out", "/dev/null"],
        {"--out": _PATHS},
    ),
    "tasks": ([], {"--strength": None}),
    "robots": ([], {}),
}


@st.composite
def CommandLine(draw):
    command = draw(st.sampled_from(sorted(_COMMANDS)))
    positionals, options = _COMMANDS[command]
    argv = [command]
    if positionals:
        argv.append(draw(st.sampled_from(positionals)))
    if command in ("plan", "compare"):
        # Keep a valid run short: few knots and seeds unless drawn.
        argv += ["--knots", "3", "--seeds", "1"]
    if command == "compare":
        argv += ["--tasks", "lift"]
    chosen = (
        draw(
            st.lists(st.sampled_from(sorted(options)), max_size=3, unique=True)
        )
        if options
        else []
    )
    for option in chosen:
        values = options[option]
        argv.append(option)
        if values is not None:
            argv.append(draw(st.sampled_from(values)))
    return argv


@FUZZ
@seed(SEED)
@given(argv=CommandLine())
def test_command_lines(tmp_path_factory, argv):
    work = _Folder(tmp_path_factory)
    (work / "inputs" / "file.txt").write_text("not a scenario\n")
    rc, out, _ = Run(argv, work, allowed_rc=(0, 1, 2))
    if argv[0] == "plan":
        _PlanAllowed(rc, out)
    else:
        assert rc in (0, 2)


def test_the_fuzz_cases_add_up():
    """Ten generated kinds; at least 200 cases a run."""
    kinds = [
        name
        for name, f in globals().items()
        if name.startswith("test_") and hasattr(f, "hypothesis")
    ]
    assert len(kinds) == 10, kinds
    assert 10 * EXAMPLES >= 200 or "INCAPABILITY_FUZZ_EXAMPLES" in os.environ


def test_runner_catches_what_it_claims(tmp_path_factory, monkeypatch):
    """The harness itself fails on an exception and on a file written
    outside the output folder (so a green fuzz run means something)."""
    import incapability.diagrams.cli.robots as robots

    work = _Folder(tmp_path_factory)
    monkeypatch.setattr(robots, "Run", lambda args: 1 / 0)
    with pytest.raises(pytest.fail.Exception, match="ZeroDivisionError"):
        Run(["robots"], work)

    def _WritesOutside(args):
        (work.parent / "escaped.txt").write_text("x")
        return 0

    monkeypatch.setattr(robots, "Run", _WritesOutside)
    with pytest.raises(AssertionError, match="escaped"):
        Run(["robots"], work)
    shutil.rmtree(work.parent)


# ---------------------------------------------------------------------------
# Meshes of a published description: STL bytes and COLLADA text damaged
# as downloads and exporters damage them, converted by `robots convert`.


@st.composite
def DamagedBytes(draw, data: bytes):
    """``data`` with up to three spans replaced (numbers, markup, nothing,
    random bytes), or truncated, or random bytes altogether."""
    if draw(st.integers(0, 9)) == 0:
        return draw(st.binary(max_size=600))
    for _ in range(draw(st.integers(1, 3))):
        start = draw(st.integers(0, len(data)))
        end = draw(st.integers(start, min(len(data), start + 40)))
        piece = draw(
            st.one_of(
                st.binary(max_size=8),
                st.sampled_from(
                    [
                        b"",
                        b"nan",
                        b"inf",
                        b"-1",
                        b"1e999",
                        b"</p>",
                        b"<p>",
                        b"solid",
                        b"\xff\xfe",
                        b'encoding="x"',
                        b"vertex 1 2",
                        # Attributes the COLLADA reader turns into sizes.
                        b'offset="-1"',
                        b'offset="99999999999999999999"',
                        b'stride="0"',
                        b'stride="2"',
                        b'stride="99999999999999999999"',
                        b'<input semantic="VERTEX" source="#nowhere"/>',
                        b"<p>0 1 99</p>",
                        b"<lookat>0 0 1 0 0 0 0 1 0</lookat>",
                    ]
                ),
                st.text(alphabet="0123456789 .-e<>/\"'#=", max_size=12).map(
                    str.encode
                ),
            )
        )
        data = data[:start] + piece + data[end:]
    return data


def _Published(work, stl: bytes, dae: bytes) -> tuple[Path, list[Path]]:
    """The published-style fixture in work/inputs with its first STL and
    first COLLADA file replaced; returns its YAML and the two files."""
    from robot_corpus import PublishedMeshes

    robot = PublishedMeshes(work / "inputs")
    meshes = sorted((work / "inputs" / "meshes").iterdir())
    damaged = [
        next(p for p in meshes if p.suffix == ".stl"),
        next(p for p in meshes if p.suffix == ".dae"),
    ]
    damaged[0].write_bytes(stl)
    damaged[1].write_bytes(dae)
    return robot, damaged


def _MeshCase(work, stl, dae):
    robot, damaged = _Published(work, stl, dae)
    rc, out, err = Run(["robots", "convert", str(robot), "--out", "out"], work)
    written = work / "out" / robot.name
    if rc == 2:
        # The damaged file named, and no description written that points
        # at files that are not there.
        assert any(p.name in err for p in damaged), err
        assert not written.exists()
    else:
        assert written.is_file() and f"wrote {written}" in out


def _Meshes():
    from robot_corpus import ColladaBox, StlBox

    return StlBox([0.1, 0.2, 0.3]), ColladaBox([0.1, 0.2, 0.3], (1, 0, 0, 1))


@FUZZ
@seed(SEED)
@given(stl=DamagedBytes(_Meshes()[0]))
def test_damaged_stl_meshes(tmp_path_factory, stl):
    _MeshCase(_Folder(tmp_path_factory), stl, _Meshes()[1].encode())


@FUZZ
@seed(SEED)
@given(dae=DamagedBytes(_Meshes()[1].encode()))
def test_damaged_collada_meshes(tmp_path_factory, dae):
    _MeshCase(_Folder(tmp_path_factory), _Meshes()[0], dae)
