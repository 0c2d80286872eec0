header: {frame_id: "base"}
child_frame_id: "cam \"left\""
transform:
  translation: {x: 0.1, y: 0.2, z: 0.3}
  rotation: {x: 0, y: 0, z: 0.70710678118654757, w: 0.70710678118654757}
pickopt:
  method: "affine-ls"
  # affine-ls: the raw 3x3 block (row-major); `pickopt transform` applies it instead of the rotation
  affine_matrix: [0.001, -1.0, 0, 1.0, 0.002, 0, 0, 0, 0.999]
