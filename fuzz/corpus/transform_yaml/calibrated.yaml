# camera pose in the robot base frame: p_parent = R(rotation) p_child + translation (metres)
header:
  frame_id: "base_link"
child_frame_id: "camera_link"
transform:
  translation:
    x: 0.65900000000000003
    y: -0.249
    z: 0.82999999999999996
  rotation:
    x: 0.12486096238701498
    y: -0.93245838384513402
    z: 0.32144391470779098
    w: 0.10948811102843296
pickopt:
  method: "svd"
  pairs: "20"
  rms_m: "0.0012345678901234568"
