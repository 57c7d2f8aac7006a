#!/usr/bin/env python3
"""Load balance and halo of domain decompositions of a real bed (issue 27, part 1).

For a bed of spheres (a CSV with radius_m, x_m, y_m, z_m, as the benchmark's bed20k.csv)
and each rank count, cuts the vessel (a cylinder about z) into
  wedges  equal angles about the axis (what `meniscus` ranks use),
  x-slabs equal widths across the vessel,
  z-slabs layers of equal counts (cut at the quantiles of height: a few beads thrown
          far above the bed would leave equal heights nearly empty),
  rcb     recursive coordinate bisection: each part halved at the median of its longer
          side (x or y), equal counts by construction,
and prints, per decomposition, the imbalance (largest part's particles over the mean) and
the ghosts (particles of other parts within the halo h = 2 r_max + skin of a part, as a
share of the part's own particles; the largest over the parts).

Usage: python3 scripts/decomposition.py BED.csv [--ranks 2 4 8] [--skin-m 2e-4]
           [--vessel-radius-m 0.0557]
"""
import argparse
import csv
import math


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [(float(r["x_m"]), float(r["y_m"]), float(r["z_m"]), float(r["radius_m"]))
            for r in rows]


def wedge_parts(bed, n):
    beta = 2 * math.pi / n
    parts = [int((math.atan2(y, x) % (2 * math.pi)) // beta) % n for x, y, _, _ in bed]

    def dist(p, k):
        x, y = p[0], p[1]
        th = math.atan2(y, x) % (2 * math.pi)
        lo, hi = k * beta, (k + 1) * beta
        if lo <= th < hi:
            return 0.0
        best = math.inf
        for phi in (lo, hi):
            c, s = math.cos(phi), math.sin(phi)
            along = x * c + y * s
            best = min(best, abs(x * s - y * c) if along >= 0 else math.hypot(x, y))
        return best
    return parts, dist


def slab_parts(bed, n, axis, lo, hi):
    w = (hi - lo) / n
    parts = [min(n - 1, max(0, int((p[axis] - lo) // w))) for p in bed]

    def dist(p, k):
        a, b = lo + k * w, lo + (k + 1) * w
        v = p[axis]
        return max(a - v, v - b, 0.0)
    return parts, dist


def layer_parts(bed, n):
    zs = sorted(p[2] for p in bed)
    cuts = [-math.inf] + [zs[len(zs) * k // n] for k in range(1, n)] + [math.inf]
    parts = [max(k for k in range(n) if cuts[k] <= p[2]) for p in bed]

    def dist(p, k):
        return max(cuts[k] - p[2], p[2] - cuts[k + 1], 0.0)
    return parts, dist


def rcb_parts(bed, n):
    boxes = [(list(range(len(bed))), [-math.inf, math.inf, -math.inf, math.inf])]
    while len(boxes) < n:
        boxes.sort(key=lambda b: -len(b[0]))
        idx, box = boxes.pop(0)
        xs = [bed[i][0] for i in idx]
        ys = [bed[i][1] for i in idx]
        axis = 0 if max(xs) - min(xs) >= max(ys) - min(ys) else 1
        idx.sort(key=lambda i: bed[i][axis])
        half = len(idx) // 2
        cut = 0.5 * (bed[idx[half - 1]][axis] + bed[idx[half]][axis])
        a, b = list(box), list(box)
        a[2 * axis + 1] = cut
        b[2 * axis] = cut
        boxes += [(idx[:half], a), (idx[half:], b)]
    parts = [0] * len(bed)
    for k, (idx, _) in enumerate(boxes):
        for i in idx:
            parts[i] = k
    regions = [b for _, b in boxes]

    def dist(p, k):
        x0, x1, y0, y1 = regions[k]
        dx = max(x0 - p[0], p[0] - x1, 0.0)
        dy = max(y0 - p[1], p[1] - y1, 0.0)
        return math.hypot(dx, dy)
    return parts, dist


def measure(bed, parts, dist, n, h):
    own = [0] * n
    for k in parts:
        own[k] += 1
    ghosts = [0] * n
    for p, home in zip(bed, parts):
        for k in range(n):
            if k != home and dist(p, k) <= h:
                ghosts[k] += 1
    mean = len(bed) / n
    return max(own) / mean, max(g / max(o, 1) for g, o in zip(ghosts, own))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bed")
    ap.add_argument("--ranks", type=int, nargs="+", default=[2, 4, 8])
    ap.add_argument("--skin-m", type=float, default=2e-4)
    ap.add_argument("--vessel-radius-m", type=float, default=0.0557)
    a = ap.parse_args()
    bed = read(a.bed)
    h = 2 * max(p[3] for p in bed) + a.skin_m
    print(f"{len(bed)} particles, halo h = {h * 1e3:.3f} mm")
    print("decomposition,ranks,imbalance_max_over_mean,ghosts_max_share")
    for n in a.ranks:
        cuts = {
            "wedges": wedge_parts(bed, n),
            "x-slabs": slab_parts(bed, n, 0, -a.vessel_radius_m, a.vessel_radius_m),
            "z-slabs": layer_parts(bed, n),
            "rcb": rcb_parts(bed, n),
        }
        for name, (parts, dist) in cuts.items():
            imb, gh = measure(bed, parts, dist, n, h)
            print(f"{name},{n},{imb:.3f},{gh:.3f}")


if __name__ == "__main__":
    main()
