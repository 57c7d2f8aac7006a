#!/usr/bin/env python3
"""Writes the wet scenes of data/scenes/ from their dry twins, so that wet and dry runs of one
speed and scale differ by the [liquid] table alone (the paper's Sec. 3.4 and 4).

    python3 scripts/wet_scenes.py        # rewrites data/scenes/{paper,quick}-wet-*.toml

The series, after the paper's Figs. 9-12:
* 108 rpm, additive contact angle 0 and 60 deg, 5 wt % water on the filler (Figs. 9-11);
* 108 rpm, 1, 2.5 and 5 wt % at an additive angle of 0 deg (Fig. 12a: the paper does not list
  its three contents; these span the pendular range it models);
* 36, 108 and 216 rpm at both angles, 5 wt % (Fig. 12b).
"""
from pathlib import Path
import re

SCENES = Path(__file__).resolve().parent.parent / "data" / "scenes"

LIQUID = """
# Wet (paper Sec. 3.4, 4): {loading} wt % water on every filler particle, the additive dry;
# filler theta = 0, additive theta = {theta} deg. Filler-additive bridges by the link-polynomial
# fits of the paper's case (fits/paper-case-best.toml); same-species and particle-wall bridges
# by Mikami et al. (1998), as in the paper (wall_model defaults to "mikami"; at 60 deg the
# additive's own and wall bridges are beyond Mikami's 40 deg: `meniscus mix` says so and needs
# --allow-extrapolation, as the paper extrapolated). A wall bridge takes half of the film
# (Eq. 18 as R_j -> inf) and gives it all back at rupture (the wall stays dry). Viscous and
# liquid-gravity forces are left out (Eq. 20: Ca and the liquid Bond number are small).
[liquid]
surface_tension_N_m = 0.073
density_kg_m3 = 1000.0
contact_angle_deg = [0.0, {theta:.1f}]
loading_wt_percent = [{loading}, 0.0]
cross_model = "../../fits/paper-case-best.toml"
same_model = "mikami"
"""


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
    wrapped = wrap(description)
    head = re.sub(r'name = "[^"]*"', f'name = "{name}"', head)
    out = f'{head}description = """{wrapped}"""{body.rstrip()}\n' + LIQUID.format(
        loading=loading, theta=theta
    )
    (SCENES / f"{name}.toml").write_text(out)


def wrap(text: str, width: int = 96) -> str:
    """TOML basic multi-line string lines joined by line-ending backslashes."""
    words, lines, line = text.split(), [], ""
    for w in words:
        if line and len(line) + 1 + len(w) > width:
            lines.append(line + " \\")
            line = w
        else:
            line = f"{line} {w}" if line else w
    lines.append(line)
    return "\n".join(lines)


if __name__ == "__main__":
    for kind in ["paper", "quick"]:
        for rpm in [36, 108, 216]:
            for theta in [0, 60]:
                wet(kind, rpm, theta, 5.0)
        for loading in [1.0, 2.5]:
            wet(kind, 108, 0, loading)
