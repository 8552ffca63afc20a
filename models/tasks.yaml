# The five incompletable tasks of the paper (Sec. 4, Fig. 5), each with a
# capable variant in which the same motion succeeds. Schema: Scenario in
# models/scenario.py. Directions are in the robot's frame at q_s, which is
# the world frame: x forward, y left, z up. Grasps are in the object's
# terms (width and squeeze force: Grasp in models/scenario.py), which each
# robot's description maps to its gripper; what differs between robots
# (the start pose) is under per_robot, by robot name.

lift:
  name: lift
  attempt: lift the cup 0.2 m off the table
  reason: the cup (15 kg) is too heavy for the arm's effort limits
  scene: package://incapability/scenes/lift.sdf
  task_object: {body: cup, joint: free}
  incapable: {mass: 15.0}
  capable: {mass: 0.25}
  x_f: [0.65, -0.20, 0.76]
  rpy_f: [0.0, 0.0, 0.0]
  displacement: [0.0, 0.0, 0.2]
  base_free: false
  approach_offset: [-0.08, 0.0, 0.0]
  # The cup is 7 cm across; each finger squeezes it with 200 N (the
  # gripper opens fully on arrival).
  grasp: {width: 0.07, force: 200.0}
  per_robot:
    pr2_like:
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
    # mobile_ur needs nothing here. A UR-style arm has no upper-arm roll:
    # with the hand at x_f its elbow can rise only ~2 cm (README, "Your own
    # robot").

push:
  name: push
  attempt: push the shelf 0.2 m forward
  reason: the shelf will not move (it is bolted to the floor)
  scene: package://incapability/scenes/push.sdf
  task_object:
    body: shelf
    joint: prismatic
    parent_frame: slide_on_floor
    child_frame: slide_on_shelf
    axis: [1.0, 0.0, 0.0]
    limits: [0.0, 0.5]
    # Bolted: stronger than the robot's base (2000 N) and arm together.
    lock_strength: 5000.0
    lock_deflection: 0.001
  incapable: {locked: true}
  # Sliding on the floor, damped so that the shelf stops where the hand
  # stops (40 kg at 200 N s/m: 0.2 s; at 20 it coasted 0.32 m for 0.2).
  capable: {damping: 200.0}
  x_f: [0.78, -0.20, 0.95]
  rpy_f: [0.0, 0.0, 0.0]
  displacement: [0.2, 0.0, 0.0]
  base_free: true
  approach_offset: [-0.12, 0.0, 0.0]
  # No grasp: the closed hand pushes.
  grasp: {width: 0.0}
  per_robot:
    pr2_like:
      start_positions:
        torso_lift: 0.1
        r_shoulder_pan: -0.6
        r_shoulder_lift: -0.3
        r_upper_arm_roll: -1.5
        r_elbow_flex: -2.1
        r_forearm_roll: -2.9
        r_wrist_flex: -0.8
        r_wrist_roll: -1.2

pull:
  name: pull
  attempt: open the cabinet door by pulling its handle 0.2 m
  reason: the cabinet door is locked
  scene: package://incapability/scenes/pull.sdf
  task_object:
    body: door
    joint: revolute
    parent_frame: hinge_on_cabinet
    child_frame: hinge_on_door
    axis: [0.0, 0.0, 1.0]
    limits: [-1.6, 0.0]
    # N·m about the hinge (the handle is 0.53 m from it); rad.
    lock_strength: 1000.0
    lock_deflection: 0.004
  incapable: {locked: true}
  capable: {damping: 1.0}
  x_f: [0.73, -0.38, 0.90]
  rpy_f: [0.0, 0.0, 0.0]
  # 0.2 m toward the robot along the handle's arc about the hinge.
  displacement: [-0.2, 0.064, 0.0]
  base_free: true
  approach_offset: [-0.08, 0.0, 0.0]
  # The handle bar is 24 mm across; each finger squeezes it with 500 N (the
  # base pulls with about 460 N) and opens to 8 cm on arrival.
  grasp: {width: 0.024, force: 500.0, open_width: 0.08}
  per_robot:
    pr2_like:
      start_positions:
        torso_lift: 0.05
        r_shoulder_pan: -0.6
        r_shoulder_lift: -0.3
        r_upper_arm_roll: -1.5
        r_elbow_flex: -2.1
        r_forearm_roll: 3.0
        r_wrist_flex: -0.8
        r_wrist_roll: -1.0
        r_gripper_l_finger: 0.045
        r_gripper_r_finger: 0.045

