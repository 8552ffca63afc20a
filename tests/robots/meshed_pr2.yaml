# Test corpus (issue 19 item 5): the PR2-like robot with mesh collision
# geometry. meshed_pr2.sdf and its OBJ files (meshed_pr2/) are written by
# make_meshed_pr2.py from models/pr2_like.sdf: every collision box and
# cylinder is an OBJ of that shape declared convex, so Drake's distance
# queries run on Convex shapes (GJK) where the built-in robot has boxes
# and cylinders. It is timed by benchmarks/plan_speed.py (README, "Speed").
# Schema: RobotConfig in models/robot.py.
name: meshed_pr2
model: meshed_pr2.sdf
package_xmls: [../../models/package.xml]
# The end-effector point between the fingertips, 0.18 m in front of the
# wrist roll; its x axis points out of the gripper, the fingers close
# along its y axis.
end_effector: {frame: tool_frame}
# The paper's body points (Sec. 3), in the order they are reported.
body_points:
  base: {frame: base}
  shoulder: {frame: shoulder}
  elbow: {frame: elbow}
# Three joints from the world: x, y, yaw.
base: {type: joints, joints: [base_x, base_y, base_yaw]}
arm_joints:
  - r_shoulder_pan
  - r_shoulder_lift
  - r_upper_arm_roll
  - r_elbow_flex
  - r_forearm_roll
  - r_wrist_flex
  - r_wrist_roll
torso_joint: torso_lift
# Both fingers are driven (no mimic joint); positions in m, 0 is closed.
gripper:
  joints: [r_gripper_l_finger, r_gripper_r_finger]
  open: 0.045
  closed: 0.0
  squeeze: 0.0
  bodies: [r_wrist_roll_link, r_gripper_l_finger_link, r_gripper_r_finger_link]
  # Each finger's position is its pad's distance from the gripper's
  # midplane (the two joints open along +y and -y), so the opening between
  # the pads is twice the value.
  widths: [[0.0, 0.0], [0.045, 0.09]]
  # SAP's implicit PD: a command 2 mm inside an object squeezes with 200 N
  # per finger (the finger's effort limit is 600 N).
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
# Joint stiffness, N/m or N·m/rad (damping is critical per joint).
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
