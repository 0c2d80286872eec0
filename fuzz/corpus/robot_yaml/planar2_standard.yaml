# two-link planar arm, standard D-H, block style
name: planar2
description: "two-link planar test arm"
convention: standard
analytic_ik: false
reach_m: 0.75
dh:
  - [0, 0.4, 0, 0.1]
  - [0, 0.35, 0, 0]
joints:
  - name: j1
    limits_deg: [-170, 170]
    max_velocity_rad_s: 3.14
    max_acceleration_rad_s2: 12
    rated_power_w: 150
    gear_ratio: 100
    rotor: {inner_rated_speed_rpm: 3000, outer_rated_speed_rpm: 30, life_h: 6000}
  - name: j2
    limits_deg: [-120.5, 120.5]
    max_velocity_rad_s: 3.14
    max_acceleration_rad_s2: 12
    rated_power_w: 100
    gear_ratio: 80
    rotor:
      inner_rated_speed_rpm: 3000
      outer_rated_speed_rpm: 37.5
      life_h: 6000
base: {xyz_m: [0.1, -0.2, 0.5], rpy_deg: [0, 0, 90]}
tool:
  xyz_m: [0, 0, 0.12]
  rpy_deg: [180, 0, 0]
