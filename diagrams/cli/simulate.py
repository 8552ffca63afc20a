"""``incapability simulate``: a task and the robot's reaction, simulated;
optionally recorded, logged or served live in Meshcat. Its exit status is
the run's verdict (``incapability.diagrams.reaction_run.Outcome``): 0 as
designed, 3 the hand never reached x_f, 4 a detected x_f far from the
scenario's, 5 never stuck, 6 a capable run that ended away from x_d, 7 cut
short; 2 bad input (a description Drake cannot simulate included)."""

import sys

from incapability.diagrams.cli.options import (
    TASK_HELP,
    AddCameraOption,
    AddRobotOption,
    AddRunOptions,
    AddSceneOffsetOption,
    Bounded,
    RunOptionsFrom,
)


def Add(parser):
    parser.add_argument("task", help=TASK_HELP)
    AddRunOptions(parser)
    parser.add_argument(
        "--give-way",
        type=Bounded(float, 0.0, 1e4),
        default=None,
        metavar="T",
        help="the object gives way at simulated time T (s)",
    )
    parser.add_argument("--record", help="write a Meshcat HTML recording")
    parser.add_argument("--log", help="write the run as JSON")
    parser.add_argument(
        "--meshcat",
        action="store_true",
        help="serve a live Meshcat on localhost until Ctrl-C",
    )
    parser.add_argument(
        "--port",
        type=Bounded(int, 1, 65535),
        default=None,
        help="Meshcat's port (default: the first free one from 7000)",
    )
    parser.add_argument(
        "--compare-baseline",
        action="store_true",
        help="record the repeated-failure baseline beside the attempt",
    )
    parser.add_argument(
        "--no-goal", action="store_true", help="no x_f, x_d marks"
    )
    parser.add_argument(
        "--no-arrows", action="store_true", help="no body-point arrows"
    )
    parser.add_argument(
        "--no-ghost", action="store_true", help="no ghost at ξ_0"
    )
    parser.add_argument(
        "--no-captions",
        action="store_true",
        help="no title, legend or phase captions in the recording",
    )
    AddCameraOption(parser)
    parser.add_argument(
        "--options",
        metavar="FILE",
        help="ReactionOptions as YAML (plant, detector, timing, random_seed "
        "…); the flags above override it",
    )
    AddRobotOption(parser)
    AddSceneOffsetOption(parser)


def Run(args) -> int:
    import dataclasses as dc

    from incapability.diagrams.reaction import (
        LoadReactionOptions,
        ReactionOptions,
    )
    from incapability.models.scenario import LoadScenario, ScenarioError

    if args.compare_baseline and not (args.record or args.meshcat):
        raise ScenarioError("--compare-baseline needs --record or --meshcat")
    scenario = LoadScenario(
        args.task, robot=args.robot, scene_offset=args.scene_offset
    )
    defaults = (
        LoadReactionOptions(args.options) if args.options else ReactionOptions()
    )
    options = dc.replace(
        RunOptionsFrom(args, defaults), give_way_time=args.give_way
    )
    with args.command_run.Polling() as should_stop:
        if args.record or args.meshcat:
            meshcat, recording = _Record(args, scenario, options, should_stop)
            runs = recording.runs
            html = recording.Html(meshcat) if args.record else None
        else:
            from incapability.diagrams.reaction_run import RunReaction

            run = RunReaction(
                scenario,
                capable=args.capable,
                options=options,
                should_stop=should_stop,
            )
            runs, html = [run], None
        _PrintRun(scenario, runs[0])
        verdict = _Judge(runs[0], options.verdict)
        if not runs[0].finished:
            print(
                "  warning: cut short at the time limit "
                f"({options.max_duration:g} s of simulated time) before the "
                "reaction finished; raise max_duration with --options",
                file=sys.stderr,
            )
        if args.compare_baseline:
            print("beside it, the baseline:")
            _PrintRun(scenario, runs[1], indent="  ")
            _Judge(runs[1], options.verdict, indent="  ")
        _Write(args, runs[0], verdict, html)
    if args.meshcat:
        _ServeUntilInterrupted(meshcat, args.command_run)
    # The verdict's exit status (README, "What simulate reports").
    return verdict.exit_code


