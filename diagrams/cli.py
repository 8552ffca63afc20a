"""incapability: robots that express their incapability (Kwon, Huang and
Dragan, HRI 2018), simulated in Drake."""

import argparse
import dataclasses as dc
import logging
import math
import os
import signal
import sys
from pathlib import Path

from incapability.diagrams.outputs.io import WrittenTogether
from incapability.models import InputError
from incapability.models.scenario import (
    BuiltinTaskNames,
    LoadScenario,
    ScenarioError,
)
from incapability.systems.attempt_optimization import (
    COSTS,
    SOLVERS,
    AttemptOptions,
)
from incapability.systems.similarity import DISTANCES
from incapability.systems.task_sequencing import BASELINES
from incapability.systems.timing import SPEED_NAMES

# Exit code for bad input (usage errors and malformed scenarios).
EXIT_USAGE = 2
# Exit code when the command ran but could not do its job (no plan found).
EXIT_FAILED = 1


def _Tasks(args) -> int:
    from incapability.diagrams.scene import TaskStrength

    for name in BuiltinTaskNames():
        s = LoadScenario(name, robot=args.robot)
        base = "base moves" if s.base_free else "base fixed"
        line = f"{name:14s} tries to {s.attempt}; fails: {s.reason}; {base}"
        if args.strength:
            line += f"; arm force toward x_d at x_f ≤ {TaskStrength(s):.0f} N"
        print(line)
    return 0


def _Robots(args) -> int:
    from incapability.models.robot import BuiltinRobotNames, LoadRobotConfig

    for name in BuiltinRobotNames():
        config = LoadRobotConfig(name)
        base = {
            "none": "fixed base",
            "joints": "base on three joints",
            "planar": "base on a planar joint",
        }[config.base.type]
        print(
            f"{name:10s} {len(config.arm_joints)}-joint arm, {base}, "
            f"{len(config.gripper.joints)} driven gripper joint(s); "
            f"{Path(config.model).name}"
        )
    return 0


def _Show(args) -> int:
    from incapability.diagrams.outputs.io import WriteAtomically
    from incapability.diagrams.outputs.overlay import InjectOverlay
    from incapability.diagrams.outputs.recording import MakeMeshcat
    from incapability.diagrams.show import RecordTaskPoses

    scenario = LoadScenario(args.task, robot=args.robot)
    meshcat = MakeMeshcat()
    overlay = RecordTaskPoses(scenario, meshcat, view=args.camera)
    html = InjectOverlay(meshcat.StaticHtml(), overlay)
    print(f"wrote {WriteAtomically(args.html, html)}")
    return 0


def _Options(args) -> AttemptOptions:
    if args.knots < 2:
        raise ScenarioError("--knots: expected at least 2 (ξ_0 and ξ_T)")
    return AttemptOptions(
        cost=args.cost,
        distance=args.distance,
        k=args.k,
        lam=args.lam,
        alpha=args.alpha,
        num_steps=args.knots - 1,
        num_seeds=args.seeds,
        fixed_base_fk=args.fixed_base_fk,
        solver=args.solver,
        orientation_tolerance=args.orientation_tolerance,
    )


def _Plan(args) -> int:
    from incapability.diagrams.outputs.io import WriteJson
    from incapability.diagrams.planning import AttemptToJson, MakeAttemptProblem
    from incapability.systems.attempt_optimization import PlanAttempt

    scenario = LoadScenario(args.task, robot=args.robot)
    options = _Options(args)
    problem = MakeAttemptProblem(scenario)
    result = PlanAttempt(problem, options)
    if args.json:
        path = WriteJson(
            args.json, AttemptToJson(scenario, problem, options, result)
        )
        print(f"wrote {path}")
    print(
        f"{scenario.name}: {result.status}; objective {result.objective:.4f}; "
        f"{_CandidateSummary(result, options)}; {result.solve_time_s:.3f} s"
    )
    if result.weakness:
        print(f"  weak: {result.weakness}")
    for b, d in result.displacements.items():
        print(f"  {b:9s} moves {d[0]:+.3f} {d[1]:+.3f} {d[2]:+.3f} m")
    return 0 if result.success else EXIT_FAILED


