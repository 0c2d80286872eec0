#!/usr/bin/env python3
"""Write the generated asymmetric (ATSP) instances that stand in for TSPLIB's ATSP files (not in ../shared/data).

    python3 scripts/gen-atsp.py OUT_DIR [N ...]        (default sizes: 100 171 200 400)

Instance `gatsp<N>.atsp` (TSPLIB TYPE ATSP, EXPLICIT FULL_MATRIX): N points uniform in a 1000 x 1000 square and
d(i, j) = round(|p_i - p_j|) + an independent integer drawn uniformly from 0..200 for each direction, so that the
costs are far from symmetric (as the energy objective's are) but keep a geometric core. The points and the
asymmetric parts come from Python's Mersenne Twister seeded with N (random.Random(N)), whose sequence is the
same on every Python 3 version, so each file is byte-identical wherever it is written; the README's ATSP
figures (issue 13) are measured on these files. Writes each file through a temporary name and a rename.
"""
import math
import os
import random
import sys


def instance(n: int) -> str:
    rng = random.Random(n)
    pts = [(rng.uniform(0, 1000), rng.uniform(0, 1000)) for _ in range(n)]
    rows = []
    for i in range(n):
        row = []
        for j in range(n):
            if i == j:
                row.append(0)
            else:
                d = math.hypot(pts[i][0] - pts[j][0], pts[i][1] - pts[j][1])
                row.append(int(round(d)) + rng.randint(0, 200))
        rows.append(" ".join(str(v) for v in row))
    head = [f"NAME: gatsp{n}", f"TYPE: ATSP",
            f"COMMENT: pickopt scripts/gen-atsp.py: uniform points, round(distance) + U{{0..200}} per direction, seed {n}",
            f"DIMENSION: {n}", "EDGE_WEIGHT_TYPE: EXPLICIT", "EDGE_WEIGHT_FORMAT: FULL_MATRIX", "EDGE_WEIGHT_SECTION"]
    return "\n".join(head + rows + ["EOF", ""])


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print("usage: gen-atsp.py OUT_DIR [N ...]", file=sys.stderr)
        return 2
    out = argv[1]
    sizes = []
    for a in argv[2:] or ["100", "171", "200", "400"]:
        if not a.isdigit() or not 3 <= int(a) <= 5000:
            print(f"gen-atsp.py: size '{a}' is not an integer in [3, 5000]", file=sys.stderr)
            return 2
        sizes.append(int(a))
    os.makedirs(out, exist_ok=True)
    for n in sizes:
        path = os.path.join(out, f"gatsp{n}.atsp")
        tmp = path + f".tmp{os.getpid()}"
        with open(tmp, "w") as f:
            f.write(instance(n))
        os.replace(tmp, path)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
