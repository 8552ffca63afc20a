# crate_push, seed [0, 389], draw 4 (incapability bench generate)
approach_offset: [-0.1025, 0.0623, -0.0]
attempt: push the crate 0.15 m forward-right
base_free: true
capable: {damping: 20.0}
displacement: [0.1296, -0.0788, 0.0]
grasp: {width: 0.0}
incapable: {locked: true}
name: crate_push_0389
per_robot:
  pr2_like:
    start_positions: {r_elbow_flex: -2.1, r_forearm_roll: -2.9, r_shoulder_lift: -0.3,
      r_shoulder_pan: -0.6, r_upper_arm_roll: -1.5, r_wrist_flex: -0.8, r_wrist_roll: -1.2,
      torso_lift: 0.1}
reason: the crate will not move (it is fixed in place)
robot: pr2_like
rpy_f: [0.0, 0.0, -0.5462]
scene: crate_push_0389.sdf
task_object:
  axis: [1.0, 0.0, 0.0]
  body: crate
  child_frame: slide_on_crate
  joint: prismatic
  limits: [0.0, 0.5]
  lock_deflection: 0.001
  lock_strength: 5000.0
  parent_frame: slide_on_floor
x_f: [0.6235, -0.024, 0.7563]
