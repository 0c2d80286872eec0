plane_height_m: 0.6
robot: aubo_i5
approach: vertical-up
pre_pick_offset_m: 0.1
row: {arms: 2, spacing_m: 1.0}
