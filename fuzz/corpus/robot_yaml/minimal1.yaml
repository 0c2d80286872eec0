name: one
convention: modified
dh: [[0, 0, 0, 0.2]]
joints: [{name: q, limits_deg: [-90, 90], max_velocity_rad_s: 1, max_acceleration_rad_s2: 1, rated_power_w: 1, gear_ratio: 1, rotor: {inner_rated_speed_rpm: 1, outer_rated_speed_rpm: 1, life_h: 1}}]