def _CandidateSummary(result, options) -> str:
    """What happened to the ξ_0 candidates, in words."""
    text = (
        f"{result.seeds_tried} ξ_0 candidate(s) at x_f, "
        f"{result.seeds_stage1} passed stage 1, "
        f"{result.seeds_refined} refined, {result.seeds_succeeded} solved"
    )
    if result.success and not options.refine_all_candidates:
        text += " (the best-ranked that solves wins; the rest are not tried)"
    return text


def _Problems(names, robot):
    """The scenarios and attempt problems of ``names``; an error in one
    names the task (and its file) it comes from."""
    from incapability.diagrams.planning import MakeAttemptProblem

    scenarios, problems = {}, {}
    for name in names:
        try:
            s = LoadScenario(name, robot=robot)
            problems[s.name] = MakeAttemptProblem(s)
        except InputError as e:
            file = name.partition(":")[0]
            if file in str(e):
                raise
            raise type(e)(f"{name}: {e}") from None
        scenarios[name] = s
    return scenarios, problems


def _Compare(args) -> int:
    from incapability.diagrams.outputs.figures import AttemptGridPng
    from incapability.diagrams.outputs.io import WriteAtomically
    from incapability.diagrams.outputs.progress import Progress
    from incapability.diagrams.studies.comparison import (
        ComparisonCells,
        RowsToCsv,
        RowsToMarkdown,
        RunComparison,
    )

    with WrittenTogether():
        scenarios, problems = _Problems(args.tasks, args.robot)
        steps = len(ComparisonCells(problems))
        with Progress(steps, "compare") as progress:
            rows, results = RunComparison(
                problems, base=_Options(args), progress=progress
            )
        out = Path(args.out)
        WriteAtomically(out / "comparison.csv", RowsToCsv(rows))
        WriteAtomically(out / "comparison.md", RowsToMarkdown(rows))
        for task, problem in problems.items():
            png = AttemptGridPng(
                problem.planning_scene.robot,
                results,
                task,
                problem.x_f,
                problem.x_d,
                COSTS,
                DISTANCES,
            )
            WriteAtomically(out / f"{task}.png", png)
        print(RowsToMarkdown(rows))
        print(f"wrote {out.resolve()}/comparison.csv, comparison.md and PNGs")
        return 0


def _Sweep(args) -> int:
    from incapability.diagrams.outputs.figures import SweepPng
    from incapability.diagrams.outputs.io import WriteAtomically
    from incapability.diagrams.outputs.progress import Progress
    from incapability.diagrams.studies.comparison import (
        MakeSweepGrid,
        RowsToCsv,
        RowsToMarkdown,
        RunSweep,
        SweepCells,
    )

    with WrittenTogether():
        scenarios, problems = _Problems([args.task], args.robot)
        ((task, problem),) = problems.items()
        with Progress(len(SweepCells()), "sweep") as progress:
            rows = RunSweep(
                task, problem, base=_Options(args), progress=progress
            )
        out = Path(args.out)
        stem = f"sweep_{task}_{args.cost}_{args.distance}"
        WriteAtomically(out / f"{stem}.csv", RowsToCsv(rows))
        WriteAtomically(out / f"{stem}.md", RowsToMarkdown(rows))
        WriteAtomically(out / f"{stem}.png", SweepPng(MakeSweepGrid(rows)))
        print(RowsToMarkdown(rows))
        print(f"wrote {out.resolve()}/{stem}.csv, .md and .png")
        return 0


# The signals that end a command early, and the ones received so far in
# this command (main() reports them with exit code 128 + the signal).
_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_received: list[int] = []


