#!/usr/bin/env python3
"""Ratios of meniscus to LIGGGHTS kinetic energies: compare_thermo.py MENISCUS.csv LIGGGHTS (a
LIGGGHTS log with thermo "step atoms ke c_rke cpu", or a CSV step,ke_J,rke_J)."""
import sys
ours = {}
for line in open(sys.argv[1]):
    f = line.strip().split(',')
    if f[0].isdigit(): ours[int(f[0])] = (float(f[1]), float(f[2]), int(f[3]))
lig = {}
for line in open(sys.argv[2]):
    f = line.split()
    if len(f) == 5 and f[0].isdigit() and f[1] == '20000':
        lig[int(f[0])] = (float(f[2]), float(f[3]))
    c = line.strip().split(',')
    if len(c) == 3 and c[0].isdigit():
        lig[int(c[0])] = (float(c[1]), float(c[2]))
steps = sorted(set(ours) & set(lig) - {0})
rk = [ours[s][0]/lig[s][0] for s in steps]
rr = [ours[s][1]/lig[s][1] for s in steps]
late = [i for i, s in enumerate(steps) if s >= 10000]
mean = lambda v: sum(v)/len(v)
print(f"{len(steps)} samples; KE ratio ours/LIGGGHTS: min {min(rk):.3f} max {max(rk):.3f}, mean after 10k steps {mean([rk[i] for i in late]):.3f}")
print(f"rotational KE ratio: min {min(rr):.3f} max {max(rr):.3f}, mean after 10k steps {mean([rr[i] for i in late]):.3f}")
for s in steps[::7]: print(s, f"{ours[s][0]/lig[s][0]:.3f} {ours[s][1]/lig[s][1]:.3f}")
