"""``incapability study``: make a user study's stimuli and questionnaire,
serve it and collect the answers, or analyze them.

Lists (``--tasks``, ``--conditions``) are written the same way: names
separated by spaces (commas work too).
"""

import os
from pathlib import Path

from incapability.diagrams.cli.options import (
    TASK_HELP,
    AddRobotOption,
    AddVideoOptions,
    Bounded,
    Size,
)
from incapability.models import InputError
from incapability.models.scenario import BuiltinTaskNames


def _List(values) -> list[str]:
    """Space- or comma-separated names, in order, without empties."""
    return [v.strip() for value in values for v in value.split(",") if v]


def Add(parser):
    study = parser.add_subparsers(dest="study_command", required=True)
    _AddMake(study)
    _AddServe(study)
    _AddAnalyze(study)


def _AddMake(study):
    q = study.add_parser(
        "make", help="videos of every condition and a questionnaire page"
    )
    q.add_argument(
        "--tasks", nargs="+", default=BuiltinTaskNames(), help=TASK_HELP
    )
    q.add_argument(
        "--conditions",
        nargs="+",
        default=["expressive", "repeated-failure"],
        help="of expressive and repeated-failure, separated by spaces "
        "(default: both; the first is the paper's attempt)",
    )
    q.add_argument("--out", required=True, help="output directory")
    q.add_argument(
        "--aids",
        action="store_true",
        help="draw the x_f/x_d markers and phase captions into the videos "
        "(for a pilot; the paper's participants saw the robot only)",
    )
    q.add_argument(
        "--every-task",
        action="store_true",
        help="each participant sees every task in a balanced order (the "
        "paper: one task each, task between-subjects)",
    )
    q.add_argument(
        "--jobs",
        type=Bounded(int, 1, 256),
        default=os.cpu_count() or 1,
        help="worker processes that simulate and render the stimuli "
        "(default: one per CPU, here %(default)s)",
    )
    AddVideoOptions(q)
    AddRobotOption(q)


def _AddServe(study):
    q = study.add_parser(
        "serve",
        help="serve a study's page and store each participant's answers",
    )
    q.add_argument("folder", help="a folder made by `study make`")
    q.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to listen on (default 127.0.0.1: this machine only; "
        "0.0.0.0 exposes it to the network)",
    )
    q.add_argument(
        "--port",
        type=Bounded(int, 0, 65535),
        default=8000,
        help="TCP port (0: any free port)",
    )
    q.add_argument(
        "--answers",
        default=None,
        help="folder of the answers files (default: FOLDER/answers)",
    )
    q.add_argument(
        "--completion-url",
        default=None,
        help="where the end page sends a participant whose answers were "
        "stored, e.g. Prolific's https://app.prolific.com/submissions/"
        "complete?cc=CODE",
    )


def _AddAnalyze(study):
    q = study.add_parser(
        "analyze", help="the paper-style results of downloaded answers"
    )
    q.add_argument("responses", nargs="+", help="CSV files or folders")
    q.add_argument("--out", required=True, help="output directory")
    q.add_argument(
        "--conditions",
        nargs="+",
        default=None,
        help="their order, separated by spaces (default: the paper's "
        "attempt, its repeated failure, then the others by name)",
    )
    q.add_argument(
        "--second-coder",
        default=None,
        help="a CSV (pid, task, question, code) of a second coder's codes "
        "of the open-ended answers: Cohen's kappa is reported",
    )
    q.add_argument(
        "--seed",
        type=Bounded(int, 0, 2**32 - 1),
        default=0,
        help="bootstrap seed",
    )


def Run(args) -> int:
    return {"make": _Make, "serve": _Serve, "analyze": _Analyze}[
        args.study_command
    ](args)


def _Make(args) -> int:
    from incapability.diagrams.outputs.io import WrittenTogether
    from incapability.diagrams.studies.design import DesignText
    from incapability.diagrams.studies.materials import MakeStudyMaterials

    tasks, conditions = _List(args.tasks), _List(args.conditions)
    print(
        DesignText(
            tasks=tasks, conditions=conditions, every_task=args.every_task
        ),
        flush=True,
    )
    with WrittenTogether():
        page = MakeStudyMaterials(
            tasks=tasks,
            conditions=conditions,
            out=Path(args.out),
            robot=args.robot,
            fps=args.fps,
            size=Size(args.size),
            aids=args.aids,
            every_task=args.every_task,
            jobs=args.jobs,
            progress=lambda message: print(message, flush=True),
        )
        print(
            f"wrote {page} (videos {'with' if args.aids else 'without'} "
            "aids); open it in a browser (add ?pid=1 for participant 1), "
            f"or collect answers with `incapability study serve {args.out}`"
        )
        return 0


def _Serve(args) -> int:
    from incapability.diagrams.studies.serve import MakeServer, ServeOptions

    url = args.completion_url
    if url is not None and not url.startswith(("https://", "http://")):
        raise InputError(f"--completion-url {url!r}: expected an http(s) URL")
    try:
        server = MakeServer(
            Path(args.folder),
            ServeOptions(
                host=args.host,
                port=args.port,
                answers=Path(args.answers) if args.answers else None,
                completion_url=url,
            ),
        )
    except OSError as e:
        raise InputError(
            f"cannot listen on {args.host}:{args.port}: {e.strerror}"
        ) from None
    host, port = server.server_address[:2]
    print(
        f"serving http://{host}:{port}/ (answers to "
        f"{Path(args.answers or Path(args.folder) / 'answers')}); "
        "Ctrl-C stops",
        flush=True,
    )
    try:
        server.serve_forever()
    finally:
        server.server_close()
    return 0


def _Analyze(args) -> int:
    from incapability.diagrams.studies.analysis import AnalyzeResponses
    from incapability.diagrams.studies.results import WriteResults

    results = AnalyzeResponses(
        [Path(r) for r in args.responses],
        conditions=_List(args.conditions) if args.conditions else None,
        seed=args.seed,
        second_coder=Path(args.second_coder) if args.second_coder else None,
    )
    for w in results.warnings:
        print(f"warning: {w}")
    for path in WriteResults(results, Path(args.out)).values():
        print(f"wrote {path}")
    print((Path(args.out) / "RESULTS.md").read_text())
    return 0
