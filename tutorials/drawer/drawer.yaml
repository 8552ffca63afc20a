# A worked example of a user's own task (README, "Your own task"): a
# drawer that will not open. Schema: Scenario in models/scenario.py.
# Positions are in the world frame = the robot's frame at its start (x
# forward, y left, z up); paths are relative to this file.
name: drawer
attempt: pull the drawer open 0.2 m
reason: the drawer is locked
scene: drawer.sdf
task_object:
  body: drawer
  # A prismatic joint between the two slide frames of the scene, along
  # their x axis; it may open 0.4 m toward the robot, not be pushed in.
  joint: prismatic
  parent_frame: slide_on_cabinet
  child_frame: slide_on_drawer
  axis: [1.0, 0.0, 0.0]
  limits: [-0.4, 0.0]
# The lock holds up to task_object.lock_strength (1000 N by default), far
# more than the arm pulls (`incapability tasks --strength` style check:
# TaskStrength); the capable drawer slides, damped.
incapable: {locked: true}
capable: {damping: 5.0}
# No start_positions: the robot starts in its own default pose (its
# YAML's start_positions) and goes to the configuration at x_f nearest it.
# x_f: the tool frame (between the fingertips) on the handle's axis.
x_f: [0.73, -0.2, 0.80]
# The tool's x axis points out of the gripper and its fingers close along
# its y axis: a roll of pi/2 makes them close across the bar (along z).
rpy_f: [1.5708, 0.0, 0.0]
# Where the hand would go had the drawer opened; a slide does not turn the
# handle, so rpy_d stays empty.
displacement: [-0.2, 0.0, 0.0]
# The base may lean and step back the way the drawer would have come.
base_free: true
# The grasp in the object's terms: the handle bar is 22 mm across (radius
# 0.011 in drawer.sdf); each finger squeezes it with 400 N; on arrival the
# fingers are open 8 cm, clear of the bar. The robot's description turns
# this into its own gripper values (for pr2_like: open 0.04 per finger,
# commanded 0.007, i.e. 4 mm inside the bar at 1e5 N/m).
grasp: {width: 0.022, force: 400.0, open_width: 0.08}
# The hand arrives from 8 cm in front of x_f, then closes in.
approach_offset: [-0.08, 0.0, 0.0]
