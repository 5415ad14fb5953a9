#!/usr/bin/env python3
"""Writes N random 7-DoF cases for `sfrida otg --cases` to stdout
(docs/trajectory.md#measured): the distribution of
tests/sim/otg/otg_random_cases.hpp, the three kinds (rest-to-rest, moving
start, moving target) in turn, seeded so the file is the same on every run.

    scripts/make_otg_cases.py 10000 > cases.csv
"""
import random
import sys


def main() -> int:
    if len(sys.argv) != 2 or not sys.argv[1].isdigit() or int(sys.argv[1]) < 1:
        print("usage: make_otg_cases.py N  (N >= 1 cases)", file=sys.stderr)
        return 2
    rng = random.Random(2026)
    n = int(sys.argv[1])
    rows = ["id,dofs,p0,v0,a0,pt,vt,vmax,amax,jmax"]
    for i in range(n):
        cols = [[] for _ in range(8)]
        for _ in range(7):
            vmax, amax, jmax = rng.uniform(0.2, 3), rng.uniform(0.5, 20), rng.uniform(5, 500)
            p0, pt, v0, a0, vt = rng.uniform(-2, 2), rng.uniform(-2, 2), 0.0, 0.0, 0.0
            if i % 3 == 2:
                vt = rng.uniform(-vmax, vmax)
            if i % 3 == 1 or (i % 3 == 2 and rng.random() < 0.5):
                # A moving start that can still stop within the velocity limit.
                while True:
                    v0, a0 = rng.uniform(-vmax, vmax), rng.uniform(-amax, amax)
                    if abs(v0 + a0 * abs(a0) / (2 * jmax)) <= vmax:
                        break
            for c, x in zip(cols, [p0, v0, a0, pt, vt, vmax, amax, jmax]):
                c.append(repr(x))
        rows.append(f"c{i},7," + ",".join(" ".join(c) for c in cols))
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
