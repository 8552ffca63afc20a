"""``incapability robots``: the built-in robots."""

from pathlib import Path


def Add(parser):
    pass


def Run(args) -> int:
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
