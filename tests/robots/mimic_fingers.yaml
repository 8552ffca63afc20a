# Test corpus (README, "Your own robot"): revolute mimic fingers
# (mimic_fingers.urdf: the pedestal arm with a driven revolute finger and a
# <mimic> follower). The fix is the width table, the lines marked "# fix":
# without it a task that grasps in the object's terms (lift: a 7 cm cup)
# is refused naming gripper.widths. Schema: RobotConfig in models/robot.py.
name: mimic_fingers
model: mimic_fingers.urdf
package_xmls: [../../models/package.xml]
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
  # The driven finger only: r_gripper_r_finger and both fingertips mimic
  # it (the model's <mimic>s, coupler constraints in Drake). Angles in rad.
  joints: [r_gripper_l_finger]
  open: 0.7
  closed: 0.0
  squeeze: 0.45
  bodies: [r_wrist_roll_link, r_gripper_l_finger_link, r_gripper_r_finger_link,
           r_gripper_l_finger_tip_link, r_gripper_r_finger_tip_link]
  # The opening between the (parallel) pads as the fingers turn:
  # 2 (0.07 sin v), sampled.
  widths: [[0.0, 0.0000], [0.1, 0.0140], [0.2, 0.0278], [0.3, 0.0414],  # fix
           [0.4, 0.0545], [0.5, 0.0671], [0.6, 0.0790], [0.7, 0.0902]]  # fix
  # SAP's implicit PD, N·m/rad: the pedestal arm's 1e5 N/m at each pad,
  # K = 1e5 (dp/dv)² with dp/dv = 0.07 cos v = 0.061 m/rad at the 7 cm
  # cup: 200 N at the pad is 12 N·m (effort 50).
  stiffness: 367.0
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