def _RaiseInterrupt(signum, frame):
    """SIGINT and SIGTERM alike: remembered, then KeyboardInterrupt at the
    next Python instruction, so that atomic writes remove their temporary
    files. A solver may turn the exception raised in its callback into
    another error or a failed status; main() still reports the signal."""
    _received.append(signum)
    raise KeyboardInterrupt


class _InterruptFlag:
    """While a simulation runs, SIGINT or SIGTERM sets a flag that its
    monitor polls instead of raising: an exception raised inside a
    solver's callback would be taken for a solver failure."""

    def __init__(self):
        self.raised = False
        self._previous = {
            s: signal.signal(s, self._Handle) for s in _STOP_SIGNALS
        }

    def _Handle(self, signum, frame):
        _received.append(signum)
        self.raised = True

    def Restore(self):
        for s, handler in self._previous.items():
            signal.signal(s, handler)

    def __call__(self) -> bool:
        return self.raised


def _Simulate(args) -> int:
    interrupt = _InterruptFlag()
    try:
        return _SimulateUntilDone(args, interrupt)
    finally:
        interrupt.Restore()


def _SimulateUntilDone(args, interrupt) -> int:
    import dataclasses as dc

    from incapability.diagrams.outputs.io import WriteAtomically, WriteJson
    from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
    from incapability.diagrams.reaction import (
        LoadReactionOptions,
        ReactionOptions,
    )
    from incapability.diagrams.reaction_run import RunReaction

    scenario = LoadScenario(args.task, robot=args.robot)
    defaults = (
        LoadReactionOptions(args.options) if args.options else ReactionOptions()
    )
    options = dc.replace(
        _RunOptions(args, defaults, args.baseline),
        give_way_time=args.give_way,
    )
    if args.record or args.meshcat:
        from incapability.diagrams.outputs.recording import (
            MakeMeshcat,
            RecordReaction,
            VisualAids,
        )

        meshcat = MakeMeshcat(args.port, live=args.meshcat)
        if args.meshcat:
            print(f"Meshcat is at {meshcat.web_url()}", flush=True)
        else:
            print(
                f"recording {scenario.name} into {args.record} …",
                file=sys.stderr,
                flush=True,
            )
        aids = VisualAids(
            goal=not args.no_goal,
            body_arrows=not args.no_arrows,
            ghost=not args.no_ghost,
            captions=not args.no_captions,
            view=args.camera,
        )
        logs = RecordReaction(
            scenario,
            meshcat,
            capable=args.capable,
            options=options,
            aids=aids,
            compare_baseline=args.compare_baseline,
            live=args.meshcat,
            should_stop=interrupt,
        )
        log = logs[0]
    else:
        if args.compare_baseline:
            raise ScenarioError(
                "--compare-baseline needs --record or --meshcat"
            )
        log = ReactionRunToJson(
            RunReaction(
                scenario,
                capable=args.capable,
                options=options,
                should_stop=interrupt,
            )
        )

    def Report(log, indent=""):
        """A run's phases, detection, plans and motion. A baseline plays no
        plan (it only moves to the plan's ξ_0) and makes no attempt: it has
        no plan or drift line."""
        phases = ", ".join(p["name"] for p in log["phases"])
        detected = log["detection_time"]
        stuck = f"stuck at t = {detected:.3f} s" if detected else "not stuck"
        print(
            f"{indent}{scenario.name} ({log['variant']}"
            + (f", {log['baseline']} baseline" if log["baseline"] else "")
            + f"): simulated {log['sim_time']:.2f} s; {stuck}; "
            f"phases: {phases}"
        )
        if not log["baseline"]:
            for plan in log["plans"]:
                print(
                    f"{indent}  plan {plan['plan_id']} (repetition "
                    f"{plan['repetition']}): {plan['status']} in "
                    f"{plan['planning_time_s']:.3f} s"
                )
        if log["max_ee_drift_attempt"] is not None and not log["baseline"]:
            print(
                f"{indent}  end-effector drift during the attempts: "
                f"{1000 * log['max_ee_drift_attempt']:.1f} mm"
            )
        print(
            f"{indent}  object moved at most "
            f"{1000 * log['max_object_displacement']:.1f} mm"
        )

    Report(log)
    if not log.get("finished", True):
        print(
            f"  warning: cut short at the time limit ({options.max_duration:g}"
            " s of simulated time) before the reaction finished; raise "
            "max_duration with --options",
            file=sys.stderr,
        )
    if args.compare_baseline:
        print("beside it, the baseline:")
        Report(logs[1], indent="  ")
    # The recording is made before anything is written, and the log and
    # the recording appear together or not at all.
    html = logs.Html(meshcat) if args.record else None
    written = []
    with WrittenTogether():
        if args.log:
            written.append(WriteJson(args.log, log))
        if args.record:
            written.append(WriteAtomically(args.record, html))
    for path in written:
        print(f"wrote {path}")
    if args.meshcat:
        interrupt.Restore()
        _ServeUntilInterrupted(meshcat)
    return 0


