#!/usr/bin/env python3
"""Writes zhang2024_pairs_synthetic.csv: 20 eye-to-hand point pairs in the setting of Zhang et al. 2024 section 3.3
(a fixed camera looking at the picking plane; the arm touches 20 marker positions), from a known camera pose.
Camera points: 20 positions in a 0.6 x 0.5 m patch at 0.7-1.1 m depth; base points: R p_cam + t plus isotropic
Gaussian noise of sigma 1 mm per axis (a depth camera's error at this range); pair 13 carries a 12 mm error in x
(a mis-touched marker), the outlier a robust method should find. Seeded: the file is reproducible.
The camera pose: R = Rz(90 deg) Rx(-120 deg) (looking forward and down), t = (0.65, -0.10, 1.35) m.
Usage: python3 make_pairs.py > zhang2024_pairs_synthetic.csv (standard library only)."""
import math
import random

rng = random.Random(2024)
cz, sz = math.cos(math.radians(90)), math.sin(math.radians(90))
cx, sx = math.cos(math.radians(-120)), math.sin(math.radians(-120))
rz = [[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]
rx = [[1, 0, 0], [0, cx, -sx], [0, sx, cx]]
r = [[sum(rz[i][k] * rx[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
t = [0.65, -0.10, 1.35]
print("cx,cy,cz,bx,by,bz")
for i in range(20):
    p = [rng.uniform(-0.3, 0.3), rng.uniform(-0.25, 0.25), rng.uniform(0.7, 1.1)]
    b = [sum(r[k][j] * p[j] for j in range(3)) + t[k] + rng.gauss(0, 0.001) for k in range(3)]
    if i == 12:
        b[0] += 0.012
    print(",".join(f"{v:.6f}" for v in p + b))
