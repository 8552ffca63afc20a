"""The PR2-like robot, the task scenes, and the scenario schema.

Everything here is data (SDFormat, YAML) plus the few functions that locate
it. Model files are found through the package map: ``PackageXml()`` is the
``package.xml`` of the ROS-style package ``incapability``, so that
``package://incapability/pr2_like.sdf`` resolves offline.

Public frame names of the robot (part of the API):

=================  ===================================================
``TOOL_FRAME``     the end-effector point, 0.18 m in front of the wrist
``ELBOW_FRAME``    the r_elbow_flex joint
``SHOULDER_FRAME`` the r_shoulder_pan joint
``BASE_FRAME``     the centre of the base footprint, on the floor
=================  ===================================================
"""

from pathlib import Path


class InputError(ValueError):
    """Bad input (a scenario, an option): the message says what is wrong.
    The command line reports these with exit code 2 and no traceback."""


_HERE = Path(__file__).resolve().parent

ROBOT_MODEL_NAME = "pr2_like"
ROBOT_URL = "package://incapability/pr2_like.sdf"
TOOL_FRAME = "tool_frame"
ELBOW_FRAME = "elbow"
SHOULDER_FRAME = "shoulder"
BASE_FRAME = "base"
# The paper's body points b (Sec. 3) mapped to frames of the robot model.
BODY_FRAMES = {
    "base": BASE_FRAME,
    "shoulder": SHOULDER_FRAME,
    "elbow": ELBOW_FRAME,
}
BASE_JOINTS = ("base_x", "base_y", "base_yaw")
TORSO_JOINT = "torso_lift"
ARM_JOINTS = (
    "r_shoulder_pan",
    "r_shoulder_lift",
    "r_upper_arm_roll",
    "r_elbow_flex",
    "r_forearm_roll",
    "r_wrist_flex",
    "r_wrist_roll",
)
FINGER_JOINTS = ("r_gripper_l_finger", "r_gripper_r_finger")
# Bodies of the gripper that may touch the task object on purpose.
GRIPPER_BODIES = (
    "r_wrist_roll_link",
    "r_gripper_l_finger_link",
    "r_gripper_r_finger_link",
)


def PackageXml() -> str:
    """Returns the path of the ``package.xml`` that maps ``incapability``."""
    return str(_HERE / "package.xml")


def RobotModelFile() -> str:
    """Returns the absolute path of the robot's SDFormat file."""
    return str(_HERE / "pr2_like.sdf")


def TasksFile() -> str:
    """Returns the path of the YAML file holding the built-in tasks."""
    return str(_HERE / "tasks.yaml")


def ResolveUrl(url: str) -> str:
    """Maps a ``package://incapability/...`` URL to a file path.

    Plain paths are returned unchanged.
    """
    prefix = "package://incapability/"
    if url.startswith(prefix):
        return str(_HERE / url[len(prefix) :])
    return url
