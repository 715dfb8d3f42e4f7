<?xml version="1.0"?>
<!-- maniptrans allegro left hand: kinematics from dex-urdf allegro_hand (BSD), commit 93505db3; primitive geometry, masses and inertias by maniptrans tools/build_hand_models.py -->
<robot name="allegro_left">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true" />
  </mujoco>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.0091 6.18949819e-08 -0.04665" rpy="0 0 0" />
      <mass value="0.4154" />
      <inertia ixx="0.000769464337" ixy="9.9173888e-27" ixz="1.62922328e-20" iyy="0.00038132093" iyz="-1.6196325e-10" izz="0.000503391983" />
    </inertial>
    <visual>
      <origin xyz="-0.0091 6.18949819e-08 -0.04665" rpy="1.570795 0 -3.14159265" />
      <geometry>
        <box size="0.0408 0.0967 0.113478" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0.0091 6.18949819e-08 -0.04665" rpy="1.570795 0 -3.14159265" />
      <geometry>
        <box size="0.0408 0.0967 0.113478" />
      </geometry>
    </collision>
  </link>
  <link name="palm" />
  <link name="wrist" />
  <link name="link_0.0">
    <inertial>
      <origin xyz="-1.34711148e-18 -6.7355574e-19 0.011" rpy="0 0 0" />
      <mass value="0.0119" />
      <inertia ixx="1.19754658e-06" ixy="-2.06121068e-23" ixz="1.2124983e-23" iyy="8.60925333e-07" iyz="-1.45496153e-23" izz="1.09853858e-06" />
    </inertial>
    <visual>
      <origin xyz="-1.34711148e-18 -6.7355574e-19 0.011" rpy="-1.57079633 2.22044605e-16 -3.14159265" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-1.34711148e-18 -6.7355574e-19 0.011" rpy="-1.57079633 2.22044605e-16 -3.14159265" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </collision>
  </link>
  <link name="link_1.0">
    <inertial>
      <origin xyz="-7.0151108e-08 -4.99999433e-05 0.0270000274" rpy="0 0 0" />
      <mass value="0.065" />
      <inertia ixx="2.47507738e-05" ixy="7.91078677e-12" ixz="2.87606694e-08" iyy="2.47508179e-05" iyz="-5.00825519e-09" izz="6.54267184e-06" />
    </inertial>
    <visual>
      <origin xyz="-7.0151108e-08 -4.99999433e-05 0.0270000274" rpy="-0.00157974065 0.000273947578 1.57009482" />
      <geometry>
        <capsule radius="0.0146593" length="0.0423025" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-7.0151108e-08 -4.99999433e-05 0.0270000274" rpy="-0.00157974065 0.000273947578 1.57009482" />
      <geometry>
        <capsule radius="0.0146593" length="0.0423025" />
      </geometry>
    </collision>
  </link>
  <link name="link_2.0">
    <inertial>
      <origin xyz="-3.061617e-21 -5e-05 0.02045" rpy="0 0 0" />
      <mass value="0.0355" />
      <inertia ixx="1.06241146e-05" ixy="-6.24662737e-23" ixz="0" iyy="9.60396292e-06" iyz="0" izz="3.29309833e-06" />
    </inertial>
    <visual>
      <origin xyz="-3.061617e-21 -5e-05 0.02045" rpy="3.14159265 0 0" />
      <geometry>
        <box size="0.0196 0.027 0.0535" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-3.061617e-21 -5e-05 0.02045" rpy="3.14159265 0 0" />
      <geometry>
        <box size="0.0196 0.027 0.0535" />
      </geometry>
    </collision>
  </link>
  <link name="link_3.0">
    <inertial>
      <origin xyz="0 0 0.0047" rpy="0 0 0" />
      <mass value="0.02" />
      <inertia ixx="2.01268333e-06" ixy="-1.03926589e-22" ixz="0" iyy="1.44693333e-06" iyz="0" izz="1.84628333e-06" />
    </inertial>
    <visual>
      <origin xyz="0 -0 0.0047" rpy="1.57079633 0 -3.33066907e-16" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0 -0 0.0047" rpy="1.57079633 0 -3.33066907e-16" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </collision>
  </link>
  <link name="link_3.0_tip">
    <inertial>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="0 0 0" />
      <mass value="0.0168" />
      <inertia ixx="1.54687347e-06" ixy="3.26676251e-10" ixz="0" iyy="1.54526362e-06" iyz="0" izz="1.61093709e-06" />
    </inertial>
    <visual>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="1.37802712 1.57079633 0" />
      <geometry>
        <box size="0.023 0.0239731972 0.0239990659" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="1.37802712 1.57079633 0" />
      <geometry>
        <box size="0.023 0.0239731972 0.0239990659" />
      </geometry>
    </collision>
  </link>
  <link name="link_4.0">
    <inertial>
      <origin xyz="-1.34711148e-18 -6.7355574e-19 0.011" rpy="0 0 0" />
      <mass value="0.005" />
      <inertia ixx="5.03170833e-07" ixy="-8.66054908e-24" ixz="5.09453068e-24" iyy="3.61733333e-07" iyz="-6.11328374e-24" izz="4.61570833e-07" />
    </inertial>
    <visual>
      <origin xyz="-1.34711148e-18 -6.7355574e-19 0.011" rpy="-1.57079633 2.22044605e-16 -3.14159265" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-1.34711148e-18 -6.7355574e-19 0.011" rpy="-1.57079633 2.22044605e-16 -3.14159265" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </collision>
  </link>
  <link name="link_5.0">
    <inertial>
      <origin xyz="-7.0151108e-08 -4.99999433e-05 0.0270000274" rpy="0 0 0" />
      <mass value="0.065" />
      <inertia ixx="2.47507738e-05" ixy="7.91078677e-12" ixz="2.87606694e-08" iyy="2.47508179e-05" iyz="-5.00825519e-09" izz="6.54267184e-06" />
    </inertial>
    <visual>
      <origin xyz="-7.0151108e-08 -4.99999433e-05 0.0270000274" rpy="-0.00157974065 0.000273947578 1.57009482" />
      <geometry>
        <capsule radius="0.0146593" length="0.0423025" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-7.0151108e-08 -4.99999433e-05 0.0270000274" rpy="-0.00157974065 0.000273947578 1.57009482" />
      <geometry>
        <capsule radius="0.0146593" length="0.0423025" />
      </geometry>
    </collision>
  </link>
  <link name="link_6.0">
    <inertial>
      <origin xyz="-3.061617e-21 -5e-05 0.02045" rpy="0 0 0" />
      <mass value="0.0355" />
      <inertia ixx="1.06241146e-05" ixy="-6.24662737e-23" ixz="0" iyy="9.60396292e-06" iyz="0" izz="3.29309833e-06" />
    </inertial>
    <visual>
      <origin xyz="-3.061617e-21 -5e-05 0.02045" rpy="3.14159265 0 0" />
      <geometry>
        <box size="0.0196 0.027 0.0535" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-3.061617e-21 -5e-05 0.02045" rpy="3.14159265 0 0" />
      <geometry>
        <box size="0.0196 0.027 0.0535" />
      </geometry>
    </collision>
  </link>
  <link name="link_7.0">
    <inertial>
      <origin xyz="0 0 0.0047" rpy="0 0 0" />
      <mass value="0.0388" />
      <inertia ixx="3.90460567e-06" ixy="-2.01617583e-22" ixz="0" iyy="2.80705067e-06" iyz="0" izz="3.58178967e-06" />
    </inertial>
    <visual>
      <origin xyz="0 -0 0.0047" rpy="1.57079633 0 -3.33066907e-16" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0 -0 0.0047" rpy="1.57079633 0 -3.33066907e-16" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </collision>
  </link>
  <link name="link_7.0_tip">
    <inertial>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="0 0 0" />
      <mass value="0.0096" />
      <inertia ixx="8.83927695e-07" ixy="1.86672143e-10" ixz="0" iyy="8.83007785e-07" iyz="0" izz="9.2053548e-07" />
    </inertial>
    <visual>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="1.37802712 1.57079633 0" />
      <geometry>
        <box size="0.023 0.0239731972 0.0239990659" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="1.37802712 1.57079633 0" />
      <geometry>
        <box size="0.023 0.0239731972 0.0239990659" />
      </geometry>
    </collision>
  </link>
  <link name="link_8.0">
    <inertial>
      <origin xyz="-1.34711148e-18 -6.7355574e-19 0.011" rpy="0 0 0" />
      <mass value="0.005" />
      <inertia ixx="5.03170833e-07" ixy="-8.66054908e-24" ixz="5.09453068e-24" iyy="3.61733333e-07" iyz="-6.11328374e-24" izz="4.61570833e-07" />
    </inertial>
    <visual>
      <origin xyz="-1.34711148e-18 -6.7355574e-19 0.011" rpy="-1.57079633 2.22044605e-16 -3.14159265" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-1.34711148e-18 -6.7355574e-19 0.011" rpy="-1.57079633 2.22044605e-16 -3.14159265" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </collision>
  </link>
  <link name="link_9.0">
    <inertial>
      <origin xyz="-7.0151108e-08 -4.99999433e-05 0.0270000274" rpy="0 0 0" />
      <mass value="0.065" />
      <inertia ixx="2.47507738e-05" ixy="7.91078677e-12" ixz="2.87606694e-08" iyy="2.47508179e-05" iyz="-5.00825519e-09" izz="6.54267184e-06" />
    </inertial>
    <visual>
      <origin xyz="-7.0151108e-08 -4.99999433e-05 0.0270000274" rpy="-0.00157974065 0.000273947578 1.57009482" />
      <geometry>
        <capsule radius="0.0146593" length="0.0423025" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-7.0151108e-08 -4.99999433e-05 0.0270000274" rpy="-0.00157974065 0.000273947578 1.57009482" />
      <geometry>
        <capsule radius="0.0146593" length="0.0423025" />
      </geometry>
    </collision>
  </link>
  <link name="link_10.0">
    <inertial>
      <origin xyz="-3.061617e-21 -5e-05 0.02045" rpy="0 0 0" />
      <mass value="0.0355" />
      <inertia ixx="1.06241146e-05" ixy="-6.24662737e-23" ixz="0" iyy="9.60396292e-06" iyz="0" izz="3.29309833e-06" />
    </inertial>
    <visual>
      <origin xyz="-3.061617e-21 -5e-05 0.02045" rpy="3.14159265 0 0" />
      <geometry>
        <box size="0.0196 0.027 0.0535" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-3.061617e-21 -5e-05 0.02045" rpy="3.14159265 0 0" />
      <geometry>
        <box size="0.0196 0.027 0.0535" />
      </geometry>
    </collision>
  </link>
  <link name="link_11.0">
    <inertial>
      <origin xyz="0 0 0.0047" rpy="0 0 0" />
      <mass value="0.0096" />
      <inertia ixx="9.66088e-07" ixy="-4.98847627e-23" ixz="0" iyy="6.94528e-07" iyz="0" izz="8.86216e-07" />
    </inertial>
    <visual>
      <origin xyz="0 -0 0.0047" rpy="1.57079633 0 -3.33066907e-16" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0 -0 0.0047" rpy="1.57079633 0 -3.33066907e-16" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </collision>
  </link>
  <link name="link_11.0_tip">
    <inertial>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="0 0 0" />
      <mass value="0.0168" />
      <inertia ixx="1.54687347e-06" ixy="3.26676251e-10" ixz="0" iyy="1.54526362e-06" iyz="0" izz="1.61093709e-06" />
    </inertial>
    <visual>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="1.37802712 1.57079633 0" />
      <geometry>
        <box size="0.023 0.0239731972 0.0239990659" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="1.37802712 1.57079633 0" />
      <geometry>
        <box size="0.023 0.0239731972 0.0239990659" />
      </geometry>
    </collision>
  </link>
  <link name="link_12.0">
    <inertial>
      <origin xyz="-0.01685 -0.00899995555 0.0167500239" rpy="0 0 0" />
      <mass value="0.0176" />
      <inertia ixx="5.28916667e-06" ixy="-5.5222094e-34" ixz="-1.07754731e-28" iyy="6.524232e-06" iyz="-5.03711104e-12" izz="4.62599867e-06" />
    </inertial>
    <visual>
      <origin xyz="-0.01685 -0.00899995555 0.0167500239" rpy="-3.14159265 -2.65357843e-06 -1.57079633" />
      <geometry>
        <box size="0.034 0.0447 0.0495" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0.01685 -0.00899995555 0.0167500239" rpy="-3.14159265 -2.65357843e-06 -1.57079633" />
      <geometry>
        <box size="0.034 0.0447 0.0495" />
      </geometry>
    </collision>
  </link>
  <link name="link_13.0">
    <inertial>
      <origin xyz="0 0 0.010833" rpy="0 0 0" />
      <mass value="0.0119" />
      <inertia ixx="1.19754658e-06" ixy="-6.18363205e-23" ixz="0" iyy="8.60925333e-07" iyz="0" izz="1.09853858e-06" />
    </inertial>
    <visual>
      <origin xyz="0 -0 0.010833" rpy="1.57079633 0 -3.33066907e-16" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0 -0 0.010833" rpy="1.57079633 0 -3.33066907e-16" />
      <geometry>
        <box size="0.0196 0.022 0.0269" />
      </geometry>
    </collision>
  </link>
  <link name="link_14.0">
    <inertial>
      <origin xyz="9.18485099e-21 5e-05 0.02445" rpy="0 0 0" />
      <mass value="0.038" />
      <inertia ixx="1.63122917e-05" ixy="-2.00595921e-22" ixz="0" iyy="1.52202983e-05" iyz="0" izz="3.52500667e-06" />
    </inertial>
    <visual>
      <origin xyz="9.18485099e-21 5e-05 0.02445" rpy="3.14159265 0 3.14159265" />
      <geometry>
        <box size="0.0196 0.027 0.0665" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="9.18485099e-21 5e-05 0.02445" rpy="3.14159265 0 3.14159265" />
      <geometry>
        <box size="0.0196 0.027 0.0665" />
      </geometry>
    </collision>
  </link>
  <link name="link_15.0">
    <inertial>
      <origin xyz="9.18485099e-21 5e-05 0.01125" rpy="0 0 0" />
      <mass value="0.0388" />
      <inertia ixx="7.55633233e-06" ixy="-2.04818993e-22" ixz="0" iyy="6.44134967e-06" iyz="0" izz="3.59921733e-06" />
    </inertial>
    <visual>
      <origin xyz="9.18485099e-21 5e-05 0.01125" rpy="3.14159265 0 3.14159265" />
      <geometry>
        <box size="0.0196 0.027 0.0401" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="9.18485099e-21 5e-05 0.01125" rpy="3.14159265 0 3.14159265" />
      <geometry>
        <box size="0.0196 0.027 0.0401" />
      </geometry>
    </collision>
  </link>
  <link name="link_15.0_tip">
    <inertial>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="0 0 0" />
      <mass value="0.0168" />
      <inertia ixx="1.54687347e-06" ixy="3.26676251e-10" ixz="0" iyy="1.54526362e-06" iyz="0" izz="1.61093709e-06" />
    </inertial>
    <visual>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="1.37802712 1.57079633 0" />
      <geometry>
        <box size="0.023 0.0239731972 0.0239990659" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="7.08476596e-06 1.38289678e-06 -0.0115" rpy="1.37802712 1.57079633 0" />
      <geometry>
        <box size="0.023 0.0239731972 0.0239990659" />
      </geometry>
    </collision>
  </link>
  <joint name="palm_joint" type="fixed">
    <parent link="base_link" />
    <child link="palm" />
    <origin xyz="0 0 -0.065" rpy="0 0 0" />
  </joint>
  <joint name="wrist_joint" type="fixed">
    <parent link="palm" />
    <child link="wrist" />
    <origin xyz="0 0 -0.03" rpy="0 0 0" />
  </joint>
  <joint name="joint_0.0" type="revolute">
    <parent link="base_link" />
    <child link="link_0.0" />
    <origin xyz="0 0.0435 -0.001542" rpy="-0.0872664625 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.47" upper="0.47" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_1.0" type="revolute">
    <parent link="link_0.0" />
    <child link="link_1.0" />
    <origin xyz="0 0 0.0164" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.196" upper="1.61" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_2.0" type="revolute">
    <parent link="link_1.0" />
    <child link="link_2.0" />
    <origin xyz="0 0 0.054" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.174" upper="1.709" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_3.0" type="revolute">
    <parent link="link_2.0" />
    <child link="link_3.0" />
    <origin xyz="0 0 0.0384" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.227" upper="1.618" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_3.0_tip" type="fixed">
    <parent link="link_3.0" />
    <child link="link_3.0_tip" />
    <origin xyz="0 0 0.0387" rpy="0 0 0" />
  </joint>
  <joint name="joint_4.0" type="revolute">
    <parent link="base_link" />
    <child link="link_4.0" />
    <origin xyz="0 0 0.0007" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.47" upper="0.47" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_5.0" type="revolute">
    <parent link="link_4.0" />
    <child link="link_5.0" />
    <origin xyz="0 0 0.0164" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.196" upper="1.61" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_6.0" type="revolute">
    <parent link="link_5.0" />
    <child link="link_6.0" />
    <origin xyz="0 0 0.054" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.174" upper="1.709" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_7.0" type="revolute">
    <parent link="link_6.0" />
    <child link="link_7.0" />
    <origin xyz="0 0 0.0384" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.227" upper="1.618" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_7.0_tip" type="fixed">
    <parent link="link_7.0" />
    <child link="link_7.0_tip" />
    <origin xyz="0 0 0.0387" rpy="0 0 0" />
  </joint>
  <joint name="joint_8.0" type="revolute">
    <parent link="base_link" />
    <child link="link_8.0" />
    <origin xyz="0 -0.0435 -0.001542" rpy="0.0872664625 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.47" upper="0.47" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_9.0" type="revolute">
    <parent link="link_8.0" />
    <child link="link_9.0" />
    <origin xyz="0 0 0.0164" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.196" upper="1.61" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_10.0" type="revolute">
    <parent link="link_9.0" />
    <child link="link_10.0" />
    <origin xyz="0 0 0.054" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.174" upper="1.709" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_11.0" type="revolute">
    <parent link="link_10.0" />
    <child link="link_11.0" />
    <origin xyz="0 0 0.0384" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.227" upper="1.618" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_11.0_tip" type="fixed">
    <parent link="link_11.0" />
    <child link="link_11.0_tip" />
    <origin xyz="0 0 0.0387" rpy="0 0 0" />
  </joint>
  <joint name="joint_12.0" type="revolute">
    <parent link="base_link" />
    <child link="link_12.0" />
    <origin xyz="-0.0182 -0.019333 -0.045987" rpy="-3.14159265 -1.48352987 -1.57079633" />
    <axis xyz="1 0 0" />
    <limit lower="0.263" upper="1.396" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_13.0" type="revolute">
    <parent link="link_12.0" />
    <child link="link_13.0" />
    <origin xyz="-0.027 0.005 0.0399" rpy="0 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="-0.105" upper="1.163" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_14.0" type="revolute">
    <parent link="link_13.0" />
    <child link="link_14.0" />
    <origin xyz="0 0 0.0177" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.189" upper="1.644" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_15.0" type="revolute">
    <parent link="link_14.0" />
    <child link="link_15.0" />
    <origin xyz="0 0 0.0514" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.162" upper="1.719" effort="10" velocity="3.14" />
  </joint>
  <joint name="joint_15.0_tip" type="fixed">
    <parent link="link_15.0" />
    <child link="link_15.0_tip" />
    <origin xyz="0 0 0.0543" rpy="0 0 0" />
  </joint>
</robot>
