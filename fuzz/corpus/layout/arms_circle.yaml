plane_height_m: 0.6
robot: aubo_i5
reach: circle
home_deg: [0, 0, 0, 0, 0, 0]
arms:
  - {name: a, base_m: [0, 0, 0], yaw_deg: 0}
  - {name: b, base_m: [1, 0, 0], yaw_deg: 90, robot: rocr6}