def _ServeUntilInterrupted(meshcat):
    import time

    print(f"serving {meshcat.web_url()}; press Ctrl-C to stop", flush=True)
    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        # Ctrl-C is how a live view ends: not an interruption.
        _received.clear()
        print("stopped")


def _Plot(args) -> int:
    from incapability.diagrams.outputs.io import WriteAtomically
    from incapability.diagrams.outputs.plots import BodyPathsPng, TimelinePng
    from incapability.diagrams.outputs.reaction_log import LoadLog

    log = LoadLog(args.log)
    out = Path(args.out)
    try:
        pngs = (
            ("timeline.png", TimelinePng(log)),
            ("body_paths.png", BodyPathsPng(log)),
        )
    except InputError as e:
        raise InputError(f"{args.log}: {e}") from None
    with WrittenTogether():
        paths = [WriteAtomically(out / name, png) for name, png in pngs]
    for path in paths:
        print(f"wrote {path}")
    return 0


def _Report(args) -> int:
    from incapability.diagrams.outputs.progress import Progress
    from incapability.diagrams.studies.report import MakeReport, ReportSteps

    with WrittenTogether():
        with Progress(ReportSteps(args.quick), "report") as progress:
            path = MakeReport(
                Path(args.out),
                quick=args.quick,
                progress=progress,
                robot=args.robot,
            )
        print(f"wrote {path}")
        return 0


def _AddRunOptions(p):
    """The options of a reaction run that simulate and video share."""
    p.add_argument("--capable", action="store_true", help="the capable variant")
    p.add_argument(
        "--baseline",
        choices=BASELINES,
        default=None,
        help="play the repeated-failure baseline instead of the attempt",
    )
    p.add_argument(
        "--repetitions",
        type=Bounded(int, 1, 100),
        default=3,
        help="attempt repetitions N (default 3)",
    )
    p.add_argument("--attempt-speed", choices=SPEED_NAMES, default="fast")
    p.add_argument("--rewind-speed", choices=SPEED_NAMES, default="moderate")


def _RunOptions(args, defaults, baseline):
    """``defaults`` with the sequencer options of _AddRunOptions."""
    import dataclasses as dc

    if args.repetitions < 1:
        raise ScenarioError("--repetitions: expected at least 1")
    return dc.replace(
        defaults,
        sequencer=dc.replace(
            defaults.sequencer,
            repetitions=args.repetitions,
            baseline=baseline,
            attempt_speed=args.attempt_speed,
            rewind_speed=args.rewind_speed,
        ),
    )


def _Size(text: str) -> tuple[int, int]:
    """WIDTHxHEIGHT of a video: even numbers from 16 to 3840 (4K)."""
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        width = height = None
    if width is None or not all(
        16 <= v <= 3840 and v % 2 == 0 for v in (width, height)
    ):
        raise InputError(
            f"--size {text!r}: expected WIDTHxHEIGHT, even numbers from 16 "
            "to 3840, e.g. 1280x720"
        )
    return width, height


