//! Limits the solution must reach and its convergence under tolerance refinement.

use std::f64::consts::PI;
use young_laplace::transfer::transfer_ratio_i;
use young_laplace::{Branch, Bridge, Geometry, Rupture, Tolerances};

fn rupture(geom: Geometry, v: f64, tol: Tolerances) -> Rupture {
    Bridge::new(geom, v, tol)
        .unwrap()
        .family()
        .unwrap()
        .rupture()
        .unwrap()
}

/// Errors against a run at accuracy 1e-13 fall with the requested accuracy and stay below it:
/// the default (1e-8) meets the 1e-9 target for F*, H*, S_B and TF_i.
#[test]
fn converges_under_tolerance_refinement() {
    for (geom, v) in [
        (
            Geometry::spheres(1.5, 0.75, 0.0, 20f64.to_radians()).unwrap(),
            0.01,
        ),
        (
            Geometry::spheres(10.0, 1.0, 30f64.to_radians(), 60f64.to_radians()).unwrap(),
            1e-4,
        ),
    ] {
        let reference = rupture(geom, v, Tolerances::for_accuracy(1e-13));
        let mut last = f64::INFINITY;
        for eps in [1e-4, 1e-6, 1e-8] {
            let r = rupture(geom, v, Tolerances::for_accuracy(eps));
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            let err = [
                rel(r.s_rupture, reference.s_rupture),
                rel(r.state.f_star, reference.state.f_star),
                rel(r.state.h_star, reference.state.h_star),
                (r.transfer_ratio_i - reference.transfer_ratio_i).abs(),
            ]
            .into_iter()
            .fold(0.0, f64::max);
            let target = if eps == 1e-8 { 1e-9 } else { eps };
            assert!(err <= target, "eps {eps}: error {err:e} above {target:e}");
            assert!(err <= last, "eps {eps}: error {err:e} grew from {last:e}");
            last = err;
        }
    }
}

/// Mirror symmetry: equal spheres with equal angles split the liquid evenly, by the profile
/// split at its neck (to 1e-9 at a fold). At θ ≥ 30° some of these families end at their
/// symmetry-breaking bifurcation rather than a fold, where the rupture reports ½ by symmetry:
/// there the split of the computed profile is checked against ½ to 1e-4.
#[test]
fn equal_spheres_share_the_liquid_evenly() {
    let mut branch_points = 0;
    for theta in [0.0, 30.0, 60.0, 80.0f64] {
        let t = theta.to_radians();
        for v in [1e-4, 0.05] {
            let fam = Bridge::new(
                Geometry::spheres(1.0, 1.0, t, t).unwrap(),
                v,
                Tolerances::default(),
            )
            .unwrap()
            .family()
            .unwrap();
            let r = fam.rupture().unwrap();
            // TF_i from the split of the profile at its neck, whatever the family's end: the
            // rupture reports ½ at a branch point by symmetry, where the computed state is
            // mirror-symmetric only to ~tol/σ_min (rupture.rs: 2e-5 measured), so the split
            // is held to 1e-4 there and to 1e-9 at a fold
            let st = &r.state;
            let u = fam.problem().scales.scale(st.h_star, st.beta_i, st.s);
            let shot = fam.shoot(u, true).unwrap();
            let split = transfer_ratio_i(&fam.bridge().geom, &shot).unwrap();
            let at_branch = fam.ends_at_branch_point();
            branch_points += usize::from(at_branch);
            let tol = if at_branch { 1e-4 } else { 1e-9 };
            assert!(
                (split - 0.5).abs() < tol,
                "θ = {theta}°, V = {v}: TF_i from the profile = {split}"
            );
            assert!(
                (r.transfer_ratio_i - 0.5).abs() < tol,
                "θ = {theta}°, V = {v}: TF_i = {}",
                r.transfer_ratio_i
            );
        }
    }
    assert!(
        branch_points >= 2,
        "{branch_points} families ended at a branch point"
    );
}

/// Swapping the particles: the family seen from j has the same S_B and F*, and TF_j = 1 − TF_i.
#[test]
fn swapping_the_particles_changes_nothing_but_the_labels() {
    let geom = Geometry::spheres(2.0, 0.5, 10f64.to_radians(), 50f64.to_radians()).unwrap();
    let a = rupture(geom, 3e-3, Tolerances::default());
    let b = rupture(geom.swapped().unwrap(), 3e-3, Tolerances::default());
    assert!((a.s_rupture - b.s_rupture).abs() < 1e-9 * a.s_rupture);
    assert!((a.state.f_star - b.state.f_star).abs() < 1e-9 * a.state.f_star);
    assert!((a.transfer_ratio_i + b.transfer_ratio_i - 1.0).abs() < 1e-9);
}

