//! The stirred-bed benchmark shared with LIGGGHTS (`../shared/peers/liggghts/README.md`):
//! 20,000 glass beads settled in the vessel (floor z = 0, lid z = 0.0703 m, cylinder
//! r = 0.0557 m), the three-blade impeller `blade.stl` rotating about +z at 216 rpm,
//! glass E = 5.4e8 Pa, ν = 0.25, ρ = 2500; steel walls E = 2.08e10 Pa, ν = 0.3; e = 0.6,
//! μ = 0.5, μ_r = 0.005 for every pair; dt = 1e-6 s, skin 0.2 mm; and its wet variant.

use crate::engine::liquid::{Liquid, Model, Wetting};
use crate::engine::material::{Interaction, Material};
use crate::engine::particles::{Particles, V3};
use crate::engine::system::{Builder, Laws, System, WallEntry};
use crate::engine::walls::{read_stl, Mesh, Wall};
use std::path::Path;

/// Glass of the benchmark (G = 216 MPa).
pub const GLASS: Material = Material {
    youngs_modulus: 5.4e8,
    poisson_ratio: 0.25,
    density: 2500.0,
};

/// Steel of the benchmark's walls.
pub const STEEL: Material = Material {
    youngs_modulus: 2.08e10,
    poisson_ratio: 0.3,
    density: crate::engine::material::STEEL_DENSITY_KG_M3,
};

/// Reads a bed file with the header `id,radius_m,x_m,y_m,z_m`.
///
/// # Errors
/// A message naming the file, line and column.
pub fn read_bed(path: &Path, density: f64) -> crate::Result<Particles> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read the bed file: {e}", path.display()))?;
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("");
    if header.trim() != "id,radius_m,x_m,y_m,z_m" {
        return Err(format!(
            "{}: line 1: the header must be id,radius_m,x_m,y_m,z_m, found '{header}'",
            path.display()
        )
        .into());
    }
    let mut rows: Vec<(u64, [f64; 4])> = Vec::new();
    for (k, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 5 {
            return Err(format!("{}: line {}: 5 columns expected", path.display(), k + 2).into());
        }
        let num = |c: usize| {
            f[c].trim()
                .parse::<f64>()
                .map_err(|e| format!("{}: line {}, column {}: {e}", path.display(), k + 2, c + 1))
        };
        let id = f[0]
            .trim()
            .parse::<u64>()
            .map_err(|e| format!("{}: line {}: id: {e}", path.display(), k + 2))?;
        let r = num(1)?;
        if !(r > 0.0 && r.is_finite()) {
            return Err(format!(
                "{}: line {}: radius_m = {r} is outside (0, inf)",
                path.display(),
                k + 2
            )
            .into());
        }
        rows.push((id, [r, num(2)?, num(3)?, num(4)?]));
    }
    // by id, so that the particle order does not depend on the file's row order
    rows.sort_by_key(|r| r.0);
    let mut p = Particles::default();
    for (_, [r, x, y, z]) in rows {
        p.push(u8::from(r < 0.0007), r, density, V3::new(x, y, z));
    }
    Ok(p)
}

/// The benchmark system from the bed file and the blade mesh.
///
/// # Errors
/// A message naming the file that could not be read.
pub fn stirred_bed(bed: &Path, blade: &Path) -> crate::Result<System> {
    stirred_bed_builder(bed, blade)?.build()
}

/// The benchmark system's builder from the bed file and the blade mesh (for a system cut
/// over ranks, [`crate::engine::ranks::RankSystem::new`]).
///
/// # Errors
/// A message naming the file that could not be read.
pub fn stirred_bed_builder(bed: &Path, blade: &Path) -> crate::Result<Builder> {
    let p = read_bed(bed, GLASS.density)?;
    let omega = 2.0 * std::f64::consts::PI * 216.0 / 60.0;
    let walls = vec![
        WallEntry {
            wall: Wall::Plane { z: 0.0, up: true },
            material: 0,
        },
        WallEntry {
            wall: Wall::Plane {
                z: 0.0703,
                up: false,
            },
            material: 0,
        },
        WallEntry {
            wall: Wall::Cylinder { radius: 0.0557 },
            material: 0,
        },
        WallEntry {
            wall: Wall::Mesh(Box::new(Mesh::new(read_stl(blade)?, omega))),
            material: 0,
        },
    ];
    let x = Interaction {
        restitution: 0.6,
        friction: 0.5,
        rolling_friction: 0.005,
    };
    let laws = Laws::hertz_mindlin(&[GLASS, GLASS], &[STEEL], |_, _| x, |_, _| x);
    Ok(System::builder(p, laws)
        .walls(walls)
        .time_step(1e-6)
        .skin(2e-4))
}

/// Film of the wet variant, per cent of each bead's volume (`surfaceLiquidContentInitial`).
pub const WET_FILM_PERCENT: f64 = 0.5;
/// Surface tension of the wet variant [N/m].
pub const WET_GAMMA: f64 = 0.072;
/// Contact angle of the wet variant, every bead [rad].
pub const WET_ANGLE: f64 = 0.35;

/// The liquid of the benchmark's wet variant (`common_wet.liggghts`): a film of
/// `film_percent` of its volume on every bead of `p` (LIGGGHTS's: [`WET_FILM_PERCENT`]),
/// γ = [`WET_GAMMA`], θ = [`WET_ANGLE`] on both kinds, every pair bridged by `model`; the
/// walls stay dry (LIGGGHTS's `easo/capillary/viscous` is pair-only).
pub fn wet_liquid(p: &Particles, model: Model, film_percent: f64) -> Liquid {
    let mut film = vec![0.0; p.len()];
    for k in 0..p.len() {
        film[p.id[k] as usize] =
            0.01 * film_percent * 4.0 / 3.0 * std::f64::consts::PI * p.radius[k].powi(3);
    }
    Liquid::new(
        film,
        Wetting {
            gamma: WET_GAMMA,
            angle: vec![WET_ANGLE; 2],
            model: vec![
                vec![model.clone(), model.clone()],
                vec![model.clone(), model],
            ],
            wall: None,
            min_volume: crate::engine::liquid::MIN_BRIDGE_VOLUME,
        },
    )
}
