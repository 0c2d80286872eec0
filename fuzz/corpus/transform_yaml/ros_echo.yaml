header:
  stamp:
    sec: 1700000000
    nanosec: 0
  frame_id: world
child_frame_id: camera_color_optical_frame
transform:
  translation:
    x: 1.0
    y: 0.0
    z: 0.5
  rotation:
    x: 0.0
    y: 0.0
    z: 0.0
    w: 2.0
