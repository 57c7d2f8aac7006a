#!/usr/bin/env python3
"""Writes the dry scenes of data/scenes/ (their wet twins come from scripts/wet_scenes.py):

    python3 scripts/dry_scenes.py && python3 scripts/wet_scenes.py

Three kinds, at the paper's 36, 108 and 216 rpm:
* paper-dry-*: the paper's experiment (Sec. 2.1, Table 1) in the whole vessel;
* paper-sector-dry-*: the same physics in one periodic 120 deg sector (a third of the beads);
* quick-dry-*: a smaller sector that runs in minutes, its gaps kept in bead diameters.

The impeller is this project's choice (the paper gives none; docs/results/sector.md
says why): a tip gap of 6.0 mm (3.3 filler diameters), a floor clearance of 5.5 mm (3.0), a
blade 20 mm long and 3 mm thick at 45 deg pitch, a 12 mm shaft. The shear moduli are the
paper's divided by STIFFNESS_DIVISOR (1: the paper's own, chosen by the measurement in
docs/results/sector.md), the quick scenes' by QUICK_STIFFNESS_DIVISOR.
"""
from pathlib import Path
import math

SCENES = Path(__file__).resolve().parent.parent / "data" / "scenes"

# the paper's Table 1 moduli over this (docs/results/sector.md)
STIFFNESS_DIVISOR = 1.0
# the quick scenes' (they run in minutes; their tip speed is 0.78 of the paper's)
QUICK_STIFFNESS_DIVISOR = 10 ** 0.5
G_PARTICLE_MPA = 216.0
G_STEEL_MPA = 8000.0

# the paper's vessel and beads; the chosen impeller [mm]
VESSEL_R, VESSEL_H = 55.7, 70.3
TIP_GAP, FLOOR_GAP, SHAFT_R = 6.0, 5.5, 6.0
BLADE_H, BLADE_T = 20.0, 3.0
FILLER_D, ADDITIVE_D = 1.84, 0.92

TEMPLATE = """name = "{name}"
description = \"\"\"{description}\"\"\"
seed = 1

[vessel]
radius_mm = {vessel_r}
height_mm = {vessel_h}
lid = true
sector_deg = {sector}

[impeller]
rpm = {rpm}
hub_radius_mm = {shaft}
shaft_radius_mm = {shaft}
tip_radius_mm = {tip}
height_mm = {blade_h}
thickness_mm = {blade_t}
pitch_deg = 45.0
floor_clearance_mm = {floor}
blades = 3

[[species]]
name = "filler"
radius_mm = 0.92
count = {count}

[[species]]
name = "additive"
radius_mm = 0.46
count = {count}

[materials]
density_kg_m3 = 2500.0
particle_shear_modulus_MPa = {g_p}
particle_poisson = 0.25
steel_shear_modulus_MPa = {g_s}
steel_poisson = 0.3

[contact]
particle_restitution = 0.6
particle_friction = 0.5
particle_rolling_friction = 0.005
steel_restitution = 0.7
steel_friction = 0.32
steel_rolling_friction = 0.02

[time]
rayleigh_fraction = 0.2
settle_s = {settle}
mix_s = {mix}
sample_every_s = {sample}
vtk_every_s = {vtk}
checkpoint_every_s = {checkpoint}

[mixing]
samples = 16
sample_particles = {sample_particles}
"""


def time_step_s(g_particle_mpa: float) -> float:
    """0.2 of the Rayleigh time of the additive (r = 0.46 mm, glass), as the scenes set it."""
    rayleigh = math.pi * 0.46e-3 * math.sqrt(2500.0 / (g_particle_mpa * 1e6))
    return 0.2 * rayleigh / (0.1631 * 0.25 + 0.8766)


def r(x: float) -> float:
    return round(x, 4)


