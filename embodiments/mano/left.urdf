<?xml version="1.0"?>
<!-- maniptrans mano left hand: kinematics from articulated MANO from the mean-shape template skeleton (betas = 0); left = mirror in x; primitive geometry, masses and inertias by maniptrans tools/build_hand_models.py -->
<robot name="mano_hand">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true" />
  </mujoco>
  <link name="wrist">
    <inertial>
      <origin xyz="0.0472612607 -0.00517104814 -0.0112615" rpy="0 0 0" />
      <mass value="0.30079992" />
      <inertia ixx="0.000200863576" ixy="4.79898146e-06" ixz="0" iyy="0.000507939633" iyz="0" izz="0.000355946302" />
    </inertial>
    <visual>
      <origin xyz="0.0472612607 -0.00517104814 -0.0112615" rpy="1.57079633 0 -1.58641923" />
      <geometry>
        <box size="0.0311739386 0.083895 0.115013803" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0472612607 -0.00517104814 -0.0112615" rpy="1.57079633 0 -1.58641923" />
      <geometry>
        <box size="0.0311739386 0.083895 0.115013803" />
      </geometry>
    </collision>
  </link>
  <link name="index_proximal_y">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.0001" />
      <inertia ixx="1.6e-10" ixy="0" ixz="0" iyy="1.6e-10" iyz="0" izz="1.6e-10" />
    </inertial>
  </link>
  <link name="index_proximal">
    <inertial>
      <origin xyz="0.0163395 0.0020045 0.0011085" rpy="0 0 0" />
      <mass value="0.00916051485" />
      <inertia ixx="3.62772982e-07" ixy="-1.03040134e-07" ixz="-5.69817853e-08" iyy="1.19005452e-06" iyz="-6.99042129e-09" izz="1.19882955e-06" />
    </inertial>
    <visual>
      <origin xyz="0.0163395 0.0020045 0.0011085" rpy="0.121791058 -1.50305839 3.14159265" />
      <geometry>
        <capsule radius="0.009" length="0.0239985" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0163395 0.0020045 0.0011085" rpy="0.121791058 -1.50305839 3.14159265" />
      <geometry>
        <capsule radius="0.009" length="0.0239985" />
      </geometry>
    </collision>
  </link>
  <link name="index_intermediate">
    <inertial>
      <origin xyz="0.011078 -0.000649 -5.7e-05" rpy="0 0 0" />
      <mass value="0.00499859024" />
      <inertia ixx="1.46923933e-07" ixy="1.17702401e-08" ixz="1.0337499e-09" iyy="3.47144578e-07" iyz="-6.05618057e-11" izz="3.47828814e-07" />
    </inertial>
    <visual>
      <origin xyz="0.011078 -0.000649 -5.7e-05" rpy="3.08307573 -1.56565104 -2.22044605e-15" />
      <geometry>
        <capsule radius="0.008" length="0.0141943" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.011078 -0.000649 -5.7e-05" rpy="3.08307573 -1.56565104 -2.22044605e-15" />
      <geometry>
        <capsule radius="0.008" length="0.0141943" />
      </geometry>
    </collision>
  </link>
  <link name="index_distal">
    <inertial>
      <origin xyz="0.012741 0.000592 -0.0002505" rpy="0 0 0" />
      <mass value="0.00454614557" />
      <inertia ixx="1.10373826e-07" ixy="-1.17315655e-08" ixz="4.96411684e-09" iyy="3.62315006e-07" iyz="2.30653573e-10" izz="3.62762505e-07" />
    </inertial>
    <visual>
      <origin xyz="0.012741 0.000592 -0.0002505" rpy="-3.09517084 -1.55113792 0" />
      <geometry>
        <capsule radius="0.0072" length="0.0183144" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.012741 0.000592 -0.0002505" rpy="-3.09517084 -1.55113792 0" />
      <geometry>
        <capsule radius="0.0072" length="0.0183144" />
      </geometry>
    </collision>
  </link>
  <link name="index_tip" />
  <link name="middle_proximal_y">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.0001" />
      <inertia ixx="1.6e-10" ixy="0" ixz="0" iyy="1.6e-10" iyz="0" izz="1.6e-10" />
    </inertial>
  </link>
  <link name="middle_proximal">
    <inertial>
      <origin xyz="0.015591 0.000931 -0.0027975" rpy="0 0 0" />
      <mass value="0.00883889255" />
      <inertia ixx="3.5951229e-07" ixy="-4.38683153e-08" ixz="1.31816984e-07" iyy="1.09153388e-06" iyz="7.87131114e-09" izz="1.07050145e-06" />
    </inertial>
    <visual>
      <origin xyz="0.015591 0.000931 -0.0027975" rpy="-3.0828849 -1.39325513 0" />
      <geometry>
        <capsule radius="0.009" length="0.0227347" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.015591 0.000931 -0.0027975" rpy="-3.0828849 -1.39325513 0" />
      <geometry>
        <capsule radius="0.009" length="0.0227347" />
      </geometry>
    </collision>
  </link>
  <link name="middle_intermediate">
    <inertial>
      <origin xyz="0.0114525 -0.000626 -0.001972" rpy="0 0 0" />
      <mass value="0.00521603723" />
      <inertia ixx="1.60582449e-07" ixy="1.23853155e-08" ixz="3.90157224e-08" iyy="3.86491445e-07" iyz="-2.13262102e-09" izz="3.80450336e-07" />
    </inertial>
    <visual>
      <origin xyz="0.0114525 -0.000626 -0.001972" rpy="3.08777685 -1.40027896 0" />
      <geometry>
        <capsule radius="0.008" length="0.0152758" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0114525 -0.000626 -0.001972" rpy="3.08777685 -1.40027896 0" />
      <geometry>
        <capsule radius="0.008" length="0.0152758" />
      </geometry>
    </collision>
  </link>
  <link name="middle_distal">
    <inertial>
      <origin xyz="0.012846 0.0019235 -0.0020685" rpy="0 0 0" />
      <mass value="0.00467502486" />
      <inertia ixx="1.25876888e-07" ixy="-3.96572926e-08" ixz="4.26467948e-08" iyy="3.84788066e-07" iyz="6.38573173e-09" izz="3.83859053e-07" />
    </inertial>
    <visual>
      <origin xyz="0.012846 0.0019235 -0.0020685" rpy="-2.99482457 -1.41114387 0" />
      <geometry>
        <capsule radius="0.0072" length="0.0191058" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.012846 0.0019235 -0.0020685" rpy="-2.99482457 -1.41114387 0" />
      <geometry>
        <capsule radius="0.0072" length="0.0191058" />
      </geometry>
    </collision>
  </link>
  <link name="middle_tip" />
  <link name="ring_proximal_y">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.0001" />
      <inertia ixx="1.6e-10" ixy="0" ixz="0" iyy="1.6e-10" iyz="0" izz="1.6e-10" />
    </inertial>
  </link>
  <link name="ring_proximal">
    <inertial>
      <origin xyz="0.014157 0.0010335 -0.002549" rpy="0 0 0" />
      <mass value="0.00810317139" />
      <inertia ixx="3.24125051e-07" ixy="-3.99957846e-08" ixz="9.8644659e-08" iyy="8.69072035e-07" iyz="7.20133185e-09" izz="8.54230642e-07" />
    </inertial>
    <visual>
      <origin xyz="0.014157 0.0010335 -0.002549" rpy="-3.06986846 -1.39265276 0" />
      <geometry>
        <capsule radius="0.009" length="0.0198435" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.014157 0.0010335 -0.002549" rpy="-3.06986846 -1.39265276 0" />
      <geometry>
        <capsule radius="0.009" length="0.0198435" />
      </geometry>
    </collision>
  </link>
  <link name="ring_intermediate">
    <inertial>
      <origin xyz="0.01176 -0.000844 -0.003817" rpy="0 0 0" />
      <mass value="0.00551957218" />
      <inertia ixx="1.9118996e-07" ixy="1.8373821e-08" ixz="8.3095823e-08" iyy="4.45885672e-07" iyz="-5.96367982e-09" izz="4.20233525e-07" />
    </inertial>
    <visual>
      <origin xyz="0.01176 -0.000844 -0.003817" rpy="3.07343538 -1.25694903 0" />
      <geometry>
        <capsule radius="0.008" length="0.0167854" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.01176 -0.000844 -0.003817" rpy="3.07343538 -1.25694903 0" />
      <geometry>
        <capsule radius="0.008" length="0.0167854" />
      </geometry>
    </collision>
  </link>
  <link name="ring_distal">
    <inertial>
      <origin xyz="0.012218 0.0019295 -0.0036705" rpy="0 0 0" />
      <mass value="0.00459347795" />
      <inertia ixx="1.38017254e-07" ixy="-3.70975425e-08" ixz="7.05708887e-08" iyy="3.67068154e-07" iyz="1.11447479e-08" izz="3.51725975e-07" />
    </inertial>
    <visual>
      <origin xyz="0.012218 0.0019295 -0.0036705" rpy="-2.99148517 -1.27895663 0" />
      <geometry>
        <capsule radius="0.0072" length="0.018605" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.012218 0.0019295 -0.0036705" rpy="-2.99148517 -1.27895663 0" />
      <geometry>
        <capsule radius="0.0072" length="0.018605" />
      </geometry>
    </collision>
  </link>
  <link name="ring_tip" />
  <link name="pinky_proximal_y">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.0001" />
      <inertia ixx="1.6e-10" ixy="0" ixz="0" iyy="1.6e-10" iyz="0" izz="1.6e-10" />
    </inertial>
  </link>
  <link name="pinky_proximal">
    <inertial>
      <origin xyz="0.008507 3.1e-05 -0.0062495" rpy="0 0 0" />
      <mass value="0.00613568732" />
      <inertia ixx="2.98097805e-07" ixy="-5.01927607e-10" ixz="1.01186986e-07" iyy="4.35834626e-07" iyz="3.68731231e-10" izz="3.61501428e-07" />
    </inertial>
    <visual>
      <origin xyz="0.008507 3.1e-05 -0.0062495" rpy="-3.13865589 -0.937204607 0" />
      <geometry>
        <capsule radius="0.009" length="0.0121117" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.008507 3.1e-05 -0.0062495" rpy="-3.13865589 -0.937204607 0" />
      <geometry>
        <capsule radius="0.009" length="0.0121117" />
      </geometry>
    </collision>
  </link>
  <link name="pinky_intermediate">
    <inertial>
      <origin xyz="0.0079335 -0.0003455 -0.005166" rpy="0 0 0" />
      <mass value="0.00434568863" />
      <inertia ixx="1.61612311e-07" ixy="3.70925323e-09" ixz="5.54616561e-08" iyy="2.46624033e-07" iyz="-2.41532768e-09" izz="2.10671002e-07" />
    </inertial>
    <visual>
      <origin xyz="0.0079335 -0.0003455 -0.005166" rpy="3.10511444 -0.993604113 0" />
      <geometry>
        <capsule radius="0.008" length="0.010947" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0079335 -0.0003455 -0.005166" rpy="3.10511444 -0.993604113 0" />
      <geometry>
        <capsule radius="0.008" length="0.010947" />
      </geometry>
    </collision>
  </link>
  <link name="pinky_distal">
    <inertial>
      <origin xyz="0.008547 0.000774 -0.0051575" rpy="0 0 0" />
      <mass value="0.0036521381" />
      <inertia ixx="1.19112377e-07" ixy="-7.91784348e-09" ixz="5.27600488e-08" iyy="2.05829213e-07" iyz="4.77784928e-09" izz="1.74709341e-07" />
    </inertial>
    <visual>
      <origin xyz="0.008547 0.000774 -0.0051575" rpy="-3.06421206 -1.02785997 0" />
      <geometry>
        <capsule radius="0.0072" length="0.012825" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.008547 0.000774 -0.0051575" rpy="-3.06421206 -1.02785997 0" />
      <geometry>
        <capsule radius="0.0072" length="0.012825" />
      </geometry>
    </collision>
  </link>
  <link name="pinky_tip" />
  <link name="thumb_proximal_x">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.0001" />
      <inertia ixx="1.6e-10" ixy="0" ixz="0" iyy="1.6e-10" iyz="0" izz="1.6e-10" />
    </inertial>
  </link>
  <link name="thumb_proximal_y">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.0001" />
      <inertia ixx="1.6e-10" ixy="0" ixz="0" iyy="1.6e-10" iyz="0" izz="1.6e-10" />
    </inertial>
  </link>
  <link name="thumb_proximal">
    <inertial>
      <origin xyz="0.0098165 0.0004455 0.01185" rpy="0 0 0" />
      <mass value="0.0118762236" />
      <inertia ixx="1.15527223e-06" ixy="-1.72309046e-08" ixz="-4.58330459e-07" iyy="1.53416965e-06" iyz="-2.08003076e-08" izz="9.81677458e-07" />
    </inertial>
    <visual>
      <origin xyz="0.0098165 0.0004455 0.01185" rpy="0.0289433132 -0.691817726 3.14159265" />
      <geometry>
        <capsule radius="0.0105" length="0.0202886" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0098165 0.0004455 0.01185" rpy="0.0289433132 -0.691817726 3.14159265" />
      <geometry>
        <capsule radius="0.0105" length="0.0202886" />
      </geometry>
    </collision>
  </link>
  <link name="thumb_intermediate_y">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.0001" />
      <inertia ixx="1.6e-10" ixy="0" ixz="0" iyy="1.6e-10" iyz="0" izz="1.6e-10" />
    </inertial>
  </link>
  <link name="thumb_intermediate">
    <inertial>
      <origin xyz="0.011109 -0.0027165 0.007262" rpy="0 0 0" />
      <mass value="0.00857986672" />
      <inertia ixx="5.2481676e-07" ixy="8.53694767e-08" ixz="-2.28217611e-07" iyy="8.53055729e-07" iyz="5.58063858e-08" izz="7.2474444e-07" />
    </inertial>
    <visual>
      <origin xyz="0.011109 -0.0027165 0.007262" rpy="-0.201890244 -0.991821502 3.14159265" />
      <geometry>
        <capsule radius="0.0095" length="0.0175943" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.011109 -0.0027165 0.007262" rpy="-0.201890244 -0.991821502 3.14159265" />
      <geometry>
        <capsule radius="0.0095" length="0.0175943" />
      </geometry>
    </collision>
  </link>
  <link name="thumb_distal">
    <inertial>
      <origin xyz="0.0130065 -0.001339 0.011941" rpy="0 0 0" />
      <mass value="0.008681531" />
      <inertia ixx="7.30178671e-07" ixy="5.2488725e-08" ixz="-4.68086531e-07" iyy="1.23462911e-06" iyz="4.81888183e-08" izz="8.10292131e-07" />
    </inertial>
    <visual>
      <origin xyz="0.0130065 -0.001339 0.011941" rpy="-0.0756906654 -0.828081913 3.14159265" />
      <geometry>
        <capsule radius="0.0085" length="0.0269147" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0130065 -0.001339 0.011941" rpy="-0.0756906654 -0.828081913 3.14159265" />
      <geometry>
        <capsule radius="0.0085" length="0.0269147" />
      </geometry>
    </collision>
  </link>
  <link name="thumb_tip" />
  <joint name="index_1y" type="revolute">
    <parent link="wrist" />
    <child link="index_proximal_y" />
    <origin xyz="0.088097 -0.0052 0.020686" rpy="0 0 0" />
    <axis xyz="-0 -1 -0" />
    <limit lower="-0.1745" upper="0.1745" effort="5" velocity="10" />
  </joint>
  <joint name="index_1z" type="revolute">
    <parent link="index_proximal_y" />
    <child link="index_proximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.571" effort="5" velocity="10" />
  </joint>
  <joint name="index_2" type="revolute">
    <parent link="index_proximal" />
    <child link="index_intermediate" />
    <origin xyz="0.032679 0.004009 0.002217" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.745" effort="5" velocity="10" />
  </joint>
  <joint name="index_3" type="revolute">
    <parent link="index_intermediate" />
    <child link="index_distal" />
    <origin xyz="0.022156 -0.001298 -0.000114" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.396" effort="5" velocity="10" />
  </joint>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_distal" />
    <child link="index_tip" />
    <origin xyz="0.025482 0.001184 -0.000501" rpy="0 0 0" />
  </joint>
  <joint name="middle_1y" type="revolute">
    <parent link="wrist" />
    <child link="middle_proximal_y" />
    <origin xyz="0.094661 -0.001479 -0.003357" rpy="0 0 0" />
    <axis xyz="-0 -1 -0" />
    <limit lower="-0.1745" upper="0.1745" effort="5" velocity="10" />
  </joint>
  <joint name="middle_1z" type="revolute">
    <parent link="middle_proximal_y" />
    <child link="middle_proximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.571" effort="5" velocity="10" />
  </joint>
  <joint name="middle_2" type="revolute">
    <parent link="middle_proximal" />
    <child link="middle_intermediate" />
    <origin xyz="0.031182 0.001862 -0.005595" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.745" effort="5" velocity="10" />
  </joint>
  <joint name="middle_3" type="revolute">
    <parent link="middle_intermediate" />
    <child link="middle_distal" />
    <origin xyz="0.022905 -0.001252 -0.003944" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.396" effort="5" velocity="10" />
  </joint>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_distal" />
    <child link="middle_tip" />
    <origin xyz="0.025692 0.003847 -0.004137" rpy="0 0 0" />
  </joint>
  <joint name="ring_1y" type="revolute">
    <parent link="wrist" />
    <child link="ring_proximal_y" />
    <origin xyz="0.081736 -0.003957 -0.026673" rpy="0 0 0" />
    <axis xyz="-0 -1 -0" />
    <limit lower="-0.1745" upper="0.1745" effort="5" velocity="10" />
  </joint>
  <joint name="ring_1z" type="revolute">
    <parent link="ring_proximal_y" />
    <child link="ring_proximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.571" effort="5" velocity="10" />
  </joint>
  <joint name="ring_2" type="revolute">
    <parent link="ring_proximal" />
    <child link="ring_intermediate" />
    <origin xyz="0.028314 0.002067 -0.005098" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.745" effort="5" velocity="10" />
  </joint>
  <joint name="ring_3" type="revolute">
    <parent link="ring_intermediate" />
    <child link="ring_distal" />
    <origin xyz="0.02352 -0.001688 -0.007634" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.396" effort="5" velocity="10" />
  </joint>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_distal" />
    <child link="ring_tip" />
    <origin xyz="0.024436 0.003859 -0.007341" rpy="0 0 0" />
  </joint>
  <joint name="pinky_1y" type="revolute">
    <parent link="wrist" />
    <child link="pinky_proximal_y" />
    <origin xyz="0.068787 -0.00994 -0.043209" rpy="0 0 0" />
    <axis xyz="-0 -1 -0" />
    <limit lower="-0.1745" upper="0.1745" effort="5" velocity="10" />
  </joint>
  <joint name="pinky_1z" type="revolute">
    <parent link="pinky_proximal_y" />
    <child link="pinky_proximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.571" effort="5" velocity="10" />
  </joint>
  <joint name="pinky_2" type="revolute">
    <parent link="pinky_proximal" />
    <child link="pinky_intermediate" />
    <origin xyz="0.017014 6.2e-05 -0.012499" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.745" effort="5" velocity="10" />
  </joint>
  <joint name="pinky_3" type="revolute">
    <parent link="pinky_intermediate" />
    <child link="pinky_distal" />
    <origin xyz="0.015867 -0.000691 -0.010332" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="0" upper="1.396" effort="5" velocity="10" />
  </joint>
  <joint name="pinky_tip_joint" type="fixed">
    <parent link="pinky_distal" />
    <child link="pinky_tip" />
    <origin xyz="0.017094 0.001548 -0.010315" rpy="0 0 0" />
  </joint>
  <joint name="thumb_1x" type="revolute">
    <parent link="wrist" />
    <child link="thumb_proximal_x" />
    <origin xyz="0.02409 -0.015522 0.025813" rpy="0 0 0" />
    <axis xyz="1 -0 -0" />
    <limit lower="-0.6" upper="0.6" effort="5" velocity="10" />
  </joint>
  <joint name="thumb_1y" type="revolute">
    <parent link="thumb_proximal_x" />
    <child link="thumb_proximal_y" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="-0 -1 -0" />
    <limit lower="-0.6" upper="0.6" effort="5" velocity="10" />
  </joint>
  <joint name="thumb_1z" type="revolute">
    <parent link="thumb_proximal_y" />
    <child link="thumb_proximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="-0.6" upper="0.9" effort="5" velocity="10" />
  </joint>
  <joint name="thumb_2y" type="revolute">
    <parent link="thumb_proximal" />
    <child link="thumb_intermediate_y" />
    <origin xyz="0.019633 0.000891 0.0237" rpy="0 0 0" />
    <axis xyz="-0 -1 -0" />
    <limit lower="-0.5" upper="0.5" effort="5" velocity="10" />
  </joint>
  <joint name="thumb_2z" type="revolute">
    <parent link="thumb_intermediate_y" />
    <child link="thumb_intermediate" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="-0 -0 -1" />
    <limit lower="-0.4" upper="1" effort="5" velocity="10" />
  </joint>
  <joint name="thumb_3" type="revolute">
    <parent link="thumb_intermediate" />
    <child link="thumb_distal" />
    <origin xyz="0.022218 -0.005433 0.014524" rpy="0 0 0" />
    <axis xyz="0.676289934 -0 -0.736635544" />
    <limit lower="0" upper="1.396" effort="5" velocity="10" />
  </joint>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_distal" />
    <child link="thumb_tip" />
    <origin xyz="0.026013 -0.002678 0.023882" rpy="0 0 0" />
  </joint>
</robot>
