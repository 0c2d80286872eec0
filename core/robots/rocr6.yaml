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
# link and motor data are ASSUMED (nothing published): the AUBO-i5's URDF inertials scaled to this smaller
# UR-like arm (masses about 0.8x, centres of mass in the same D-H frames at the same fractions of the links),
# and motors like the AUBO-i5's (motor-side K 0.07 Nm/A, 0.4 / 1.2 ohm, rotor 1.5e-4 / 2e-5 kg m^2); no friction.
# rotor.rated_torque_nm is ASSUMED (not published): 100 Nm (joints 1-2), 60 Nm (joint 3), 13.5 Nm (wrist), the
# AUBO-i5's wrist value and big-joint values scaled down with the rated powers (200, 200, 118 W).
joints:
  - {name: joint1, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 100},
     link: {mass_kg: 4.0, com_m: [0, 0.0015, -0.011], inertia_kg_m2: [0.0085, 0, 0, 0.0085, 0, 0.006]},
     motor: {torque_constant_nm_a: 0.07, resistance_ohm: 0.4, rotor_inertia_kg_m2: 1.5e-4}}
  - {name: joint2, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 100},
     link: {mass_kg: 8.5, com_m: [0.165, 0, 0.005], inertia_kg_m2: [0.018, 0, 0, 0.25, 0, 0.245]},
     motor: {torque_constant_nm_a: 0.07, resistance_ohm: 0.4, rotor_inertia_kg_m2: 1.5e-4}}
  - {name: joint3, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 118, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 60},
     link: {mass_kg: 2.3, com_m: [0.205, 0, 0.077], inertia_kg_m2: [0.0025, 0, 0, 0.036, 0, 0.035]},
     motor: {torque_constant_nm_a: 0.07, resistance_ohm: 0.4, rotor_inertia_kg_m2: 1.5e-4}}
  - {name: joint4, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 59, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 13.5},
     link: {mass_kg: 1.3, com_m: [0, 0.009, -0.0012], inertia_kg_m2: [0.0012, 0, 0, 0.0008, 0, 0.0012]},
     motor: {torque_constant_nm_a: 0.07, resistance_ohm: 1.2, rotor_inertia_kg_m2: 2.0e-5}}
  - {name: joint5, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 59, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 13.5},
     link: {mass_kg: 1.3, com_m: [0, -0.009, -0.0012], inertia_kg_m2: [0.0012, 0, 0, 0.0008, 0, 0.0012]},
     motor: {torque_constant_nm_a: 0.07, resistance_ohm: 1.2, rotor_inertia_kg_m2: 2.0e-5}}
  - {name: joint6, limits_deg: [-175, 175], max_velocity_rad_s: 3.1416, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 59, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 13.5},
     link: {mass_kg: 0.18, com_m: [0, 0, -0.012], inertia_kg_m2: [0.00008, 0, 0, 0.00008, 0, 0.00012]},
     motor: {torque_constant_nm_a: 0.07, resistance_ohm: 1.2, rotor_inertia_kg_m2: 2.0e-5}}
# Electronics power while the arm is on: ASSUMED 46 W, what Ma et al. 2023's three measured energy rows imply.
idle_power_w: 46
payload_kg: 0
base: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
tool: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
