//! What the dem crate's integration tests share: the paper's glass beads (Table 1), their
//! wetting, and a thread pool of a given size. Each test file uses a part of it.
#![allow(dead_code)]

use bridge_models::FittedBridge;
use dem::engine::liquid::{Model, Wetting};
use dem::Material;
use std::path::{Path, PathBuf};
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

/// The 300-bead test scene (`tests/fixtures/tiny-scene.toml`) as a 120° sector with a 2.4 mm
/// shaft (the clearance needs 2.09 mm: 2ρ sin 60° > 2 (2 r_filler + skin)).
pub fn tiny_sector() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/tiny-scene.toml"),
    )
    .unwrap()
    .replace("lid = true", "lid = true\nsector_deg = 120.0")
    .replace("blades = 3", "blades = 3\nshaft_radius_mm = 2.4")
}

/// The tiny sector made wet (666 beads in a wider vessel, 5 wt % water on the filler, the
/// paper's fits, wall bridges): the scene of `tests/sector.rs`'s wet run.
pub fn wet_sector() -> String {
    let fits = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fits");
    format!(
        "{}\n[liquid]\nsurface_tension_N_m = 0.073\ndensity_kg_m3 = 1000.0\n\
         contact_angle_deg = [0.0, 0.0]\nloading_wt_percent = [5.0, 0.0]\n\
         cross_model = \"{}\"\nsame_model = \"mikami\"\nwall_model = \"{}\"\n",
        tiny_sector()
            .replace("radius_mm = 9.0", "radius_mm = 14.0")
            .replace("height_mm = 14.0", "height_mm = 20.0")
            .replace("tip_radius_mm = 8.4", "tip_radius_mm = 12.6")
            .replace("count = 150", "count = 1000")
            .replace("mix_s = 0.02", "mix_s = 0.01"),
        fits.join("paper-case-best.toml").display(),
        fits.join("wall-theta0.toml").display(),
    )
}

/// Writes `text` to `dir/name` (making `dir`), and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The particles of `p` in id order.
pub fn by_id(p: &dem::Particles) -> dem::Particles {
    let mut idx = Vec::new();
    p.index_of_ids(&mut idx);
    let mut q = p.clone();
    q.permute(&idx);
    q
}

/// The largest distance [m] between particle k of `a` and the nearest image (turned by 0,
/// ±α of `s`; as it is without a sector) of particle k of `b`, both in id order.
pub fn apart(
    s: Option<&dem::engine::sector::Sector>,
    a: &dem::Particles,
    b: &dem::Particles,
) -> f64 {
    (0..a.len())
        .map(|k| match s {
            Some(s) => [-1, 0, 1]
                .iter()
                .map(|&t| (s.turn_by(&b.pos[k], t) - a.pos[k]).norm())
                .fold(f64::INFINITY, f64::min),
            None => (b.pos[k] - a.pos[k]).norm(),
        })
        .fold(0.0, f64::max)
}
