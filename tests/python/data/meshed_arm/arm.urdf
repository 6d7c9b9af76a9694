<?xml version="1.0"?>
<!-- soave test fixture: a 3-joint arm whose upper arm is an STL mesh and whose forearm is a
     COLLADA mesh (in centimetres), with a primitive base and wrist. -->
<robot name="meshed_arm">
  <material name="grey"><color rgba="0.6 0.62 0.66 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.09" length="0.1"/></geometry><material name="grey"/></visual>
    <inertial><mass value="5"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="shoulder">
    <visual><geometry><sphere radius="0.07"/></geometry><material name="grey"/></visual>
    <inertial><mass value="2"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="upper_arm">
    <visual><geometry><mesh filename="package://meshed_arm/meshes/upper_arm.stl"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.85 1"/></material></visual>
    <inertial><origin xyz="0 0 0.15"/><mass value="3"/><inertia ixx="0.03" iyy="0.03" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="forearm">
    <visual><geometry><mesh filename="meshes/forearm.dae"/></geometry></visual>
    <inertial><origin xyz="0 0 0.12"/><mass value="2"/><inertia ixx="0.02" iyy="0.02" izz="0.003" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="tool">
    <visual><geometry><box size="0.05 0.05 0.05"/></geometry><material name="grey"/></visual>
    <inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="waist" type="revolute">
    <parent link="base"/><child link="shoulder"/><origin xyz="0 0 0.17"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1.5" effort="80"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder"/><child link="upper_arm"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="1.2" effort="80"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/><origin xyz="0 0 0.30"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" velocity="1.5" effort="40"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="forearm"/><child link="tool"/><origin xyz="0 0 0.25"/>
  </joint>
</robot>
