# Test corpus (README, "Your own robot"): fingers that overlap
# (overlapping_fingers.sdf: the two finger carriages' collision boxes
# intersect at every opening). The fix is gripper.filter_self, on by
# default; the copy without it (the line marked "# unfixed", uncommented)
# starts in collision, and robots check and plan name the finger pair.
# Schema: RobotConfig in models/robot.py.
name: overlapping_fingers
model: overlapping_fingers.sdf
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
  joints: [r_gripper_l_finger, r_gripper_r_finger]
  open: 0.045
  closed: 0.0
  # 2 mm inside the built-in lift's cup.
  squeeze: 0.033
  bodies: [r_wrist_roll_link, r_gripper_l_finger_link, r_gripper_r_finger_link]
  # The fix is the default, filter_self: true (the gripper's bodies never
  # collide with each other); the copy without the fix says:
  # filter_self: false  # unfixed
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
  torso_lift: 100000.0
  r_shoulder_pan: 300.0
  r_shoulder_lift: 300.0
  r_upper_arm_roll: 300.0
  r_elbow_flex: 150.0
  r_forearm_roll: 150.0
  r_wrist_flex: 40.0
  r_wrist_roll: 40.0
