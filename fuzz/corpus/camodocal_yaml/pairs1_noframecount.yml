%YAML:1.0
T1_0: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0.5, 0., 1., 0., 0., 0., 0., 1., 0.25, 0., 0., 0., 1. ]
T2_0: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 0., -1., 0., 0.1, 1., 0., 0., 0.2, 0., 0., 1., 0.9, 0., 0., 0., 1. ]
