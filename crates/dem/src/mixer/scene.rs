//! Scenes: a TOML description of the vessel, impeller, particles, materials, time and
//! sampling (units in the key names), checked on load with messages that name the key and
//! its valid range; and the system built from one.

use crate::engine::material::{Interaction, Material};
use crate::engine::particles::Particles;
use crate::engine::system::{Builder, Laws, System, WallEntry};
use crate::engine::walls::{read_stl, Mesh, Wall};
use crate::error::{Error, Result};
use crate::mixer::impeller::Impeller;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The vessel: a cylinder about z on a floor at z = 0.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vessel {
    /// Inner radius [mm].
    pub radius_mm: f64,
    /// Height (floor to lid) [mm].
    pub height_mm: f64,
    /// Whether the lid is a wall.
    pub lid: bool,
}

/// The impeller: parametric blades, or a user's STL mesh.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpellerSpec {
    /// Speed [rpm] about +z.
    pub rpm: f64,
    /// Hub (inner blade) radius [mm].
    pub hub_radius_mm: f64,
    /// Blade tip radius [mm] (< the vessel radius).
    pub tip_radius_mm: f64,
    /// Blade height [mm].
    pub height_mm: f64,
    /// Blade thickness [mm].
    pub thickness_mm: f64,
    /// Pitch about the radial axis [deg].
    pub pitch_deg: f64,
    /// Gap between the floor and the blades [mm].
    pub floor_clearance_mm: f64,
    /// Number of blades.
    pub blades: usize,
    /// An STL file replacing the parametric blades (relative to the scene file), in metres.
    #[serde(default)]
    pub stl: Option<PathBuf>,
}

/// One particle species.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Species {
    /// Name ("filler", "additive").
    pub name: String,
    /// Radius [mm].
    pub radius_mm: f64,
    /// Number of particles.
    pub count: usize,
}

/// Material properties (the paper's Table 1).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Materials {
    /// Particle density [kg/m³].
    pub density_kg_m3: f64,
    /// Particle shear modulus [MPa].
    #[serde(rename = "particle_shear_modulus_MPa")]
    pub particle_shear_modulus_mpa: f64,
    /// Particle Poisson's ratio.
    pub particle_poisson: f64,
    /// Steel shear modulus [MPa].
    #[serde(rename = "steel_shear_modulus_MPa")]
    pub steel_shear_modulus_mpa: f64,
    /// Steel Poisson's ratio.
    pub steel_poisson: f64,
}

/// Contact coefficients (the paper's Table 1).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contacts {
    /// Particle–particle restitution.
    pub particle_restitution: f64,
    /// Particle–particle sliding friction.
    pub particle_friction: f64,
    /// Particle–particle rolling friction.
    pub particle_rolling_friction: f64,
    /// Particle–steel restitution.
    pub steel_restitution: f64,
    /// Particle–steel sliding friction.
    pub steel_friction: f64,
    /// Particle–steel rolling friction.
    pub steel_rolling_friction: f64,
}

/// Time stepping and output.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// dt as a fraction of the smallest particle's Rayleigh time.
    pub rayleigh_fraction: f64,
    /// Settling time after each species is inserted [s].
    pub settle_s: f64,
    /// Mixing time [s].
    pub mix_s: f64,
    /// Mixing-index sampling interval [s].
    pub sample_every_s: f64,
    /// VTK output interval [s] (0: none).
    pub vtk_every_s: f64,
    /// Checkpoint interval [s].
    pub checkpoint_every_s: f64,
}

/// Sampling of the mixing index.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sampling {
    /// Samples per evaluation (the paper: 16).
    pub samples: usize,
    /// Particles per sample (the paper: ~600).
    pub sample_particles: usize,
}

