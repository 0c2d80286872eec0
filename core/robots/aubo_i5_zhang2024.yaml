# AUBO-i5 exactly as printed in Zhang et al. 2024, Table 1 (joint-2 theta offset +90 deg), for reproducing
# the paper. Relation to aubo_i5: the same arm with joint 2 shifted by 180 deg, i.e.
#   fk_zhang2024(q) == fk_aubo_i5(q + [0, pi, 0, 0, 0, 0]);  at q = 0 this arm hangs downwards.
# Everything else (limits, velocities, powers) is identical to aubo_i5.yaml.
name: aubo_i5_zhang2024
description: AUBO-i5 exactly as printed in Zhang et al. 2024 Table 1 (joint-2 offset +90 deg), for reproduction
convention: modified
analytic_ik: true
reach_m: 0.8865          # AUBO datasheet working radius
# modified D-H rows: [alpha_{i-1} deg, a_{i-1} m, theta offset deg, d_i m]   (Zhang et al. 2024, Table 1)
dh:
  - [0,    0,     180, 0.122]
  - [-90,  0,      90, 0.1215]
  - [180,  0.408,   0, 0]
  - [180,  0.376, -90, 0]
  - [-90,  0,       0, 0.1025]
  - [90,   0,       0, 0.094]
# Limits: +-175 deg (controller default). Velocities from the URDF. Gear ratios from the URDF.
# Accelerations, rated powers and rotor data are ASSUMED (not published): same class as Ma et al.'s
# RoCR6 (rotor life 1000 h, inner/outer rotor 1000/30 rpm, Ma et al. 2023 section 6).
# Jerk limits (max_jerk_rad_s3, for the S-curve motion-time model) are ASSUMED (not published):
# 50 rad/s^3 for the three big joints, 80 rad/s^3 for the wrist.
joints:
  - {name: shoulder_joint, limits_deg: [-175, 175], max_velocity_rad_s: 2.5964, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 121, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: upperArm_joint, limits_deg: [-175, 175], max_velocity_rad_s: 2.5964, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 121, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: foreArm_joint, limits_deg: [-175, 175], max_velocity_rad_s: 2.5964, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 121, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: wrist1_joint, limits_deg: [-175, 175], max_velocity_rad_s: 3.1105, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 100, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: wrist2_joint, limits_deg: [-175, 175], max_velocity_rad_s: 3.1105, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 100, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
  - {name: wrist3_joint, limits_deg: [-175, 175], max_velocity_rad_s: 3.1105, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 100, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000}}
base: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
tool: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