def _Judge(run, config, indent=""):
    """Prints the run's verdict under ``config`` (VerdictConfig, the
    options' ``verdict``); returns it."""
    from incapability.diagrams.reaction_run import JudgeRun

    verdict = JudgeRun(run, config)
    print(f"{indent}  {verdict.Describe()}")
    return verdict


def _Record(args, scenario, options, should_stop):
    """Runs the reaction (and the baseline beside it), shown live in a
    Meshcat with ``--meshcat``, then records the finished runs into that
    Meshcat; returns the Meshcat and the ``Recording``."""
    from incapability.diagrams.outputs.recording import (
        MakeMeshcat,
        RecordReaction,
        VisualAids,
    )
    from incapability.diagrams.reaction_run import RunReaction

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
    baselines = [None] + (["repeated-failure"] if args.compare_baseline else [])
    runs = [
        RunReaction(
            scenario,
            capable=args.capable,
            options=options,
            baseline=baseline,
            # Live: the run is shown at real time while it is simulated.
            meshcat=meshcat if args.meshcat else None,
            visualizer_prefix=f"live_{k}",
            realtime_rate=1.0 if args.meshcat else 0.0,
            should_stop=should_stop,
        )
        for k, baseline in enumerate(baselines)
    ]
    return meshcat, RecordReaction(scenario, runs, meshcat, aids=aids)


def _PrintRun(scenario, run, indent=""):
    """A run's phases, detection, measured x_f, plans and motion. A
    baseline plays no plan (it only moves to the plan's ξ_0) and makes no
    attempt: it has no plan or drift line."""
    import numpy as np

    phases = ", ".join(p.name for p in run.phases)
    detected = run.detection_time
    stuck = f"stuck at t = {detected:.3f} s" if detected else "not stuck"
    print(
        f"{indent}{scenario.name} ({run.variant}"
        + (f", {run.baseline} baseline" if run.baseline else "")
        + f"): simulated {run.sim_time:.2f} s; {stuck}; "
        f"phases: {phases}"
    )
    if run.x_f is not None:
        print(
            f"{indent}  measured x_f {np.round(run.x_f, 3).tolist()} "
            f"({1000 * np.linalg.norm(run.x_f - run.x_f_scenario):.0f} mm "
            "from the scenario's)"
        )
    if not run.baseline:
        for plan in run.plans:
            print(
                f"{indent}  plan {plan.plan_id} (repetition "
                f"{plan.repetition}): {plan.status} in "
                f"{plan.planning_time_s:.3f} s"
            )
    drift = run.max_ee_drift_attempt()
    if drift is not None and not run.baseline:
        print(
            f"{indent}  end-effector drift during the attempts: "
            f"{1000 * drift:.1f} mm"
        )
    print(
        f"{indent}  object moved at most "
        f"{1000 * run.max_object_displacement():.1f} mm"
    )


def _Write(args, run, verdict, html):
    """The log (the run's JSON with its verdict) and the recording appear
    together or not at all."""
    from incapability.diagrams.outputs.io import (
        WriteAtomically,
        WriteJson,
        WrittenTogether,
    )
    from incapability.diagrams.outputs.reaction_log import ReactionRunToJson

    written = []
    with WrittenTogether():
        if args.log:
            log = dict(ReactionRunToJson(run), verdict=verdict.ToJson())
            written.append(WriteJson(args.log, log))
        if args.record:
            written.append(WriteAtomically(args.record, html))
    for path in written:
        print(f"wrote {path}")


def _ServeUntilInterrupted(meshcat, command_run):
    import time

    print(f"serving {meshcat.web_url()}; press Ctrl-C to stop", flush=True)
    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        command_run.Forget()
        print("stopped")