def scene(kind: str, rpm: int) -> None:
    from wet_scenes import wrap

    divisor = QUICK_STIFFNESS_DIVISOR if kind == "quick" else STIFFNESS_DIVISOR
    g_p, g_s = G_PARTICLE_MPA / divisor, G_STEEL_MPA / divisor
    tip = VESSEL_R - TIP_GAP
    geometry = (
        f"The paper gives no impeller: this one (docs/results/sector.md) has a tip gap of "
        f"{TIP_GAP} mm ({TIP_GAP / FILLER_D:.1f} filler diameters), a floor clearance of "
        f"{FLOOR_GAP} mm ({FLOOR_GAP / FILLER_D:.1f}), blades {BLADE_H:g} x {BLADE_T:g} mm at 45 deg "
        f"pitch, a {2 * SHAFT_R:g} mm shaft."
    )
    if kind == "quick":
        stiffness = (
            f"Shear moduli {g_p:.2f} and {g_s:.0f} MPa, the paper's 216 and 8000 over "
            f"{divisor:.2f} (a time step {math.sqrt(divisor):.2f} times the paper's, so that the "
            f"scene runs in minutes): on paper-sector at 216 rpm these moduli hold the largest "
            f"overlap within 5 % of the smaller radius for the first 0.55 s of mixing, not over "
            f"1 s (4.9-8.5 % from 0.6 s: docs/results/sector.md); the quick scenes' overlaps "
            f"are not measured over 1 s."
        )
    else:
        stiffness = (
            f"The paper's shear moduli, {g_p:.0f} and {g_s:.0f} MPa: the softest of those tried "
            f"(the paper's over 31.6, 10, 3.16 and 1) whose largest overlap at 216 rpm stays "
            f"within 5 % of the smaller radius over 1 s of mixing (dry: 4.3 % at 1 ms, "
            f"the blade starting at full speed in the settled bed as in the paper; 1.6-3.3 % "
            f"after; wet, 0 deg, 5 wt %: 4.4 %, then 2.0-2.4 % over the 0.4 s measured; "
            f"impeller.spin_up_s = 0.05 lowers the start). Over 3.16 the overlaps reached "
            f"4.9-8.5 % from 0.6 s, beads squeezed under the blade's lower edge "
            f"(docs/results/sector.md). The time step is 0.2 of the Rayleigh time, "
            f"{time_step_s(g_p) * 1e6:.3f} us."
        )
    kept = (
        "Kept from the paper: the vessel (111.4 x 70.3 mm), the beads and their numbers (Table 1: "
        "50,000 filler r = 0.92 mm then 50,000 additive r = 0.46 mm), densities, Poisson ratios, "
        "restitution and friction, the speed, 20 s of mixing and 16 samples of 600 beads."
    )
    p = dict(
        rpm=f"{rpm:.1f}",
        blade_t=BLADE_T,
        g_p=r(g_p),
        g_s=r(g_s),
        settle=0.15,
        sample=0.1,
        vtk=1.0,
        checkpoint=0.25,
    )
    if kind in ("paper", "paper-sector"):
        # the paper's vessel and beads, whole or as one 120 deg sector
        p.update(
            sector="360.0" if kind == "paper" else "120.0",
            vessel_r=VESSEL_R,
            vessel_h=VESSEL_H,
            shaft=SHAFT_R,
            tip=r(tip),
            blade_h=BLADE_H,
            floor=FLOOR_GAP,
            count=50000,
            mix=20.0,
            sample_particles=600,
        )
    if kind == "paper":
        description = (
            f"The paper's experiment (Sec. 2.1) in the whole vessel at {rpm} rpm. {kept} "
            f"{geometry} {stiffness} About {1.87e12 / divisor ** 0.5:.1e} particle-steps: "
            f"paper-sector-dry-{rpm}rpm is the same physics at a third of the cost."
        )
    elif kind == "paper-sector":
        description = (
            f"paper-dry-{rpm}rpm as one periodic 120 deg sector (a third of the vessel, 16,667 + "
            f"16,667 beads, one blade; the impeller is 3-fold symmetric, so the sector holds the "
            f"whole physics): what leaves through one face enters through the other, turned. "
            f"{kept} The 16 samples of 600 beads are drawn in the sector (the whole vessel's "
            f"statistics). {geometry} {stiffness}"
        )
    else:
        s = 0.5
        # Froude number omega^2 R_tip / g kept
        tip_q = s * VESSEL_R - TIP_GAP
        rpm_q = rpm * math.sqrt(tip / tip_q)
        p.update(
            rpm=f"{rpm_q:.1f}",
            sector="120.0",
            vessel_r=r(s * VESSEL_R),
            vessel_h=r(s * VESSEL_H),
            shaft=s * SHAFT_R,
            tip=r(tip_q),
            blade_h=s * BLADE_H,
            blade_t=s * BLADE_T,
            floor=FLOOR_GAP,
            count=round(50000 * s ** 3),
            mix=2.0,
            settle=0.2,
            sample=0.05,
            vtk=0.5,
            checkpoint=0.25,
            sample_particles=round(600 * s ** 3),
        )
        speed = rpm_q / 60 * 2 * math.pi * tip_q / (rpm / 60 * 2 * math.pi * tip)
        description = (
            f"The paper-sector scene at {rpm} rpm made small enough to run in minutes: a 120 deg "
            f"sector of a vessel scaled by {s} ({2 * s * VESSEL_R:.2f} x {s * VESSEL_H:.2f} mm) "
            f"holding {s}^3 of the beads (6,250 + 6,250 in the vessel, 2,083 + 2,083 in the "
            f"sector) at their full size. The gaps are kept in bead diameters, not scaled: tip "
            f"gap {TIP_GAP} mm, floor clearance {FLOOR_GAP} mm ({TIP_GAP / FILLER_D:.1f} and "
            f"{FLOOR_GAP / FILLER_D:.1f} filler diameters, as paper-sector); blade, shaft and "
            f"thickness scaled by {s}. The speed keeps the Froude number at the tip ({rpm} -> "
            f"{rpm_q:.1f} rpm), so the tip speed is {speed:.2f} of the paper's: collision "
            f"energies {speed ** 2:.2f} of the paper's against the same bridge energies "
            f"(cohesion {1 / speed ** 2:.1f} times stronger against inertia). The bed is "
            f"{s} as deep (about 16 mm) and samples hold {round(600 * s ** 3)} beads "
            f"(600 x {s}^3). 2 s of mixing. {stiffness}"
        )
    p["name"] = f"{kind}-dry-{rpm}rpm"
    p["description"] = wrap(description)
    (SCENES / f"{p['name']}.toml").write_text(TEMPLATE.format(**p))


if __name__ == "__main__":
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    for kind in ["paper", "paper-sector", "quick"]:
        for rpm in [36, 108, 216]:
            scene(kind, rpm)
