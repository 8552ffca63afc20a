<?xml version="1.0"?>
<!-- mobile_ur: a mobile manipulator with a UR5-style arm, for the
incapability project. Authored for this project from the UR5's published
DH dimensions (d1 0.089159, a2 0.425, a3 0.39225, d4 0.10915,
d5 0.09465, d6 0.0823 m) and link masses; no third-party model file was
used. Written by a generator script kept outside the repository; edit the
numbers with care (the collision geometry and the tool frame depend on
them).

Structure
  world -(planar: x, y, yaw)-> base_link      box 0.5 x 0.5 x 0.35 m, 60.0 kg, with a column
  base_link -(shoulder_pan, z)-> shoulder_link  column top, 0.76 m above the floor
  shoulder_link -(shoulder_lift, y)-> upper_arm_link  shoulder lift axis 0.849159 m above the floor
  upper_arm_link -(elbow, y)-> forearm_link
  forearm_link -(wrist_1, y)-> wrist_1_link
  wrist_1_link -(wrist_2, z)-> wrist_2_link
  wrist_2_link -(wrist_3, x; continuous)-> wrist_3_link
  wrist_3_link -(fixed)-> gripper_palm          at the tool flange
  gripper_palm -(finger_left, +y)-> finger_left_link
  gripper_palm -(finger_right, -y; mimics finger_left)-> finger_right_link

At q = 0 every link frame is parallel to base_link's: the arm is stretched
horizontally along +x, the wrist_2 link hangs down from the forearm line,
and the gripper points along +x with its fingers closing along y.
Joint signs: shoulder_lift < 0 raises the upper arm; elbow > 0 bends the
forearm down.

The base. URDF "planar" is a PlanarJoint in Drake (positions x, y, qz;
velocities vx, vy, wz; the plane normal is the joint axis, +z). A Drake
JointActuator drives a single-dof joint only, so the base has no
transmission: a controller moves it through the plant's applied
generalized force input port (or by commanding its positions directly).
The root link "world" is Drake's world body.

Actuators: one SimpleTransmission per arm joint and one for finger_left;
their actuator names (..._motor) differ from the joint names on purpose.
Effort limits are the joints' <limit effort>, derated from the UR5's
(150, 150, 150, 28, 28, 28 N m) to 56, 70, 40, 12, 12, 12 N m, so that the arm
lifts well under 15 kg at the tool (the heavy cup of the lift task) and
easily 0.25 kg.

The gripper: finger_right follows finger_left through <mimic>. Drake makes
it a coupler constraint, which only a discrete SAP plant (or a continuous
plant with the CENIC integrator) can simulate; kinematic planning on a
continuous plant must set both fingers itself. finger_* = 0: the fingers
touch at the gripper's midplane; 0.045: open; the lower limit -0.01 lets a
squeeze command press on a held object.

Frames (Drake's <frame> extension; the robot YAML may instead give them as
body + offset):
  tool_frame  between the fingertips, 0.02 m inside them:
              gripper_palm + (0.12, 0, 0); +x out of the gripper
              (approach), fingers close along +-y. In the world it has
              rpy = 0 when the gripper points along +x with the fingers
              closing along world y.
  base        base_link origin: centre of the base footprint, on the floor
  shoulder    the shoulder_pan joint (shoulder_link origin)
  elbow       the elbow joint (forearm_link origin)

