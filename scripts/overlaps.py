#!/usr/bin/env python3
"""Where the largest particle-particle overlaps of a mixing run sit.

Reads the particle frames of a run (`RUN/vtk/particles_*.vtk`, written by `meniscus mix`) and,
for each frame, prints the overlaps above a threshold (relative to the smaller radius, as
`mixing.csv`'s `max_overlap_rel`): the species of the pair, the height of the contact above
the floor and its distance from the axis [mm], and the pair's approach speed [m/s].

    python3 scripts/overlaps.py RUN [--above 0.03] [--blade-top-mm 4.8]

Needs numpy. Brute force over all pairs per frame (6,400 particles: a few seconds).
"""
import argparse
import glob
import os

import numpy as np


def read_frame(path):
    with open(path) as f:
        lines = f.read().split("\n")
    k = next(i for i, l in enumerate(lines) if l.startswith("POINTS"))
    n = int(lines[k].split()[1])
    pos = np.array([[float(x) for x in l.split()] for l in lines[k + 1:k + 1 + n]])

    def block(name, width):
        i = next(i for i, l in enumerate(lines) if l.split()[:2] in (["SCALARS", name], ["VECTORS", name]))
        start = i + (2 if lines[i].startswith("SCALARS") else 1)
        rows = [[float(x) for x in l.split()] for l in lines[start:start + n]]
        return np.array(rows).reshape(n, width)

    return pos, block("radius", 1)[:, 0], block("type", 1)[:, 0].astype(int), block("velocity", 3)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--above", type=float, default=0.03, help="overlap threshold, relative to the smaller radius")
    ap.add_argument("--blade-top-mm", type=float, default=None, help="count contacts below this height [mm] apart")
    a = ap.parse_args()
    names = {0: "filler", 1: "additive"}
    for path in sorted(glob.glob(os.path.join(a.run, "vtk", "particles_*.vtk"))):
        pos, r, kind, vel = read_frame(path)
        n = len(r)
        rows = []
        for i in range(n - 1):
            d = pos[i + 1:] - pos[i]
            dist = np.sqrt((d * d).sum(axis=1))
            rmin = np.minimum(r[i], r[i + 1:])
            rel = (r[i] + r[i + 1:] - dist) / rmin
            for j in np.nonzero(rel > a.above)[0]:
                jj = i + 1 + j
                c = pos[i] + d[j] * r[i] / (r[i] + r[jj])
                approach = -np.dot(vel[jj] - vel[i], d[j]) / dist[j]
                rows.append((rel[j], names.get(kind[i], kind[i]), names.get(kind[jj], kind[jj]),
                             c[2] * 1e3, np.hypot(c[0], c[1]) * 1e3, approach))
        rows.sort(reverse=True)
        print(f"{os.path.basename(path)}: {len(rows)} overlaps above {a.above:.0%}")
        if a.blade_top_mm is not None and rows:
            low = sum(1 for x in rows if x[3] <= a.blade_top_mm)
            print(f"  {low} of them below {a.blade_top_mm} mm (the blades' layer)")
        for rel, ki, kj, z, rho, v in rows[:8]:
            print(f"  {rel:6.2%}  {ki}-{kj}  z {z:6.2f} mm  r {rho:6.2f} mm  approach {v:+.3f} m/s")


if __name__ == "__main__":
    main()
