<?xml version="1.0"?>
<!-- maniptrans inspire right hand: kinematics from Unitree avp_teleoperate inspire_hand URDF (Apache-2.0), commit 728ffa0f; primitive geometry, masses and inertias by maniptrans tools/build_hand_models.py -->
<robot name="inspire_hand_right">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true" />
  </mujoco>
  <link name="R_hand_base_link">
    <inertial>
      <origin xyz="-0.000679629041 -0.0707750025 0.00179152354" rpy="0 0 0" />
      <mass value="0.14143" />
      <inertia ixx="0.000307069066" ixy="-1.28064195e-20" ixz="1.3449618e-05" iyy="0.000111373982" iyz="-1.09405034e-20" izz="0.000276596343" />
    </inertial>
    <visual>
      <origin xyz="-0.000679629041 -0.0707750025 0.00179152354" rpy="1.57079633 -0.361596116 0" />
      <geometry>
        <box size="0.0547770048 0.0803075207 0.141550004" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0.000679629041 -0.0707750025 0.00179152354" rpy="1.57079633 -0.361596116 0" />
      <geometry>
        <box size="0.0547770048 0.0803075207 0.141550004" />
      </geometry>
    </collision>
  </link>
  <link name="R_thumb_proximal_base">
    <inertial>
      <origin xyz="-0.00389961206 -0.000428543297 -0.00583026581" rpy="0 0 0" />
      <mass value="0.0018869" />
      <inertia ixx="7.27755569e-08" ixy="1.24462508e-08" ixz="0" iyy="1.11975209e-07" iyz="0" izz="9.55734521e-08" />
    </inertial>
    <visual>
      <origin xyz="-0.00389961206 -0.000428543297 -0.00583026581" rpy="1.57079633 2.22044605e-16 1.28791075" />
      <geometry>
        <box size="0.0124999998 0.0168394684 0.0212500003" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0.00389961206 -0.000428543297 -0.00583026581" rpy="1.57079633 2.22044605e-16 1.28791075" />
      <geometry>
        <box size="0.0124999998 0.0168394684 0.0212500003" />
      </geometry>
    </collision>
  </link>
  <link name="R_thumb_proximal">
    <inertial>
      <origin xyz="0.0248780411 0.0158886581 -0.00775617076" rpy="0 0 0" />
      <mass value="0.0066075" />
      <inertia ixx="1.34727298e-06" ixy="-8.84976868e-07" ixz="2.32377067e-08" iyy="2.17075648e-06" iyz="1.71013219e-08" izz="3.10308032e-06" />
    </inertial>
    <visual>
      <origin xyz="0.0248780411 0.0158886581 -0.00775617076" rpy="-2.74294225 1.55733546 -2.17523395" />
      <geometry>
        <box size="0.019394108 0.0323285867 0.0677575792" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0248780411 0.0158886581 -0.00775617076" rpy="-2.74294225 1.55733546 -2.17523395" />
      <geometry>
        <box size="0.019394108 0.0323285867 0.0677575792" />
      </geometry>
    </collision>
  </link>
  <link name="R_thumb_intermediate">
    <inertial>
      <origin xyz="0.00759316577 -0.00145682312 -0.00724705347" rpy="0 0 0" />
      <mass value="0.0037847" />
      <inertia ixx="3.65483241e-07" ixy="-1.44106095e-07" ixz="1.77289467e-09" iyy="3.57311708e-07" iyz="1.82387308e-09" izz="5.05539039e-07" />
    </inertial>
    <visual>
      <origin xyz="0.00759316577 -0.00145682312 -0.00724705347" rpy="1.57961845 0.0117619379 2.3704707" />
      <geometry>
        <capsule radius="0.0112135" length="0.0193593" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00759316577 -0.00145682312 -0.00724705347" rpy="1.57961845 0.0117619379 2.3704707" />
      <geometry>
        <capsule radius="0.0112135" length="0.0193593" />
      </geometry>
    </collision>
  </link>
  <link name="R_thumb_distal">
    <inertial>
      <origin xyz="0.00865642726 0.0043410725 -0.00615792448" rpy="0 0 0" />
      <mass value="0.0033441" />
      <inertia ixx="1.5528296e-07" ixy="-6.8240136e-08" ixz="-2.8159292e-11" iyy="1.73086547e-07" iyz="-2.47245453e-11" izz="2.33003041e-07" />
    </inertial>
    <visual>
      <origin xyz="0.00865642726 0.0043410725 -0.00615792448" rpy="-1.57106965 -0.0879372165 2.2913607" />
      <geometry>
        <capsule radius="0.00789175" length="0.0144706" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00865642726 0.0043410725 -0.00615792448" rpy="-1.57106965 -0.0879372165 2.2913607" />
      <geometry>
        <capsule radius="0.00789175" length="0.0144706" />
      </geometry>
    </collision>
  </link>
  <link name="R_thumb_tip" />
  <link name="R_index_proximal">
    <inertial>
      <origin xyz="5.63816665e-05 0.0130465227 -0.00600283398" rpy="0 0 0" />
      <mass value="0.0042403" />
      <inertia ixx="7.99112974e-07" ixy="2.6049712e-08" ixz="-9.39663803e-10" iyy="2.30036533e-07" iyz="1.34416694e-09" izz="8.84741122e-07" />
    </inertial>
    <visual>
      <origin xyz="5.63816665e-05 0.0130465227 -0.00600283398" rpy="-1.77142306 1.56019518 -0.154964348" />
      <geometry>
        <box size="0.0142934584 0.021055212 0.045392943" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="5.63816665e-05 0.0130465227 -0.00600283398" rpy="-1.77142306 1.56019518 -0.154964348" />
      <geometry>
        <box size="0.0142934584 0.021055212 0.045392943" />
      </geometry>
    </collision>
  </link>
  <link name="R_index_intermediate">
    <inertial>
      <origin xyz="0.00180577135 0.0186910832 -0.00501071067" rpy="0 0 0" />
      <mass value="0.0045683" />
      <inertia ixx="9.60818927e-07" ixy="9.20082558e-08" ixz="-1.98420544e-11" iyy="1.22582093e-07" iyz="1.82922409e-10" izz="9.70799254e-07" />
    </inertial>
    <visual>
      <origin xyz="0.00180577135 0.0186910832 -0.00501071067" rpy="-1.57101074 -0.0136998458 0.108052994" />
      <geometry>
        <capsule radius="0.00716317" length="0.0391158" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00180577135 0.0186910832 -0.00501071067" rpy="-1.57101074 -0.0136998458 0.108052994" />
      <geometry>
        <capsule radius="0.00716317" length="0.0391158" />
      </geometry>
    </collision>
  </link>
  <link name="R_index_tip" />
  <link name="R_middle_proximal">
    <inertial>
      <origin xyz="0.000134136081 0.0130459544 -0.00600283396" rpy="0 0 0" />
      <mass value="0.0042403" />
      <inertia ixx="7.99403154e-07" ixy="2.26562788e-08" ixz="-9.31636221e-10" iyy="2.29746258e-07" iyz="1.34974219e-09" izz="8.84741027e-07" />
    </inertial>
    <visual>
      <origin xyz="0.000134136081 0.0130459544 -0.00600283396" rpy="-1.7714229 1.56019518 -0.160924125" />
      <geometry>
        <box size="0.0142934584 0.0210552129 0.0453929396" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.000134136081 0.0130459544 -0.00600283396" rpy="-1.7714229 1.56019518 -0.160924125" />
      <geometry>
        <box size="0.0142934584 0.0210552129 0.0453929396" />
      </geometry>
    </collision>
  </link>
  <link name="R_middle_intermediate">
    <inertial>
      <origin xyz="0.00176821986 0.0204288095 -0.0050380053" rpy="0 0 0" />
      <mass value="0.0050396" />
      <inertia ixx="1.20355117e-06" ixy="1.02637564e-07" ixz="9.49639686e-11" iyy="1.32897623e-07" iyz="-9.99628711e-10" izz="1.21330074e-06" />
    </inertial>
    <visual>
      <origin xyz="0.00176821986 0.0204288095 -0.0050380053" rpy="1.57172044 -0.0809005203 0.0946403141" />
      <geometry>
        <capsule radius="0.00712195" length="0.0425524" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00176821986 0.0204288095 -0.0050380053" rpy="1.57172044 -0.0809005203 0.0946403141" />
      <geometry>
        <capsule radius="0.00712195" length="0.0425524" />
      </geometry>
    </collision>
  </link>
  <link name="R_middle_tip" />
  <link name="R_ring_proximal">
    <inertial>
      <origin xyz="0.000134136081 0.0130459544 -0.00600283396" rpy="0 0 0" />
      <mass value="0.0042403" />
      <inertia ixx="7.99403154e-07" ixy="2.26562788e-08" ixz="-9.31636221e-10" iyy="2.29746258e-07" iyz="1.34974219e-09" izz="8.84741027e-07" />
    </inertial>
    <visual>
      <origin xyz="0.000134136081 0.0130459544 -0.00600283396" rpy="-1.7714229 1.56019518 -0.160924125" />
      <geometry>
        <box size="0.0142934584 0.0210552129 0.0453929396" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.000134136081 0.0130459544 -0.00600283396" rpy="-1.7714229 1.56019518 -0.160924125" />
      <geometry>
        <box size="0.0142934584 0.0210552129 0.0453929396" />
      </geometry>
    </collision>
  </link>
  <link name="R_ring_intermediate">
    <inertial>
      <origin xyz="0.00198011492 0.0186691811 -0.00501392543" rpy="0 0 0" />
      <mass value="0.0045683" />
      <inertia ixx="9.62348159e-07" ixy="8.42720751e-08" ixz="-2.41515077e-11" iyy="1.2153023e-07" iyz="2.43366525e-10" izz="9.70711186e-07" />
    </inertial>
    <visual>
      <origin xyz="0.00198011492 0.0186691811 -0.00501392543" rpy="-1.57108156 -0.0176902169 0.0989204084" />
      <geometry>
        <capsule radius="0.00718154" length="0.0390795" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.00198011492 0.0186691811 -0.00501392543" rpy="-1.57108156 -0.0176902169 0.0989204084" />
      <geometry>
        <capsule radius="0.00718154" length="0.0390795" />
      </geometry>
    </collision>
  </link>
  <link name="R_ring_tip" />
  <link name="R_pinky_proximal">
    <inertial>
      <origin xyz="0.000134136081 0.0130459544 -0.00600283396" rpy="0 0 0" />
      <mass value="0.0042403" />
      <inertia ixx="7.99403154e-07" ixy="2.26562788e-08" ixz="-9.31636221e-10" iyy="2.29746258e-07" iyz="1.34974219e-09" izz="8.84741027e-07" />
    </inertial>
    <visual>
      <origin xyz="0.000134136081 0.0130459544 -0.00600283396" rpy="-1.7714229 1.56019518 -0.160924125" />
      <geometry>
        <box size="0.0142934584 0.0210552129 0.0453929396" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.000134136081 0.0130459544 -0.00600283396" rpy="-1.7714229 1.56019518 -0.160924125" />
      <geometry>
        <box size="0.0142934584 0.0210552129 0.0453929396" />
      </geometry>
    </collision>
  </link>
  <link name="R_pinky_intermediate">
    <inertial>
      <origin xyz="0.0027285857 0.0148936794 -0.00493839198" rpy="0 0 0" />
      <mass value="0.0035996" />
      <inertia ixx="5.48983155e-07" ixy="3.24942422e-08" ixz="1.41639425e-10" iyy="8.89224604e-08" iyz="-2.01531704e-09" izz="5.51258113e-07" />
    </inertial>
    <visual>
      <origin xyz="0.0027285857 0.0148936794 -0.00493839198" rpy="-1.57514466 -0.00900922865 -3.07138739" />
      <geometry>
        <capsule radius="0.00710496" length="0.0312726" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0027285857 0.0148936794 -0.00493839198" rpy="-1.57514466 -0.00900922865 -3.07138739" />
      <geometry>
        <capsule radius="0.00710496" length="0.0312726" />
      </geometry>
    </collision>
  </link>
  <link name="R_pinky_tip" />
  <joint name="R_thumb_proximal_yaw_joint" type="revolute">
    <parent link="R_hand_base_link" />
    <child link="R_thumb_proximal_base" />
    <origin xyz="-0.01696 -0.0691 -0.02045" rpy="-1.57079265 -1.57079265 -3.14159265" />
    <axis xyz="0 0 -1" />
    <limit lower="-0.1" upper="1.3" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_thumb_proximal_pitch_joint" type="revolute">
    <parent link="R_thumb_proximal_base" />
    <child link="R_thumb_proximal" />
    <origin xyz="-0.0088099 0.010892 -0.00925" rpy="1.5708 0 2.8587" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="0.5" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_thumb_intermediate_joint" type="revolute">
    <parent link="R_thumb_proximal" />
    <child link="R_thumb_intermediate" />
    <origin xyz="0.04407 0.034553 -0.0008" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="0.8" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_thumb_distal_joint" type="revolute">
    <parent link="R_thumb_intermediate" />
    <child link="R_thumb_distal" />
    <origin xyz="0.020248 0.010156 -0.0012" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="1.2" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_thumb_tip_joint" type="fixed">
    <parent link="R_thumb_distal" />
    <child link="R_thumb_tip" />
    <origin xyz="0.015 0.013 -0.004" rpy="0 0 0" />
  </joint>
  <joint name="R_index_proximal_joint" type="revolute">
    <parent link="R_hand_base_link" />
    <child link="R_index_proximal" />
    <origin xyz="0.00028533 -0.13653 -0.032268" rpy="-3.1067 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_index_intermediate_joint" type="revolute">
    <parent link="R_index_proximal" />
    <child link="R_index_intermediate" />
    <origin xyz="-0.0026138 0.032026 -0.001" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_index_tip_joint" type="fixed">
    <parent link="R_index_intermediate" />
    <child link="R_index_tip" />
    <origin xyz="-0.005 0.04 -0.004" rpy="0 0 0" />
  </joint>
  <joint name="R_middle_proximal_joint" type="revolute">
    <parent link="R_hand_base_link" />
    <child link="R_middle_proximal" />
    <origin xyz="0.00028533 -0.1371 -0.01295" rpy="3.14158531 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_middle_intermediate_joint" type="revolute">
    <parent link="R_middle_proximal" />
    <child link="R_middle_intermediate" />
    <origin xyz="-0.0024229 0.032041 -0.001" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_middle_tip_joint" type="fixed">
    <parent link="R_middle_intermediate" />
    <child link="R_middle_tip" />
    <origin xyz="-0.005 0.045 -0.004" rpy="0 0 0" />
  </joint>
  <joint name="R_ring_proximal_joint" type="revolute">
    <parent link="R_hand_base_link" />
    <child link="R_ring_proximal" />
    <origin xyz="0.00028533 -0.13691 0.0062872" rpy="3.0892 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_ring_intermediate_joint" type="revolute">
    <parent link="R_ring_proximal" />
    <child link="R_ring_intermediate" />
    <origin xyz="-0.0024229 0.032041 -0.001" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_ring_tip_joint" type="fixed">
    <parent link="R_ring_intermediate" />
    <child link="R_ring_tip" />
    <origin xyz="-0.002 0.04 -0.004" rpy="0 0 0" />
  </joint>
  <joint name="R_pinky_proximal_joint" type="revolute">
    <parent link="R_hand_base_link" />
    <child link="R_pinky_proximal" />
    <origin xyz="0.00028533 -0.13571 0.025488" rpy="3.0369 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_pinky_intermediate_joint" type="revolute">
    <parent link="R_pinky_proximal" />
    <child link="R_pinky_intermediate" />
    <origin xyz="-0.0024229 0.032041 -0.001" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="1.7" effort="1" velocity="0.5" />
  </joint>
  <joint name="R_pinky_tip_joint" type="fixed">
    <parent link="R_pinky_intermediate" />
    <child link="R_pinky_tip" />
    <origin xyz="-0.002 0.032 -0.004" rpy="0 0 0" />
  </joint>
</robot>
