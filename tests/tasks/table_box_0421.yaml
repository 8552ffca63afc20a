# table_box, seed [0, 421], draw 1 (incapability bench generate)
approach_offset: [-0.12, -0.0, -0.0]
attempt: push the box 0.16 m forward
base_free: true
capable: {damping: 20.0}
displacement: [0.1561, 0.0, 0.0]
grasp: {width: 0.0}
incapable: {locked: true}
name: table_box_0421
per_robot:
  pr2_like:
    start_positions: {r_elbow_flex: -2.1, r_forearm_roll: -2.9, r_shoulder_lift: -0.3,
      r_shoulder_pan: -0.6, r_upper_arm_roll: -1.5, r_wrist_flex: -0.8, r_wrist_roll: -1.2,
      torso_lift: 0.1}
reason: the box will not move (it is fixed in place)
robot: pr2_like
rpy_f: [0.0, 0.0, 0.0]
scene: table_box_0421.sdf
task_object:
  axis: [1.0, 0.0, 0.0]
  body: box
  child_frame: slide_on_box
  joint: prismatic
  limits: [0.0, 0.4]
  lock_deflection: 0.001
  lock_strength: 5000.0
  parent_frame: slide_on_table
x_f: [0.6542, -0.3274, 0.8255]
