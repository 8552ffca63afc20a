# A mobile manipulator with a UR5-style six-joint arm (models/mobile_ur/
# mobile_ur.urdf) as the method sees it. Schema: RobotConfig in
# models/robot.py; paths are relative to this file.
name: mobile_ur
model: ../mobile_ur/mobile_ur.urdf
package_xmls: [../package.xml]
# The end-effector point between the fingertips, 0.02 m inside them
# (gripper_palm + [0.12, 0, 0]); its x axis points out of the gripper, the
# fingers close along its y axis. A Drake <frame> of the URDF; without
# Drake's extension: {body: gripper_palm, xyz: [0.12, 0.0, 0.0]}.
end_effector: {frame: tool_frame}
# The paper's body points (Sec. 3), in the order they are reported:
# the base footprint's centre on the floor (base_link origin), the
# shoulder_pan joint (shoulder_link origin), the elbow joint (forearm_link
# origin).
body_points:
  base: {frame: base}
  shoulder: {frame: shoulder}
  elbow: {frame: elbow}
# One PlanarJoint from the world (positions base_planar_x, base_planar_y,
# base_planar_qz). It has no actuator (a Drake JointActuator is single-dof):
# the controller drives it with generalized forces up to `effort`
# [x N, y N, yaw N·m].
base:
  type: planar
  joints: [base_planar]
  effort: [1000.0, 1000.0, 400.0]
arm_joints:
  - shoulder_pan
  - shoulder_lift
  - elbow
  - wrist_1
  - wrist_2
  - wrist_3
torso_joint: ""
# finger_left is driven; finger_right mimics it (URDF <mimic>). Positions
# in m from the gripper's midplane: 0 the fingers touch, 0.045 open; the
# lower limit -0.01 lets a command press on a held object.
gripper:
  joints: [finger_left]
  open: 0.045
  closed: 0.0
  squeeze: -0.01
  bodies: [gripper_palm, finger_left_link, finger_right_link]
  # The opening between the pads is twice finger_left's position (the
  # mimic finger_right mirrors it).
  widths: [[0.0, 0.0], [0.045, 0.09]]
  # SAP's implicit PD on finger_left_motor: 2 mm inside an object squeezes
  # with 200 N (effort limit 600 N).
  stiffness: 100000.0
# Arm raised in front of the column, elbow up over the base, gripper
# pointing forward (tool at about [0.47, -0.11, 0.90] in the world), open.
# Collision-free (>= 0.03 m) in the five task scenes with the base at the
# world origin. The base (unlisted) starts at x = y = yaw = 0.
start_positions:
  shoulder_pan: 0.0
  shoulder_lift: -1.9
  elbow: 2.6
  wrist_1: -0.7
  wrist_2: 0.0
  wrist_3: 0.0
  finger_left: 0.045
  finger_right: 0.045
# Joint stiffness, N/m or N·m/rad. Unlisted actuated joints get
# effort / gain_error (shoulder_pan 560, shoulder_lift 700, elbow 400,
# wrists 120 N·m/rad); the base gets base.effort / gain_error.
gains: {}
# Adjacent links that overlap by construction are filtered in the URDF
# (drake:collision_filter_group); nothing to add here.
collision_filter_groups: []
