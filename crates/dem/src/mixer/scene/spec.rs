//! The sections of a scene file, as serde reads them (units in the key names).

use serde::Deserialize;
use std::path::PathBuf;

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
    /// The periodic sector simulated [deg]: 360 (the whole vessel, the default) or 360/n for
    /// an n ≥ 3 that divides the impeller's blades (120 for three blades): one of n identical
    /// wedges with rotational periodic faces, holding 1/n of each species' `count` (which
    /// stays the whole vessel's). A sector needs a shaft (`impeller.shaft_radius_mm`).
    #[serde(default = "whole_vessel")]
    pub sector_deg: f64,
}

fn whole_vessel() -> f64 {
    360.0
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
    /// A shaft on the axis, from the floor to the lid, turning with the impeller [mm] (0, the
    /// default: none), at most the hub radius.
    #[serde(default)]
    pub shaft_radius_mm: f64,
    /// The impeller's spin-up [s]: from rest at the start of mixing to `rpm` at a constant
    /// angular acceleration over this time (0, the default: at full speed at once).
    #[serde(default)]
    pub spin_up_s: f64,
}

/// One particle species.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Species {
    /// Name ("filler", "additive").
    pub name: String,
    /// Radius [mm].
    pub radius_mm: f64,
    /// Number of particles in the whole vessel (a sector holds its share).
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
    /// Mixing-index sampling interval [s]: the k-th sample is at the step nearest k times it
    /// (as are the frames and checkpoints at theirs).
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

impl LiquidSpec {
    /// The film [m³] a particle of species `kind` and mass `mass` [kg] is loaded with: its
    /// species' loading (weight per cent of its mass) at the liquid's density.
    pub fn loaded_film(&self, kind: u8, mass: f64) -> f64 {
        0.01 * self.loading_wt_percent[kind as usize] * mass / self.density_kg_m3
    }
}
