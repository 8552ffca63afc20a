"""``incapability video``: a task simulated and its run rendered as a
video (H.264 MP4 or GIF)."""

import contextlib

from incapability.diagrams.cli.options import (
    TASK_HELP,
    AddRobotOption,
    AddRunOptions,
    AddVideoOptions,
    Bounded,
    RunOptionsFrom,
    Size,
)


def Add(parser):
    parser.add_argument("task", help=TASK_HELP)
    parser.add_argument("--out", required=True, help="output .mp4 or .gif")
    AddRunOptions(parser)
    parser.add_argument(
        "--side-by-side",
        action="store_true",
        help="the attempt and the repeated-failure baseline side by side",
    )
    AddVideoOptions(parser)
    parser.add_argument(
        "--no-caption", action="store_true", help="no phase text"
    )
    parser.add_argument("--no-markers", action="store_true", help="no x_f, x_d")
    parser.add_argument(
        "--workers",
        type=Bounded(int, 1, 16),
        default=2,
        help="processes that render the frames (started while the run is "
        "simulated; 1: render in this process); the video is the same",
    )
    AddRobotOption(parser)


def Run(args) -> int:
    from incapability.diagrams.outputs.video import RenderRunVideo
    from incapability.diagrams.outputs.video_workers import RenderWorkers
    from incapability.diagrams.reaction import ReactionOptions
    from incapability.diagrams.reaction_run import RunReaction
    from incapability.models.scenario import LoadScenario

    scenario = LoadScenario(args.task, robot=args.robot)
    size = Size(args.size)

    def Simulate(**sequencer):
        options = RunOptionsFrom(args, ReactionOptions(), **sequencer)
        return RunReaction(scenario, capable=args.capable, options=options)

    workers = RenderWorkers(workers=args.workers) if args.workers > 1 else None
    with workers or contextlib.nullcontext():
        if workers is not None:
            workers.Prepare(scenario)
        run = Simulate()
        baseline_run = (
            Simulate(baseline="repeated-failure") if args.side_by_side else None
        )
        path = RenderRunVideo(
            run=run,
            scenario=scenario,
            out=args.out,
            fps=args.fps,
            size=size,
            caption=not args.no_caption,
            markers=not args.no_markers,
            baseline_run=baseline_run,
            workers=workers,
        )
    print(f"wrote {path}")
    return 0
