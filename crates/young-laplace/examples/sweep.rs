//! Hard-case sweeps of the solver, printed as a summary.
//!
//! 1. A grid: every (Ψ, θ_i, θ_j, V) of Ψ ∈ {1, 2, 5, 10, wall}, θ_i ∈ {0, 30, 60, 85}°,
//!    θ_j ∈ {0, 20, 45, 70, 85}°, V ∈ {1e-7, 1e-5, 1e-3, 0.1, 1}, solved at
//!    S/S_B ∈ {0, ½, 1 − 1e-6} on the stable branch: each failure (a typed error), the worst
//!    force-identity and volume residuals of the successes.
//! 2. Random draws (seeded; `--draws N`, default 2000): Ψ log-uniform in 1–10 (one in six a
//!    wall), θ_i and θ_j uniform in 0–75°, V log-uniform in 1e-5–0.3. Each family's S_B and
//!    TF_i are compared with a reference trace of the same family at a 20× shorter
//!    continuation step, and (spheres) with the family seen from particle j; the two fold
//!    locations (traced and direct) are compared. Prints how many converge, how many are
//!    refused and why, and the largest disagreements.
//!
//! `cargo run --release -p young-laplace --example sweep [-- --draws N]`

use rayon::prelude::*;
use std::collections::BTreeMap;
use young_laplace::{Branch, Bridge, BridgeState, Geometry, Rupture, SolveError, Tolerances};

fn family_states(geom: Geometry, v: f64) -> Result<Vec<BridgeState>, SolveError> {
    let fam = Bridge::new(geom, v, Tolerances::default())?.family()?;
    let s_b = fam.rupture()?.s_rupture;
    [0.0, 0.5, 1.0 - 1e-6]
        .iter()
        .map(|f| fam.state(f * s_b, Branch::Stable))
        .collect()
}

fn grid() {
    let t0 = std::time::Instant::now();
    let (mut n, mut failed) = (0, 0);
    let (mut worst_force, mut worst_volume) = (0.0f64, 0.0f64);
    for psi in [1.0, 2.0, 5.0, 10.0, 0.0] {
        for ti in [0.0, 30.0, 60.0, 85.0f64] {
            for tj in [0.0, 20.0, 45.0, 70.0, 85.0f64] {
                for v in [1e-7, 1e-5, 1e-3, 0.1, 1.0] {
                    n += 1;
                    let geom = geometry(psi, ti, tj);
                    match family_states(geom, v) {
                        Ok(states) => {
                            for st in states {
                                let f = st.f_star.abs();
                                worst_force = worst_force
                                    .max((st.f_star - st.f_star_neck).abs() / f)
                                    .max((st.f_star - st.f_star_j).abs() / f);
                                worst_volume = worst_volume.max((st.v - v).abs() / v);
                            }
                        }
                        Err(e) => {
                            failed += 1;
                            println!("Psi {psi} (0 = wall), theta ({ti}, {tj}) deg, V {v}: {e}");
                        }
                    }
                }
            }
        }
    }
    println!(
        "grid: {failed} of {n} families failed; successes: force identity within \
         {worst_force:.1e}, volume within {worst_volume:.1e} (relative); {:.2} s",
        t0.elapsed().as_secs_f64()
    );
}

