//! What the dem crate's integration tests share: the paper's glass beads (Table 1), their
//! wetting, and a thread pool of a given size. Each test file uses a part of it.
#![allow(dead_code)]

use bridge_models::FittedBridge;
use dem::engine::liquid::{Model, Wetting};
use dem::Material;
use std::sync::Arc;

/// Glass (Table 1 of the paper).
pub const GLASS: Material = Material {
    youngs_modulus: 5.4e8,
    poisson_ratio: 0.25,
    density: 2500.0,
};
/// Table 1: filler and additive radii [m], γ of water [N/m].
pub const R_FILLER: f64 = 0.92e-3;
pub const R_ADDITIVE: f64 = 0.46e-3;
pub const GAMMA: f64 = 0.073;

/// The paper's wetting: filler θ = 0, additive θ = 60°, the published Eqs. 15–17 for every
/// pair (the DEM evaluates whatever model a pair is given).
pub fn wetting() -> Wetting {
    let m: Model = Arc::new(FittedBridge::paper_published());
    Wetting {
        gamma: GAMMA,
        angle: vec![0.0, 60f64.to_radians()],
        model: vec![vec![m.clone(), m.clone()], vec![m.clone(), m]],
        wall: None,
        min_volume: dem::engine::liquid::MIN_BRIDGE_VOLUME,
    }
}

/// 5 wt % water on a glass filler particle [m³].
pub fn film() -> f64 {
    0.05 * GLASS.density * 4.0 / 3.0 * std::f64::consts::PI * R_FILLER.powi(3) / 1000.0
}

/// `threads` worker threads running `f`.
pub fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}