/// A scene file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name.
    pub name: String,
    /// What it is and what is scaled.
    pub description: String,
    /// Seed of insertion and sampling.
    pub seed: u64,
    /// The vessel.
    pub vessel: Vessel,
    /// The impeller.
    pub impeller: ImpellerSpec,
    /// Species: the first is the filler (inserted first), the second the additive.
    pub species: Vec<Species>,
    /// Materials.
    pub materials: Materials,
    /// Contact coefficients.
    pub contact: Contacts,
    /// Time.
    pub time: Timing,
    /// Mixing index.
    pub mixing: Sampling,
    /// Liquid (a wet scene); absent for a dry one.
    #[serde(default)]
    pub liquid: Option<LiquidSpec>,
    /// The folder of the scene file (for relative paths).
    #[serde(skip)]
    pub dir: PathBuf,
}

/// The `[liquid]` table of a wet scene (paper §3.4): films, wetting and the bridge models.
/// Viscous and liquid-gravity forces are left out, as in the paper (Eq. 20; the liquid Bond
/// number is below 0.003 there). Particle–wall bridges are modelled by `wall_model` (the
/// paper: Mikami et al.), with all their liquid back to the particle at rupture.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiquidSpec {
    /// Surface tension γ [N/m].
    #[serde(rename = "surface_tension_N_m")]
    pub surface_tension_n_m: f64,
    /// Liquid density [kg/m³] (turns the loading by mass into film volumes).
    pub density_kg_m3: f64,
    /// Contact angle of each species [deg], each in [0, 90).
    pub contact_angle_deg: Vec<f64>,
    /// Liquid on each species at the start, in per cent of the particle's mass.
    pub loading_wt_percent: Vec<f64>,
    /// The model of bridges between different species: a fits file (relative to the scene)
    /// or a built-in model name (`meniscus models list`).
    pub cross_model: String,
    /// The model of bridges within one species (the paper: Mikami et al.).
    pub same_model: String,
    /// The model of particle–wall bridges: one for every species (the paper: Mikami et al.,
    /// the default) or a list with one per species (a species' wall bridges differ by its
    /// radius, angle and film: `fits/wall-theta0.toml`, `fits/wall-theta60.toml`), or
    /// `"none"` for walls that form no bridges.
    #[serde(default = "default_wall_model")]
    pub wall_model: WallModel,
    /// The contact angle of the liquid on the walls [deg], in [0, 90); when absent, each
    /// species' own angle (Mikami et al.'s sphere–plate fit has one angle for both surfaces).
    #[serde(default)]
    pub wall_contact_angle_deg: Option<f64>,
    /// The least volume a bridge forms with, V = v/r_ij³ (dimensionless), in [0, 1): where
    /// the films would give less, no bridge forms and the liquid stays on them. Default 1e-5,
    /// the lower end of Mikami et al.'s range.
    #[serde(default = "default_min_bridge_volume")]
    pub min_bridge_volume: f64,
}

fn default_min_bridge_volume() -> f64 {
    crate::engine::liquid::MIN_BRIDGE_VOLUME
}

fn default_wall_model() -> WallModel {
    WallModel::All("mikami".into())
}

/// `liquid.wall_model`: one model name (or fits file) for every species, or one per species.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum WallModel {
    /// One model for the walls' bridges with every species; `"none"`: dry walls.
    All(String),
    /// The model of each species' wall bridges, in the order of `[[species]]`.
    PerSpecies(Vec<String>),
}

impl WallModel {
    /// The walls form bridges.
    pub fn wets(&self) -> bool {
        *self != Self::All("none".into())
    }

    /// The model name of species `k`'s wall bridges.
    pub fn of(&self, k: usize) -> &str {
        match self {
            Self::All(m) => m,
            Self::PerSpecies(v) => &v[k],
        }
    }
}

/// The solid fraction of a random close packing of equal spheres (Scott & Kilgour 1969,
/// 0.64). A poured bed of frictional beads settles looser (0.58–0.62); a binary mixture
/// compacted can pass it by a few per cent, but not as it is poured. So a bed whose beads
/// need more than the vessel at this fraction cannot be filled.
pub const RANDOM_CLOSE_PACKING: f64 = 0.64;

/// The Verlet skin of a scene, as a share of its largest radius: the pair list is rebuilt when
/// a particle has moved half of it. A thicker skin lists more pairs that do not touch, a
/// thinner one rebuilds more often; at 0.4 r the stirred-bed benchmark rebuilds about every
/// 50 steps (61 rebuilds in 3,000 steps).
pub const SKIN_PER_RADIUS: f64 = 0.4;

