<?xml version="1.0"?>
<!-- maniptrans shadow left hand: kinematics from dex-urdf shadow_hand, no-arm variant (Apache-2.0), commit 93505db3; primitive geometry, masses and inertias by maniptrans tools/build_hand_models.py -->
<robot name="shadow_left">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true" />
  </mujoco>
  <link name="palm">
    <inertial>
      <origin xyz="7.15065892e-05 -0.00499534452 0.0425657835" rpy="0 0 0" />
      <mass value="0.3" />
      <inertia ixx="0.000435228724" ixy="-3.03196612e-06" ixz="-1.40374784e-06" iyy="0.000566309008" iyz="2.482494e-05" izz="0.000226736433" />
    </inertial>
    <visual>
      <origin xyz="7.15065892e-05 -0.00499534452 0.0425657835" rpy="3.13768987 0.0726527731 -1.54722831" />
      <geometry>
        <box size="0.0428715853 0.0846109267 0.124773802" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="7.15065892e-05 -0.00499534452 0.0425657835" rpy="3.13768987 0.0726527731 -1.54722831" />
      <geometry>
        <box size="0.0428715853 0.0846109267 0.124773802" />
      </geometry>
    </collision>
  </link>
  <link name="ffknuckle">
    <inertial>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="0 0 0" />
      <mass value="0.008" />
      <inertia ixx="4.2009158e-07" ixy="-6.61626093e-24" ixz="1.46791209e-23" iyy="3.12039839e-07" iyz="7.23299531e-25" izz="3.00227461e-07" />
    </inertial>
    <visual>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="6.123234e-17 0 -6.123234e-17" />
      <geometry>
        <box size="0.01200549 0.01749884 0.017997999" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="6.123234e-17 0 -6.123234e-17" />
      <geometry>
        <box size="0.01200549 0.01749884 0.017997999" />
      </geometry>
    </collision>
  </link>
  <link name="ffproximal">
    <inertial>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0 0 0" />
      <mass value="0.03" />
      <inertia ixx="7.98050672e-06" ixy="2.4930051e-10" ixz="-2.71455261e-08" iyy="7.98007415e-06" iyz="5.94876409e-08" izz="1.50320369e-06" />
    </inertial>
    <visual>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0.00930915959 0.00390371315 0.0310423981" />
      <geometry>
        <capsule radius="0.0102771" length="0.0394248" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0.00930915959 0.00390371315 0.0310423981" />
      <geometry>
        <capsule radius="0.0102771" length="0.0394248" />
      </geometry>
    </collision>
  </link>
  <link name="ffmiddle">
    <inertial>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="0 0 0" />
      <mass value="0.017" />
      <inertia ixx="2.0445002e-06" ixy="-1.06946461e-11" ixz="5.33239553e-09" iyy="2.04451655e-06" iyz="2.6348992e-09" izz="7.30750013e-07" />
    </inertial>
    <visual>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="-0.00197492352 0.00407382667 -3.13405366" />
      <geometry>
        <capsule radius="0.00964942" length="0.0206722" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="-0.00197492352 0.00407382667 -3.13405366" />
      <geometry>
        <capsule radius="0.00964942" length="0.0206722" />
      </geometry>
    </collision>
  </link>
  <link name="ffdistal">
    <inertial>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="0 0 0" />
      <mass value="0.12" />
      <inertia ixx="9.52310781e-06" ixy="-5.04417035e-12" ixz="-8.38045529e-18" iyy="1.04043183e-05" iyz="1.46410394e-12" izz="4.99292263e-06" />
    </inertial>
    <visual>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="3.14159265 -2.70559394e-07 1.57080205" />
      <geometry>
        <box size="0.0143382567 0.017137872 0.0273262726" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="3.14159265 -2.70559394e-07 1.57080205" />
      <geometry>
        <box size="0.0143382567 0.017137872 0.0273262726" />
      </geometry>
    </collision>
  </link>
  <link name="fftip" />
  <link name="mfknuckle">
    <inertial>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="0 0 0" />
      <mass value="0.008" />
      <inertia ixx="4.2009158e-07" ixy="-6.61626093e-24" ixz="1.46791209e-23" iyy="3.12039839e-07" iyz="7.23299531e-25" izz="3.00227461e-07" />
    </inertial>
    <visual>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="6.123234e-17 0 -6.123234e-17" />
      <geometry>
        <box size="0.01200549 0.01749884 0.017997999" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="6.123234e-17 0 -6.123234e-17" />
      <geometry>
        <box size="0.01200549 0.01749884 0.017997999" />
      </geometry>
    </collision>
  </link>
  <link name="mfproximal">
    <inertial>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0 0 0" />
      <mass value="0.03" />
      <inertia ixx="7.98050672e-06" ixy="2.4930051e-10" ixz="-2.71455261e-08" iyy="7.98007415e-06" iyz="5.94876409e-08" izz="1.50320369e-06" />
    </inertial>
    <visual>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0.00930915959 0.00390371315 0.0310423981" />
      <geometry>
        <capsule radius="0.0102771" length="0.0394248" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0.00930915959 0.00390371315 0.0310423981" />
      <geometry>
        <capsule radius="0.0102771" length="0.0394248" />
      </geometry>
    </collision>
  </link>
  <link name="mfmiddle">
    <inertial>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="0 0 0" />
      <mass value="0.017" />
      <inertia ixx="2.0445002e-06" ixy="-1.06946461e-11" ixz="5.33239553e-09" iyy="2.04451655e-06" iyz="2.6348992e-09" izz="7.30750013e-07" />
    </inertial>
    <visual>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="-0.00197492352 0.00407382667 -3.13405366" />
      <geometry>
        <capsule radius="0.00964942" length="0.0206722" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="-0.00197492352 0.00407382667 -3.13405366" />
      <geometry>
        <capsule radius="0.00964942" length="0.0206722" />
      </geometry>
    </collision>
  </link>
  <link name="mfdistal">
    <inertial>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="0 0 0" />
      <mass value="0.12" />
      <inertia ixx="9.52310781e-06" ixy="-5.04417035e-12" ixz="-8.38045529e-18" iyy="1.04043183e-05" iyz="1.46410394e-12" izz="4.99292263e-06" />
    </inertial>
    <visual>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="3.14159265 -2.70559394e-07 1.57080205" />
      <geometry>
        <box size="0.0143382567 0.017137872 0.0273262726" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="3.14159265 -2.70559394e-07 1.57080205" />
      <geometry>
        <box size="0.0143382567 0.017137872 0.0273262726" />
      </geometry>
    </collision>
  </link>
  <link name="mftip" />
  <link name="rfknuckle">
    <inertial>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="0 0 0" />
      <mass value="0.008" />
      <inertia ixx="4.2009158e-07" ixy="-6.61626093e-24" ixz="1.46791209e-23" iyy="3.12039839e-07" iyz="7.23299531e-25" izz="3.00227461e-07" />
    </inertial>
    <visual>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="6.123234e-17 0 -6.123234e-17" />
      <geometry>
        <box size="0.01200549 0.01749884 0.017997999" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="6.123234e-17 0 -6.123234e-17" />
      <geometry>
        <box size="0.01200549 0.01749884 0.017997999" />
      </geometry>
    </collision>
  </link>
  <link name="rfproximal">
    <inertial>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0 0 0" />
      <mass value="0.03" />
      <inertia ixx="7.98050672e-06" ixy="2.4930051e-10" ixz="-2.71455261e-08" iyy="7.98007415e-06" iyz="5.94876409e-08" izz="1.50320369e-06" />
    </inertial>
    <visual>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0.00930915959 0.00390371315 0.0310423981" />
      <geometry>
        <capsule radius="0.0102771" length="0.0394248" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0.00930915959 0.00390371315 0.0310423981" />
      <geometry>
        <capsule radius="0.0102771" length="0.0394248" />
      </geometry>
    </collision>
  </link>
  <link name="rfmiddle">
    <inertial>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="0 0 0" />
      <mass value="0.017" />
      <inertia ixx="2.0445002e-06" ixy="-1.06946461e-11" ixz="5.33239553e-09" iyy="2.04451655e-06" iyz="2.6348992e-09" izz="7.30750013e-07" />
    </inertial>
    <visual>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="-0.00197492352 0.00407382667 -3.13405366" />
      <geometry>
        <capsule radius="0.00964942" length="0.0206722" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="-0.00197492352 0.00407382667 -3.13405366" />
      <geometry>
        <capsule radius="0.00964942" length="0.0206722" />
      </geometry>
    </collision>
  </link>
  <link name="rfdistal">
    <inertial>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="0 0 0" />
      <mass value="0.12" />
      <inertia ixx="9.52310781e-06" ixy="-5.04417035e-12" ixz="-8.38045529e-18" iyy="1.04043183e-05" iyz="1.46410394e-12" izz="4.99292263e-06" />
    </inertial>
    <visual>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="3.14159265 -2.70559394e-07 1.57080205" />
      <geometry>
        <box size="0.0143382567 0.017137872 0.0273262726" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="3.14159265 -2.70559394e-07 1.57080205" />
      <geometry>
        <box size="0.0143382567 0.017137872 0.0273262726" />
      </geometry>
    </collision>
  </link>
  <link name="rftip" />
  <link name="lfmetacarpal">
    <inertial>
      <origin xyz="-0.0372525606 0.000248412483 0.0144267602" rpy="0 0 0" />
      <mass value="0.03" />
      <inertia ixx="7.43466183e-06" ixy="-6.23329983e-10" ixz="3.88277255e-06" iyy="1.52043244e-05" iyz="3.73574252e-10" izz="1.0301185e-05" />
    </inertial>
    <visual>
      <origin xyz="-0.0372525606 0.000248412483 0.0144267602" rpy="-2.1793857 2.09513985e-05 -1.57072657" />
      <geometry>
        <box size="0.02250121 0.0372198995 0.06853035" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0.0372525606 0.000248412483 0.0144267602" rpy="-2.1793857 2.09513985e-05 -1.57072657" />
      <geometry>
        <box size="0.02250121 0.0372198995 0.06853035" />
      </geometry>
    </collision>
  </link>
  <link name="lfknuckle">
    <inertial>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="0 0 0" />
      <mass value="0.008" />
      <inertia ixx="4.2009158e-07" ixy="-6.61626093e-24" ixz="1.46791209e-23" iyy="3.12039839e-07" iyz="7.23299531e-25" izz="3.00227461e-07" />
    </inertial>
    <visual>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="6.123234e-17 0 -6.123234e-17" />
      <geometry>
        <box size="0.01200549 0.01749884 0.017997999" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="2.745e-06 -0.00025031 0.0004966695" rpy="6.123234e-17 0 -6.123234e-17" />
      <geometry>
        <box size="0.01200549 0.01749884 0.017997999" />
      </geometry>
    </collision>
  </link>
  <link name="lfproximal">
    <inertial>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0 0 0" />
      <mass value="0.03" />
      <inertia ixx="7.98050672e-06" ixy="2.4930051e-10" ixz="-2.71455261e-08" iyy="7.98007415e-06" iyz="5.94876409e-08" izz="1.50320369e-06" />
    </inertial>
    <visual>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0.00930915959 0.00390371315 0.0310423981" />
      <geometry>
        <capsule radius="0.0102771" length="0.0394248" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="4.81519266e-05 -0.000803778604 0.021957965" rpy="0.00930915959 0.00390371315 0.0310423981" />
      <geometry>
        <capsule radius="0.0102771" length="0.0394248" />
      </geometry>
    </collision>
  </link>
  <link name="lfmiddle">
    <inertial>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="0 0 0" />
      <mass value="0.017" />
      <inertia ixx="2.0445002e-06" ixy="-1.06946461e-11" ixz="5.33239553e-09" iyy="2.04451655e-06" iyz="2.6348992e-09" izz="7.30750013e-07" />
    </inertial>
    <visual>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="-0.00197492352 0.00407382667 -3.13405366" />
      <geometry>
        <capsule radius="0.00964942" length="0.0206722" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="6.73131168e-06 -0.000510912429 0.0119881266" rpy="-0.00197492352 0.00407382667 -3.13405366" />
      <geometry>
        <capsule radius="0.00964942" length="0.0206722" />
      </geometry>
    </collision>
  </link>
  <link name="lfdistal">
    <inertial>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="0 0 0" />
      <mass value="0.12" />
      <inertia ixx="9.52310781e-06" ixy="-5.04417035e-12" ixz="-8.38045529e-18" iyy="1.04043183e-05" iyz="1.46410394e-12" izz="4.99292263e-06" />
    </inertial>
    <visual>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="3.14159265 -2.70559394e-07 1.57080205" />
      <geometry>
        <box size="0.0143382567 0.017137872 0.0273262726" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-2.83875328e-05 -0.000169113328 0.0183537934" rpy="3.14159265 -2.70559394e-07 1.57080205" />
      <geometry>
        <box size="0.0143382567 0.017137872 0.0273262726" />
      </geometry>
    </collision>
  </link>
  <link name="lftip" />
  <link name="thbase">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.01" />
      <inertia ixx="8.00994743e-07" ixy="3.13987097e-12" ixz="1.50994283e-10" iyy="8.00961224e-07" iyz="6.23569316e-11" izz="8.00813664e-07" />
    </inertial>
    <visual>
      <origin xyz="-0 0 -0" rpy="3.08289698 0.533354769 -2.82620922" />
      <geometry>
        <box size="0.0219169871 0.0219204389 0.0219271934" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0 0 -0" rpy="3.08289698 0.533354769 -2.82620922" />
      <geometry>
        <box size="0.0219169871 0.0219204389 0.0219271934" />
      </geometry>
    </collision>
  </link>
  <link name="thproximal">
    <inertial>
      <origin xyz="5.75547572e-06 9.4643974e-05 0.018740432" rpy="0 0 0" />
      <mass value="0.04" />
      <inertia ixx="1.10085182e-05" ixy="-1.28532863e-11" ixz="-2.95363372e-09" iyy="1.10083671e-05" iyz="-3.49766833e-08" izz="2.97101755e-06" />
    </inertial>
    <visual>
      <origin xyz="5.75547572e-06 9.4643974e-05 0.018740432" rpy="-3.13955616 -0.00386324752 -2.14017147" />
      <geometry>
        <capsule radius="0.0125978" length="0.0356757" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="5.75547572e-06 9.4643974e-05 0.018740432" rpy="-3.13955616 -0.00386324752 -2.14017147" />
      <geometry>
        <capsule radius="0.0125978" length="0.0356757" />
      </geometry>
    </collision>
  </link>
  <link name="thhub">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.005" />
      <inertia ixx="3.30989563e-07" ixy="-1.29746734e-12" ixz="6.23943317e-11" iyy="3.30975712e-07" iyz="-2.57673271e-11" izz="3.30914737e-07" />
    </inertial>
    <visual>
      <origin xyz="-0 -0 0" rpy="0.0586956688 0.533354769 2.82620922" />
      <geometry>
        <box size="0.0199245338 0.0199276717 0.0199338122" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-0 -0 0" rpy="0.0586956688 0.533354769 2.82620922" />
      <geometry>
        <box size="0.0199245338 0.0199276717 0.0199338122" />
      </geometry>
    </collision>
  </link>
  <link name="thmiddle">
    <inertial>
      <origin xyz="6.59604028e-05 -9.31463715e-06 0.0151817861" rpy="0 0 0" />
      <mass value="0.02" />
      <inertia ixx="3.97697972e-06" ixy="-4.18423712e-12" ixz="1.99531206e-08" iyy="3.97712114e-06" iyz="5.89831509e-10" izz="1.16442713e-06" />
    </inertial>
    <visual>
      <origin xyz="6.59604028e-05 -9.31463715e-06 0.0151817861" rpy="-0.000184521219 0.00709453373 -3.13804368" />
      <geometry>
        <capsule radius="0.0111732" length="0.0293249" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="6.59604028e-05 -9.31463715e-06 0.0151817861" rpy="-0.000184521219 0.00709453373 -3.13804368" />
      <geometry>
        <capsule radius="0.0111732" length="0.0293249" />
      </geometry>
    </collision>
  </link>
  <link name="thdistal">
    <inertial>
      <origin xyz="-2.05e-07 8.58161062e-05 0.0191688341" rpy="0 0 0" />
      <mass value="0.16" />
      <inertia ixx="1.75981533e-05" ixy="-1.0628489e-22" ixz="-9.04569195e-22" iyy="1.93339153e-05" iyz="-1.25583933e-12" izz="1.02117847e-05" />
    </inertial>
    <visual>
      <origin xyz="-2.05e-07 8.58161062e-05 0.0191688341" rpy="3.14159265 1.37669519e-07 1.57079633" />
      <geometry>
        <box size="0.0178283721 0.02116679 0.0316545518" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="-2.05e-07 8.58161062e-05 0.0191688341" rpy="3.14159265 1.37669519e-07 1.57079633" />
      <geometry>
        <box size="0.0178283721 0.02116679 0.0316545518" />
      </geometry>
    </collision>
  </link>
  <link name="thtip" />
  <joint name="FFJ4" type="revolute">
    <parent link="palm" />
    <child link="ffknuckle" />
    <origin xyz="-0.033 0 0.095" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.34906585" upper="0.34906585" effort="2" velocity="2" />
  </joint>
  <joint name="FFJ3" type="revolute">
    <parent link="ffknuckle" />
    <child link="ffproximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="-0.261799388" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="FFJ2" type="revolute">
    <parent link="ffproximal" />
    <child link="ffmiddle" />
    <origin xyz="0 0 0.045" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="FFJ1" type="revolute">
    <parent link="ffmiddle" />
    <child link="ffdistal" />
    <origin xyz="0 0 0.025" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="FFtip" type="fixed">
    <parent link="ffdistal" />
    <child link="fftip" />
    <origin xyz="0 0 0.026" rpy="0 0 0" />
  </joint>
  <joint name="MFJ4" type="revolute">
    <parent link="palm" />
    <child link="mfknuckle" />
    <origin xyz="-0.011 0 0.099" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="-0.34906585" upper="0.34906585" effort="2" velocity="2" />
  </joint>
  <joint name="MFJ3" type="revolute">
    <parent link="mfknuckle" />
    <child link="mfproximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="-0.261799388" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="MFJ2" type="revolute">
    <parent link="mfproximal" />
    <child link="mfmiddle" />
    <origin xyz="0 0 0.045" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="MFJ1" type="revolute">
    <parent link="mfmiddle" />
    <child link="mfdistal" />
    <origin xyz="0 0 0.025" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="MFtip" type="fixed">
    <parent link="mfdistal" />
    <child link="mftip" />
    <origin xyz="0 0 0.026" rpy="0 0 0" />
  </joint>
  <joint name="RFJ4" type="revolute">
    <parent link="palm" />
    <child link="rfknuckle" />
    <origin xyz="0.011 0 0.095" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="-0.34906585" upper="0.34906585" effort="2" velocity="2" />
  </joint>
  <joint name="RFJ3" type="revolute">
    <parent link="rfknuckle" />
    <child link="rfproximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="-0.261799388" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="RFJ2" type="revolute">
    <parent link="rfproximal" />
    <child link="rfmiddle" />
    <origin xyz="0 0 0.045" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="RFJ1" type="revolute">
    <parent link="rfmiddle" />
    <child link="rfdistal" />
    <origin xyz="0 0 0.025" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="RFtip" type="fixed">
    <parent link="rfdistal" />
    <child link="rftip" />
    <origin xyz="0 0 0.026" rpy="0 0 0" />
  </joint>
  <joint name="LFJ5" type="revolute">
    <parent link="palm" />
    <child link="lfmetacarpal" />
    <origin xyz="0.033 0 0.02071" rpy="0 0.9599 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="0.785398163" effort="2" velocity="2" />
  </joint>
  <joint name="LFJ4" type="revolute">
    <parent link="lfmetacarpal" />
    <child link="lfknuckle" />
    <origin xyz="-0.05397275 0 0.03779463" rpy="0 -0.9599 0" />
    <axis xyz="0 -1 0" />
    <limit lower="-0.34906585" upper="0.34906585" effort="2" velocity="2" />
  </joint>
  <joint name="LFJ3" type="revolute">
    <parent link="lfknuckle" />
    <child link="lfproximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="-0.261799388" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="LFJ2" type="revolute">
    <parent link="lfproximal" />
    <child link="lfmiddle" />
    <origin xyz="0 0 0.045" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="LFJ1" type="revolute">
    <parent link="lfmiddle" />
    <child link="lfdistal" />
    <origin xyz="0 0 0.025" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="0" upper="1.57079633" effort="2" velocity="2" />
  </joint>
  <joint name="LFtip" type="fixed">
    <parent link="lfdistal" />
    <child link="lftip" />
    <origin xyz="0 0 0.026" rpy="0 0 0" />
  </joint>
  <joint name="THJ5" type="revolute">
    <parent link="palm" />
    <child link="thbase" />
    <origin xyz="-0.034 -0.00858 0.029" rpy="-0.785398163 0 1.57079633" />
    <axis xyz="0 0 1" />
    <limit lower="-1.04719755" upper="1.04719755" effort="5" velocity="4" />
  </joint>
  <joint name="THJ4" type="revolute">
    <parent link="thbase" />
    <child link="thproximal" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="0" upper="1.22173048" effort="3" velocity="4" />
  </joint>
  <joint name="THJ3" type="revolute">
    <parent link="thproximal" />
    <child link="thhub" />
    <origin xyz="0 0 0.038" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="-0.20943951" upper="0.20943951" effort="2" velocity="4" />
  </joint>
  <joint name="THJ2" type="revolute">
    <parent link="thhub" />
    <child link="thmiddle" />
    <origin xyz="0 0 0" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="-0.698131701" upper="0.698131701" effort="2" velocity="2" />
  </joint>
  <joint name="THJ1" type="revolute">
    <parent link="thmiddle" />
    <child link="thdistal" />
    <origin xyz="0 0 0.032" rpy="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="-0.261799388" upper="1.57079633" effort="1" velocity="4" />
  </joint>
  <joint name="THtip" type="fixed">
    <parent link="thdistal" />
    <child link="thtip" />
    <origin xyz="0 0 0.0275" rpy="0 0 0" />
  </joint>
</robot>