def _Video(args) -> int:

    from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
    from incapability.diagrams.outputs.video import RenderRunVideo
    from incapability.diagrams.reaction import ReactionOptions
    from incapability.diagrams.reaction_run import RunReaction

    scenario = LoadScenario(args.task, robot=args.robot)
    size = _Size(args.size)

    def Log(baseline):
        options = _RunOptions(args, ReactionOptions(), baseline)
        return ReactionRunToJson(
            RunReaction(scenario, capable=args.capable, options=options)
        )

    log = Log(args.baseline)
    baseline_log = Log("repeated-failure") if args.side_by_side else None
    path = RenderRunVideo(
        log=log,
        scenario=scenario,
        out=args.out,
        fps=args.fps,
        size=size,
        caption=not args.no_caption,
        markers=not args.no_markers,
        baseline_log=baseline_log,
    )
    print(f"wrote {path}")
    return 0


def _StudyMake(args) -> int:
    from incapability.diagrams.studies.materials import MakeStudyMaterials

    with WrittenTogether():
        page = MakeStudyMaterials(
            tasks=args.tasks,
            conditions=[c.strip() for c in args.conditions.split(",") if c],
            out=Path(args.out),
            robot=args.robot,
            fps=args.fps,
            size=_Size(args.size),
            post_url=args.post_url,
            progress=lambda message: print(message, flush=True),
        )
        print(
            f"wrote {page}; open it in a browser, add ?pid=1 for participant 1"
        )
        return 0


def _StudyAnalyze(args) -> int:
    from incapability.diagrams.studies.analysis import AnalyzeResponses
    from incapability.diagrams.studies.results import WriteResults

    results = AnalyzeResponses(
        [Path(r) for r in args.responses], seed=args.seed
    )
    for path in WriteResults(results, Path(args.out)).values():
        print(f"wrote {path}")
    print((Path(args.out) / "RESULTS.md").read_text())
    return 0


def _AddPlanOptions(p, *, section_4=False):
    """The attempt's options; ``section_4``: defaults of the paper's
    comparisons (compare, sweep), whose Eq. 1 constrains the hand's
    position only."""
    defaults = AttemptOptions()
    if section_4:
        defaults = dc.replace(defaults, orientation_tolerance=None)
    p.add_argument(
        "--cost",
        choices=COSTS,
        default=defaults.cost,
        help="similarity cost: c_ee, c_b or c_q (Sec. 3)",
    )
    p.add_argument(
        "--distance",
        choices=DISTANCES,
        default=defaults.distance,
        help="distance: d_proj, d_dot or d_l2 (Sec. 3)",
    )
    p.add_argument(
        "--k",
        type=Bounded(float, 1.0, 20.0),
        default=defaults.k,
        help=f"d_proj's k (default {defaults.k})",
    )
    p.add_argument(
        "--lam",
        type=Bounded(float, 1e-6, 1e6),
        default=defaults.lam,
        help=f"smoothness λ (default {defaults.lam})",
    )
    p.add_argument(
        "--alpha",
        type=Bounded(float, -1e6, 1e6),
        default=defaults.alpha,
        help=f"bias α (default {defaults.alpha})",
    )
    p.add_argument(
        "--knots",
        type=Bounded(int, 2, 200),
        default=defaults.num_steps + 1,
        help=f"number of knots T + 1 (default {defaults.num_steps + 1})",
    )
    p.add_argument(
        "--seeds",
        type=Bounded(int, 0, 64),
        default=defaults.num_seeds,
        help=f"IK seeds for ξ_0 candidates (default {defaults.num_seeds})",
    )
    p.add_argument(
        "--fixed-base-fk",
        action="store_true",
        help="non-base body points with the base held at ξ_0 (paper fn. 3)",
    )
    p.add_argument(
        "--orientation-tolerance",
        type=Bounded(float, 1e-4, math.pi),
        default=defaults.orientation_tolerance,
        metavar="RAD",
        help="how far the hand may turn from ξ_0 (default: "
        + (
            "none, the position only as in the paper's Eq. 1 and Sec. 4)"
            if section_4
            else f"{defaults.orientation_tolerance}, as in the reaction; "
            "π: position only, the paper's Eq. 1)"
        ),
    )
    p.add_argument(
        "--solver",
        choices=SOLVERS,
        default=defaults.solver,
        help="nonlinear solver of the attempt",
    )