/// The species index of the additive: the scene's second `[[species]]` (the filler, inserted
/// first, is 0), whose share in each sample is the mixing index's (Eqs. 3–5).
pub const ADDITIVE: u8 = 1;

/// Largest Rayleigh fraction accepted: explicit Hertzian DEM is unstable well before 1, and
/// codes warn above 0.2–0.3.
pub const MAX_RAYLEIGH_FRACTION: f64 = 0.4;

fn check(
    ok: bool,
    path: &Path,
    key: &str,
    value: impl std::fmt::Display,
    range: &str,
) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            path: path.into(),
            key: key.into(),
            value: value.to_string(),
            range: range.into(),
        })
    }
}

impl Scene {
    /// Reads and checks a scene file.
    ///
    /// # Errors
    /// A message naming the file, the key and the valid range (or TOML's line and column).
    pub fn load(path: &Path) -> crate::Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the scene: {e}", path.display()))?;
        Self::parse(&text, path, path.parent().unwrap_or(Path::new("")))
    }

    /// Parses and checks the text of a scene (`path` names it in messages; relative paths in
    /// it are taken from `dir`).
    ///
    /// # Errors
    /// As [`Scene::load`].
    pub fn parse(text: &str, path: &Path, dir: &Path) -> crate::Result<Self> {
        let mut s: Scene = toml::from_str(text).map_err(|e| {
            format!(
                "{}: {}",
                path.display(),
                e.to_string().trim_end().replace('\n', " | ")
            )
        })?;
        s.dir = dir.to_path_buf();
        s.validate(path)?;
        Ok(s)
    }

    /// A hash of everything the scene says (not where it was read from): a checkpoint
    /// records it, and a run resumes only with the scene it was started with. A file the
    /// scene names (a fits file, the mesh) counts by its contents, not its path, so that a
    /// run folder's copy of the scene, naming the copies of its files ([`crate::io::bundle`]),
    /// has its original's hash.
    pub fn hash(&self) -> u64 {
        let mut s = self.clone();
        s.dir = PathBuf::new();
        s.impeller.stl = self
            .impeller
            .stl
            .as_ref()
            .map(|f| self.file_identity(f).into());
        if let Some(l) = &mut s.liquid {
            let id = |m: &mut String| {
                if m.ends_with(".toml") {
                    *m = self.file_identity(Path::new(m));
                }
            };
            id(&mut l.cross_model);
            id(&mut l.same_model);
            match &mut l.wall_model {
                WallModel::All(m) => id(m),
                WallModel::PerSpecies(v) => v.iter_mut().for_each(id),
            }
        }
        crate::io::hash::fnv1a(format!("{s:?}").as_bytes())
    }

    /// A file the scene names (relative to its folder), by its contents: "file" and the
    /// FNV-1a hash of its bytes, or its name where it cannot be read.
    pub fn file_identity(&self, name: &Path) -> String {
        std::fs::read(self.dir.join(name)).map_or_else(
            |_| name.display().to_string(),
            |b| format!("file {:016x}", crate::io::hash::fnv1a(&b)),
        )
    }

    /// The wetting of a wet scene — angles and the bridge models of every pair of kinds and
    /// of each kind with the walls, resolved from the scene's folder; `None` for a dry scene.
    ///
    /// # Errors
    /// A message naming the key, the model and why it cannot be used.
    pub fn wetting(&self) -> crate::Result<Option<crate::engine::liquid::Wetting>> {
        let Some(l) = &self.liquid else {
            return Ok(None);
        };
        let load = |key: &str, name: &str| {
            crate::engine::liquid::load_model(&self.dir, name)
                .map_err(|e| format!("liquid.{key}{e}"))
        };
        let (cross, same) = (
            load("cross_model", &l.cross_model)?,
            load("same_model", &l.same_model)?,
        );
        let n = self.species.len();
        let angle: Vec<f64> = l.contact_angle_deg.iter().map(|a| a.to_radians()).collect();
        let wall = if l.wall_model.wets() {
            Some(crate::engine::liquid::WallWetting {
                angle: match l.wall_contact_angle_deg {
                    Some(a) => vec![a.to_radians(); n],
                    None => angle.clone(),
                },
                model: (0..n)
                    .map(|k| load("wall_model", l.wall_model.of(k)))
                    .collect::<std::result::Result<_, String>>()?,
            })
        } else {
            None
        };
        Ok(Some(crate::engine::liquid::Wetting {
            gamma: l.surface_tension_n_m,
            model: (0..n)
                .map(|a| {
                    (0..n)
                        .map(|b| if a == b { same.clone() } else { cross.clone() })
                        .collect()
                })
                .collect(),
            angle,
            wall,
            min_volume: l.min_bridge_volume,
        }))
    }

    /// The liquid of a wet scene at the start of mixing: films of the scene's loading on the
    /// particles of `p` (by id), and its wetting; `None` for a dry scene.
    ///
    /// # Errors
    /// As [`Scene::wetting`].
    pub fn liquid(&self, p: &Particles) -> crate::Result<Option<crate::engine::liquid::Liquid>> {
        let (Some(l), Some(wetting)) = (&self.liquid, self.wetting()?) else {
            return Ok(None);
        };
        let mut film = vec![0.0; p.len()];
        for k in 0..p.len() {
            let w = l.loading_wt_percent[p.kind[k] as usize];
            film[p.id[k] as usize] = 0.01 * w * p.mass[k] / l.density_kg_m3;
        }
        Ok(Some(crate::engine::liquid::Liquid::new(film, wetting)))
    }

    fn validate(&self, p: &Path) -> Result<()> {
        if let Some(l) = &self.liquid {
            check(
                l.surface_tension_n_m > 0.0 && l.surface_tension_n_m.is_finite(),
                p,
                "liquid.surface_tension_N_m",
                l.surface_tension_n_m,
                "(0, inf)",
            )?;
            check(
                l.density_kg_m3 > 0.0 && l.density_kg_m3.is_finite(),
                p,
                "liquid.density_kg_m3",
                l.density_kg_m3,
                "(0, inf)",
            )?;
            for (key, v) in [
                ("liquid.contact_angle_deg", &l.contact_angle_deg),
                ("liquid.loading_wt_percent", &l.loading_wt_percent),
            ] {
                if v.len() != self.species.len() {
                    return Err(format!(
                        "{}: {key} has {} values for {} species (one per species)",
                        p.display(),
                        v.len(),
                        self.species.len()
                    )
                    .into());
                }
            }
            if let WallModel::PerSpecies(v) = &l.wall_model {
                if v.len() != self.species.len() || v.iter().any(|m| m == "none") {
                    return Err(format!(
                        "{}: liquid.wall_model has {} models for {} species (one per species, \
                         none of them \"none\"; or one name for all, \"none\" for dry walls)",
                        p.display(),
                        v.len(),
                        self.species.len()
                    )
                    .into());
                }
            }
            for &a in &l.contact_angle_deg {
                check(
                    (0.0..90.0).contains(&a),
                    p,
                    "liquid.contact_angle_deg",
                    a,
                    "[0, 90)",
                )?;
            }
            for &w in &l.loading_wt_percent {
                check(
                    w >= 0.0 && w.is_finite(),
                    p,
                    "liquid.loading_wt_percent",
                    w,
                    "[0, inf)",
                )?;
            }
            check(
                (0.0..1.0).contains(&l.min_bridge_volume),
                p,
                "liquid.min_bridge_volume",
                l.min_bridge_volume,
                "[0, 1)",
            )?;
            if let Some(a) = l.wall_contact_angle_deg {
                check(
                    (0.0..90.0).contains(&a),
                    p,
                    "liquid.wall_contact_angle_deg",
                    a,
                    "[0, 90)",
                )?;
            }
            self.wetting()
                .map_err(|e| format!("{}: {e}", p.display()))?;
        }
        let v = &self.vessel;
        check(
            v.radius_mm > 0.0 && v.radius_mm.is_finite(),
            p,
            "vessel.radius_mm",
            v.radius_mm,
            "(0, inf)",
        )?;
        check(
            v.height_mm > 0.0 && v.height_mm.is_finite(),
            p,
            "vessel.height_mm",
            v.height_mm,
            "(0, inf)",
        )?;
        let i = &self.impeller;
        check(
            i.rpm >= 0.0 && i.rpm.is_finite(),
            p,
            "impeller.rpm",
            i.rpm,
            "[0, inf)",
        )?;
        check(
            i.hub_radius_mm >= 0.0,
            p,
            "impeller.hub_radius_mm",
            i.hub_radius_mm,
            "[0, tip_radius_mm)",
        )?;
        check(
            i.tip_radius_mm > i.hub_radius_mm && i.tip_radius_mm < v.radius_mm,
            p,
            "impeller.tip_radius_mm",
            i.tip_radius_mm,
            &format!("(hub_radius_mm, vessel.radius_mm) = ({}, {}) (the blades may not overlap the wall)", i.hub_radius_mm, v.radius_mm),
        )?;
        check(
            i.height_mm > 0.0,
            p,
            "impeller.height_mm",
            i.height_mm,
            "(0, inf)",
        )?;
        check(
            i.thickness_mm > 0.0,
            p,
            "impeller.thickness_mm",
            i.thickness_mm,
            "(0, inf)",
        )?;
        check(
            i.pitch_deg.abs() <= 90.0,
            p,
            "impeller.pitch_deg",
            i.pitch_deg,
            "[-90, 90]",
        )?;
        check(
            i.floor_clearance_mm >= 0.0,
            p,
            "impeller.floor_clearance_mm",
            i.floor_clearance_mm,
            "[0, inf) (the blades may not cut the floor)",
        )?;
        check(i.blades >= 1, p, "impeller.blades", i.blades, "[1, inf)")?;
        let top = self.impeller_shape().centre_z() * 2.0 - i.floor_clearance_mm * 1e-3;
        check(
            top < v.height_mm * 1e-3,
            p,
            "impeller.height_mm",
            i.height_mm,
            "a blade lower than the vessel",
        )?;
        check(
            self.species.len() == 2,
            p,
            "species",
            self.species.len(),
            "2 entries (filler, then additive)",
        )?;
        for sp in &self.species {
            check(
                sp.radius_mm > 0.0 && sp.radius_mm.is_finite(),
                p,
                "species.radius_mm",
                sp.radius_mm,
                "(0, inf)",
            )?;
            check(sp.count >= 1, p, "species.count", sp.count, "[1, inf)")?;
        }
        self.check_bed_fits(p)?;
        let m = &self.materials;
        check(
            m.density_kg_m3 > 0.0,
            p,
            "materials.density_kg_m3",
            m.density_kg_m3,
            "(0, inf)",
        )?;
        check(
            m.particle_shear_modulus_mpa > 0.0,
            p,
            "materials.particle_shear_modulus_MPa",
            m.particle_shear_modulus_mpa,
            "(0, inf)",
        )?;
        check(
            m.steel_shear_modulus_mpa > 0.0,
            p,
            "materials.steel_shear_modulus_MPa",
            m.steel_shear_modulus_mpa,
            "(0, inf)",
        )?;
        for (k, nu) in [
            ("materials.particle_poisson", m.particle_poisson),
            ("materials.steel_poisson", m.steel_poisson),
        ] {
            check((0.0..0.5).contains(&nu), p, k, nu, "[0, 0.5)")?;
        }
        let c = &self.contact;
        for (k, e) in [
            ("contact.particle_restitution", c.particle_restitution),
            ("contact.steel_restitution", c.steel_restitution),
        ] {
            check(e > 0.0 && e <= 1.0, p, k, e, "(0, 1]")?;
        }
        for (k, mu) in [
            ("contact.particle_friction", c.particle_friction),
            (
                "contact.particle_rolling_friction",
                c.particle_rolling_friction,
            ),
            ("contact.steel_friction", c.steel_friction),
            ("contact.steel_rolling_friction", c.steel_rolling_friction),
        ] {
            check(mu >= 0.0 && mu.is_finite(), p, k, mu, "[0, inf)")?;
        }
        let t = &self.time;
        check(
            t.rayleigh_fraction > 0.0 && t.rayleigh_fraction <= MAX_RAYLEIGH_FRACTION,
            p,
            "time.rayleigh_fraction",
            t.rayleigh_fraction,
            &format!("(0, {MAX_RAYLEIGH_FRACTION}] (the stability limit of the time step)"),
        )?;
        for (k, x) in [
            ("time.settle_s", t.settle_s),
            ("time.mix_s", t.mix_s),
            ("time.vtk_every_s", t.vtk_every_s),
        ] {
            check(x >= 0.0 && x.is_finite(), p, k, x, "[0, inf)")?;
        }
        for (k, x) in [
            ("time.sample_every_s", t.sample_every_s),
            ("time.checkpoint_every_s", t.checkpoint_every_s),
        ] {
            check(x > 0.0 && x.is_finite(), p, k, x, "(0, inf)")?;
        }
        let n = self.species.iter().map(|s| s.count).sum::<usize>();
        check(
            self.mixing.samples >= 2,
            p,
            "mixing.samples",
            self.mixing.samples,
            "[2, inf)",
        )?;
        check(
            self.mixing.sample_particles >= 1 && self.mixing.sample_particles <= n,
            p,
            "mixing.sample_particles",
            self.mixing.sample_particles,
            &format!("[1, {n}] (the particle count)"),
        )?;
        Ok(())
    }

    /// Refuses, before any work, a bed whose beads could not fit the vessel even at a random
    /// close packing ([`RANDOM_CLOSE_PACKING`]): their solid volume over that fraction
    /// against the vessel's free volume (the cylinder less the parametric blades' boxes; an
    /// STL impeller's volume is not subtracted).
    fn check_bed_fits(&self, p: &Path) -> Result<()> {
        let ball = |r_mm: f64| 4.0 / 3.0 * std::f64::consts::PI * (r_mm * 1e-1).powi(3);
        let solid: f64 = self
            .species
            .iter()
            .map(|s| s.count as f64 * ball(s.radius_mm))
            .sum();
        let (v, i) = (&self.vessel, &self.impeller);
        let cylinder = std::f64::consts::PI * (v.radius_mm * 0.1).powi(2) * v.height_mm * 0.1;
        let blades = match i.stl {
            Some(_) => 0.0,
            None => {
                i.blades as f64
                    * (i.tip_radius_mm - i.hub_radius_mm)
                    * i.height_mm
                    * i.thickness_mm
                    * 1e-3
            }
        };
        let free = cylinder - blades;
        let packed = solid / RANDOM_CLOSE_PACKING;
        if packed <= free {
            return Ok(());
        }
        let counts: Vec<String> = self
            .species
            .iter()
            .map(|s| format!("{} {}", s.count, s.name))
            .collect();
        Err(Error::Invalid(format!(
            "{}: the bed does not fit its vessel: {} beads (species.count) are {solid:.1} cm³ \
             of solid, {packed:.1} cm³ at a random close packing (φ = {RANDOM_CLOSE_PACKING}), \
             against the vessel's free volume of {free:.1} cm³ (the cylinder of \
             vessel.radius_mm = {} and vessel.height_mm = {}, {cylinder:.1} cm³, less the \
             blades' {blades:.2} cm³); lower species.count or enlarge the vessel",
            p.display(),
            counts.join(" + "),
            v.radius_mm,
            v.height_mm,
        )))
    }

    /// The parametric impeller [m, rad].
    pub fn impeller_shape(&self) -> Impeller {
        let i = &self.impeller;
        Impeller {
            hub_radius: i.hub_radius_mm * 1e-3,
            tip_radius: i.tip_radius_mm * 1e-3,
            height: i.height_mm * 1e-3,
            thickness: i.thickness_mm * 1e-3,
            pitch: i.pitch_deg.to_radians(),
            floor_clearance: i.floor_clearance_mm * 1e-3,
            blades: i.blades,
        }
    }

    /// The particle material.
    pub fn particle_material(&self) -> Material {
        let m = &self.materials;
        Material::from_shear(
            m.particle_shear_modulus_mpa * 1e6,
            m.particle_poisson,
            m.density_kg_m3,
        )
    }

    /// The time step [s].
    pub fn dt(&self) -> f64 {
        let r_min = self
            .species
            .iter()
            .map(|s| s.radius_mm)
            .fold(f64::INFINITY, f64::min)
            * 1e-3;
        self.time.rayleigh_fraction * crate::rayleigh_time(r_min, &self.particle_material())
    }

    /// The blades at mixing time `t` [s] (the impeller turned by ω·t from its body frame, where
    /// blade b's centre line lies at azimuth 2πb/n), for [`crate::mixer::agglomerate`]; `None` for an
    /// impeller read from an STL file (its blades' azimuths are not known).
    pub fn blades(&self, t: f64) -> Option<crate::mixer::agglomerate::Blades> {
        if self.impeller.stl.is_some() {
            return None;
        }
        let shape = self.impeller_shape();
        let n = shape.blades;
        Some(crate::mixer::agglomerate::Blades {
            azimuth: (0..n)
                .map(|b| std::f64::consts::TAU * b as f64 / n as f64 + self.omega() * t)
                .collect(),
            counter_clockwise: self.omega() > 0.0,
            top: 2.0 * shape.centre_z() - shape.floor_clearance,
            tip: shape.tip_radius,
        })
    }

    /// The walls, with the impeller turning at `omega` [rad/s].
    ///
    /// # Errors
    /// When the STL file cannot be read.
    pub fn walls(&self, omega: f64) -> crate::Result<Vec<WallEntry>> {
        let v = &self.vessel;
        let tris = match &self.impeller.stl {
            Some(f) => read_stl(&self.dir.join(f))?,
            None => self.impeller_shape().triangles(),
        };
        let mut walls = vec![
            WallEntry {
                wall: Wall::Plane { z: 0.0, up: true },
                material: 0,
            },
            WallEntry {
                wall: Wall::Cylinder {
                    radius: v.radius_mm * 1e-3,
                },
                material: 0,
            },
            WallEntry {
                wall: Wall::Mesh(Box::new(Mesh::new(tris, omega))),
                material: 0,
            },
        ];
        if v.lid {
            walls.push(WallEntry {
                wall: Wall::Plane {
                    z: v.height_mm * 1e-3,
                    up: false,
                },
                material: 0,
            });
        }
        Ok(walls)
    }

    /// The impeller's angular speed [rad/s].
    pub fn omega(&self) -> f64 {
        self.impeller.rpm * 2.0 * std::f64::consts::PI / 60.0
    }

    /// The contact laws (species share the particle material; walls are steel).
    pub fn laws(&self) -> Laws {
        let m = &self.materials;
        let steel = Material::from_shear(
            m.steel_shear_modulus_mpa * 1e6,
            m.steel_poisson,
            crate::engine::material::STEEL_DENSITY_KG_M3,
        );
        let c = &self.contact;
        let pp = Interaction {
            restitution: c.particle_restitution,
            friction: c.particle_friction,
            rolling_friction: c.particle_rolling_friction,
        };
        let pw = Interaction {
            restitution: c.steel_restitution,
            friction: c.steel_friction,
            rolling_friction: c.steel_rolling_friction,
        };
        let mat = self.particle_material();
        Laws::hertz_mindlin(&[mat, mat], &[steel], |_, _| pp, |_, _| pw)
    }

    /// The Verlet skin [m]: [`SKIN_PER_RADIUS`] of the largest radius.
    pub fn skin(&self) -> f64 {
        SKIN_PER_RADIUS * self.species.iter().map(|s| s.radius_mm).fold(0.0, f64::max) * 1e-3
    }

    /// A builder of this scene's system of `particles` in the walls `walls` (the scene's at
    /// some impeller speed, [`Scene::walls`]): its laws, time step and skin.
    pub fn builder(&self, particles: Particles, walls: Vec<WallEntry>) -> Builder {
        System::builder(particles, self.laws())
            .walls(walls)
            .time_step(self.dt())
            .skin(self.skin())
    }
}
