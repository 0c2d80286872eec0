# AUBO-i5 in AUBO's own joint convention (shared/data/robots/aubo_i5.urdf, dh_type modified):
# base z up, origin on the mounting face, flange = wrist3_Link, no tool.
# At q = 0 the arm points straight up and the flange is at (0, -0.2155, 1.0085) m.
# This is Zhang et al. 2024 Table 1 with the joint-2 theta offset -90 deg (the paper prints +90 deg,
# which is the same arm with q2 shifted by 180 deg; see aubo_i5_zhang2024.yaml).
name: aubo_i5
description: AUBO-i5 collaborative arm, AUBO joint convention (URDF-verified), flange without tool
convention: modified
analytic_ik: true
reach_m: 0.8865          # AUBO datasheet working radius
# modified D-H rows: [alpha_{i-1} deg, a_{i-1} m, theta offset deg, d_i m]   (Zhang et al. 2024, Table 1)
dh:
  - [0,    0,     180, 0.122]
  - [-90,  0,     -90, 0.1215]
  - [180,  0.408,   0, 0]
  - [180,  0.376, -90, 0]
  - [-90,  0,       0, 0.1025]
  - [90,   0,       0, 0.094]
# Limits: +-175 deg (controller default). Velocities from the URDF. Gear ratios from the URDF.
# Accelerations, rated powers and rotor data are ASSUMED (not published): same class as Ma et al.'s
# RoCR6 (rotor life 1000 h, inner/outer rotor 1000/30 rpm, Ma et al. 2023 section 6).
# Jerk limits (max_jerk_rad_s3, for the S-curve motion-time model) are ASSUMED (not published):
# 50 rad/s^3 for the three big joints, 80 rad/s^3 for the wrist.
# link: the mass properties of AUBO's URDF <inertial> tags (mass, COM, inertia about the COM). AUBO's link frames
# coincide with the modified D-H frames of this table (transforming the URDF values by F_i(D-H)^-1 F_i(URDF) at
# q = 0 left them unchanged), so the numbers are AUBO's; tests/energy/test_dynamics.cpp checks the gravity torques
# and the full inverse dynamics against the URDF chain (1e-9 Nm).
# motor: from the URDF's <property ratio motor_constant inertia> tags, whose units AUBO does not document.
# ASSUMED: motor_constant is the output-side torque constant in Nm/A (8.72 for the 121:1 joints, 7.092 for the
# 101:1 wrist), so the motor-side K here is motor_constant / ratio (8.72 / 121, 7.092 / 101); `inertia` is the
# motor-side rotor inertia in kg cm^2 (2.027236783 and 0.219280696), here in kg m^2.
# Winding resistances are ASSUMED (not published): 0.4 ohm (big joints), 1.2 ohm (wrist), typical of 48 V
# frameless servo motors of this size. Friction is not modelled (no data: coulomb_nm, viscous_nm_s = 0).
# rotor.rated_torque_nm (T_N of the gear rating rule, energy/wear.hpp): the URDF's <limit effort> (133 Nm for the
# 121:1 joints, 13.5 Nm for the wrist). ASSUMED: that AUBO's effort is the reducer's rated output torque (the file
# also gives start_stop 207 / 34 Nm, which matches a strain-wave gear's repeated peak torque of that size); the
# catalogue rated torque of AUBO's reducers is not published.
joints:
  - {name: shoulder_joint, limits_deg: [-175, 175], max_velocity_rad_s: 2.5964, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 121, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 133},
     link: {mass_kg: 4.848581, com_m: [-0.00001, 0.001807, -0.013854], inertia_kg_m2: [0.011842, 0, 0.000004, 0.0118, -0.000103, 0.008103]},
     motor: {torque_constant_nm_a: 0.0720661157025, resistance_ohm: 0.4, rotor_inertia_kg_m2: 2.027236783e-4}}
  - {name: upperArm_joint, limits_deg: [-175, 175], max_velocity_rad_s: 2.5964, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 121, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 133},
     link: {mass_kg: 10.836261, com_m: [0.2040, 0, 0.006603], inertia_kg_m2: [0.026024, 0.00002, 0, 0.432805, 0, 0.425155]},
     motor: {torque_constant_nm_a: 0.0720661157025, resistance_ohm: 0.4, rotor_inertia_kg_m2: 2.027236783e-4}}
  - {name: foreArm_joint, limits_deg: [-175, 175], max_velocity_rad_s: 2.5964, max_acceleration_rad_s2: 8.0, max_jerk_rad_s3: 50,
     rated_power_w: 200, gear_ratio: 121, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 133},
     link: {mass_kg: 2.849168, com_m: [0.264626, -0.00002, 0.093611], inertia_kg_m2: [0.003634, 0.000007, 0.000168, 0.065327, 0.000002, 0.064676]},
     motor: {torque_constant_nm_a: 0.0720661157025, resistance_ohm: 0.4, rotor_inertia_kg_m2: 2.027236783e-4}}
  - {name: wrist1_joint, limits_deg: [-175, 175], max_velocity_rad_s: 3.1105, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 100, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 13.5},
     link: {mass_kg: 1.628022, com_m: [0.000038, 0.011278, -0.001539], inertia_kg_m2: [0.001951, 0.000003, 0.000001, 0.001154, -0.000042, 0.001931]},
     motor: {torque_constant_nm_a: 0.0702178217822, resistance_ohm: 1.2, rotor_inertia_kg_m2: 2.19280696e-5}}
  - {name: wrist2_joint, limits_deg: [-175, 175], max_velocity_rad_s: 3.1105, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 100, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 13.5},
     link: {mass_kg: 1.628022, com_m: [-0.000038, -0.011278, -0.001539], inertia_kg_m2: [0.001951, 0.000003, -0.000001, 0.001154, 0.000042, 0.001931]},
     motor: {torque_constant_nm_a: 0.0702178217822, resistance_ohm: 1.2, rotor_inertia_kg_m2: 2.19280696e-5}}
  - {name: wrist3_joint, limits_deg: [-175, 175], max_velocity_rad_s: 3.1105, max_acceleration_rad_s2: 10.0, max_jerk_rad_s3: 80,
     rated_power_w: 100, gear_ratio: 101, rotor: {inner_rated_speed_rpm: 1000, outer_rated_speed_rpm: 30, life_h: 1000, rated_torque_nm: 13.5},
     link: {mass_kg: 0.1978, com_m: [0.000022, 0.0006, -0.017081], inertia_kg_m2: [0.000118, 0, 0, 0.000112, 0.000001, 0.000184]},
     motor: {torque_constant_nm_a: 0.0702178217822, resistance_ohm: 1.2, rotor_inertia_kg_m2: 2.19280696e-5}}
# Electronics power while the arm is on: ASSUMED 46 W (not published for the AUBO-i5; Ma et al. 2023's three
# measured energy rows imply about 46 W for their RoCR6, an arm of the same class). Payload: none by default.
idle_power_w: 46
payload_kg: 0
base: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
tool: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
