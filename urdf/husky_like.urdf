<?xml version="1.0"?>
<!-- A Husky-like skid-steer vehicle for trav_costmap's simulator, with the public dimensions of
     Clearpath's husky_description (launch_docs/method.md, section 1): chassis 0.987 x 0.571 x 0.248 m, 46 kg; wheels
     r = 0.1651 m, width 0.1143 m, 2.637 kg; wheelbase 0.512 m, track 0.571 m; base_link 0.132 m
     above the ground. The simulator reads geometry and masses from here (sim/vehicle_model.hpp). -->
<robot name="husky_like">
  <!-- Colours for rviz only. -->
  <material name="husky_yellow"><color rgba="0.95 0.75 0.05 1"/></material>
  <material name="tyre_black"><color rgba="0.1 0.1 0.1 1"/></material>
  <link name="base_link">
    <inertial>
      <mass value="46.034"/>
      <origin xyz="-0.00065 -0.085 0.062"/>
      <inertia ixx="0.6022" ixy="-0.0239" ixz="-0.1199" iyy="1.7386" iyz="-0.0018" izz="2.0296"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.124"/>
      <geometry><box size="0.987 0.571 0.248"/></geometry>
      <material name="husky_yellow"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.124"/>
      <geometry><box size="0.987 0.571 0.248"/></geometry>
    </collision>
  </link>

  <link name="front_left_wheel">
    <inertial><mass value="2.637"/><inertia ixx="0.02467" ixy="0" ixz="0" iyy="0.04411" iyz="0" izz="0.02467"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1651" length="0.1143"/></geometry><material name="tyre_black"/></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1651" length="0.1143"/></geometry></collision>
  </link>
  <link name="front_right_wheel">
    <inertial><mass value="2.637"/><inertia ixx="0.02467" ixy="0" ixz="0" iyy="0.04411" iyz="0" izz="0.02467"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1651" length="0.1143"/></geometry><material name="tyre_black"/></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1651" length="0.1143"/></geometry></collision>
  </link>
  <link name="rear_left_wheel">
    <inertial><mass value="2.637"/><inertia ixx="0.02467" ixy="0" ixz="0" iyy="0.04411" iyz="0" izz="0.02467"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1651" length="0.1143"/></geometry><material name="tyre_black"/></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1651" length="0.1143"/></geometry></collision>
  </link>
  <link name="rear_right_wheel">
    <inertial><mass value="2.637"/><inertia ixx="0.02467" ixy="0" ixz="0" iyy="0.04411" iyz="0" izz="0.02467"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1651" length="0.1143"/></geometry><material name="tyre_black"/></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1651" length="0.1143"/></geometry></collision>
  </link>

  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_left_wheel"/>
    <origin xyz="0.256 0.2855 0.03282"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_right_wheel"/>
    <origin xyz="0.256 -0.2855 0.03282"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_left_wheel"/>
    <origin xyz="-0.256 0.2855 0.03282"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_right_wheel"/>
    <origin xyz="-0.256 -0.2855 0.03282"/><axis xyz="0 1 0"/>
  </joint>

  <!-- D435-like camera on the front of the top plate, pitched 12 degrees down. -->
  <link name="camera_link">
    <visual><geometry><box size="0.025 0.09 0.025"/></geometry><material name="tyre_black"/></visual>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/><child link="camera_link"/>
    <origin xyz="0.38 0 0.42" rpy="0 0.21 0"/>
  </joint>
  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/><child link="imu_link"/>
    <origin xyz="0 0 0"/>
  </joint>
</robot>
