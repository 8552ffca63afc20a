<?xml version="1.0"?>
<!-- Test corpus (README, "Your own robot"): revolute mimic fingers, as on
many published grippers (a Robotiq-style linkage reduced to its pivots).
The pedestal arm of pedestal_arm.sdf, written as a URDF (the root
base_link floats until the description mounts it), whose gripper is one
driven revolute finger and <mimic> followers: the other finger, and a
fingertip on each finger that turns back by the finger's angle (multiplier
-1, as the inner finger joints of Robotiq's and the PR2's published
descriptions do), so that the pads stay parallel to the midplane. The
opening between the pads is no multiple of the joint angle: the
description maps widths to angles (gripper.widths). -->
<robot name="mimic_fingers" xmlns:drake="http://drake.mit.edu">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.2" rpy="0 0 0"/><mass value="100.0"/><inertia ixx="4.27083" ixy="0" ixz="0" iyy="4.27083" iyz="0" izz="7.04167"/></inertial>
    <visual name="base_body"><origin xyz="0 0 0.2" rpy="0 0 0"/><geometry><box size="0.65 0.65 0.30"/></geometry><material name="color_0"><color rgba="0.82 0.82 0.80 1"/></material></visual>
    <visual name="base_bumper"><origin xyz="0 0 0.09" rpy="0 0 0"/><geometry><box size="0.67 0.67 0.06"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <visual name="caster_0"><origin xyz="0.225 0.225 0.04" rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <visual name="caster_1"><origin xyz="0.225 -0.225 0.04" rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <visual name="caster_2"><origin xyz="-0.225 0.225 0.04" rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <visual name="caster_3"><origin xyz="-0.225 -0.225 0.04" rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <collision name="base_body"><origin xyz="0 0 0.2" rpy="0 0 0"/><geometry><box size="0.65 0.65 0.30"/></geometry></collision>
  </link>
  <link name="torso_lift_link">
    <inertial><origin xyz="-0.08 0 -0.2" rpy="0 0 0"/><mass value="20.0"/><inertia ixx="1.33333" ixy="0" ixz="0" iyy="1.17933" iyz="0" izz="0.379333"/></inertial>
    <visual name="torso_column"><origin xyz="-0.10 0 -0.38" rpy="0 0 0"/><geometry><box size="0.26 0.30 0.76"/></geometry><material name="color_0"><color rgba="0.82 0.82 0.80 1"/></material></visual>
    <visual name="torso_shoulders"><origin xyz="-0.05 0 0.0" rpy="0 0 0"/><geometry><box size="0.22 0.52 0.16"/></geometry><material name="color_0"><color rgba="0.82 0.82 0.80 1"/></material></visual>
    <visual name="head_pan"><origin xyz="-0.05 0 0.20" rpy="0 0 0"/><geometry><cylinder radius="0.07" length="0.1"/></geometry><material name="color_2"><color rgba="0.16 0.32 0.72 1"/></material></visual>
    <visual name="head"><origin xyz="0.0 0 0.32" rpy="0 0 0"/><geometry><box size="0.16 0.30 0.14"/></geometry><material name="color_0"><color rgba="0.82 0.82 0.80 1"/></material></visual>
    <visual name="head_eyes"><origin xyz="0.085 0 0.32" rpy="0 0 0"/><geometry><box size="0.01 0.22 0.05"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <collision name="torso_column"><origin xyz="-0.10 0 -0.38" rpy="0 0 0"/><geometry><box size="0.26 0.30 0.76"/></geometry></collision>
    <collision name="torso_shoulders"><origin xyz="-0.05 0 0.0" rpy="0 0 0"/><geometry><box size="0.22 0.52 0.16"/></geometry></collision>
    <collision name="head_pan"><origin xyz="-0.05 0 0.20" rpy="0 0 0"/><geometry><cylinder radius="0.07" length="0.1"/></geometry></collision>
    <collision name="head"><origin xyz="0.0 0 0.32" rpy="0 0 0"/><geometry><box size="0.16 0.30 0.14"/></geometry></collision>
  </link>
  <link name="l_arm_tucked">
    <inertial><origin xyz="0.1 0.2 -0.25" rpy="0 0 0"/><mass value="5.0"/><inertia ixx="0.0708333" ixy="0" ixz="0" iyy="0.104167" iyz="0" izz="0.0416667"/></inertial>
    <visual name="l_shoulder"><origin xyz="0 0.188 0" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.14"/></geometry><material name="color_2"><color rgba="0.16 0.32 0.72 1"/></material></visual>
    <visual name="l_upper_arm"><origin xyz="0.02 0.20 -0.20" rpy="0 0 0"/><geometry><box size="0.10 0.10 0.36"/></geometry><material name="color_0"><color rgba="0.82 0.82 0.80 1"/></material></visual>
    <visual name="l_elbow"><origin xyz="0.02 0.20 -0.38" rpy="1.5708 0 0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry><material name="color_2"><color rgba="0.16 0.32 0.72 1"/></material></visual>
    <visual name="l_forearm"><origin xyz="0.17 0.20 -0.38" rpy="0 0 0"/><geometry><box size="0.30 0.09 0.09"/></geometry><material name="color_0"><color rgba="0.82 0.82 0.80 1"/></material></visual>
    <visual name="l_gripper"><origin xyz="0.36 0.20 -0.38" rpy="0 0 0"/><geometry><box size="0.10 0.07 0.05"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <collision name="l_shoulder"><origin xyz="0 0.188 0" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.14"/></geometry></collision>
    <collision name="l_upper_arm"><origin xyz="0.02 0.20 -0.20" rpy="0 0 0"/><geometry><box size="0.10 0.10 0.36"/></geometry></collision>
    <collision name="l_elbow"><origin xyz="0.02 0.20 -0.38" rpy="1.5708 0 0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry></collision>
    <collision name="l_forearm"><origin xyz="0.17 0.20 -0.38" rpy="0 0 0"/><geometry><box size="0.30 0.09 0.09"/></geometry></collision>
    <collision name="l_gripper"><origin xyz="0.36 0.20 -0.38" rpy="0 0 0"/><geometry><box size="0.10 0.07 0.05"/></geometry></collision>
  </link>
  <link name="r_shoulder_pan_link">
    <inertial><origin xyz="0.03 0 -0.05" rpy="0 0 0"/><mass value="4.0"/><inertia ixx="0.0381" ixy="0" ixz="0" iyy="0.0381" iyz="0" izz="0.0162"/></inertial>
    <visual name="r_shoulder_pan"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.26"/></geometry><material name="color_2"><color rgba="0.16 0.32 0.72 1"/></material></visual>
    <collision name="r_shoulder_pan"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.26"/></geometry></collision>
  </link>
  <link name="r_shoulder_lift_link">
    <inertial><origin xyz="0.02 0 0" rpy="0 0 0"/><mass value="1.2"/><inertia ixx="0.00403" ixy="0" ixz="0" iyy="0.00294" iyz="0" izz="0.00403"/></inertial>
    <visual name="r_shoulder_lift"><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.07" length="0.16"/></geometry><material name="color_0"><color rgba="0.82 0.82 0.80 1"/></material></visual>
    <collision name="r_shoulder_lift"><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.07" length="0.16"/></geometry></collision>
  </link>
  <link name="r_upper_arm_roll_link">
    <inertial><origin xyz="0.2 0 0" rpy="0 0 0"/><mass value="1.6"/><inertia ixx="0.00266667" ixy="0" ixz="0" iyy="0.0133333" iyz="0" izz="0.0133333"/></inertial>
    <visual name="r_upper_arm"><origin xyz="0.22 0 0" rpy="0 0 0"/><geometry><box size="0.26 0.10 0.10"/></geometry><material name="color_0"><color rgba="0.82 0.82 0.80 1"/></material></visual>
    <visual name="r_upper_arm_roll"><origin xyz="0.06 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.06" length="0.06"/></geometry><material name="color_2"><color rgba="0.16 0.32 0.72 1"/></material></visual>
    <collision name="r_upper_arm"><origin xyz="0.22 0 0" rpy="0 0 0"/><geometry><box size="0.26 0.10 0.10"/></geometry></collision>
  </link>
  <link name="r_elbow_flex_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.6"/><inertia ixx="0.00117375" ixy="0" ixz="0" iyy="0.0009075" iyz="0" izz="0.00117375"/></inertial>
    <visual name="r_elbow_flex"><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry><material name="color_2"><color rgba="0.16 0.32 0.72 1"/></material></visual>
    <collision name="r_elbow_flex"><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry></collision>
  </link>
  <link name="r_forearm_roll_link">
    <inertial><origin xyz="0.17 0 0" rpy="0 0 0"/><mass value="0.9"/><inertia ixx="0.00096" ixy="0" ixz="0" iyy="0.00348" iyz="0" izz="0.00348"/></inertial>
    <visual name="r_forearm"><origin xyz="0.17 0 0" rpy="0 0 0"/><geometry><box size="0.20 0.08 0.08"/></geometry><material name="color_0"><color rgba="0.82 0.82 0.80 1"/></material></visual>
    <visual name="r_forearm_roll"><origin xyz="0.05 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry><material name="color_2"><color rgba="0.16 0.32 0.72 1"/></material></visual>
    <collision name="r_forearm"><origin xyz="0.17 0 0" rpy="0 0 0"/><geometry><box size="0.20 0.08 0.08"/></geometry></collision>
  </link>
  <link name="r_wrist_flex_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.0003225" ixy="0" ixz="0" iyy="0.00024" iyz="0" izz="0.0003225"/></inertial>
    <visual name="r_wrist_flex"><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.09"/></geometry><material name="color_2"><color rgba="0.16 0.32 0.72 1"/></material></visual>
    <collision name="r_wrist_flex"><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.09"/></geometry></collision>
  </link>
  <link name="r_wrist_roll_link">
    <inertial><origin xyz="0.07 0 0" rpy="0 0 0"/><mass value="0.4"/><inertia ixx="0.000453333" ixy="0" ixz="0" iyy="0.000333333" iyz="0" izz="0.000546667"/></inertial>
    <visual name="r_gripper_palm"><origin xyz="0.07 0 0" rpy="0 0 0"/><geometry><box size="0.07 0.10 0.06"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <visual name="r_wrist_roll"><origin xyz="0.02 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.04" length="0.03"/></geometry><material name="color_2"><color rgba="0.16 0.32 0.72 1"/></material></visual>
    <collision name="r_gripper_palm"><origin xyz="0.07 0 0" rpy="0 0 0"/><geometry><box size="0.07 0.10 0.06"/></geometry></collision>
  </link>
  <joint name="torso_lift" type="prismatic">
    <parent link="base_link"/><child link="torso_lift_link"/><origin xyz="-0.05 0 0.7907" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0115" upper="0.325" effort="10000" velocity="0.013"/>
    <dynamics damping="100.0"/>
  </joint>
  <joint name="l_arm_weld" type="fixed">
    <parent link="torso_lift_link"/><child link="l_arm_tucked"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="r_shoulder_pan" type="revolute">
    <parent link="torso_lift_link"/><child link="r_shoulder_pan_link"/><origin xyz="0 -0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.135" upper="0.565" effort="30" velocity="2.088"/>
    <dynamics damping="0.5"/>
  </joint>
  <joint name="r_shoulder_lift" type="revolute">
    <parent link="r_shoulder_pan_link"/><child link="r_shoulder_lift_link"/><origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.354" upper="1.296" effort="30" velocity="2.082"/>
    <dynamics damping="0.5"/>
  </joint>
  <joint name="r_upper_arm_roll" type="revolute">
    <parent link="r_shoulder_lift_link"/><child link="r_upper_arm_roll_link"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.75" upper="0.65" effort="30" velocity="3.27"/>
    <dynamics damping="0.2"/>
  </joint>
  <joint name="r_elbow_flex" type="revolute">
    <parent link="r_upper_arm_roll_link"/><child link="r_elbow_flex_link"/><origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.121" upper="-0.15" effort="30" velocity="3.3"/>
    <dynamics damping="0.2"/>
  </joint>
  <joint name="r_forearm_roll" type="continuous">
    <parent link="r_elbow_flex_link"/><child link="r_forearm_roll_link"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="r_wrist_flex" type="revolute">
    <parent link="r_forearm_roll_link"/><child link="r_wrist_flex_link"/><origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="-0.1" effort="10" velocity="3.078"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="r_wrist_roll" type="continuous">
    <parent link="r_wrist_flex_link"/><child link="r_wrist_roll_link"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
    <dynamics damping="0.05"/>
  </joint>
  <!-- The revolute fingers: each pivots about z at the front of the palm
       (0.11 m from the wrist roll axis, 2 cm off the midplane), and 7 cm
       along it a fingertip pivots back by the same angle, so its pad stays
       parallel to the midplane: the opening is 2 (0.07 sin v) at finger
       angle v, at any depth along the pads (0 at v = 0, 9 cm at 0.7 rad).
       r_gripper_r_finger mimics r_gripper_l_finger (Drake: a coupler
       constraint), turning about -z so that both open together; each
       *_finger_tip mimics r_gripper_l_finger with multiplier -1. Without
       the tips the flat pads turned with the fingers and met a round cup
       in a V opening away from the palm (29 degrees at the 7 cm cup),
       which pushed the cup out of the grasp. -->
  <link name="r_gripper_l_finger_link">
    <inertial><origin xyz="0.035 0 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="5e-06" ixy="0" ixz="0" iyy="2.5e-05" iyz="0" izz="2.5e-05"/></inertial>
    <visual name="r_gripper_l_finger"><origin xyz="0.035 0 0" rpy="0 0 0"/><geometry><box size="0.07 0.01 0.03"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <collision name="r_gripper_l_finger_link"><origin xyz="0.035 0 0" rpy="0 0 0"/><geometry><box size="0.07 0.01 0.03"/></geometry></collision>
  </link>
  <joint name="r_gripper_l_finger" type="revolute">
    <parent link="r_wrist_roll_link"/><child link="r_gripper_l_finger_link"/><origin xyz="0.11 0.02 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.7" effort="50" velocity="2.0"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="r_gripper_l_finger_tip_link">
    <inertial><origin xyz="0.01 -0.01 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="8e-06" ixy="0" ixz="0" iyy="1.8e-05" iyz="0" izz="1.6e-05"/></inertial>
    <visual name="r_gripper_l_finger_tip"><origin xyz="0.01 -0.01 0" rpy="0 0 0"/><geometry><box size="0.06 0.02 0.04"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <collision name="r_gripper_l_finger_pad"><origin xyz="0.01 -0.015 0" rpy="0 0 0"/><geometry><box size="0.06 0.01 0.04"/></geometry>
        <drake:proximity_properties>
          <drake:compliant_hydroelastic/>
          <drake:hydroelastic_modulus value="1e7"/>
          <drake:hunt_crossley_dissipation value="5.0"/>
          <drake:mesh_resolution_hint value="0.005"/>
          <drake:mu_dynamic value="1.0"/>
          <drake:mu_static value="1.0"/>
        </drake:proximity_properties>
    </collision>
    <collision name="r_gripper_l_finger"><origin xyz="0.01 -0.005 0" rpy="0 0 0"/><geometry><box size="0.06 0.01 0.04"/></geometry>
        <drake:proximity_properties>
          <drake:mu_dynamic value="1.0"/>
          <drake:mu_static value="1.0"/>
        </drake:proximity_properties>
    </collision>
  </link>
  <joint name="r_gripper_l_finger_tip" type="revolute">
    <parent link="r_gripper_l_finger_link"/><child link="r_gripper_l_finger_tip_link"/><origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7" upper="0.0" effort="50" velocity="2.0"/>
    <dynamics damping="0.05"/>
    <mimic joint="r_gripper_l_finger" multiplier="-1" offset="0"/>
  </joint>
  <link name="r_gripper_r_finger_link">
    <inertial><origin xyz="0.035 0 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="5e-06" ixy="0" ixz="0" iyy="2.5e-05" iyz="0" izz="2.5e-05"/></inertial>
    <visual name="r_gripper_r_finger"><origin xyz="0.035 0 0" rpy="0 0 0"/><geometry><box size="0.07 0.01 0.03"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <collision name="r_gripper_r_finger_link"><origin xyz="0.035 0 0" rpy="0 0 0"/><geometry><box size="0.07 0.01 0.03"/></geometry></collision>
  </link>
  <joint name="r_gripper_r_finger" type="revolute">
    <parent link="r_wrist_roll_link"/><child link="r_gripper_r_finger_link"/><origin xyz="0.11 -0.02 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.7" effort="50" velocity="2.0"/>
    <dynamics damping="0.05"/>
    <mimic joint="r_gripper_l_finger" multiplier="1" offset="0"/>
  </joint>
  <link name="r_gripper_r_finger_tip_link">
    <inertial><origin xyz="0.01 0.01 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="8e-06" ixy="0" ixz="0" iyy="1.8e-05" iyz="0" izz="1.6e-05"/></inertial>
    <visual name="r_gripper_r_finger_tip"><origin xyz="0.01 0.01 0" rpy="0 0 0"/><geometry><box size="0.06 0.02 0.04"/></geometry><material name="color_1"><color rgba="0.12 0.12 0.13 1"/></material></visual>
    <collision name="r_gripper_r_finger_pad"><origin xyz="0.01 0.015 0" rpy="0 0 0"/><geometry><box size="0.06 0.01 0.04"/></geometry>
        <drake:proximity_properties>
          <drake:compliant_hydroelastic/>
          <drake:hydroelastic_modulus value="1e7"/>
          <drake:hunt_crossley_dissipation value="5.0"/>
          <drake:mesh_resolution_hint value="0.005"/>
          <drake:mu_dynamic value="1.0"/>
          <drake:mu_static value="1.0"/>
        </drake:proximity_properties>
    </collision>
    <collision name="r_gripper_r_finger"><origin xyz="0.01 0.005 0" rpy="0 0 0"/><geometry><box size="0.06 0.01 0.04"/></geometry>
        <drake:proximity_properties>
          <drake:mu_dynamic value="1.0"/>
          <drake:mu_static value="1.0"/>
        </drake:proximity_properties>
    </collision>
  </link>
  <joint name="r_gripper_r_finger_tip" type="revolute">
    <parent link="r_gripper_r_finger_link"/><child link="r_gripper_r_finger_tip_link"/><origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.7" upper="0.0" effort="50" velocity="2.0"/>
    <dynamics damping="0.05"/>
    <mimic joint="r_gripper_l_finger" multiplier="-1" offset="0"/>
  </joint>
  <frame name="tool_frame" link="r_wrist_roll_link" xyz="0.18 0 0" rpy="0 0 0"/>
  <frame name="elbow" link="r_elbow_flex_link" xyz="0 0 0" rpy="0 0 0"/>
  <frame name="shoulder" link="r_shoulder_pan_link" xyz="0 0 0" rpy="0 0 0"/>
  <frame name="base" link="base_link" xyz="0 0 0" rpy="0 0 0"/>
  <drake:collision_filter_group name="trunk_neighbours">
    <drake:member link="base_link"/>
    <drake:member link="torso_lift_link"/>
    <drake:member link="l_arm_tucked"/>
    <drake:member link="r_shoulder_pan_link"/>
    <drake:member link="r_shoulder_lift_link"/>
    <drake:ignored_collision_filter_group name="trunk_neighbours"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="shoulder_neighbours">
    <drake:member link="r_shoulder_pan_link"/>
    <drake:member link="r_shoulder_lift_link"/>
    <drake:member link="r_upper_arm_roll_link"/>
    <drake:ignored_collision_filter_group name="shoulder_neighbours"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="elbow_neighbours">
    <drake:member link="r_upper_arm_roll_link"/>
    <drake:member link="r_elbow_flex_link"/>
    <drake:member link="r_forearm_roll_link"/>
    <drake:ignored_collision_filter_group name="elbow_neighbours"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="hand_neighbours">
    <drake:member link="r_forearm_roll_link"/>
    <drake:member link="r_wrist_flex_link"/>
    <drake:member link="r_wrist_roll_link"/>
    <drake:member link="r_gripper_l_finger_link"/>
    <drake:member link="r_gripper_r_finger_link"/>
    <drake:member link="r_gripper_l_finger_tip_link"/>
    <drake:member link="r_gripper_r_finger_tip_link"/>
    <drake:ignored_collision_filter_group name="hand_neighbours"/>
  </drake:collision_filter_group>
  <!-- One actuator per joint but the mimic followers (which the coupler
       constraints move). -->
  <transmission name="torso_lift_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="torso_lift"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="torso_lift"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="r_shoulder_pan_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="r_shoulder_pan"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="r_shoulder_pan"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="r_shoulder_lift_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="r_shoulder_lift"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="r_shoulder_lift"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="r_upper_arm_roll_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="r_upper_arm_roll"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="r_upper_arm_roll"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="r_elbow_flex_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="r_elbow_flex"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="r_elbow_flex"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="r_forearm_roll_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="r_forearm_roll"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="r_forearm_roll"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="r_wrist_flex_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="r_wrist_flex"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="r_wrist_flex"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="r_wrist_roll_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="r_wrist_roll"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="r_wrist_roll"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="r_gripper_l_finger_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="r_gripper_l_finger"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="r_gripper_l_finger"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