def Bounded(kind, lo, hi):
    """An argparse type: a finite ``kind`` (int or float) in [lo, hi]; the
    message names the range. Every numeric option goes through it (NaN,
    inf and sizes that would exhaust memory are usage errors)."""

    def Parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {'an integer' if kind is int else 'a number'} "
                f"in [{lo}, {hi}], got {text!r}"
            ) from None
        if not (math.isfinite(value) and lo <= value <= hi):
            raise argparse.ArgumentTypeError(
                f"expected a value in [{lo}, {hi}], got {text}"
            )
        return value

    Parse.__name__ = kind.__name__
    return Parse


def _AddCameraOption(p):
    from incapability.diagrams.outputs.camera import VIEWS, ParseCameraView

    p.add_argument(
        "--camera",
        type=ParseCameraView,
        default=ParseCameraView("task"),
        metavar="VIEW",
        help=f"the view: one of {', '.join(VIEWS)} or an eye:target pair "
        "EX,EY,EZ:TX,TY,TZ in m (default: task, framed on x_f, x_d and "
        "the robot)",
    )


def _AddRobotOption(p):
    p.add_argument(
        "--robot",
        default=None,
        metavar="NAME|FILE",
        help="a built-in robot (see `incapability robots`) or a robot YAML "
        "file; default: the scenario's robot",
    )


