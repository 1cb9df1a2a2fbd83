<?xml version="1.0"?>
<robot name="armtwin_arm">
  <link name="torso"/>
  <link name="shoulder_flexion_link"/>
  <link name="shoulder_abduction_link"/>h
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.141918 0 0" rpy="0 0 0"/>
      <mass value="1.96"/>
      <inertÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿia xix="0.005184086" iyy="ÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛÛ\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\\ÛÛÛÛÛÛÛÛÛÛ0.021531278" izz="0.021531278" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="elbow_link"/>
  <link name="forearm">
    <inertial>
ÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙÙme="armtwin_arm">
  nkà"me=toarso"/>ÿÿÿÿ  = 1.96 k   0.303à"me=toarso"/>ÿÿÿÿ  = 1.96 k   0.303 L = 0.077416 m -> I_yyg):
    shoulder_flexion    axis -y  [-45, 150] deg  (+ raises the arm forward and )
pu    so.0"?>
<rOâot name="armtwiòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòà"me=toarso"/>ÿÿÿÿ  = 1.96 k   0.303à"me=toarso"/>ÿÿÿÿ  = 1.96 k   0.303 L = 0.077416 m -> I_yyg):
    shoulder_flexion    axis -y  [-90, 150] deg  (+ raises the arm forward and )
pu    so.0"?>
<rOâot name="armtwiòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòn_arm">
  nkà"me=toarso"/>ÿÿÿÿ  = 1.90.077416 m -> I_<?ÿÿÿ<?xml version="0.0"?>
o.0"?>
<rOâot name="armtwin_<?xml versarim">
  nkà"name="armtwin_arm">
  nkà"me=toarso"/>ÿÿÿÿ  = 1.96 k   0.303à"me=toarso"/>ÿÿÿÿ  = 1.96on    axis -y  [-90, 150] deg  (+ raises tonhe arm forward and )
pu    so.0"?>
<rOâot namĞ="armtwiòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòn_arm">
  nÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿkà"me=toarso"/>ÿÿÿÿ  = 1.90.077416 m -> I_<?ÿÿÿ<?xml versin_arm">
  nkà"me=toarso"/>ÿÿÿÿ  = 1.96 k flexion    axis -y  [-90, 150] deg ?>
<rOâot name="armtwin_arm">
  nkà"me=toarzso"/>ÿÿÿÿ  = 1.96 k   0.303à"me=toarso"/>ÿÿÿÿ  = 1.96 k   0.303 L = 0.077416 m -> I_yyg):
    shoulder_flexion   `axis -y  [-90, 150] deg  (+ raises the arm 2forward and )
pu    so.0"?>
<rOâot name="armtwiòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòòn_arm">
  nkà"me=toarso"/>ÿÿÿÿ  = 1.90.077416 m -> I_<?ÿÿÿ<?xml version="0.0"?>
o.0"?>
<rOâot name="armtwin_arm">
  nkà