fn geometry(psi: f64, ti: f64, tj: f64) -> Geometry {
    if psi == 0.0 {
        Geometry::sphere_wall(1.0, ti.to_radians(), tj.to_radians())
    } else {
        Geometry::spheres(psi, 1.0, ti.to_radians(), tj.to_radians())
    }
    .expect("angles below 90 deg")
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

/// One random draw: (Ψ or 0 for a wall, θ_i, θ_j [deg], V).
fn draw(k: u64) -> (f64, f64, f64, f64) {
    let mut r = SplitMix(0x5eed_0000 + k);
    let psi = if r.next() < 1.0 / 6.0 {
        0.0
    } else {
        10f64.powf(r.next())
    };
    let (ti, tj) = (75.0 * r.next(), 75.0 * r.next());
    let v = 10f64.powf(-5.0 + (0.3f64.log10() + 5.0) * r.next());
    (psi, ti, tj, v)
}

fn rupture(geom: Geometry, v: f64, tol: Tolerances) -> Result<Rupture, SolveError> {
    Bridge::new(geom, v, tol)?.family()?.rupture()
}

/// Outcome of one draw: Ok((|ΔS_B|/S_B vs the reference, |ΔTF_i|, swap ΔS_B/S_B, fold
/// locations' ΔS_B/S_B)) or the error's class.
type Outcome = Result<[f64; 4], String>;

fn one_draw(k: u64) -> Outcome {
    let (psi, ti, tj, v) = draw(k);
    let geom = geometry(psi, ti, tj);
    let tol = Tolerances::default();
    let class = |e: SolveError| {
        let s = e.to_string();
        s.split(['(', ':']).next().unwrap_or(&s).trim().to_string()
    };
    let r = rupture(geom, v, tol).map_err(class)?;
    let reference = rupture(geom, v, tol.with_max_step(0.02))
        .map_err(|e| format!("reference: {}", class(e)))?;
    let swap = match geom.swapped() {
        Some(g) => {
            let rs = rupture(g, v, tol).map_err(|e| format!("swapped: {}", class(e)))?;
            (rs.s_rupture - r.s_rupture).abs() / r.s_rupture
        }
        None => 0.0,
    };
    Ok([
        (r.s_rupture - reference.s_rupture).abs() / reference.s_rupture,
        (r.transfer_ratio_i - reference.transfer_ratio_i).abs(),
        swap,
        r.fold_disagreement,
    ])
}

/// Largest relative errors of (F*, H*, S_B) and absolute error of TF_i of the default
/// tolerances against a solve at `Tolerances::for_accuracy(1e-13)`, over the first `n` draws
/// that converge both ways, at S/S_B = 0.3 and 0.9 and at the fold.
fn accuracy(n: u64) -> [f64; 4] {
    let errors: Vec<[f64; 4]> = (0..n)
        .into_par_iter()
        .filter_map(|k| {
            let (psi, ti, tj, v) = draw(k);
            let geom = geometry(psi, ti, tj);
            let solve = |tol: Tolerances| -> Result<(Rupture, Vec<BridgeState>), SolveError> {
                let fam = Bridge::new(geom, v, tol)?.family()?;
                let r = fam.rupture()?;
                let states = [0.3, 0.9]
                    .iter()
                    .map(|f| fam.state(f * r.s_rupture, Branch::Stable))
                    .collect::<Result<_, _>>()?;
                Ok((r, states))
            };
            let (r, st) = solve(Tolerances::default()).ok()?;
            let (rr, sr) = solve(Tolerances::for_accuracy(1e-13)).ok()?;
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            // H* changes sign along a family: scale its error by the contact-line curvature
            let rel_h = |a: &BridgeState, b: &BridgeState| {
                (a.h_star - b.h_star).abs() / b.h_star.abs().max(1.0 / b.y_i)
            };
            let mut e = [
                rel(r.state.f_star, rr.state.f_star),
                rel_h(&r.state, &rr.state),
                rel(r.s_rupture, rr.s_rupture),
                (r.transfer_ratio_i - rr.transfer_ratio_i).abs(),
            ];
            // states at the same fractions of (slightly different) S_B: compare at equal S
            // through the force's slope would need more solves; the fractions' S differ by
            // ~ΔS_B, far below the errors measured
            for (a, b) in st.iter().zip(&sr) {
                e[0] = e[0].max(rel(a.f_star, b.f_star));
                e[1] = e[1].max(rel_h(a, b));
            }
            Some(e)
        })
        .collect();
    errors
        .iter()
        .fold([0.0; 4], |m, e| std::array::from_fn(|k| m[k].max(e[k])))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let draws: u64 = args
        .iter()
        .position(|a| a == "--draws")
        .and_then(|i| args.get(i + 1))
        .map_or(2000, |s| s.parse().expect("--draws takes a count"));
    if !args.iter().any(|a| a == "--no-grid") {
        grid();
    }
    let t0 = std::time::Instant::now();
    let outcomes: Vec<Outcome> = (0..draws).into_par_iter().map(one_draw).collect();
    let mut refused: BTreeMap<String, usize> = BTreeMap::new();
    let mut worst = [0.0f64; 4];
    let mut wrong = 0;
    for (k, o) in outcomes.iter().enumerate() {
        match o {
            Ok(d) => {
                for (w, x) in worst.iter_mut().zip(d) {
                    *w = w.max(*x);
                }
                if d[0] > 1e-6 || d[1] > 1e-6 || d[2] > 1e-6 {
                    wrong += 1;
                    let (psi, ti, tj, v) = draw(k as u64);
                    println!(
                        "draw {k}: Psi {psi} (0 = wall), theta ({ti}, {tj}) deg, V {v}: \
                         dS_B/S_B {:.1e} (reference), dTF_i {:.1e}, swap dS_B/S_B {:.1e}",
                        d[0], d[1], d[2]
                    );
                }
            }
            Err(e) => *refused.entry(e.clone()).or_default() += 1,
        }
    }
    let n_ok = outcomes.iter().filter(|o| o.is_ok()).count();
    println!(
        "random: {n_ok} of {draws} draws converge ({wrong} of them disagree by > 1e-6 with the \
         reference trace or the swapped family); {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    for (why, n) in &refused {
        println!("  refused ({n}): {why}");
    }
    let acc = accuracy(draws.min(1000));
    println!(
        "  default tolerances against 1e-13, first {} draws: F* {:.1e}, H* {:.1e} (by max(|H*|, 1/Y_i)), S_B {:.1e} \
         (relative), TF_i {:.1e} (absolute)",
        draws.min(1000),
        acc[0],
        acc[1],
        acc[2],
        acc[3]
    );
    println!(
        "  largest disagreements: S_B vs a trace at 1/20 the step {:.1e} (relative), TF_i {:.1e} \
         (absolute), S_B vs the swapped family {:.1e}, traced vs direct fold {:.1e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}