def MakeParser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="incapability", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    task_help = "a built-in task name or a scenario YAML file"

    p = sub.add_parser("robots", help="list the built-in robots")
    p.set_defaults(run=_Robots)

    p = sub.add_parser("tasks", help="list the built-in tasks")
    _AddRobotOption(p)
    p.add_argument(
        "--strength",
        action="store_true",
        help="also print the arm's static force toward x_d at x_f",
    )
    p.set_defaults(run=_Tasks)

    p = sub.add_parser("show", help="write a Meshcat HTML of a task's poses")
    p.add_argument("task", help=task_help)
    p.add_argument("--html", required=True, help="output HTML file")
    _AddCameraOption(p)
    _AddRobotOption(p)
    p.set_defaults(run=_Show)

    p = sub.add_parser("plan", help="plan the expressive attempt of a task")
    p.add_argument("task", help=task_help)
    p.add_argument("--json", help="write the plan as JSON to this file")
    _AddPlanOptions(p)
    _AddRobotOption(p)
    p.set_defaults(run=_Plan)

    p = sub.add_parser(
        "compare", help="every cost × distance on tasks (paper Sec. 4)"
    )
    p.add_argument(
        "--tasks", nargs="+", default=BuiltinTaskNames(), help=task_help
    )
    p.add_argument("--out", required=True, help="output directory")
    _AddPlanOptions(p, section_4=True)
    _AddRobotOption(p)
    p.set_defaults(run=_Compare)

    p = sub.add_parser(
        "simulate", help="simulate a task and the robot's reaction"
    )
    p.add_argument("task", help=task_help)
    _AddRunOptions(p)
    p.add_argument(
        "--give-way",
        type=Bounded(float, 0.0, 1e4),
        default=None,
        metavar="T",
        help="the object gives way at simulated time T (s)",
    )
    p.add_argument("--record", help="write a Meshcat HTML recording")
    p.add_argument("--log", help="write the run as JSON")
    p.add_argument(
        "--meshcat",
        action="store_true",
        help="serve a live Meshcat on localhost until Ctrl-C",
    )
    p.add_argument(
        "--port",
        type=Bounded(int, 1, 65535),
        default=None,
        help="Meshcat's port (default: the first free one from 7000)",
    )
    p.add_argument(
        "--compare-baseline",
        action="store_true",
        help="record the repeated-failure baseline beside the attempt",
    )
    p.add_argument("--no-goal", action="store_true", help="no x_f, x_d marks")
    p.add_argument(
        "--no-arrows", action="store_true", help="no body-point arrows"
    )
    p.add_argument("--no-ghost", action="store_true", help="no ghost at ξ_0")
    p.add_argument(
        "--no-captions",
        action="store_true",
        help="no title, legend or phase captions in the recording",
    )
    _AddCameraOption(p)
    p.add_argument(
        "--options",
        metavar="FILE",
        help="ReactionOptions as YAML (plant, detector, timing, random_seed "
        "…); the flags above override it",
    )
    _AddRobotOption(p)
    p.set_defaults(run=_Simulate)

    p = sub.add_parser(
        "video", help="simulate a task and render the run as a video"
    )
    p.add_argument("task", help=task_help)
    p.add_argument("--out", required=True, help="output .mp4 or .gif")
    _AddRunOptions(p)
    p.add_argument(
        "--side-by-side",
        action="store_true",
        help="the attempt and the repeated-failure baseline side by side",
    )
    p.add_argument(
        "--fps",
        type=Bounded(float, 1.0, 240.0),
        default=30.0,
        help="frames per second (default 30)",
    )
    p.add_argument(
        "--size", default="1280x720", help="WIDTHxHEIGHT (default 1280x720)"
    )
    p.add_argument("--no-caption", action="store_true", help="no phase text")
    p.add_argument("--no-markers", action="store_true", help="no x_f, x_d")
    _AddRobotOption(p)
    p.set_defaults(run=_Video)

    p = sub.add_parser("study", help="make or analyze a user study")
    study = p.add_subparsers(dest="study_command", required=True)
    q = study.add_parser(
        "make", help="videos of every condition and a questionnaire page"
    )
    q.add_argument(
        "--tasks", nargs="+", default=BuiltinTaskNames(), help=task_help
    )
    q.add_argument(
        "--conditions",
        default="expressive,repeated-failure",
        help="comma-separated, of expressive and repeated-failure "
        "(default: both; the first is the paper's attempt)",
    )
    q.add_argument("--out", required=True, help="output directory")
    q.add_argument(
        "--post-url", default=None, help="also POST the answers there"
    )
    q.add_argument(
        "--fps",
        type=Bounded(float, 1.0, 240.0),
        default=30.0,
        help="frames per second (default 30)",
    )
    q.add_argument("--size", default="1280x720", help="WIDTHxHEIGHT")
    _AddRobotOption(q)
    q.set_defaults(run=_StudyMake)
    q = study.add_parser(
        "analyze", help="the paper-style results of downloaded answers"
    )
    q.add_argument("responses", nargs="+", help="CSV files or folders")
    q.add_argument("--out", required=True, help="output directory")
    q.add_argument(
        "--seed",
        type=Bounded(int, 0, 2**32 - 1),
        default=0,
        help="bootstrap seed (default 0)",
    )
    q.set_defaults(run=_StudyAnalyze)

    p = sub.add_parser(
        "report", help="reproduce the paper's results in simulation"
    )
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument(
        "--quick", action="store_true", help="a reduced version (lift, push)"
    )
    _AddRobotOption(p)
    p.set_defaults(run=_Report)

    p = sub.add_parser("plot", help="figures of a simulate log")
    p.add_argument("log", help="a JSON log from simulate --log")
    p.add_argument("--out", required=True, help="output directory")
    p.set_defaults(run=_Plot)

    p = sub.add_parser(
        "sweep", help="the paper's λ × α grid for one cost and distance"
    )
    p.add_argument("--task", default="push", help=task_help)
    p.add_argument("--out", required=True, help="output directory")
    _AddPlanOptions(p, section_4=True)
    _AddRobotOption(p)
    p.set_defaults(run=_Sweep)

    from incapability.diagrams.bench.cli import AddBenchCommands

    AddBenchCommands(sub)
    _Finish(parser)
    return parser


