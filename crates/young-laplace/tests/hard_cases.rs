//! Hard cases (issue 2 §7): each converges to tolerance with its invariants, or returns a typed
//! error that says why — never a panic, a NaN or a wrong number.

use proptest::prelude::*;
use young_laplace::geometry::cap_volume_beta;
use young_laplace::{Branch, Bridge, BridgeState, Geometry, SolveError, Tolerances};

/// Invariants of a converged state, at the default accuracy (1e-8, corrector 1e-9):
/// finite outputs, the force identity (Eq. 14a at the neck = Eq. 14b at both contact
/// lines, which the solve does not impose) and the volume constraint (the solve's own
/// volume here; [`solve`] recomputes it from the profile).
fn check_invariants(st: &BridgeState, v: f64) {
    let all = [
        st.s,
        st.v,
        st.h_star,
        st.beta_i,
        st.y_i,
        st.x_j,
        st.y_j,
        st.x_neck,
        st.y_neck,
        st.f_star,
        st.f_star_neck,
        st.f_star_j,
        st.arc_length,
    ];
    assert!(
        all.iter().all(|x| x.is_finite()),
        "non-finite output {st:?}"
    );
    assert!(st.beta_j.is_none_or(|b| b.is_finite() && b > 0.0));
    let f = st.f_star.abs().max(1e-300);
    assert!((st.f_star - st.f_star_neck).abs() <= 1e-7 * f, "{st:?}");
    assert!((st.f_star - st.f_star_j).abs() <= 1e-7 * f, "{st:?}");
    assert!((st.v - v).abs() <= 1e-8 * v, "V {} vs {v}", st.v);
    // the neck is the thinnest section (a symmetric bridge reports y_i when the contact-line
    // radii agree to 1e-9)
    assert!(st.y_neck <= st.y_i.min(st.y_j) * (1.0 + 1e-9));
}

fn geometry(psi: f64, ti: f64, tj: f64) -> Geometry {
    if psi == 0.0 {
        Geometry::sphere_wall(1.0, ti.to_radians(), tj.to_radians()).unwrap()
    } else {
        Geometry::spheres(psi, 1.0, ti.to_radians(), tj.to_radians()).unwrap()
    }
}

/// The volume of a state recomputed from its profile, not the solve's own: π∫y² dx − cap_i −
/// cap_j (Eq. 13) as π∫y² cos ψ ds by Simpson's rule on 2,001 points even in arc length (the
/// rule's error ~(Δψ per step)⁴ ≈ (π/2000)⁴ ≈ 6e-12 relative), each integrated from the
/// last at the shot's tolerance.
fn profile_volume(fam: &young_laplace::FamilyTrace, st: &BridgeState) -> f64 {
    let pts = fam.profile(st, 2001).unwrap();
    let f: Vec<f64> = pts.iter().map(|[_, y, psi]| y * y * psi.cos()).collect();
    let ds = st.arc_length / (f.len() - 1) as f64;
    let simpson: f64 = (0..f.len() - 1)
        .step_by(2)
        .map(|k| f[k] + 4.0 * f[k + 1] + f[k + 2])
        .sum::<f64>()
        * ds
        / 3.0;
    let g = fam.problem().geom;
    let cap_j = match (g.r_j(), st.beta_j) {
        (Some(r_j), Some(b)) => cap_volume_beta(r_j, b),
        _ => 0.0,
    };
    std::f64::consts::PI * simpson - cap_volume_beta(g.r_i, st.beta_i) - cap_j
}

/// Solves the family, its rupture and the states at `fractions` of S_B on the stable branch;
/// each state's volume recomputed from its profile is V to 1e-8 (the solve's tolerance).
fn solve(geom: Geometry, v: f64, fractions: &[f64]) -> Result<Vec<BridgeState>, SolveError> {
    let fam = Bridge::new(geom, v, Tolerances::default())?.family()?;
    let s_b = fam.rupture()?.s_rupture;
    assert!(s_b > 0.0 && s_b.is_finite(), "S_B = {s_b}");
    let states = fractions
        .iter()
        .map(|f| fam.state(f * s_b, Branch::Stable))
        .collect::<Result<Vec<_>, _>>()?;
    for st in &states {
        let vp = profile_volume(&fam, st);
        assert!(
            (vp - v).abs() <= 1e-8 * v,
            "V from the profile {vp} vs {v}: {st:?}"
        );
    }
    Ok(states)
}

