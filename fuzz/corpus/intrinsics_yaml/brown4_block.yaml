width: 848
height: 480
fx: 421.2
fy: 421.2
cx: 424
cy: 237.5
distortion:
  - -0.055
  - 0.065
  - 0
  - 0.0002
