#!/usr/bin/env python3
"""Writes the wet scenes of data/scenes/ from their dry twins, so that wet and dry runs of one
speed and scale differ by the [liquid] table alone (the paper's Sec. 3.4 and 4).

    python3 scripts/wet_scenes.py   # rewrites data/scenes/{paper,paper-sector,quick}-wet-*.toml

The series, after the paper's Figs. 9-12:
* 108 rpm, additive contact angle 0 and 60 deg, 5 wt % water on the filler (Figs. 9-11);
* 108 rpm, 1, 2.5 and 5 wt % at an additive angle of 0 deg (Fig. 12a: the paper does not list
  its three contents; these span the pendular range it models);
* 36, 108 and 216 rpm at both angles, 5 wt % (Fig. 12b).
"""
from pathlib import Path
import math
import re

SCENES = Path(__file__).resolve().parent.parent / "data" / "scenes"

LIQUID = """
{comment}
[liquid]
surface_tension_N_m = 0.073
density_kg_m3 = 1000.0
contact_angle_deg = [0.0, {theta:.1f}]
loading_wt_percent = [{loading}, 0.0]
cross_model = "../../fits/paper-case-best.toml"
same_model = "mikami"
wall_model = {wall_model}
"""


def liquid_comment(theta: int, loading: float) -> str:
    """What the [liquid] table models and why, as one paragraph."""
    # half the filler's film on a wall (Eqs. 18-19 as R_j -> inf) by the filler's radius
    # cubed: the loading by mass times the bead's volume 4/3 pi R^3, rho_p/rho_l = 2.5
    wall_vr = 0.5 * 0.01 * loading * 2.5 * 4.0 / 3.0 * math.pi
    if wall_vr > 0.1:
        mikami_wall = (
            "beyond Mikami's 0.1 (at 5 wt % Mikami is 7 % off the solver there in F* and 13 % "
            "in S_B)"
        )
    else:
        mikami_wall = "within Mikami's 0.1, where the solver's fit is still the closer"
    same_note = ""
    if theta == 60:
        same_note = (
            " (at 60 deg the additive's own bridges are beyond Mikami's 40 deg: `meniscus mix` "
            "says so and needs --allow-extrapolation, as the paper extrapolated)"
        )
    return (
        f"Wet (paper Sec. 3.4, 4): {loading} wt % water on every filler particle, the additive "
        f"dry; filler theta = 0, additive theta = {theta} deg. Filler-additive bridges by the "
        f"link-polynomial fits of the paper's case (fits/paper-case-best.toml); same-species "
        f"bridges by Mikami et al. (1998), as in the paper{same_note}. Particle-wall bridges by "
        f"the solver's sphere-wall fits, one per species (fits/wall-theta0.toml at 0 deg, "
        f"fits/wall-theta60.toml at 60 deg), not by Mikami et al. as in the paper: half a "
        f"filler's film on a wall is V_R = v/R^3 = {wall_vr:.3f}, {mikami_wall}. A wall bridge "
        f"takes half of the film (Eq. 18 as R_j -> inf) and gives it all back at rupture (the "
        f"wall stays dry). Viscous and liquid-gravity forces are left out (Eq. 20: Ca and the "
        f"liquid Bond number are small)."
    )


def wet(kind: str, rpm: int, theta: int, loading: float) -> None:
    dry_name = f"{kind}-dry-{rpm}rpm"
    text = (SCENES / f"{dry_name}.toml").read_text()
    suffix = "" if loading == 5.0 else f"-{loading:g}wt"
    name = f"{kind}-wet-{rpm}rpm-theta{theta}{suffix}"
    head, rest = text.split('description = """', 1)
    _, body = rest.split('"""', 1)
    description = (
        f"{dry_name} made wet (the paper's Sec. 4: additive contact angle {theta} deg, "
        f"{loading:g} wt % water on the filler, gamma = 0.073 N/m): the same vessel, impeller, "
        f"bed, materials and times as {dry_name}, so that wet and dry compare; the [liquid] "
        f"table below is the only difference. Written by scripts/wet_scenes.py."
    )
    head = re.sub(r'name = "[^"]*"', f'name = "{name}"', head)
    wall = '"../../fits/wall-theta0.toml"'
    if theta == 60:
        wall = '["../../fits/wall-theta0.toml", "../../fits/wall-theta60.toml"]'
    out = f'{head}description = """{wrap(description)}"""{body.rstrip()}\n' + LIQUID.format(
        comment=wrap(liquid_comment(theta, loading), prefix="# "),
        loading=loading,
        theta=theta,
        wall_model=wall,
    )
    (SCENES / f"{name}.toml").write_text(out)


def wrap(text: str, width: int = 96, prefix: str = "") -> str:
    """Lines of at most `width` characters: TOML basic multi-line string lines joined by
    line-ending backslashes, or comment lines when `prefix` is given."""
    words, lines, line = text.split(), [], ""
    for w in words:
        if line and len(prefix) + len(line) + 1 + len(w) > width:
            lines.append(prefix + line if prefix else line + " \\")
            line = w
        else:
            line = f"{line} {w}" if line else w
    lines.append(prefix + line)
    return "\n".join(lines)


if __name__ == "__main__":
    for kind in ["paper", "paper-sector", "quick"]:
        for rpm in [36, 108, 216]:
            for theta in [0, 60]:
                wet(kind, rpm, theta, 5.0)
        for loading in [1.0, 2.5]:
            wet(kind, 108, 0, loading)