# Options that name a file or folder to write.
_OUTPUT_OPTIONS = ("--out", "--json", "--log", "--record", "--html")


def OutputPathArg(text: str) -> str:
    """An argparse type for an output path: not empty (an empty path would
    silently write into the current folder, or nothing at all)."""
    if not text.strip() or "\0" in text:
        raise argparse.ArgumentTypeError(
            f"expected a file or folder path, got {text!r}"
        )
    return text


class _DefaultsHelpFormatter(argparse.HelpFormatter):
    """Appends each option's default to its help, unless the help already
    says it or there is none to say (a flag, a required option)."""

    def _get_help_string(self, action):
        text = action.help or ""
        default = action.default
        if (
            action.option_strings
            and default not in (None, False, argparse.SUPPRESS)
            and "default" not in text
        ):
            shown = " ".join(default) if isinstance(default, list) else default
            text += f" (default: {shown})"
        return text


def _Finish(parser: argparse.ArgumentParser):
    """Gives every command the same treatment: output paths are checked
    (OutputPathArg) and every --help shows the defaults."""
    parser.formatter_class = _DefaultsHelpFormatter
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for child in action.choices.values():
                _Finish(child)
            continue
        if set(action.option_strings) & set(_OUTPUT_OPTIONS):
            action.type = OutputPathArg
        if action.help is None and action.default not in (None, False):
            action.help = action.dest.replace("_", " ")


def _Interrupted(written_before: int) -> int:
    """Says what an interrupted command left behind; returns 128 + the
    first signal received."""
    from incapability.diagrams.outputs.io import WrittenFiles

    signum = _received[0] if _received else signal.SIGINT
    written = WrittenFiles()[written_before:]
    left = (
        "wrote " + ", ".join(map(str, written)) + " before it"
        if written
        else "no output was written (nothing is half-written)"
    )
    name = signal.Signals(signum).name
    print(f"incapability: interrupted by {name}; {left}", file=sys.stderr)
    return 128 + signum


def _Error(args, e: BaseException) -> int:
    message = str(e)
    task = getattr(args, "task", None)
    if isinstance(task, str):
        file = task.partition(":")[0]
        if Path(file).is_file() and file not in message:
            message = f"{task}: {message}"
    print(f"incapability: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def _BrokenPipe() -> int:
    """The reader of stdout went away (``… | head -1``): stop quietly."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return 128 + signal.SIGPIPE


def main(argv=None) -> int:
    from incapability.diagrams.outputs.io import WrittenFiles

    logging.basicConfig(
        level=logging.WARNING, format="%(levelname)s %(message)s"
    )
    parser = MakeParser()
    args = parser.parse_args(argv)
    _received.clear()
    written_before = len(WrittenFiles())
    previous = {s: signal.signal(s, _RaiseInterrupt) for s in _STOP_SIGNALS}
    try:
        code = args.run(args)
        sys.stdout.flush()
    except BaseException as e:
        if _received or isinstance(e, KeyboardInterrupt):
            return _Interrupted(written_before)
        if isinstance(e, BrokenPipeError):
            return _BrokenPipe()
        if isinstance(e, (InputError, FileNotFoundError, IsADirectoryError)):
            return _Error(args, e)
        raise
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    return _Interrupted(written_before) if _received else code


if __name__ == "__main__":
    sys.exit(main())
