#!/usr/bin/env python3
"""Statistics of `meniscus mix` runs of one scene as a periodic sector and as the whole vessel
(issue 26): kinetic energy and contacts per simulated particle, and the RSD, at each sample and
averaged over a window, with the seed-to-seed spread of each kind.

    python3 scripts/sector_vs_whole.py RUN... [--window FROM_S TO_S]

Each RUN is a run folder (its scene.toml says whether it is a sector, vessel.sector_deg < 360,
and how many particles it simulates). Prints markdown tables.
"""
import csv
import math
import sys
import tomllib
from pathlib import Path


def simulated(scene: dict) -> tuple[str, int]:
    """The kind ("sector 120°" or "whole") and the particles a run simulates."""
    deg = scene["vessel"].get("sector_deg", 360.0)
    copies = round(360.0 / deg)
    n = sum(round(s["count"] / copies) for s in scene["species"])
    return ("whole" if copies == 1 else f"sector {deg:g}°"), n


def load(run: Path) -> tuple[str, int, list[dict]]:
    scene = tomllib.loads((run / "scene.toml").read_text())
    kind, n = simulated(scene)
    with open(run / "mixing.csv", newline="") as f:
        rows = [{k: float(v) for k, v in r.items() if v not in ("", None)} for r in csv.DictReader(f)]
    return kind, n, rows


def mean_sd(xs: list[float]) -> tuple[float, float]:
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else float("nan")
    return m, sd


def main(argv: list[str]) -> None:
    window = (0.1, math.inf)
    if "--window" in argv:
        i = argv.index("--window")
        window = (float(argv[i + 1]), float(argv[i + 2]))
        argv = argv[:i] + argv[i + 3 :]
    runs = [(Path(a).name, *load(Path(a))) for a in argv]
    dt_sample = min(r[3][1]["t_s"] - r[3][0]["t_s"] for r in runs)
    lo, hi = window[0] - 0.5 * dt_sample, window[1] + 0.5 * dt_sample
    print(f"| run | kind | particles | KE per particle [J] | contacts per particle | mean RSD | samples in {window[0]:g}–{window[1]:g} s |")
    print("|---|---|---|---|---|---|---|")
    per_kind: dict[str, list[tuple[float, float, float]]] = {}
    for name, kind, n, rows in runs:
        w = [r for r in rows if lo <= r["t_s"] <= hi]
        ke = sum(r["kinetic_energy_J"] for r in w) / len(w) / n
        c = sum(r["contacts"] for r in w) / len(w) / n
        rsd = sum(r["RSD"] for r in w) / len(w)
        per_kind.setdefault(kind, []).append((ke, c, rsd))
        print(f"| {name} | {kind} | {n} | {ke:.3e} | {c:.3f} | {rsd:.3f} | {len(w)} |")
    print()
    print("| kind | runs | KE per particle [J], mean ± sd | contacts per particle | mean RSD |")
    print("|---|---|---|---|---|")
    for kind, xs in per_kind.items():
        cols = [mean_sd([x[k] for x in xs]) for k in range(3)]
        print(
            f"| {kind} | {len(xs)} | {cols[0][0]:.3e} ± {cols[0][1]:.1e} | "
            f"{cols[1][0]:.3f} ± {cols[1][1]:.3f} | {cols[2][0]:.3f} ± {cols[2][1]:.3f} |"
        )
    print()
    times = [r["t_s"] for r in runs[0][3]]
    print("| t [s] | " + " | ".join(f"RSD {r[0]}" for r in runs) + " |")
    print("|---|" + "---|" * len(runs))
    for k, t in enumerate(times):
        vals = [f"{r[3][k]['RSD']:.3f}" if k < len(r[3]) else "" for r in runs]
        print(f"| {t:.2f} | " + " | ".join(vals) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
