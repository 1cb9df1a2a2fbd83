<?xml yyg):
    shoulder_flexion    axis -y  [-90, 150] deg  (+ raises the arm forward and )
pu    so.0"?>
<rOвot name="armtwiтттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттn_arm">
  nkаЋ"me=toarso"/>яяяя  = 1.90.077416 m -> I_<?яяя<?xml version="0.0"?>
o.0"?>
<rOвot name="armtwin_arm">
  nkаЋ"name="armtwin_arm">
  nkаЋ"me=toarso"/>яяяя  = 1.96 k   0.303аЋ"me=toarso"/>яяяя  = 1.96on    axis -y  [-90, 150] deg  (+ raises the arm forward and )
pu    so.0"?>
<rOвot namР="armtwiтттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттттn_arm">
  versio.=1n"0"?Вхђhоя