<?xml version="1.0"?>
<!--
  armtwin right arm: a fixed shoulder, upper arm, forearm and hand, for MuJoCo scenes and forward
  kinematics (read with urdfdom; the MJCF scenes are generated from this file, see docs/truth.md).

  Subject: body height H = 1.75 m, body mass M = 70 kg.

  Anthropometry source: D. A. Winter, "Biomechanics and Motor Control of Human Movement", 4th ed.
  (Wiley, 2009), Table 4.1 "Anthropometric data" (segment mass fractions, centre-of-mass locations
  and radii of gyration from Dempster, 1955) and Fig. 4.1 (segment lengths as fractions of H).
  Winter gives no radius of gyration about the long axis; that one is from P. de Leva, "Adjustments
  to Zatsiorsky-Seluyanov's segment inertia parameters", J. Biomech. 29(9), 1996, Table 4 (males,
  longitudinal radius as a fraction of segment length).

  Upper arm (shoulder to elbow):
    length    0.186 H = 0.186 * 1.75        = 0.3255 m
    mass      0.028 M = 0.028 * 70          = 1.96 kg
    COM       0.436 L from proximal          = 0.141918 m
    r_g COM   0.322 L (transverse)           = 0.104811 m -> I_yy = I_zz = m r^2 = 0.021531278 kg m^2
    r_g long  0.158 L (de Leva)              = 0.051429 m -> I_xx = m r^2 = 0.005184086 kg m^2
  Forearm (elbow to wrist):
    length    0.146 H = 0.2555 m;  mass 0.016 M = 1.12 kg;  COM 0.430 L = 0.109865 m
    r_g COM   0.303 L = 0.077416 m -> I_yy = I_zz = 0.006712512 kg m^2
    r_g long  0.121 L (de Leva) = 0.030916 m -> I_xx = 0.001070460 kg m^2
  Hand (wrist to knuckle II of the middle finger):
    length    0.108 H = 0.189 m;  mass 0.006 M = 0.42 kg;  COM 0.506 L = 0.095634 m
    r_g COM   0.297 L = 0.056133 m -> I_yy = I_zz = 0.001323384 kg m^2
    I_xx: no table value; taken as half the transverse one = 0.000661692 kg m^2 (assumption)

  Frames (README "Frames and units"): in the zero pose the arm is horizontal along +x of W, palm
  down; every segment frame has x along the bone (proximal to distal), z up, y to the subject's left.
  Joints and limits (/work/shared/notes/paper.md: elbow 0-140 deg; the experiments use shoulder
  flexion to 135 deg, shoulder rotation to 110 deg, upper-arm roll to 30 deg, forearm roll 0-180 deg):
    shoulder_flexion    axis -y  [-90, 150] deg  (+ raises the arm forward and up)
    shoulder_abduction  axis +z  [-120, 120] deg (horizontal ab/adduction; + swings towards +y)
    shoulder_rotation   axis +x  [-90, 110] deg  (internal/external rotation about the humerus)
    elbow_flexion       axis -y  [0, 140] deg    (+ lifts the forearm)
    forearm_pronation   axis +x  [-30, 180] deg  (0 = palm down, 180 = palm up)
  Limits in rad, rounded outwards at 1e-10 so that the exact angles are admitted:
  150 deg = 2.6179938780, 120 deg = 2.0943951024, 110 deg = 1.9198621772, 140 deg = 2.4434609528,
  180 deg = 3.1415926536, 90 deg = 1.5707963268, 30 deg = 0.5235987756.
  effort/velocity are placeholders required by the URDF schema (not used).
-->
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
    <visual>
      <origin xyz="0.16275 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.045" length="0.3255"/></geometry>
    </visual>
  </link>

  <link name="elbow_link"/>

  <link name="forearm">
    <inertial>
      <origin xyz="0.109865 0 0" rpy="0 0 0"/>
      <mass value="1.12"/>
      <inertia ixx="0.001070460" iyy="0.006712512" izz="0.006712512" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.12775 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.035" length="0.2555"/></geometry>
    </visual>
  </link>

  <link name="hand">
    <inertial>
      <origin xyz="0.095634 0 0" rpy="0 0 0"/>
      <mass value="0.42"/>
      <inertia ixx="0.000661692" iyy="0.001323384" izz="0.001323384" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.0945 0 0" rpy="0 0 0"/>
      <geometry><box size="0.189 0.08 0.025"/></geometry>
    </visual>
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
    <origin xyz="0.3255 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.4434609528" effort="100" velocity="10"/>
  </joint>

  <joint name="forearm_pronation" type="revolute">
    <parent link="elbow_link"/>
    <child link="forearm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5235987756" upper="3.1415926536" effort="100" velocity="10"/>
  </joint>

  <joint name="wrist" type="fixed">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="0.2555 0 0" rpy="0 0 0"/>
  </joint>
</robot>