/// V → 0 at contact: F* → π(cos θ_i + cos θ_j) (the 2π(cos θ_i + cos θ_j)/2 in r_ij
/// units). The leading correction is linear in the contact radius a = (2V/π)^¼, so the
/// Richardson extrapolation of two small volumes must reach the limit far closer than either.
#[test]
fn small_volume_force_at_contact() {
    for (ti, tj) in [(0.0f64, 0.0f64), (0.0, 40.0), (30.0, 60.0)] {
        let geom = Geometry::spheres(1.0, 2.0, ti.to_radians(), tj.to_radians()).unwrap();
        let limit = PI * (ti.to_radians().cos() + tj.to_radians().cos());
        let f_at = |v: f64| {
            let fam = Bridge::new(geom, v, Tolerances::default())
                .unwrap()
                .family()
                .unwrap();
            (
                (2.0 * v / PI).powf(0.25),
                fam.state(0.0, Branch::Stable).unwrap().f_star,
            )
        };
        let (a1, f1) = f_at(1e-6);
        let (a2, f2) = f_at(1e-8);
        let extrapolated = (a1 * f2 - a2 * f1) / (a1 - a2);
        let [e1, e2, e0] = [f1, f2, extrapolated].map(|f| ((f - limit) / limit).abs());
        assert!(
            e2 < e1 && e2 < 0.05,
            "θ = ({ti}, {tj}): errors {e1:e}, {e2:e}"
        );
        assert!(e0 < 0.1 * e2, "extrapolated error {e0:e} vs {e2:e}");
    }
}

/// V → 0 rupture distance, equal spheres and angles: Lian et al. (1993), S_B ≈ (1 + θ/2) V^⅓
/// (θ in rad), an empirical fit they report good to a few per cent for θ ≤ 40°; exact as θ → 0.
#[test]
fn small_volume_rupture_distance_follows_lian() {
    let v: f64 = 1e-7;
    for (theta, tol) in [(0.0f64, 0.01), (20.0, 0.05), (40.0, 0.05)] {
        let t = theta.to_radians();
        let r = rupture(
            Geometry::spheres(1.0, 1.0, t, t).unwrap(),
            v,
            Tolerances::default(),
        );
        let lian = (1.0 + 0.5 * t) * v.cbrt();
        let rel = (r.s_rupture - lian).abs() / lian;
        assert!(
            rel < tol,
            "θ = {theta}°: S_B = {}, Lian {lian}",
            r.s_rupture
        );
    }
}

/// A sphere of radius R_j → ∞ becomes a wall: the difference in F* and S_B falls like 1/R_j
/// (the sphere's surface departs from the plane by y²/(2R_j) across the wetted radius).
#[test]
fn large_sphere_approaches_the_wall() {
    let (ti, tj) = (10f64.to_radians(), 30f64.to_radians());
    let v = 1e-3;
    let wall = rupture(
        Geometry::sphere_wall(1.0, ti, tj).unwrap(),
        v,
        Tolerances::default(),
    );
    let wall_f0 = Bridge::new(
        Geometry::sphere_wall(1.0, ti, tj).unwrap(),
        v,
        Tolerances::default(),
    )
    .unwrap()
    .family()
    .unwrap()
    .state(0.0, Branch::Stable)
    .unwrap()
    .f_star;
    // sphere i of radius 1 against a sphere of radius r_j: V and S in units of 2 r_i as for
    // the wall, i.e. rescaled from r_ij units
    let diff = |r_j: f64| {
        let g = Geometry::spheres(1.0, r_j, ti, tj).unwrap();
        let k = 2.0 / g.r_ij; // length ratio r_ij(wall)/r_ij(spheres)
        let fam = Bridge::new(g, v * k.powi(3), Tolerances::default())
            .unwrap()
            .family()
            .unwrap();
        let r = fam.rupture().unwrap();
        let f0 = fam.state(0.0, Branch::Stable).unwrap().f_star / k;
        (
            ((f0 - wall_f0) / wall_f0).abs(),
            ((r.s_rupture / k - wall.s_rupture) / wall.s_rupture).abs(),
        )
    };
    let (f10, s10) = diff(10.0);
    let (f100, s100) = diff(100.0);
    for (d10, d100) in [(f10, f100), (s10, s100)] {
        let ratio = d10 / d100;
        assert!(
            (5.0..20.0).contains(&ratio),
            "difference should fall ~10× from R_j = 10 to 100: {d10:e} → {d100:e}"
        );
    }
}

/// The two end conditions formulate one curve: where both are regular (θ_j = 25°, between
/// the gap condition's cylinder-like ends and the angle condition's tangential contact), each
/// alone gives the same S_B, F* and TF_i to the default accuracy (1e-9).
#[test]
fn both_end_conditions_trace_the_same_family() {
    use young_laplace::shooting::EndCondition;
    let t = 25f64.to_radians();
    let bridge = Bridge::new(
        Geometry::spheres(1.0, 1.0, t, t).unwrap(),
        0.02,
        Tolerances::default(),
    )
    .unwrap();
    let gap = bridge
        .family_with(EndCondition::Gap)
        .unwrap()
        .rupture()
        .unwrap();
    let angle = bridge
        .family_with(EndCondition::Angle)
        .unwrap()
        .rupture()
        .unwrap();
    assert!((gap.s_rupture / angle.s_rupture - 1.0).abs() < 1e-9);
    assert!((gap.state.f_star / angle.state.f_star - 1.0).abs() < 1e-9);
    assert!((gap.transfer_ratio_i - angle.transfer_ratio_i).abs() < 1e-9);
}
