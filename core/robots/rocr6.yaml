# RoCR6, the six-axis arm of Ma et al. 2023 (section 2.3, Table 3).
# Published: rated joint powers 200, 200, 118, 59, 59, 59 W (RJSII-17 / RJSII-14 / RJS14S modules),
# a 720 mm spherical workspace radius and a sum of link lengths L = 980 mm (Ma eqs. 1-2).
# ASSUMED here (not published): the geometry. We give it the UR-like layout of the AUBO-i5
# (three parallel middle axes, same D-H pattern, so the closed-form IK applies) with link lengths chosen
# so that sum(a_i + d_i) = 0.980 m and the Monte Carlo reach is about 0.72 m. Velocities, accelerations,
# gear ratios and limits are ASSUMED as well; the rotor data are Ma's (life 1000 h, inner 1000 rpm, outer 30 rpm).
name: rocr6
description: RoCR6 (Ma et al. 2023) with an assumed UR-like geometry consistent with L = 980 mm and 720 mm reach
convention: modified
analytic_ik: true
reach_m: 0.72
# modified D-H rows: [alpha_{i-1} deg, a_{i-1} m, theta offset deg, d_i m]
dh:
  - [0,    0,      180, 0.130]
  - [-90,  0,      -90, 0.100]
  - [180,  0.330,    0, 0]
  - [180,  0.290,  -90, 0]
  - [-90,  0,        0, 0.075]
  - [90,   0,        0, 0.055]
# Jerk limits (max_jerk_rad_s3, for the S-curve motion-time model) are ASSUMED (not published):
# 50 rad/s^3 for the three big joints, 80 rad/s^3 for the wrist.
joints:
  - {name: joint1, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: joint2, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: joint3, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 118, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: joint4, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 59, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: joint5, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 59, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: joint6, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 59, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
base: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
tool: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
