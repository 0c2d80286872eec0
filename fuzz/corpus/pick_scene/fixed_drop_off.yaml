robot: aubo_i5
fruits: fruits.csv
approach: horizontal
pre_pick_offset_m: 0.02
drop_off_m: [0, -0.385, 0.3]
initial_deg: [0, 0, 0, 0, 0, 0]
dwell_s: 10
