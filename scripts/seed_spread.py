#!/usr/bin/env python3
"""Statistics of groups of `meniscus mix` runs with their seed-to-seed spread: a scene as a
periodic sector and as the whole vessel (issue 26), or on MPI ranks and on threads (issue 27).
Kinetic energy and contacts per simulated particle and the RSD, at each sample and averaged
over a window, and for wet runs the bridges per particle, the additive's share of the liquid
(its films alone, and with its bridges' shares) and the liquid's worst balance.

    python3 scripts/seed_spread.py [KIND=]RUN... [--window FROM_S TO_S]

Each RUN is a run folder. Its scene.toml says how many particles it simulates and, unless the
argument names its KIND (`ranks=runs/r-s1`), whether it is a sector (vessel.sector_deg < 360)
or the whole vessel. Prints markdown tables.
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


def series(path: Path) -> list[dict]:
    """A run's time series (`mixing.csv` or `liquid.csv`) as rows of numbers; none if absent."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in r.items() if v not in ("", None)} for r in csv.DictReader(f)]


def load(arg: str) -> tuple[str, str, int, list[dict], list[dict]]:
    """A run's name, kind, simulated particles, mixing and liquid series."""
    label, _, folder = arg.rpartition("=")
    run = Path(folder)
    scene = tomllib.loads((run / "scene.toml").read_text())
    kind, n = simulated(scene)
    return run.name, label or kind, n, series(run / "mixing.csv"), series(run / "liquid.csv")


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
    runs = [load(a) for a in argv]
    dt_sample = min(r[3][1]["t_s"] - r[3][0]["t_s"] for r in runs)
    lo, hi = window[0] - 0.5 * dt_sample, window[1] + 0.5 * dt_sample
    wet = all(r[4] for r in runs)
    names = ["KE per particle [J]", "contacts per particle", "mean RSD"]
    if wet:
        names += ["bridges per particle", "additive's films [%]", "additive with bridges [%]",
                  "worst liquid balance"]
    print(f"| run | kind | particles | " + " | ".join(names) + f" | samples in {window[0]:g}–{window[1]:g} s |")
    print("|---|---|---|" + "---|" * (len(names) + 1))
    per_kind: dict[str, list[list[float]]] = {}
    for name, kind, n, rows, liquid in runs:
        w = [r for r in rows if lo <= r["t_s"] <= hi]
        mean = lambda rs, k: sum(r[k] for r in rs) / len(rs)
        x = [mean(w, "kinetic_energy_J") / n, mean(w, "contacts") / n, mean(w, "RSD")]
        if wet:
            lw = [r for r in liquid if lo <= r["t_s"] <= hi]
            x += [
                mean(lw, "bridges") / n,
                100 * mean(lw, "liquid_share_additive"),
                100 * mean(lw, "liquid_share_additive_with_bridges"),
                max(abs(r.get("liquid_balance_rel", math.nan)) for r in liquid),
            ]
        per_kind.setdefault(kind, []).append(x)
        print(f"| {name} | {kind} | {n} | " + " | ".join(f"{v:.4g}" for v in x) + f" | {len(w)} |")
    print()
    print("| kind | runs | " + " | ".join(f"{c}, mean ± sd" for c in names) + " |")
    print("|---|---|" + "---|" * len(names))
    for kind, xs in per_kind.items():
        cols = [mean_sd([x[k] for x in xs]) for k in range(len(names))]
        print(f"| {kind} | {len(xs)} | " + " | ".join(f"{m:.4g} ± {sd:.2g}" for m, sd in cols) + " |")
    print()
    times = [r["t_s"] for r in runs[0][3]]
    print("| t [s] | " + " | ".join(f"RSD {r[0]}" for r in runs) + " |")
    print("|---|" + "---|" * len(runs))
    for k, t in enumerate(times):
        vals = [f"{r[3][k]['RSD']:.3f}" if k < len(r[3]) else "" for r in runs]
        print(f"| {t:.2f} | " + " | ".join(vals) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
