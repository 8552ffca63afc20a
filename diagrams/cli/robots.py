"""``incapability robots``: the built-in robots; ``robots check FILE``
reports on a robot description, ``robots convert FILE --out DIR`` writes a
copy of it whose STL and COLLADA meshes are OBJ files (README, "Your own
robot")."""

from pathlib import Path


def Add(parser):
    sub = parser.add_subparsers(
        dest="robots_command", metavar="{check,convert}"
    )
    check = sub.add_parser(
        "check",
        help="load a robot description and report what a user should read "
        "before anything else",
        description="Loads the description and prints its frames, joints "
        "(continuous ones marked), actuators with their effort limits, held "
        "joints, the start pose's collisions and overlapping adjacent "
        "pairs, and per task whether the arm holds itself at q_f and its "
        "largest static force toward x_d. Exit 2 naming the field on a "
        "malformed description, 1 when something needs attention.",
    )
    check.add_argument("file", help="a robot YAML file or a built-in name")
    check.add_argument(
        "--task",
        action="append",
        default=None,
        help="check this task only (repeatable; default: the built-in ones)",
    )
    convert = sub.add_parser(
        "convert",
        help="write a copy of a robot description whose STL and COLLADA "
        "meshes are OBJ files Drake reads",
        description="Drake reads collision meshes only as .obj, .vtk or "
        ".gltf, and its video renderer draws .obj and .gltf only; published "
        "URDFs carry STL collision meshes and COLLADA visuals. This writes "
        "DIR/<model file>, DIR/meshes/*.obj and DIR/<robot YAML> (its "
        "'model' the copy). Exit 2 naming the file on a mesh or model it "
        "cannot read.",
    )
    convert.add_argument("file", help="a robot YAML file")
    convert.add_argument(
        "--out", required=True, help="folder to write the copy to"
    )


def Run(args) -> int:
    if getattr(args, "robots_command", None) == "check":
        return _Check(args)
    if getattr(args, "robots_command", None) == "convert":
        return _Convert(args)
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


def _Check(args) -> int:
    from incapability.diagrams.outputs.robot_check import (
        CheckRobot,
        FormatReport,
        ReportProblems,
    )

    report = CheckRobot(args.file, tasks=args.task)
    for line in FormatReport(report):
        print(line)
    problems = ReportProblems(report)
    if problems:
        print(f"{len(problems)} thing(s) to fix:")
        for p in problems:
            print(f"  {p}")
    return 1 if problems else 0


def _Convert(args) -> int:
    from incapability.diagrams.outputs.robot_convert import ConvertRobot

    done = ConvertRobot(args.file, out=args.out)
    for role, link, uri, obj in done.meshes:
        print(f"{role} mesh of {link}: {uri} -> {obj}")
    for uri, path in done.absolute.items():
        print(f"relative {uri} -> {path}")
    print(f"wrote {done.model}")
    print(f"wrote {done.robot}")
    print(f"next: incapability robots check {done.robot}")
    return 0
