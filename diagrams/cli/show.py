"""``incapability show``: a Meshcat HTML of a task's scene and poses."""

import sys

from incapability.diagrams.cli.options import (
    TASK_HELP,
    AddCameraOption,
    AddRobotOption,
    AddSceneOffsetOption,
)


def Add(parser):
    parser.add_argument("task", help=TASK_HELP)
    parser.add_argument("--html", required=True, help="output HTML file")
    AddCameraOption(parser)
    AddRobotOption(parser)
    AddSceneOffsetOption(parser)


def Run(args) -> int:
    from incapability.diagrams.outputs.io import WriteAtomically
    from incapability.diagrams.outputs.overlay import InjectOverlay
    from incapability.diagrams.outputs.recording import MakeMeshcat
    from incapability.diagrams.outputs.show import (
        RecordTaskPosesOrUnreachable,
    )
    from incapability.models.scenario import LoadScenario

    scenario = LoadScenario(
        args.task, robot=args.robot, scene_offset=args.scene_offset
    )
    meshcat = MakeMeshcat()
    shown = RecordTaskPosesOrUnreachable(scenario, meshcat, view=args.camera)
    html = InjectOverlay(meshcat.StaticHtml(), shown.overlay)
    print(f"wrote {WriteAtomically(args.html, html)}")
    for warning in shown.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    if shown.unreachable is not None:
        # The scene is written, with the target marked; the error still
        # names the field (exit 2).
        raise shown.unreachable
    return 0
