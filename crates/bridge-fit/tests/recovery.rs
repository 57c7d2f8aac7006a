//! The engine recovers known coefficients from data made by a form, and fits solver tables
//! to the error it reports.

use bridge_fit::data::points;
use bridge_fit::{fit, start, FitError, Point, ResidualKind, Target};
use bridge_models::paper::{Inputs, PaperForm, Regression};
use young_laplace::tabulate::{tabulate, Case, Silent};
use young_laplace::{Geometry, Tolerances};

/// A grid over θ_j 0–60° (7 values), V 1e-3–0.3 (8 log-spaced), S 0–0.3 (5 values).
fn grid<R: Regression>(form: &R, with_s: bool) -> Vec<Point> {
    let mut out = Vec::new();
    for t in 0..7 {
        for k in 0..8 {
            let ss: &[f64] = if with_s {
                &[0.0, 0.05, 0.1, 0.2, 0.3]
            } else {
                &[0.0]
            };
            for &s in ss {
                let x = Inputs {
                    theta_j: (10.0 * t as f64).to_radians(),
                    v: 1e-3 * 300f64.powf(k as f64 / 7.0),
                    s,
                };
                out.push(Point {
                    x,
                    y: form.eval(&x),
                });
            }
        }
    }
    out
}

/// Fits `form`'s own noiseless values from the staged start `start` and checks that its
/// coefficients come back.
fn recovers<R: Regression + Clone>(
    target: Target,
    form: R,
    with_s: bool,
    start: impl Fn(&[Point]) -> R,
    kind: ResidualKind,
) {
    let pts = grid(&form, with_s);
    let fitted = fit(target, start(&pts), &pts, kind).unwrap();
    // why it stopped: argmin's own reason, and the optimality it was accepted at (an exact
    // fit reports 0)
    assert!(
        fitted.stats.termination == "Solver converged" && fitted.stats.optimality < 1e-6,
        "{target:?}: {} at {}",
        fitted.stats.termination,
        fitted.stats.optimality
    );
    let got = fitted.form.params();
    for (w, g) in form.params().iter().zip(&got) {
        assert!(
            (w - g).abs() <= 1e-8 * w.abs().max(1e-3),
            "{target:?}: {:?} vs {got:?}",
            form.params()
        );
    }
}

/// Without noise the published coefficients come back to 1e-8 relative (the optimiser stops
/// at the optimality test 1e-6 of a zero residual: far tighter) from the staged starts alone.
#[test]
fn exact_data_give_back_their_coefficients() {
    let p = PaperForm::PUBLISHED;
    recovers(
        Target::Force,
        p.force_form(),
        true,
        start::paper_force,
        ResidualKind::Relative,
    );
    recovers(
        Target::Rupture,
        p.rupture_form(),
        false,
        start::paper_rupture,
        ResidualKind::Relative,
    );
    recovers(
        Target::Transfer,
        p.transfer_form(),
        false,
        start::paper_transfer,
        ResidualKind::Absolute,
    );
}

/// The shipped link-polynomials (`fits/paper-case-best.toml`, the best fit the mixer uses)
/// come back from their own noiseless values on a grid inside their domain (θ_j, V and
/// σ = S/V^⅓ over their ranges, more nodes per axis than each exponent needs), to 1e-8.
#[test]
fn link_polynomials_give_back_their_coefficients() {
    use bridge_models::fitted::Form;
    let shipped = bridge_models::FittedBridge::from_path(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fits/paper-case-best.toml"),
    )
    .unwrap();
    let Form::Poly(forms) = &shipped.file.form else {
        panic!("paper-case-best.toml is not a [form.poly] file")
    };
    for (target, form, kind) in [
        (Target::Force, &forms.force, ResidualKind::Relative),
        (Target::Rupture, &forms.rupture, ResidualKind::Relative),
        (Target::Transfer, &forms.transfer, ResidualKind::Absolute),
    ] {
        let lin =
            |r: [f64; 2], k: usize, n: usize| r[0] + (r[1] - r[0]) * k as f64 / (n - 1) as f64;
        let mut pts = Vec::new();
        for a in 0..8 {
            let theta_j = lin(form.theta_j_deg, a, 8).to_radians();
            for b in 0..8 {
                let v = lin(form.volume.map(f64::ln), b, 8).exp();
                let sigmas: Vec<f64> = match form.sigma {
                    Some(r) => (0..8).map(|d| lin(r, d, 8)).collect(),
                    None => vec![0.0],
                };
                for sigma in sigmas {
                    let x = Inputs {
                        theta_j,
                        v,
                        s: sigma * v.cbrt(),
                    };
                    pts.push(Point {
                        x,
                        y: form.eval(&x),
                    });
                }
            }
        }
        let got = fit(target, start::poly(form, &pts), &pts, kind)
            .unwrap()
            .form;
        for (w, g) in form.params().iter().zip(got.params()) {
            assert!(
                (w - g).abs() <= 1e-8 * w.abs().max(1e-3),
                "{target:?}: {w} came back as {g}"
            );
        }
    }
}

