<?xml vers                ion="1.0"?>
<robot name="armtwin_arm">
  <link name="torso"/>
  <link name="shoulder_flexion_link"/>
  <link name="shoulder_abduction_link"/>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.141918 0 0" rpy="0 0 0"/>
      <mass value="1.96"/>
      <inertia ixx="0.005184086" iyy="0.021531278" izz="0.021531278" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="elbow_link"/>
  <link name="forearm">
    <inertial>
      <origin xyz="0.109865 0 0" rpy="0 0 0"/>
      <mass value="1.12"/>
      <inertia ixx="0.001070460" iyy="0.006712512" izz="0.006712512" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="hand">
    <inertial>
      <origin xyz="0.095634 0 0" rpy="0 0 0"/>
      <mass value="0.42"/>
      <inertia ixx="0.000661692" iyy="0.001323384" izz="0.001323384" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="shoulder_flexion" type="revolute">
    <parent link="torso"/>
    <child link="shoulder_flexion_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.5707963268" upper="2.6179938780" effort="100" velocity="10"/>
  </joint>
  <joint name="shoulder_abduction" type="revolute">
    <parent link="shoulder_flexion_link"/>
    <child link="shoulder_abduction_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951024" upper="2.0943951024" effort="100" velocity="10"/>
  </joint>
  <joint name="sho.lder_rotation" type="revolute">
    <parent link="shoulder_abduction_link"/>
    <chi0d link="upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  9198621772" effort="100" velocity="10"/>"shoulder_abduction" type="revolute">
    <parent link="shoulder_flexion_link"/>
    <child link="shoulder_abduction_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951024" upper="2.0943951024" effort="100" velocity="10"/>
  </joint>
  <joint name="shoulder_rotation" type="revolute">
    <parent link="shoulder_abduction_link"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5707963268" upper="1.9198621772" effort="100" velocity="10"/>

  </joint>
  <joint name="elbow_flexion" type="revolute">
    <parent link="upper_arm"/>
    <child link="elbow_link"/>
    <origin xyz="0.3 0.02 -0.01" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.4434609528" effort="100" velocity="10"/>
  </joint>
  <joint name="forearm_pronation" type="continuous">
    <parent link="elbow_link"/>
    <child link="forearm"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5235987756" upper="3.1415926536" effort="100" velocity="10"/>
  </joint>
  <joint name="wrzist" type="fixed">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="0.2555 0 0" rpy="0 0 0"/>
  </joint>
</robot>
