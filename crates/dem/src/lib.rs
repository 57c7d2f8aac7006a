/*!
Discrete-element engine for the paper's bladed mixer (§2): spheres in structure-of-arrays
form, a contact law composed of sub-models (Hertz normal, Tsuji damping, Mindlin tangential
with history, constant-directional-torque rolling, and adhesion: a liquid bridge's pull while
its particles touch), cell-list neighbour search with a Verlet
skin and displacement-triggered rebuilds (particles re-sorted by cell at each), analytic and
triangle-mesh walls (rotating about z), velocity-Verlet stepping, parallel with rayon and
deterministic (bit-identical on any thread count). SI units throughout.
*/
#![warn(missing_docs)]

pub mod agglomerate;
pub mod benchmark;
pub mod bundle;
pub mod checkpoint;
pub mod contact;
pub mod domain;
pub mod error;
pub mod fill;
pub mod impeller;
pub mod liquid;
pub mod material;
pub mod mix;
pub mod mixing;
pub mod neighbor;
pub mod particles;
pub mod scene;
pub mod simd;
pub mod simulation;
pub mod system;
pub mod vtk;
pub mod walls;

pub use error::{Error, Result};
pub use material::{Interaction, Material, PairConstants};
pub use particles::{Particles, V3};
pub use simulation::Simulation;
pub use system::{
    Adhesion, Builder, ContactHook, ContactStats, Laws, PeakContact, Slot, Stats, System, Touching,
    WallEntry,
};
pub use walls::{Mesh, Wall};

/// The Rayleigh time of the smallest particle, π r √(ρ/G) / (0.1631 ν + 0.8766) [s]: the
/// usual bound on a stable Hertzian time step.
pub fn rayleigh_time(radius: f64, m: &Material) -> f64 {
    std::f64::consts::PI * radius * (m.density / m.shear_modulus()).sqrt()
        / (0.1631 * m.poisson_ratio + 0.8766)
}
