robot: aubo_i5
fruits: fruits.csv
approach: vertical-up
pre_pick_offset_m: 0.1
drop_off_m: none