/// The corners of the domain that this solver covers: V from 1e-7 to 1, θ up to 85°,
/// θ_i ≠ θ_j, Ψ from 1 to 10 and the wall, S = 0, mid-range and within 1e-6 of S_B.
#[test]
fn domain_corners_converge() {
    for psi in [1.0, 10.0, 0.0] {
        for (ti, tj) in [(0.0, 20.0), (85.0, 85.0), (30.0, 70.0)] {
            for v in [1e-7, 1e-3, 1.0] {
                let states = solve(geometry(psi, ti, tj), v, &[0.0, 0.5, 1.0 - 1e-6])
                    .unwrap_or_else(|e| panic!("Ψ {psi}, θ ({ti}, {tj}), V {v}: {e}"));
                for st in &states {
                    check_invariants(st, v);
                }
                // the force falls with S on the stable branch of wetting bridges
                if ti + tj < 90.0 {
                    assert!(states[0].f_star > states[2].f_star);
                }
            }
        }
    }
}

/// Near rupture, both branches exist and approach each other: at S = S_B(1 − 1e-6) the stable
/// and unstable necks differ by O(√1e-6) of the neck (the fold is quadratic).
#[test]
fn both_branches_meet_at_the_fold() {
    let fam = Bridge::new(geometry(2.0, 0.0, 20.0), 0.01, Tolerances::default())
        .unwrap()
        .family()
        .unwrap();
    let s_b = fam.s_rupture();
    let s = s_b * (1.0 - 1e-6);
    let a = fam.state(s, Branch::Stable).unwrap();
    let b = fam.state(s, Branch::Unstable).unwrap();
    check_invariants(&a, 0.01);
    check_invariants(&b, 0.01);
    assert!(a.y_neck > b.y_neck, "stable has the larger neck");
    let gap = (a.y_neck - b.y_neck) / a.y_neck;
    assert!(gap > 1e-5 && gap < 1e-2, "neck gap {gap:e}");
    // far from the fold the two branches are far apart
    let c = fam.state(0.5 * s_b, Branch::Unstable).unwrap();
    check_invariants(&c, 0.01);
    assert!(c.y_neck < 0.7 * fam.state(0.5 * s_b, Branch::Stable).unwrap().y_neck);
}

#[test]
fn beyond_rupture_there_is_no_bridge() {
    let fam = Bridge::new(geometry(2.0, 0.0, 20.0), 0.01, Tolerances::default())
        .unwrap()
        .family()
        .unwrap();
    let s_b = fam.s_rupture();
    let e = fam.state(s_b * 1.001, Branch::Stable).unwrap_err();
    assert!(matches!(e, SolveError::NoBridge { .. }));
    let msg = e.to_string();
    assert!(
        msg.starts_with("no bridge: S = ") && msg.contains(&format!("S_B = {s_b} of this volume")),
        "{msg}"
    );
}

/// Convex bridges (β + θ > 90°: the profile leaves sphere i outwards and bulges), with the
/// neck on a contact line, and inflected profiles: still the first integral and the volume.
#[test]
fn convex_and_inflected_bridges() {
    let v = 0.05;
    let states = solve(geometry(1.0, 80.0, 80.0), v, &[0.0, 0.3]).unwrap();
    for st in &states {
        check_invariants(st, v);
        assert!(
            st.beta_i + 80f64.to_radians() > std::f64::consts::FRAC_PI_2,
            "convex"
        );
        assert!(
            st.h_star < 0.0,
            "a bulging bridge is above ambient pressure"
        );
    }
    // unequal angles: concave at i (θ_i = 0), convex at j (θ_j = 85°) — an inflected profile
    let st = &solve(geometry(2.0, 0.0, 85.0), 0.01, &[0.2]).unwrap()[0];
    check_invariants(st, 0.01);
}