/// Eq. (16) fitted to `pts` from its staged start, relative residuals.
fn fit_rupture(pts: &[Point]) -> bridge_fit::Fit<bridge_models::paper::PaperRupture> {
    fit(
        Target::Rupture,
        start::paper_rupture(pts),
        pts,
        ResidualKind::Relative,
    )
    .unwrap()
}

/// Seeded Gaussian noise, `sd` relative, on the published S_B form's values over the grid.
fn noisy_rupture(seed: u64, sd: f64) -> Vec<Point> {
    let form = PaperForm::PUBLISHED.rupture_form();
    let mut seed = seed;
    let mut normal = || {
        let mut u = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    grid(&form, false)
        .into_iter()
        .map(|p| Point {
            y: p.y * (1.0 + sd * normal()),
            ..p
        })
        .collect()
}

/// The stated 95 % intervals cover the true coefficients 95 % of the time: over 400 seeds of
/// 1 % Gaussian noise on S_B (56 points, 3 coefficients: 1,200 intervals), the share that
/// cover lies within 0.95 ± 0.025 (the binomial standard deviation of 1,200 draws is 0.0063:
/// ±4 of them); the intervals are not vacuous (below 5 % of each value) and the noise level
/// comes back as the RMSE, 0.01 ± 0.003 in every seed.
#[test]
fn the_stated_intervals_cover_at_their_level() {
    let form = PaperForm::PUBLISHED.rupture_form();
    let (mut covered, mut total) = (0usize, 0usize);
    for k in 0..400u64 {
        let pts = noisy_rupture(0x1234_5678 + 7919 * k, 0.01);
        let fitted = fit_rupture(&pts);
        for ((w, g), ci) in form
            .params()
            .iter()
            .zip(fitted.form.params())
            .zip(&fitted.stats.ci95)
        {
            covered += usize::from((w - g).abs() <= *ci);
            total += 1;
            assert!(*ci < 0.05 * w.abs(), "interval {ci} of {w}");
        }
        assert!(
            (fitted.stats.rmse - 0.01).abs() < 0.003,
            "seed {k}: RMSE {}",
            fitted.stats.rmse
        );
    }
    let share = covered as f64 / total as f64;
    assert!(
        (share - 0.95).abs() < 0.025,
        "coverage {share} over {total} intervals"
    );
}

#[test]
fn too_few_points_and_undetermined_coefficients_are_refused() {
    let form = PaperForm::PUBLISHED.rupture_form();
    let pts: Vec<Point> = grid(&form, false).into_iter().take(3).collect();
    let e = fit(Target::Rupture, form, &pts, ResidualKind::Relative).unwrap_err();
    assert!(matches!(e, FitError::TooFewPoints { .. }), "{e}");
    // one θ_j only: c₁ (the θ slope) is not determined
    let one_theta: Vec<Point> = grid(&form, false)
        .into_iter()
        .filter(|p| p.x.theta_j == 0.0)
        .collect();
    let e = fit(Target::Rupture, form, &one_theta, ResidualKind::Relative).unwrap_err();
    assert!(e.to_string().contains("c1"), "{e}");
}

/// On a solver table of the paper's case (Ψ = 2, θ_i = 0, θ_j 0–60°, V 1e-3–0.3), the
/// refitted Eq. (16) reproduces S_B to the max error it reports, and is better than the
/// published coefficients on the same points.
#[test]
fn a_fit_on_solver_data_meets_its_reported_error() {
    let mut cases = Vec::new();
    for tj in [0.0, 20.0, 40.0, 60.0f64] {
        let geom = Geometry::spheres(2.0, 1.0, 0.0, tj.to_radians()).unwrap();
        for k in 0..6 {
            cases.push(Case {
                geom,
                psi: 2.0,
                theta_deg: (0.0, tj),
                volume: 1e-3 * 300f64.powf(k as f64 / 5.0),
            });
        }
    }
    let rows = tabulate(&cases, &[0.0, 0.5, 1.0], Tolerances::default(), &Silent);
    let pts = points(&rows, Target::Rupture, "the table").unwrap();
    assert_eq!(pts.len(), cases.len());
    let fitted = fit_rupture(&pts);
    let published = PaperForm::PUBLISHED.rupture_form();
    let (mut worst_fit, mut worst_pub) = (0.0f64, 0.0f64);
    for p in &pts {
        worst_fit = worst_fit.max(((fitted.form.eval(&p.x) - p.y) / p.y).abs());
        worst_pub = worst_pub.max(((published.eval(&p.x) - p.y) / p.y).abs());
    }
    assert!((worst_fit - fitted.stats.max_error).abs() < 1e-12);
    assert!(
        worst_fit < worst_pub,
        "refit {worst_fit} vs published {worst_pub}"
    );
}
