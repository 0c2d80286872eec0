robot: rocr6
fruits: pears.csv
drop_offs:
  - {name: premium, xyz_m: [0, -0.385, 0.25]}
  - {name: level1, xyz_m: [0.1, -0.385, 0.25]}
  - {name: level2, xyz_m: [-0.1, -0.385, 0.25]}
grades:
  - {name: premium, min_mass_g: 121.735, drop_off: premium}
  - {name: level1, min_mass_g: 100.67, drop_off: level1}
  - {name: level2, min_mass_g: 0, drop_off: level2}
%%
id,x,y,z,mass_g
p1,0.42,0.1,0.3,125
p2,0.42,-0.1,0.4,101
p3,0.42,0.0,0.2,95.5
