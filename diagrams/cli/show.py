"""``incapability show``: a Meshcat HTML of a task's scene and poses."""

from incapability.diagrams.cli.options import (
    TASK_HELP,
    AddCameraOption,
    AddRobotOption,
)


def Add(parser):
    parser.add_argument("task", help=TASK_HELP)
    parser.add_argument("--html", required=True, help="output HTML file")
    AddCameraOption(parser)
    AddRobotOption(parser)


def Run(args) -> int:
    from incapability.diagrams.outputs.io import WriteAtomically
    from incapability.diagrams.outputs.overlay import InjectOverlay
    from incapability.diagrams.outputs.recording import MakeMeshcat
    from incapability.diagrams.outputs.show import RecordTaskPoses
    from incapability.models.scenario import LoadScenario

    scenario = LoadScenario(args.task, robot=args.robot)
    meshcat = MakeMeshcat()
    overlay = RecordTaskPoses(scenario, meshcat, view=args.camera)
    html = InjectOverlay(meshcat.StaticHtml(), overlay)
    print(f"wrote {WriteAtomically(args.html, html)}")
    return 0
