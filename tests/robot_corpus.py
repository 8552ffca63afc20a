"""The corpus of robot-description pathologies (tests/robots/), for the
tests: each fixture's fix is its lines marked "# fix" (removed in the copy
without the fix), or, where the fix is a default, a commented-out line
marked "# unfixed" (uncommented in that copy)."""

import re
from pathlib import Path

from incapability.models.robot import LoadRobotConfig, RobotConfig

CORPUS = Path(__file__).resolve().parent / "robots"
REPO = CORPUS.parents[1]

# Every physics field of a robot description, on the corpus's pedestal arm
# (a floating root): the tests of the fields, the Counterbalance and the
# statics start from it.
ONE_OF_EVERYTHING = f"""
name: physics
model: {CORPUS / "pedestal_arm.sdf"}
package_xmls: [{REPO / "models" / "package.xml"}]
end_effector: {{frame: tool_frame}}
base: {{type: none, mount: {{body: base_link, xyz: [0.5, 0, 0.1],
        rpy: [0, 0, 1.5708]}}}}
arm_joints: [r_shoulder_pan, r_shoulder_lift, r_upper_arm_roll, r_elbow_flex,
             r_forearm_roll, r_wrist_flex, r_wrist_roll]
torso_joint: torso_lift
gripper: {{joints: [r_gripper_l_finger, r_gripper_r_finger], open: 0.04}}
counterbalance: {{r_shoulder_lift: 0.5, torso_lift: 1.0}}
effort_limits: {{r_shoulder_lift: 12.0}}
velocity_limits: {{r_elbow_flex: 0.5}}
"""


def LoadRobotText(tmp_path: Path, text: str) -> RobotConfig:
    """A robot description written to ``tmp_path`` and loaded."""
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    return LoadRobotConfig(str(path))


def Fixture(name: str, tmp_path: Path, *, fixed: bool = True) -> str:
    """The fixture's description file: as written, or a copy in
    ``tmp_path`` without its "# fix" lines and with its "# unfixed" lines
    uncommented (its relative paths made absolute)."""
    if fixed:
        return str(CORPUS / f"{name}.yaml")
    text = (CORPUS / f"{name}.yaml").read_text()
    assert "# fix" in text or "# unfixed" in text, f"{name} has no fix"
    lines = [
        re.sub(r"^(\s*)# (.*?)\s*# unfixed$", r"\1\2", ln)
        for ln in text.splitlines()
        if not ln.endswith("# fix")
    ]
    text = "\n".join(lines) + "\n"
    text = re.sub(
        r"^model: (?!package://)(\S+)$",
        lambda m: f"model: {CORPUS / m.group(1)}",
        text,
        flags=re.M,
    )
    text = re.sub(
        r"^package_xmls: \[(\S+)\]$",
        lambda m: f"package_xmls: [{(CORPUS / m.group(1)).resolve()}]",
        text,
        flags=re.M,
    )
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return str(path)