/// Where the solver has no regular formulation (V = 1 with θ_j = 0 and a cylinder-like end on
/// a small sphere j), or does not find the touching bridge of a large volume on a much smaller
/// sphere (Ψ ≈ 8, V ≈ 0.28, small θ_j), it says so in a typed error instead of returning a
/// wrong state.
#[test]
fn unsupported_corner_is_a_clear_error() {
    for (psi, ti, tj, v, frac) in [
        (2.0, 0.0, 0.0, 2.37, 0.5),
        (8.228468762438688, 58.789835432973284, 0.0, 0.2779, 0.0),
        (5.69, 67.1, 0.0, 0.2807, 0.0),
    ] {
        let e = match solve(geometry(psi, ti, tj), v, &[frac]) {
            Ok(states) => panic!(
                "Ψ {psi}, θ ({ti}, {tj}), V {v}: expected the typed error, got F* = {}",
                states[0].f_star
            ),
            Err(e) => e,
        };
        let msg = e.to_string();
        assert!(matches!(e, SolveError::BothEndConditions(_)), "{msg}");
        assert!(msg.contains("both end conditions"), "{msg}");
    }
}

#[test]
fn invalid_inputs_name_the_value_and_range() {
    let g = geometry(1.0, 0.0, 0.0);
    for (v, name) in [(-1.0, "V"), (0.0, "V"), (f64::NAN, "V"), (100.0, "V")] {
        let msg = Bridge::new(g, v, Tolerances::default())
            .unwrap_err()
            .to_string();
        assert!(msg.contains(name) && msg.contains("valid range"), "{msg}");
    }
    for theta in [95f64, -1.0, 90.0, f64::INFINITY] {
        let msg = Geometry::spheres(1.0, 1.0, theta.to_radians(), 0.0)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("theta_i") && msg.contains("[0, pi/2)"),
            "{msg}"
        );
    }
    let fam = Bridge::new(g, 0.01, Tolerances::default())
        .unwrap()
        .family()
        .unwrap();
    let msg = fam.state(-0.1, Branch::Stable).unwrap_err().to_string();
    assert!(
        msg.contains("S = -0.1") && msg.contains("[0, inf)"),
        "{msg}"
    );
}

proptest! {
    // a fixed seed: the same 64 cases on every run (CI must not depend on the draw); no
    // regression file is written
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261213),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Over the valid domain (Ψ 1–10 or a wall, θ 0–80°, V 1e-6–0.1, S anywhere up to S_B)
    /// every state converges with its invariants or fails with a typed error that says what did
    /// not converge — never a wrong state. (How often it fails: `nearly_every_draw_converges`.)
    #[test]
    fn invariants_over_the_domain(
        psi in prop_oneof![Just(0.0), 1.0..10.0f64],
        ti in 0.0..80.0f64,
        tj in 0.0..80.0f64,
        log_v in -6.0..-1.0f64,
        frac in 0.0..1.0f64,
    ) {
        let v = 10f64.powf(log_v);
        match solve(geometry(psi, ti, tj), v, &[frac]) {
            Ok(states) => check_invariants(&states[0], v),
            Err(e) => prop_assert!(is_typed_failure(&e), "{e}"),
        }
    }
}

/// A failure that names what did not converge (and why), as the solver's errors must.
fn is_typed_failure(e: &SolveError) -> bool {
    matches!(
        e,
        SolveError::NotConverged { .. } | SolveError::BothEndConditions(_)
    ) && e.to_string().contains("converge")
}

/// Over 400 seeded draws from the domain of `invariants_over_the_domain`, at least 99 %
/// converge, and every failure is typed. Measured: 1 of 400 fails (Ψ = 10, θ = 66°/74°,
/// V = 6.5e-6 at 0.71 S_B); the failures seen are convex bridges (θ_i + θ_j > 120°) at
/// V ~ 1e-5 past mid-range S, where the continuation corrector stalls (in a proptest run of
/// 2,000 draws the first came after 1,243 successes). The bound is 1 %.
#[test]
fn nearly_every_draw_converges() {
    let mut seed = 0x5eed_u64;
    let mut uniform = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (draws, mut failed) = (400, Vec::new());
    for _ in 0..draws {
        let psi = if uniform() < 0.15 {
            0.0
        } else {
            1.0 + 9.0 * uniform()
        };
        let (ti, tj) = (80.0 * uniform(), 80.0 * uniform());
        let v = 10f64.powf(-6.0 + 5.0 * uniform());
        let frac = uniform();
        match solve(geometry(psi, ti, tj), v, &[frac]) {
            Ok(states) => check_invariants(&states[0], v),
            Err(e) => {
                assert!(is_typed_failure(&e), "{e}");
                failed.push((psi, ti, tj, v, frac));
            }
        }
    }
    assert!(
        failed.len() * 100 <= draws,
        "{} of {draws} failed: {failed:?}",
        failed.len()
    );
}
