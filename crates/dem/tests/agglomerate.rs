//! Agglomerates of a hand-built state: which particles the bridges join, which additive
//! particles are bonded to a filler, and which sit behind a blade, all counted by hand.

use bridge_models::FittedBridge;
use dem::engine::liquid::{Liquid, Model, Wetting};
use dem::mixer::agglomerate::{agglomerates, Blades};
use dem::{Adhesion, Particles, Touching, V3};
use std::sync::Arc;

const R_F: f64 = 0.92e-3;
const R_A: f64 = 0.46e-3;

/// Filler 0 at azimuth 0 with a film; additive 1 touching it (azimuth ≈ 7.8°); additive 2
/// alone at azimuth 180°; filler 3 touching filler 0 outwards. Bridges form on 0–1 and 0–3.
fn state() -> (Particles, Liquid) {
    let mut p = Particles::default();
    let x0 = V3::new(10e-3, 0.0, 1e-3);
    p.push(0, R_F, 2500.0, x0);
    p.push(1, R_A, 2500.0, x0 + V3::new(0.0, R_F + R_A - 1e-7, 0.0));
    p.push(1, R_A, 2500.0, V3::new(-10e-3, 0.0, 1e-3));
    p.push(0, R_F, 2500.0, x0 + V3::new(2.0 * R_F - 1e-7, 0.0, 0.0));
    let m: Model = Arc::new(FittedBridge::paper_published());
    let wetting = Wetting {
        gamma: 0.073,
        angle: vec![0.0, 0.0],
        model: vec![vec![m.clone(), m.clone()], vec![m.clone(), m]],
        wall: None,
        min_volume: dem::engine::liquid::MIN_BRIDGE_VOLUME,
    };
    let mut liquid = Liquid::new(vec![1e-10, 0.0, 0.0, 0.0], wetting);
    let ev = liquid.apply(
        &mut p,
        &Touching::pairs(vec![&[(0, 1), (0, 3)]]),
        &mut Adhesion::none(),
    );
    assert_eq!(ev.formed, 2);
    (p, liquid)
}

#[test]
fn components_bonding_and_the_region_behind_a_blade() {
    let (p, liquid) = state();
    // one blade at 30°, turning counter-clockwise: it has just passed additive 1 (lag ≈ 22°,
    // within the first third of its 360° sector), not additive 2 (lag 210°)
    let blade = |ccw: bool| Blades {
        azimuth: vec![30f64.to_radians()],
        counter_clockwise: ccw,
        top: 5e-3,
        tip: 9.5e-3,
    };
    let g = agglomerates(&p, liquid.bridges(), Some(&blade(true)));
    assert_eq!((g.components, g.largest), (1, 3)); // {0, 1, 3}
    assert_eq!(g.bed.additive, 2);
    assert_eq!(g.bed.bonded_share, Some(0.5));
    assert_eq!(g.bed.cross_per_additive, Some(0.5));
    let [layer, behind] = g.layer.unwrap();
    assert_eq!((layer.additive, layer.bonded_share), (2, Some(0.5)));
    assert_eq!((behind.additive, behind.bonded_share), (1, Some(1.0)));
    assert_eq!(behind.cross_per_additive, Some(1.0));
    // reaching beyond a 9.5 mm tip (centre distance + radius): all four, fillers 0 and 3 (10.92,
    // 12.76 mm) and additives 1 (10.09 + 0.46) and 2 (10.46 mm): half, as of the layer
    assert_eq!(g.additive_share, Some([Some(0.5), Some(0.5)]));
    let wide = Blades {
        tip: 10.6e-3,
        ..blade(true)
    };
    // beyond a 10.6 mm tip only the fillers reach
    let g = agglomerates(&p, liquid.bridges(), Some(&wide));
    assert_eq!(g.additive_share, Some([Some(0.5), Some(0.0)]));
    // turning the other way, additive 1 lies ahead (lag 338°) and additive 2 at 150°,
    // beyond the first third: no additive behind
    let g = agglomerates(&p, liquid.bridges(), Some(&blade(false)));
    let [_, behind] = g.layer.unwrap();
    assert_eq!((behind.additive, behind.bonded_share), (0, None));
    // a layer below every particle holds none
    let low = Blades {
        top: 0.5e-3,
        ..blade(true)
    };
    let [layer, _] = agglomerates(&p, liquid.bridges(), Some(&low))
        .layer
        .unwrap();
    assert_eq!(layer.additive, 0);
    // without bridges (a dry run): every particle alone, no additive bonded
    let g = agglomerates(&p, &[], Some(&blade(true)));
    assert_eq!((g.components, g.largest), (0, 1));
    assert_eq!(g.bed.bonded_share, Some(0.0));
    assert_eq!(g.additive_share, Some([Some(0.5), Some(0.5)]));
}
