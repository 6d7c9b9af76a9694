<?xml version="1.0"?>
<!-- A 6R arm with offsets everywhere (no closed-form IK) and masses, for the time-optimal tests
     (crates/motion/tests/time_optimal_cartesian.rs, crates/pdl/tests/time_optimal_sim.rs,
     tests/python/test_motion.py). The base joint's effort limit is the token EFFORT1 [N·m]:
     each test puts its own value there. -->
<robot name="arm6m">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.05"/><mass value="4"/><inertia ixx="0.02" iyy="0.02" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0 0 0.2"/><mass value="5"/><inertia ixx="0.08" iyy="0.08" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0.15 0 0.02"/><mass value="3"/><inertia ixx="0.01" iyy="0.03" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0.03 0 0"/><mass value="1.2"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l5"><inertial><origin xyz="0.02 0 0"/><mass value="0.8"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l6"><inertial><origin xyz="0.03 0 0"/><mass value="0.4"/><inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="EFFORT1" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0.08 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="120" velocity="2"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 -0.02 0.4"/><axis xyz="0 1 0"/><limit lower="-2.8" upper="2.8" effort="60" velocity="2.5"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.3 0.03 0.04"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="20" velocity="3"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0.06 0 0.02"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="20" velocity="3"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0.05 0.01 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="4"/></joint>
  <joint name="flange" type="fixed"><parent link="l6"/><child link="tool"/><origin xyz="0.08 0 0"/></joint>
</robot>
