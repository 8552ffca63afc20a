# Test corpus (README, "Your own robot"): the revolute mimic fingers of
# mimic_fingers.yaml, loaded through a wrapper SDFormat file that includes
# the URDF (wrapped_mimic_fingers.sdf): the <mimic> is in the included
# file, not in the one the description names. The fix is the width table,
# the lines marked "# fix". Schema: RobotConfig in models/robot.py.
name: wrapped_mimic_fingers
model: wrapped_mimic_fingers.sdf
package_xmls: [../../models/package.xml]
# The wrapper includes the URDF as package://robot_corpus/ (this folder).
packages: {robot_corpus: .}
end_effector: {frame: tool_frame}
body_points:
  base: {frame: base}
  shoulder: {frame: shoulder}
  elbow: {frame: elbow}
base:
  type: none
  mount: {xyz: [0.0, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
arm_joints: [r_shoulder_pan, r_shoulder_lift, r_upper_arm_roll, r_elbow_flex,
             r_forearm_roll, r_wrist_flex, r_wrist_roll]
torso_joint: torso_lift
gripper:
  # The driven finger only: r_gripper_r_finger mimics it (the model's
  # <mimic>, a coupler constraint in Drake). Angles in rad.
  joints: [r_gripper_l_finger]
  open: 0.7
  closed: 0.0
  squeeze: 0.45
  bodies: [r_wrist_roll_link, r_gripper_l_finger_link, r_gripper_r_finger_link]
  # The opening between the pads at the cup's depth (7 cm from the pivot)
  # as the fingers turn: 2 (0.02 + 0.07 sin v - 0.02 cos v), sampled.
  widths: [[0.0, 0.0], [0.2, 0.0286], [0.4, 0.0577], [0.5, 0.072],  # fix
           [0.6, 0.086], [0.7, 0.0996]]  # fix
  # SAP's implicit PD, N·m/rad: 200 N at the pad is 14 N·m (effort 50).
  stiffness: 1000.0
start_positions:
  torso_lift: 0.05
  r_shoulder_pan: -0.6
  r_shoulder_lift: -0.3
  r_upper_arm_roll: -1.5
  r_elbow_flex: -2.1
  r_forearm_roll: 3.0
  r_wrist_flex: -0.8
  r_wrist_roll: -1.1
  r_gripper_l_finger: 0.7
gains:
  torso_lift: 100000.0
  r_shoulder_pan: 300.0
  r_shoulder_lift: 300.0
  r_upper_arm_roll: 300.0
  r_elbow_flex: 150.0
  r_forearm_roll: 150.0
  r_wrist_flex: 40.0
  r_wrist_roll: 40.0
