//! The traced family stays on the branch connected to contact (S = 0), and its fold is the
//! rupture distance, located two independent ways.

use young_laplace::{Branch, Bridge, BridgeState, Geometry, Rupture, SolveError, Tolerances};

/// The case of the solver issue on branch jumps: the tracer used to step past this family's
/// sharp fold onto a separate solution curve (S_B 0.11681, TF_i 0.462). The reference values
/// are the issue's, from an independent solver whose two formulations agree to 1e-13 and from
/// smooth continuation in S of this solver's own state at S = 0.085: S_B = 0.1028863 and
/// TF_i = 0.6912, given to 7 and 4 digits, which set the tolerances.
fn issue_case() -> (Geometry, f64) {
    let geom = Geometry::spheres(
        2.552_098_614_482_394_3,
        0.621_826_503_968_016_2,
        55.187_948_487_287_93f64.to_radians(),
        53.082_569_686_204_316f64.to_radians(),
    )
    .unwrap();
    (geom, 0.000_440_740_438_419_092_5)
}

#[test]
fn the_issue_case_folds_on_the_connected_branch() {
    let (geom, v) = issue_case();
    let fam = Bridge::new(geom, v, Tolerances::default())
        .unwrap()
        .family()
        .unwrap();
    let r = fam.rupture().unwrap();
    assert!(
        (r.s_rupture - 0.102_886_3).abs() < 1e-7,
        "S_B = {}",
        r.s_rupture
    );
    assert!(
        (r.transfer_ratio_i - 0.6912).abs() < 1e-4,
        "TF_i = {}",
        r.transfer_ratio_i
    );
    // past the true fold there is no bridge, and it says so (the old trace gave states of
    // the other curve there, or a corrector failure)
    for s in [0.1029, 0.104, 0.106, 0.11] {
        let e = fam.state(s, Branch::Stable).unwrap_err();
        assert!(matches!(e, SolveError::NoBridge { .. }), "S = {s}: {e}");
        assert!(e.to_string().contains("exceeds the rupture distance S_B"));
    }
    // just below it the state exists and lies on the branch from contact: its filling angle
    // on i grows towards the fold's (the other curve had β_i 0.90–1.17°, below 1.24°)
    let st = fam.state(0.1028, Branch::Stable).unwrap();
    assert!(st.beta_i.to_degrees() > 1.24, "{}", st.beta_i.to_degrees());
}

/// SplitMix64: a seeded stream of uniform numbers in [0, 1).
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn geometry(psi: f64, ti: f64, tj: f64) -> Geometry {
    if psi == 0.0 {
        Geometry::sphere_wall(1.0, ti.to_radians(), tj.to_radians()).unwrap()
    } else {
        Geometry::spheres(psi, 1.0, ti.to_radians(), tj.to_radians()).unwrap()
    }
}

fn rupture(geom: Geometry, v: f64) -> Result<Rupture, SolveError> {
    Bridge::new(geom, v, Tolerances::default())?
        .family()?
        .rupture()
}

/// Force identity (Eq. 14a at the neck = Eq. 14b at both contact lines, not imposed by the
/// solve) and the volume constraint, to the bounds the default tolerances give (measured
/// within 1e-9; 1e-7 leaves room for ill-conditioned shapes).
fn check_state(st: &BridgeState, v: f64, what: &str) {
    let f = st.f_star.abs();
    assert!(
        (st.f_star - st.f_star_neck).abs() <= 1e-7 * f
            && (st.f_star - st.f_star_j).abs() <= 1e-7 * f,
        "{what}: {st:?}"
    );
    assert!((st.v - v).abs() <= 1e-8 * v, "{what}: V {} vs {v}", st.v);
}

