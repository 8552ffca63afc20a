# Test corpus: a second arm to hold (second_arm.sdf's l_arm_lift): unlisted,
# it is held at 0, inside the base, and the start pose is refused naming
# the pair; held tucked (the lines marked "# fix") it is clear.
# Schema: RobotConfig in models/robot.py.
name: second_arm
model: second_arm.sdf
package_xmls: [../../models/package.xml]
base: {type: joints, joints: [base_x, base_y, base_yaw]}
held_positions: {l_arm_lift: 0.25}  # fix
end_effector: {frame: tool_frame}
body_points:
  base: {frame: base}
  shoulder: {frame: shoulder}
  elbow: {frame: elbow}
arm_joints: [r_shoulder_pan, r_shoulder_lift, r_upper_arm_roll, r_elbow_flex,
             r_forearm_roll, r_wrist_flex, r_wrist_roll]
torso_joint: torso_lift
gripper:
  joints: [r_gripper_l_finger, r_gripper_r_finger]
  open: 0.045
  closed: 0.0
  # 2 mm inside the built-in lift's cup.
  squeeze: 0.033
  bodies: [r_wrist_roll_link, r_gripper_l_finger_link, r_gripper_r_finger_link]
  # Each pad is the value's distance from the midplane.
  widths: [[0.0, 0.0], [0.045, 0.09]]
  stiffness: 100000.0
start_positions:
  torso_lift: 0.05
  r_shoulder_pan: -0.6
  r_shoulder_lift: -0.3
  r_upper_arm_roll: -1.5
  r_elbow_flex: -2.1
  r_forearm_roll: 3.0
  r_wrist_flex: -0.8
  r_wrist_roll: -1.1
  r_gripper_l_finger: 0.045
  r_gripper_r_finger: 0.045
gains:
  base_x: 20000.0
  base_y: 20000.0
  base_yaw: 5000.0
  torso_lift: 100000.0
  r_shoulder_pan: 300.0
  r_shoulder_lift: 300.0
  r_upper_arm_roll: 300.0
  r_elbow_flex: 150.0
  r_forearm_roll: 150.0
  r_wrist_flex: 40.0
  r_wrist_roll: 40.0