Collision geometry: primitives, except the forearm, which is a convex mesh
(meshes/forearm.obj; Drake uses its convex hull, drake:declare_convex).
-->
<robot name="mobile_ur" xmlns:drake="http://drake.mit.edu">
  <material name="ur_grey"><color rgba="0.78 0.80 0.82 1"/></material>
  <material name="ur_teal"><color rgba="0.10 0.55 0.58 1"/></material>
  <material name="dark"><color rgba="0.15 0.16 0.17 1"/></material>
  <material name="base_white"><color rgba="0.92 0.92 0.90 1"/></material>

  <link name="world"/>

  <!-- ================= mobile base ================= -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.205" rpy="0 0 0"/>
      <mass value="60"/>
      <inertia ixx="1.8625" ixy="0" ixz="0" iyy="1.8625" iyz="0" izz="2.5"/>
    </inertial>
    <visual name="base_body">
      <origin xyz="0 0 0.205" rpy="0 0 0"/>
      <geometry><box size="0.5 0.5 0.35"/></geometry>
      <material name="base_white"/>
    </visual>
    <collision name="base_body">
      <origin xyz="0 0 0.205" rpy="0 0 0"/>
      <geometry><box size="0.5 0.5 0.35"/></geometry>
    </collision>
    <visual name="base_bumper">
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.52 0.52 0.06"/></geometry>
      <material name="dark"/>
    </visual>
    <visual name="wheel_0">
      <origin xyz="0.17 0.23 0.05" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
    <visual name="wheel_1">
      <origin xyz="0.17 -0.23 0.05" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
    <visual name="wheel_2">
      <origin xyz="-0.17 0.23 0.05" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
    <visual name="wheel_3">
      <origin xyz="-0.17 -0.23 0.05" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
    <visual name="column">
      <origin xyz="0.1 0 0.57" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.38"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="column">
      <origin xyz="0.1 0 0.57" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.38"/></geometry>
    </collision>
    <visual name="arm_mount">
      <origin xyz="0.1 0 0.74" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.04"/></geometry>
      <material name="ur_teal"/>
    </visual>
  </link>

  <!-- The base moves in the floor plane: x, y and yaw about +z. -->
  <joint name="base_planar" type="planar">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- ================= UR5-style arm ================= -->
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.0102675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/>
    </inertial>
    <visual name="pan_housing">
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
      <material name="ur_teal"/>
    </visual>
    <collision name="pan_housing">
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0.1 0 0.76" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141593" upper="3.141593" effort="56" velocity="3.15"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0.2125 0 0" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.0104913" ixy="0" ixz="0" iyy="0.131578" iyz="0" izz="0.131578"/>
    </inertial>
    <visual name="shoulder_housing">
      <origin xyz="0 0.02 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.06" length="0.14"/></geometry>
      <material name="ur_teal"/>
    </visual>
    <collision name="shoulder_housing">
      <origin xyz="0 0.02 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.06" length="0.14"/></geometry>
    </collision>
    <visual name="upper_tube">
      <origin xyz="0.2125 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.045" length="0.305"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="upper_tube">
      <origin xyz="0.2125 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.045" length="0.305"/></geometry>
    </collision>
    <visual name="elbow_housing">
      <origin xyz="0.425 0.05985 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1597"/></geometry>
      <material name="ur_teal"/>
    </visual>
    <collision name="elbow_housing">
      <origin xyz="0.425 0.05985 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1597"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 -0.13585 0.089159" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141593" upper="3.141593" effort="70" velocity="3.15"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="forearm_link">
    <inertial>
      <origin xyz="0.196125 0 0" rpy="0 0 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.00182" ixy="0" ixz="0" iyy="0.0300793" iyz="0" izz="0.0300793"/>
    </inertial>
    <visual name="forearm_tube">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://incapability/mobile_ur/meshes/forearm.obj"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="forearm_tube">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://incapability/mobile_ur/meshes/forearm.obj">
          <drake:declare_convex/>
        </mesh>
      </geometry>
    </collision>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0.425 0.1197 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141593" upper="3.141593" effort="40" velocity="3.15"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.0465 0" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0019504" ixy="0" ixz="0" iyy="0.0009752" iyz="0" izz="0.0019504"/>
    </inertial>
    <visual name="wrist_1_housing">
      <origin xyz="0 -0.0365 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.042" length="0.153"/></geometry>
      <material name="ur_teal"/>
    </visual>
    <collision name="wrist_1_housing">
      <origin xyz="0 -0.0365 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.042" length="0.153"/></geometry>
    </collision>
  </link>
  <joint name="wrist_1" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185" upper="6.283185" effort="12" velocity="3.15"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0 -0.047325" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0019504" ixy="0" ixz="0" iyy="0.0019504" iyz="0" izz="0.0009752"/>
    </inertial>
    <visual name="wrist_2_housing">
      <origin xyz="0 0 -0.037325" rpy="0 0 0"/>
      <geometry><cylinder radius="0.042" length="0.15465"/></geometry>
      <material name="ur_teal"/>
    </visual>
    <collision name="wrist_2_housing">
      <origin xyz="0 0 -0.037325" rpy="0 0 0"/>
      <geometry><cylinder radius="0.042" length="0.15465"/></geometry>
    </collision>
  </link>
  <joint name="wrist_2" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="12" velocity="3.15"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0.04115 0 0" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="0.00015032" ixy="0" ixz="0" iyy="0.000181218" iyz="0" izz="0.000181218"/>
    </inertial>
    <visual name="wrist_3_housing">
      <origin xyz="0.02115 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.042" length="0.1223"/></geometry>
      <material name="ur_teal"/>
    </visual>
    <collision name="wrist_3_housing">
      <origin xyz="0.02115 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.042" length="0.1223"/></geometry>
    </collision>
    <visual name="flange">
      <origin xyz="0.0773 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.032" length="0.01"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- continuous: no position limit -->
  <joint name="wrist_3" type="continuous">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 -0.09465" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="12" velocity="3.15"/>
    <dynamics damping="0.5"/>
  </joint>

  <!-- ================= parallel gripper ================= -->
  <link name="gripper_palm">
    <inertial>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00116" ixy="0" ixz="0" iyy="0.000305" iyz="0" izz="0.001105"/>
    </inertial>
    <visual name="palm">
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.14 0.06"/></geometry>
      <material name="dark"/>
    </visual>
    <collision name="palm">
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.14 0.06"/></geometry>
    </collision>
  </link>
  <joint name="gripper_mount" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="gripper_palm"/>
    <origin xyz="0.0823 0 0" rpy="0 0 0"/>
  </joint>

  <link name="finger_left_link">
    <inertial>
      <origin xyz="0.045 0.01 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.66667e-05" ixy="0" ixz="0" iyy="8.08333e-05" iyz="0" izz="7.08333e-05"/>
    </inertial>
    <visual name="finger">
      <origin xyz="0.045 0.01 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.04"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <!-- The inner half is a compliant hydroelastic pad (a contact patch
         holds a bar or a cup by friction); the outer half point contact. -->
    <collision name="finger_pad">
      <origin xyz="0.045 0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.01 0.04"/></geometry>
      <drake:proximity_properties>
        <drake:compliant_hydroelastic/>
        <drake:hydroelastic_modulus value="1e7"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mesh_resolution_hint value="0.005"/>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
    <collision name="finger">
      <origin xyz="0.045 0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.01 0.04"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <!-- Fingers: 0 touching at the midplane, 0.045 open. finger_right moves
       along -y and mimics finger_left, so both close symmetrically. -->
  <joint name="finger_left" type="prismatic">
    <parent link="gripper_palm"/>
    <child link="finger_left_link"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.01" upper="0.045" effort="600" velocity="0.2"/>
    <dynamics damping="1"/>
  </joint>

  <link name="finger_right_link">
    <inertial>
      <origin xyz="0.045 -0.01 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.66667e-05" ixy="0" ixz="0" iyy="8.08333e-05" iyz="0" izz="7.08333e-05"/>
    </inertial>
    <visual name="finger">
      <origin xyz="0.045 -0.01 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.04"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <!-- The inner half is a compliant hydroelastic pad (a contact patch
         holds a bar or a cup by friction); the outer half point contact. -->
    <collision name="finger_pad">
      <origin xyz="0.045 -0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.01 0.04"/></geometry>
      <drake:proximity_properties>
        <drake:compliant_hydroelastic/>
        <drake:hydroelastic_modulus value="1e7"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:mesh_resolution_hint value="0.005"/>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
    <collision name="finger">
      <origin xyz="0.045 -0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.01 0.04"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <joint name="finger_right" type="prismatic">
    <parent link="gripper_palm"/>
    <child link="finger_right_link"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.01" upper="0.045" effort="600" velocity="0.2"/>
    <dynamics damping="1"/>
    <mimic joint="finger_left" multiplier="1" offset="0"/>
  </joint>

  <!-- ================= frames (Drake extension) ================= -->
  <frame name="tool_frame" link="gripper_palm" xyz="0.12 0 0" rpy="0 0 0"/>
  <frame name="base" link="base_link" xyz="0 0 0" rpy="0 0 0"/>
  <frame name="shoulder" link="shoulder_link" xyz="0 0 0" rpy="0 0 0"/>
  <frame name="elbow" link="forearm_link" xyz="0 0 0" rpy="0 0 0"/>

  <!-- ================= actuators ================= -->
  <!-- No transmission for base_planar: a JointActuator is single-dof. -->
  <transmission name="shoulder_pan_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder_pan">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="shoulder_pan_motor">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="shoulder_lift_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder_lift">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="shoulder_lift_motor">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="elbow_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="elbow">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="elbow_motor">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="wrist_1_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist_1">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="wrist_1_motor">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="wrist_2_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist_2">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="wrist_2_motor">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="wrist_3_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist_3">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="wrist_3_motor">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="finger_left_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="finger_left">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="finger_left_motor">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <!-- ================= collision filters ================= -->
  <!-- Drake already filters bodies joined by a joint (and bodies welded
       together). These groups filter the further pairs that overlap or
       touch by construction. -->
  <drake:collision_filter_group name="shoulder_group">
    <drake:member link="base_link"/>
    <drake:member link="shoulder_link"/>
    <drake:member link="upper_arm_link"/>
    <drake:ignored_collision_filter_group name="shoulder_group"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="elbow_group">
    <drake:member link="upper_arm_link"/>
    <drake:member link="forearm_link"/>
    <drake:member link="wrist_1_link"/>
    <drake:ignored_collision_filter_group name="elbow_group"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="wrist_group">
    <drake:member link="forearm_link"/>
    <drake:member link="wrist_1_link"/>
    <drake:member link="wrist_2_link"/>
    <drake:member link="wrist_3_link"/>
    <drake:ignored_collision_filter_group name="wrist_group"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="hand_group">
    <drake:member link="wrist_2_link"/>
    <drake:member link="wrist_3_link"/>
    <drake:member link="gripper_palm"/>
    <drake:member link="finger_left_link"/>
    <drake:member link="finger_right_link"/>
    <drake:ignored_collision_filter_group name="hand_group"/>
  </drake:collision_filter_group>
</robot>
