<?xml version="1.0"?>
<!-- maniptrans inspire left hand: kinematics from Unitree avp_teleoperate inspire_hand URDF (Apache-2.0), commit 728ffa0f; primitive geometry, masses and inertias by maniptrans tools/build_hand_models.py -->
<robot name="inspire_hand_left">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true" />
  </mujoco>
  <link name="L_hand_base_link">
    <inertial>
      <origin xyz="-0.000677133683 -0.0707750025 -0.00179246735" rpy="0 0 0" />
      <mass value="0.14143" />
      <inertia ixx="0.000307069928" ixy="-1.11590869e-20" ixz="-1.34473382e-05" iyy="0.000111380871" iyz="-9.29348705e-21" izz="0.000276602371" />
    </inertial>
    <visual>
      <origin xyz="-0.000677133683 -0.0707750025 -0.00179246735" rpy="-1.57079633 -0.361596116 3.14159265" />
      <geometry>
        <box size="0.0547823405 0.0803075207 0.141550004" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0.000677133683 -0.0707750025 -0.00179246735" rpy="-1.57079633 -0.361596116 3.14159265" />
      <geometry>
        <box size="0.0547823405 0.0803075207 0.141550004" />
      </geometry>
    </collision>
  </link>
  <link name="L_thumb_proximal_base">
    <inertial>
      <origin xyz="0.00382599285 -0.000867412137 -0.00548026606" rpy="0 0 0" />
      <mass value="0.0018869" />
      <inertia ixx="7.0477399e-08" ixy="-7.71624928e-09" ixz="0" iyy="1.14273376e-07" iyz="0" izz="9.55734538e-08" />
    </inertial>
    <visual>
      <origin xyz="0.00382599285 -0.000867412137 -0.00548026606" rpy="1.57079633 -2.22044605e-16 1.74018975" />
      <geometry>
        <box size="0.0124999997 0.0168394691 0.0212500006" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00382599285 -0.000867412137 -0.00548026606" rpy="1.57079633 -2.22044605e-16 1.74018975" />
      <geometry>
        <box size="0.0124999997 0.0168394691 0.0212500006" />
      </geometry>
    </collision>
  </link>
  <link name="L_thumb_proximal">
    <inertial>
      <origin xyz="0.0248790081 -0.0158895823 -0.00776021226" rpy="0 0 0" />
      <mass value="0.0066101" />
      <inertia ixx="1.3477249e-06" ixy="8.85249317e-07" ixz="2.23398954e-08" iyy="2.17152148e-06" iyz="-1.70347084e-08" izz="3.10413404e-06" />
    </inertial>
    <visual>
      <origin xyz="0.0248790081 -0.0158895823 -0.00776021226" rpy="2.65486597 1.55715186 2.08716314" />
      <geometry>
        <box size="0.0193947943 0.0323283707 0.0677552438" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0248790081 -0.0158895823 -0.00776021226" rpy="2.65486597 1.55715186 2.08716314" />
      <geometry>
        <box size="0.0193947943 0.0323283707 0.0677552438" />
      </geometry>
    </collision>
  </link>
  <link name="L_thumb_intermediate">
    <inertial>
      <origin xyz="0.00753429525 0.0014201983 -0.0071600305" rpy="0 0 0" />
      <mass value="0.0037844" />
      <inertia ixx="3.62905109e-07" ixy="1.44315001e-07" ixz="8.44835118e-10" iyy="3.59562791e-07" iyz="-8.54674898e-10" izz="5.05553623e-07" />
    </inertial>
    <visual>
      <origin xyz="0.00753429525 0.0014201983 -0.0071600305" rpy="1.56663136 0.0279058109 -2.36210041" />
      <geometry>
        <capsule radius="0.0112055" length="0.0193801" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00753429525 0.0014201983 -0.0071600305" rpy="1.56663136 0.0279058109 -2.36210041" />
      <geometry>
        <capsule radius="0.0112055" length="0.0193801" />
      </geometry>
    </collision>
  </link>
  <link name="L_thumb_distal">
    <inertial>
      <origin xyz="0.00855160924 -0.00444264403 -0.00626388388" rpy="0 0 0" />
      <mass value="0.003344" />
      <inertia ixx="1.54990441e-07" ixy="6.87304342e-08" ixz="-8.93055787e-10" iyy="1.72756175e-07" iyz="7.85063066e-10" izz="2.33165185e-07" />
    </inertial>
    <visual>
      <origin xyz="0.00855160924 -0.00444264403 -0.00626388388" rpy="-1.57975401 0.291947036 0.847084745" />
      <geometry>
        <capsule radius="0.00785614" length="0.0145669" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00855160924 -0.00444264403 -0.00626388388" rpy="-1.57975401 0.291947036 0.847084745" />
      <geometry>
        <capsule radius="0.00785614" length="0.0145669" />
      </geometry>
    </collision>
  </link>
  <link name="L_index_proximal">
    <inertial>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="0 0 0" />
      <mass value="0.0042405" />
      <inertia ixx="7.98478222e-07" ixy="-2.26311863e-08" ixz="6.14671339e-10" iyy="2.29767458e-07" iyz="6.29001694e-10" izz="8.83835989e-07" />
    </inertial>
    <visual>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="-1.42885568 1.56374959 -3.03936665" />
      <geometry>
        <box size="0.0142939067 0.0210557945 0.0453629216" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="-1.42885568 1.56374959 -3.03936665" />
      <geometry>
        <box size="0.0142939067 0.0210557945 0.0453629216" />
      </geometry>
    </collision>
  </link>
  <link name="L_thumb_tip" />
  <link name="L_index_intermediate">
    <inertial>
      <origin xyz="0.00201298929 -0.0186717617 -0.00500919815" rpy="0 0 0" />
      <mass value="0.0045682" />
      <inertia ixx="9.62851491e-07" ixy="-8.26483386e-08" ixz="-5.18599366e-11" iyy="1.20190721e-07" iyz="-5.33788726e-10" izz="9.70880808e-07" />
    </inertial>
    <visual>
      <origin xyz="0.00201298929 -0.0186717617 -0.00500919815" rpy="1.57142087 0.00295355601 -0.0968486201" />
      <geometry>
        <capsule radius="0.00714888" length="0.0391449" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00201298929 -0.0186717617 -0.00500919815" rpy="1.57142087 0.00295355601 -0.0968486201" />
      <geometry>
        <capsule radius="0.00714888" length="0.0391449" />
      </geometry>
    </collision>
  </link>
  <link name="L_index_tip" />
  <link name="L_middle_proximal">
    <inertial>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="0 0 0" />
      <mass value="0.0042405" />
      <inertia ixx="7.98478222e-07" ixy="-2.26311863e-08" ixz="6.14671339e-10" iyy="2.29767458e-07" iyz="6.29001694e-10" izz="8.83835989e-07" />
    </inertial>
    <visual>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="-1.42885568 1.56374959 -3.03936665" />
      <geometry>
        <box size="0.0142939067 0.0210557945 0.0453629216" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="-1.42885568 1.56374959 -3.03936665" />
      <geometry>
        <box size="0.0142939067 0.0210557945 0.0453629216" />
      </geometry>
    </collision>
  </link>
  <link name="L_middle_intermediate">
    <inertial>
      <origin xyz="0.00178215194 -0.0204272128 -0.00501109218" rpy="0 0 0" />
      <mass value="0.0050397" />
      <inertia ixx="1.20421729e-06" ixy="-1.02170475e-07" ixz="2.81875874e-10" iyy="1.31467761e-07" iyz="2.98619219e-09" izz="1.21385324e-06" />
    </inertial>
    <visual>
      <origin xyz="0.00178215194 -0.0204272128 -0.00501109218" rpy="1.56803833 -0.0906937223 -0.0938644279" />
      <geometry>
        <capsule radius="0.00708247" length="0.042636" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00178215194 -0.0204272128 -0.00501109218" rpy="1.56803833 -0.0906937223 -0.0938644279" />
      <geometry>
        <capsule radius="0.00708247" length="0.042636" />
      </geometry>
    </collision>
  </link>
  <link name="L_middle_tip" />
  <link name="L_ring_proximal">
    <inertial>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="0 0 0" />
      <mass value="0.0042405" />
      <inertia ixx="7.98478222e-07" ixy="-2.26311863e-08" ixz="6.14671339e-10" iyy="2.29767458e-07" iyz="6.29001694e-10" izz="8.83835989e-07" />
    </inertial>
    <visual>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="-1.42885568 1.56374959 -3.03936665" />
      <geometry>
        <box size="0.0142939067 0.0210557945 0.0453629216" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="-1.42885568 1.56374959 -3.03936665" />
      <geometry>
        <box size="0.0142939067 0.0210557945 0.0453629216" />
      </geometry>
    </collision>
  </link>
  <link name="L_ring_intermediate">
    <inertial>
      <origin xyz="0.00200423777 -0.0186711187 -0.0050062872" rpy="0 0 0" />
      <mass value="0.0045682" />
      <inertia ixx="9.62639298e-07" ixy="-8.30295307e-08" ixz="-4.3271036e-11" iyy="1.20963177e-07" iyz="-4.42869343e-10" izz="9.70751558e-07" />
    </inertial>
    <visual>
      <origin xyz="0.00200423777 -0.0186711187 -0.0050062872" rpy="1.57131502 0.00485941441 -0.0973944313" />
      <geometry>
        <capsule radius="0.00717133" length="0.0391" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00200423777 -0.0186711187 -0.0050062872" rpy="1.57131502 0.00485941441 -0.0973944313" />
      <geometry>
        <capsule radius="0.00717133" length="0.0391" />
      </geometry>
    </collision>
  </link>
  <link name="L_ring_tip" />
  <link name="L_pinky_proximal">
    <inertial>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="0 0 0" />
      <mass value="0.0042405" />
      <inertia ixx="7.98478222e-07" ixy="-2.26311863e-08" ixz="6.14671339e-10" iyy="2.29767458e-07" iyz="6.29001694e-10" izz="8.83835989e-07" />
    </inertial>
    <visual>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="-1.42885568 1.56374959 -3.03936665" />
      <geometry>
        <box size="0.0142939067 0.0210557945 0.0453629216" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.000134525282 -0.0130360216 -0.00599366492" rpy="-1.42885568 1.56374959 -3.03936665" />
      <geometry>
        <box size="0.0142939067 0.0210557945 0.0453629216" />
      </geometry>
    </collision>
  </link>
  <link name="L_pinky_intermediate">
    <inertial>
      <origin xyz="0.00273239792 -0.0148955912 -0.00496552691" rpy="0 0 0" />
      <mass value="0.0036036" />
      <inertia ixx="5.49530544e-07" ixy="-3.23846888e-08" ixz="7.09457277e-11" iyy="8.8917868e-08" iyz="1.01403621e-09" izz="5.51794075e-07" />
    </inertial>
    <visual>
      <origin xyz="0.00273239792 -0.0148955912 -0.00496552691" rpy="1.57298203 -0.0174463995 3.07170464" />
      <geometry>
        <capsule radius="0.00710176" length="0.0312754" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00273239792 -0.0148955912 -0.00496552691" rpy="1.57298203 -0.0174463995 3.07170464" />
      <geometry>
        <capsule radius="0.00710176" length="0.0312754" />
      </geometry>
    </collision>
  </link>
  <link name="L_pinky_tip" />
  <joint name="L_thumb_proximal_yaw_joint" type="revolute">
    <parent link="L_hand_base_link" />
    <child link="L_thumb_proximal_base" />
    <origin xyz="-0.01696 -0.0691 0.02045" rpy="-1.57079265 -1.57079265 -3.14159265" />
    <axis xyz="0 0 1" />
    <limit lower="-0.1" upper="1.3" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_thumb_proximal_pitch_joint" type="revolute">
    <parent link="L_thumb_proximal_base" />
    <child link="L_thumb_proximal" />
    <origin xyz="0.0099867 0.0098242 -0.0089" rpy="-1.5708 0 0.16939" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="0.5" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_thumb_intermediate_joint" type="revolute">
    <parent link="L_thumb_proximal" />
    <child link="L_thumb_intermediate" />
    <origin xyz="0.04407 -0.034553 -0.0008" rpy="0 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="0.8" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_thumb_distal_joint" type="revolute">
    <parent link="L_thumb_intermediate" />
    <child link="L_thumb_distal" />
    <origin xyz="0.020248 -0.010156 -0.0012" rpy="0 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="1.2" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_thumb_tip_joint" type="fixed">
    <parent link="L_thumb_distal" />
    <child link="L_thumb_tip" />
    <origin xyz="0.015 -0.013 -0.004" rpy="0 0 0" />
  </joint>
  <joint name="L_index_proximal_joint" type="revolute">
    <parent link="L_hand_base_link" />
    <child link="L_index_proximal" />
    <origin xyz="0.00028533 -0.13653 0.032268" rpy="-0.034907 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_index_intermediate_joint" type="revolute">
    <parent link="L_index_proximal" />
    <child link="L_index_intermediate" />
    <origin xyz="-0.0024229 -0.032041 -0.001" rpy="0 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_index_tip_joint" type="fixed">
    <parent link="L_index_intermediate" />
    <child link="L_index_tip" />
    <origin xyz="-0.005 -0.04 -0.004" rpy="0 0 0" />
  </joint>
  <joint name="L_middle_proximal_joint" type="revolute">
    <parent link="L_hand_base_link" />
    <child link="L_middle_proximal" />
    <origin xyz="0.00028533 -0.1371 0.01295" rpy="0 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_middle_intermediate_joint" type="revolute">
    <parent link="L_middle_proximal" />
    <child link="L_middle_intermediate" />
    <origin xyz="-0.0024229 -0.032041 -0.001" rpy="0 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_middle_tip_joint" type="fixed">
    <parent link="L_middle_intermediate" />
    <child link="L_middle_tip" />
    <origin xyz="-0.005 -0.045 -0.004" rpy="0 0 0" />
  </joint>
  <joint name="L_ring_proximal_joint" type="revolute">
    <parent link="L_hand_base_link" />
    <child link="L_ring_proximal" />
    <origin xyz="0.00028533 -0.13691 -0.0062872" rpy="0.05236 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_ring_intermediate_joint" type="revolute">
    <parent link="L_ring_proximal" />
    <child link="L_ring_intermediate" />
    <origin xyz="-0.0024229 -0.032041 -0.001" rpy="0 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_ring_tip_joint" type="fixed">
    <parent link="L_ring_intermediate" />
    <child link="L_ring_tip" />
    <origin xyz="-0.002 -0.04 -0.004" rpy="0 0 0" />
  </joint>
  <joint name="L_pinky_proximal_joint" type="revolute">
    <parent link="L_hand_base_link" />
    <child link="L_pinky_proximal" />
    <origin xyz="0.00028533 -0.13571 -0.025488" rpy="0.10472 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_pinky_intermediate_joint" type="revolute">
    <parent link="L_pinky_proximal" />
    <child link="L_pinky_intermediate" />
    <origin xyz="-0.0024229 -0.032041 -0.001" rpy="0 0 0" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="L_pinky_tip_joint" type="fixed">
    <parent link="L_pinky_intermediate" />
    <child link="L_pinky_tip" />
    <origin xyz="-0.002 -0.032 -0.004" rpy="0 0 0" />
  </joint>
</robot>
