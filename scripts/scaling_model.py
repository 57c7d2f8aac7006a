#!/usr/bin/env python3
"""A model of a step's cost on P wedge ranks (issue 27, part 5), fitted to measured figures.

Per step, each rank computes its own particles and its ghosts (newton off: every pair of
its particles and ghosts is evaluated), at the measured cost per particle-step and thread,
times the measured load imbalance, and exchanges the ghosts' motion with its two
neighbours (72 bytes per ghost: position, velocity, angular velocity) plus one `any`
reduction; a rebuild every `--rebuild-every` steps adds the full states (112 bytes per
ghost) and a few reductions.

Ghosts per rank do not shrink with P: a wedge has two faces whatever its angle, each with
the particles within h of it (density x h x the face's area, the bed's radial extent times
its height). So the ghost share grows as P and bounds the useful rank count of pure
wedges; the model also refuses wedges narrower than the clearance at the shaft allows.

Inputs: the measured rate of one rank on one thread (particle-steps/s) and the ghosts per
face measured on a bed, a bed to project (particles, vessel scale against the measured
one), a network (latency, bandwidth) and threads per rank.

Usage: python3 scripts/scaling_model.py --rate-1x1 R --ghosts-per-face G [--particles N]
           [--scale S] [--ranks 1 2 4 ...] [--threads T] [--latency-us L] [--bandwidth-GBps B]
           [--steps N] [--axis-clearance-m C] [--halo-m H]

What it leaves out: the wait for the slowest rank beyond the imbalance given (on the
two-core machine the measured halo share, waiting included, was 8-33 %, not the model's
fraction of a per cent), and any contention between ranks sharing a node's memory.
"""
import argparse
import math


def step_time(a, p):
    """Seconds per step on p ranks of a bed of a.particles, and the halo's share."""
    own = a.particles / p
    ghosts = 0.0 if (p == 1 and not a.sector) else 2.0 * a.ghosts_per_face * a.scale ** 2
    imbalance = 1.0 if p == 1 else a.imbalance
    efficiency = a.thread_efficiency if a.threads > 1 else 1.0
    compute = (own + ghosts) * imbalance / (a.rate_1x1 * a.threads * efficiency)
    lat, bw = a.latency_us * 1e-6, a.bandwidth_GBps * 1e9
    motion = 2 * (lat + 72.0 * ghosts / 2 / bw)
    reduce = lat * max(1.0, math.log2(p)) if p > 1 else 0.0
    regroup = (2 * (lat + 112.0 * ghosts / 2 / bw) + 2 * reduce) / a.rebuild_every
    comm = motion + reduce + regroup if p > 1 or a.sector else 0.0
    return compute + comm, comm / (compute + comm), ghosts / own


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rate-1x1", type=float, required=True,
                    help="measured particle-steps/s of one rank on one thread")
    ap.add_argument("--ghosts-per-face", type=float, required=True,
                    help="measured ghosts per wedge face on the measured bed")
    ap.add_argument("--imbalance", type=float, default=1.08,
                    help="largest rank's particles over the mean (scripts/decomposition.py)")
    ap.add_argument("--thread-efficiency", type=float, default=0.9,
                    help="rate per thread at --threads against one thread")
    ap.add_argument("--particles", type=float, default=1e5)
    ap.add_argument("--scale", type=float, default=1.0,
                    help="vessel size against the measured bed's (face area goes as scale^2)")
    ap.add_argument("--sector", action="store_true",
                    help="a periodic sector: one rank has ghosts too (its own, turned)")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32, 64])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--latency-us", type=float, default=1.5)
    ap.add_argument("--bandwidth-GBps", type=float, default=10.0)
    ap.add_argument("--rebuild-every", type=float, default=40.0)
    ap.add_argument("--steps", type=float, default=None,
                    help="steps of the run, for its projected wall time")
    ap.add_argument("--axis-clearance-m", type=float, default=6.46e-3,
                    help="shaft radius + smallest bead radius (the paper scenes': 6.46 mm)")
    ap.add_argument("--halo-m", type=float, default=2.04e-3,
                    help="the halo h = 2 r_max + skin")
    a = ap.parse_args()
    base, _, _ = step_time(a, 1)
    # wedges narrower than 2 asin(h / 2 rho_min) meet particles beyond their neighbours
    rho = a.axis_clearance_m * a.scale
    beta_min = 2 * math.asin(min(1.0, a.halo_m / (2 * rho)))
    most = int(2 * math.pi / beta_min)
    print(f"wedges allowed by the clearance at the shaft ({rho * 1e3:.1f} mm): at most {most}")
    print("ranks,threads,particle_steps_per_s,speedup,efficiency,ghost_share,halo_share,hours,"
          "allowed")
    for p in a.ranks:
        t, halo, ghosts = step_time(a, p)
        rate = a.particles / t
        hours = a.steps * t / 3600 if a.steps else float("nan")
        print(f"{p},{a.threads},{rate:.3e},{base / t:.2f},{base / t / p:.2f},"
              f"{ghosts:.3f},{halo:.3f},{hours:.1f},{'yes' if p <= most else 'no'}")


if __name__ == "__main__":
    main()