pull_down:
  name: pull_down
  attempt: turn the door handle down 0.1 m
  reason: the door handle is locked
  scene: package://incapability/scenes/pull_down.sdf
  task_object:
    body: lever
    joint: revolute
    parent_frame: pivot_on_wall
    child_frame: pivot_on_lever
    axis: [1.0, 0.0, 0.0]
    limits: [0.0, 1.2]
    # N·m about the pivot (the hand is 0.12 m from it); rad.
    lock_strength: 100.0
    lock_deflection: 0.01
  incapable: {locked: true}
  capable: {damping: 0.2, stiffness: 3.0}
  x_f: [0.74, -0.22, 0.95]
  rpy_f: [1.5708, 0.0, 0.0]
  # 0.1 m down along the lever tip's arc about the pivot: the lever turns
  # by asin(0.1 / 0.12) = 0.985 rad about x, and the hand with it.
  displacement: [0.0, 0.054, -0.1]
  rpy_d: [2.556, 0.0, 0.0]
  base_free: false
  approach_offset: [-0.12, 0.0, 0.0]
  # The lever's bar is 22 mm across; 200 N per finger, open to 8 cm.
  grasp: {width: 0.022, force: 200.0, open_width: 0.08}
  per_robot:
    pr2_like:
      start_positions:
        torso_lift: 0.1
        r_shoulder_pan: -0.6
        r_shoulder_lift: -0.3
        r_upper_arm_roll: -1.5
        r_elbow_flex: -2.1
        r_forearm_roll: -2.9
        r_wrist_flex: -0.8
        r_wrist_roll: 0.3
        r_gripper_l_finger: 0.045
        r_gripper_r_finger: 0.045
    mobile_ur:
      # With the base still, the optimizer finds no motion of the elbow
      # from this grasp (the UR-style arm has no upper-arm roll).
      base_free: true

push_sideways:
  name: push_sideways
  attempt: push the shelf 0.2 m sideways, to the robot's left
  reason: the shelf will not move (it is bolted to the floor)
  scene: package://incapability/scenes/push_sideways.sdf
  task_object:
    body: shelf
    joint: prismatic
    parent_frame: slide_on_floor
    child_frame: slide_on_shelf
    axis: [0.0, 1.0, 0.0]
    limits: [0.0, 0.5]
    lock_strength: 5000.0
    lock_deflection: 0.001
  incapable: {locked: true}
  # Sliding on the floor, damped so that the shelf stops where the hand
  # stops (40 kg at 200 N s/m: 0.2 s; at 20 it coasted 0.32 m for 0.2).
  capable: {damping: 200.0}
  x_f: [0.62, 0.02, 0.95]
  rpy_f: [0.0, 0.0, 1.5708]
  displacement: [0.0, 0.2, 0.0]
  base_free: true
  approach_offset: [0.0, -0.12, 0.0]
  # No grasp: the closed hand pushes.
  grasp: {width: 0.0}
  per_robot:
    pr2_like:
      start_positions:
        torso_lift: 0.1
        r_shoulder_pan: -0.6
        r_shoulder_lift: -0.3
        r_upper_arm_roll: -1.5
        r_elbow_flex: -2.1
        r_forearm_roll: 0.5
        r_wrist_flex: -0.8
        r_wrist_roll: 1.3
