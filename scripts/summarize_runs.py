#!/usr/bin/env python3
"""A markdown table of mixing runs (folders of `meniscus mix`), one row each.

    python3 scripts/summarize_runs.py RUN... [--window 1 2]

Columns: the run's last time; the mean RSD over the window [s] (default 1-2 s, both ends
included: samples are matched to within half an interval) and the last RSD; the first time
RSD < 0.3; for wet runs the additive's share of the liquid on its films and (runs since the
column was added) with its bridges split by their transfer ratios, the share in bridges, bridges and wall bridges at the end, and the liquid's drift |total(end) -
total(0)|/total(0); the largest and the median of the sampled largest overlaps, and, where
mixing.csv has `peak_overlap_rel` (runs since it was added), the largest overlap at any step
of the run and the number of sampling intervals whose peak passed 5 %; where it also has the
`peak_*` columns (since they were added), `--peaks` prints, per run, a second table of the
intervals whose peak passed 5 %: when, where (height above the floor, distance from the axis,
angle ahead of the blade behind it) and between which sizes. Standard library only.
"""
import argparse
import csv
import os
import statistics


def rows(path):
    """The rows of a CSV file as numbers (an empty cell, as the peak_* cells of an interval
    with no contact, as None)."""
    with open(path) as f:
        return [{k: float(v) if v != "" else None for k, v in r.items()} for r in csv.DictReader(f)]


def in_window(m, lo, hi):
    """The samples of `m` in [lo, hi] s, each end matched to within half the sampling
    interval (the median spacing of the samples): sample times are sums of whole steps and
    drift from the nominal ones (2 s reads 1.9999995 s), so an exact bound drops the samples
    at the window's ends."""
    t = [r["t_s"] for r in m]
    half = 0.5 * statistics.median(b - a for a, b in zip(t, t[1:])) if len(t) > 1 else 0.0
    return [r for r in m if lo - half < r["t_s"] < hi + half]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--window", nargs=2, type=float, default=[1.0, 2.0], metavar=("FROM_S", "TO_S"))
    ap.add_argument("--peaks", action="store_true", help="also list the intervals whose peak passed 5 %%")
    a = ap.parse_args()
    lo, hi = a.window
    print(f"| run | t_end s | mean RSD {lo:g}-{hi:g} s | last RSD | first RSD<0.3 | additive liquid % "
          "| additive with bridges % | in bridges % | bridges | wall bridges | liquid drift "
          "| max overlap | median max overlap | peak overlap, any step | intervals > 5 % |")
    print("|" + "---|" * 15)
    for run in a.runs:
        m = rows(os.path.join(run, "mixing.csv"))
        mixed = [r for r in m if r["t_s"] > 0]
        win = [r["RSD"] for r in in_window(m, lo, hi)]
        first = next((r["t_s"] for r in mixed if r["RSD"] < 0.3), None)
        over = [r["max_overlap_rel"] for r in m]
        cells = [os.path.basename(os.path.normpath(run)), f"{m[-1]['t_s']:.2f}",
                 f"{statistics.mean(win):.3f}" if win else "", f"{m[-1]['RSD']:.3f}",
                 f"{first:.1f} s" if first is not None else "–"]
        lpath = os.path.join(run, "liquid.csv")
        if os.path.exists(lpath):
            liq = rows(lpath)
            end, start = liq[-1], liq[0]
            drift = abs(end["total_liquid_m3"] - start["total_liquid_m3"]) / start["total_liquid_m3"]
            with_bridges = end.get("liquid_share_additive_with_bridges")
            cells += [f"{100 * end['liquid_share_additive']:.2f}",
                      f"{100 * with_bridges:.2f}" if with_bridges is not None else "–",
                      f"{100 * end['liquid_share_bridges']:.1f}",
                      f"{end['bridges']:.0f}", f"{end['wall_bridges']:.0f}", f"{drift:.0e}"]
        else:
            cells += ["–"] * 6
        cells += [f"{100 * max(over):.1f} %", f"{100 * statistics.median(over):.1f} %"]
        # the intervals between samples (the row at t = 0 closes none)
        peaks = [r["peak_overlap_rel"] for r in mixed if "peak_overlap_rel" in r]
        cells += [f"{100 * max(peaks):.1f} %", f"{sum(p > 0.05 for p in peaks)} of {len(peaks)}"] if peaks else ["–", "–"]
        print("| " + " | ".join(cells) + " |")
    if a.peaks:
        print_peaks(a.runs)


def print_peaks(runs):
    """Per run, the sampling intervals whose largest overlap at any step passed 5 %."""
    for run in runs:
        m = [r for r in rows(os.path.join(run, "mixing.csv"))
             if r["t_s"] > 0 and r.get("peak_t_s") is not None]
        big = [r for r in m if r["peak_overlap_rel"] > 0.05]
        print(f"\n{os.path.basename(os.path.normpath(run))}: {len(big)} of {len(m)} intervals past 5 %")
        if not big:
            continue
        print("| sample t s | peak % | at t s | z mm | r mm | ahead of blade deg | smaller radius mm |")
        print("|" + "---|" * 7)
        for r in big:
            print(f"| {r['t_s']:.2f} | {100 * r['peak_overlap_rel']:.1f} | {r['peak_t_s']:.4f} | "
                  f"{r['peak_z_mm']:.2f} | {r['peak_r_mm']:.2f} | {r['peak_blade_angle_deg']:.0f} | "
                  f"{r['peak_smaller_radius_mm']:.2f} |")


if __name__ == "__main__":
    main()
