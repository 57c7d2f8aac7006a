/*!
Discrete-element engine for the paper's bladed mixer (§2), in three parts: [`engine`] (the
DEM: particles, contact law, neighbours, walls, the step with its contact events, the liquid
and the simulation that owns them), [`mixer`] (the paper's vessel and impeller, scenes, fill,
the mixing run, the mixing index) and [`io`] (checkpoints, VTK, run folders). The engine: spheres in structure-of-arrays
form, a contact law composed of sub-models (Hertz normal, Tsuji damping, Mindlin tangential
with history, constant-directional-torque rolling, and adhesion: a liquid bridge's pull while
its particles touch), cell-list neighbour search with a Verlet
skin and displacement-triggered rebuilds (particles re-sorted by cell at each), analytic and
triangle-mesh walls (rotating about z), velocity-Verlet stepping, parallel with rayon and
deterministic (bit-identical on any thread count). SI units throughout.
*/
#![warn(missing_docs)]

pub mod engine;
pub mod error;
pub mod io;
pub mod mixer;

pub use engine::material::{Interaction, Material, PairConstants};
pub use engine::particles::{Particles, V3};
pub use engine::simulation::Simulation;
pub use engine::system::{
    Adhesion, Builder, ContactHook, ContactStats, ContactSums, Laws, PeakContact, Slot, Stats,
    System, Touching, WallEntry,
};
pub use engine::walls::{Mesh, Spin, Wall};
pub use error::{Error, Result};

/// The Rayleigh time of the smallest particle, π r √(ρ/G) / (0.1631 ν + 0.8766) [s]: the
/// usual bound on a stable Hertzian time step.
pub fn rayleigh_time(radius: f64, m: &Material) -> f64 {
    std::f64::consts::PI * radius * (m.density / m.shear_modulus()).sqrt()
        / (0.1631 * m.poisson_ratio + 0.8766)
}