/// A seeded draw of 300 cases over Ψ 1–10 (log-uniform) and walls, θ_i, θ_j 0–75°, V
/// 1e-5–0.3 (log-uniform), checking what needs no reference:
/// * the force identity and the volume at the fold and at a random fraction of S_B;
/// * the traced and the directly solved fold agree (to 10 corrector tolerances, 1e-9
///   relative at most: the fold's S is quadratic in its position);
/// * S_B seen from particle j (radii and angles swapped) is the same: a different shot
///   (from the other sphere) of the same family, to 1e-8 relative;
/// * S_B grows with V: 2 % more liquid gives a larger S_B (S_B ~ V^⅓ grows by ~0.7 %, far
///   above the 1e-9 errors);
/// * S_B is continuous in θ_j: 0.2° more changes it by less than 3 % (jumps to another
///   solution curve changed it by 5–30 %; its steepest slope seen is ~1.2 % per 0.2°, where
///   the family passes near a bifurcation);
/// * S_B and TF_i agree with a trace of the same family at an 8× shorter step (to 1e-8 and
///   1e-7). TF_i itself is *not* continuous in θ_j everywhere: on a surface in (Ψ, θ_i, θ_j)
///   the family passes a bifurcation, and TF_i runs steeply across it (Ψ 1.61, θ_i 69.6°:
///   0.37, 0.54, 0.64 at θ_j 68.24°, 68.44°, 68.64°; both traces agree), so a closeness test
///   on TF_i would fail on physics, not on the solver.
///
/// Every case converges or fails with a typed error; at most 1 % are refused.
#[test]
fn randomized_families_keep_their_invariants() {
    let (n, mut refused) = (300, Vec::new());
    for k in 0..n {
        let mut r = SplitMix(0xb4a2_c0de + k);
        let psi = if r.next() < 1.0 / 6.0 {
            0.0
        } else {
            10f64.powf(r.next())
        };
        let (ti, tj) = (75.0 * r.next(), 75.0 * r.next());
        let v = 10f64.powf(-5.0 + (0.3f64.log10() + 5.0) * r.next());
        let frac = r.next();
        let case = format!("Psi {psi} (0 = wall), theta ({ti}, {tj}) deg, V {v}");
        let geom = geometry(psi, ti, tj);
        let checked = (|| -> Result<(), SolveError> {
            let fam = Bridge::new(geom, v, Tolerances::default())?.family()?;
            let rup = fam.rupture()?;
            check_state(&rup.state, v, &case);
            check_state(&fam.state(frac * rup.s_rupture, Branch::Stable)?, v, &case);
            assert!(
                rup.fold_disagreement <= 1e-9,
                "{case}: folds {:e} apart",
                rup.fold_disagreement
            );
            if let Some(swapped) = geom.swapped() {
                let rs = rupture(swapped, v)?;
                let d = (rs.s_rupture - rup.s_rupture).abs() / rup.s_rupture;
                assert!(d <= 1e-8, "{case}: swapped S_B differs by {d:e}");
                let tf = (rs.transfer_ratio_i - (1.0 - rup.transfer_ratio_i)).abs();
                assert!(tf <= 1e-7, "{case}: swapped TF differs by {tf:e}");
            }
            let more = rupture(geom, 1.02 * v)?;
            assert!(
                more.s_rupture > rup.s_rupture,
                "{case}: S_B not rising in V"
            );
            let wetter = rupture(geometry(psi, ti, tj + 0.2), v)?;
            let d = (wetter.s_rupture - rup.s_rupture).abs() / rup.s_rupture;
            assert!(d < 0.03, "{case}: S_B jumps by {d} for 0.2 deg of theta_j");
            let fine = Bridge::new(geom, v, Tolerances::default().with_max_step(0.05))?
                .family()?
                .rupture()?;
            let d = (fine.s_rupture - rup.s_rupture).abs() / rup.s_rupture;
            let d_tf = (fine.transfer_ratio_i - rup.transfer_ratio_i).abs();
            assert!(
                d <= 1e-8 && d_tf <= 1e-7,
                "{case}: shorter steps {d:e}, {d_tf:e}"
            );
            Ok(())
        })();
        if let Err(e) = checked {
            assert!(!e.to_string().is_empty(), "{case}: untyped failure");
            refused.push(format!("{case}: {e}"));
        }
    }
    assert!(
        refused.len() * 100 <= n as usize,
        "{} of {n} refused: {refused:#?}",
        refused.len()
    );
}

/// A trace at a 20× shorter step finds the same fold: the default step does not skip over a
/// sharp fold (seeded cases from the class that used to jump: θ_i above 50°, small V).
#[test]
fn shorter_steps_find_the_same_fold() {
    let mut r = SplitMix(0x0f01_d000);
    for _ in 0..40 {
        let psi = 10f64.powf(r.next());
        let (ti, tj) = (50.0 + 25.0 * r.next(), 40.0 + 35.0 * r.next());
        let v = 10f64.powf(-5.0 + 3.0 * r.next());
        let geom = geometry(psi, ti, tj);
        let tol = Tolerances::default();
        let (Ok(a), Ok(b)) = (
            Bridge::new(geom, v, tol).unwrap().family(),
            Bridge::new(geom, v, tol.with_max_step(0.02))
                .unwrap()
                .family(),
        ) else {
            continue;
        };
        let d = (a.s_rupture() - b.s_rupture()).abs() / b.s_rupture();
        assert!(d <= 1e-8, "Psi {psi}, theta ({ti}, {tj}), V {v}: {d:e}");
    }
}
