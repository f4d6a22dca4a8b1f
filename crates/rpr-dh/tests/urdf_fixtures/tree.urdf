<?xml version="1.0"?>
<!-- A small hand-made tree for the import tests (crates/rpr-dh/tests/urdf_trees.rs, where the
     expected numbers are derived by hand).

       base ==mount_joint==> mount --j1--> l1 --j2--> l2 --j3--> l3 ==flange_joint==> flange
                                      |                     \==camera_joint==> camera
                                      \--side_joint--> side ==side_fixed==> side_tip

     == fixed (every one with a zero axis, as Kinova, so101 and Talos files have), -- movable.
     j1's origin is not a DH row from the base (rpy with all three angles nonzero, an offset,
     and an axis that ends up along the base x axis), so the import keeps origin/axis joints.
     side_joint is off the main chain: locked at 0, its subtree folded into l1. -->
<robot name="tree">
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="mount"/>
  <link name="l1">
    <inertial>
      <origin xyz="0.05 0 0.1" rpy="0 0 1.5707963267948966"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <link name="side">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <link name="side_tip">
    <inertial>
      <origin xyz="0.2 0 0"/><mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="l2">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="l3">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <link name="camera">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="flange"/>

  <joint name="mount_joint" type="fixed">
    <parent link="base"/><child link="mount"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 0"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="mount"/><child link="l1"/>
    <origin xyz="0.1 0.2 0.3" rpy="1.5707963267948966 1.5707963267948966 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="40" velocity="2"/>
  </joint>
  <joint name="side_joint" type="revolute">
    <parent link="l1"/><child link="side"/>
    <origin xyz="0 0.2 0" rpy="0 0 1.5707963267948966"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/>
  </joint>
  <joint name="side_fixed" type="fixed">
    <parent link="side"/><child link="side_tip"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 0 0"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="3"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="2 0 0"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <parent link="l3"/><child link="flange"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 0 0"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="l3"/><child link="camera"/>
    <origin xyz="0 0 0.05"/>
    <axis xyz="0 0 0"/>
  </joint>
</robot>
