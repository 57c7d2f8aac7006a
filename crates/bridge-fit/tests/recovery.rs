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
    let got = fit(target, start(&pts), &pts, kind).unwrap().form.params();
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

/// With seeded Gaussian noise of 1 % on S_B, each coefficient lies within its stated 95 %
/// interval (3 coefficients: the chance that one misses is ~14 %; with this seed none does;
/// the check that the intervals are not vacuous is that they are below 5 % of the value).
#[test]
fn noisy_data_stay_within_the_stated_intervals() {
    let form = PaperForm::PUBLISHED.rupture_form();
    let mut seed = 0x1234_5678_u64;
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
    let pts: Vec<Point> = grid(&form, false)
        .into_iter()
        .map(|p| Point {
            y: p.y * (1.0 + 0.01 * normal()),
            ..p
        })
        .collect();
    let fitted = fit(
        Target::Rupture,
        start::paper_rupture(&pts),
        &pts,
        ResidualKind::Relative,
    )
    .unwrap();
    for ((w, g), ci) in form
        .params()
        .iter()
        .zip(fitted.form.params())
        .zip(&fitted.stats.ci95)
    {
        assert!((w - g).abs() <= *ci, "{w} vs {g} ± {ci}");
        assert!(*ci < 0.05 * w.abs(), "interval {ci} of {w}");
    }
    // the noise level comes back as the RMSE (56 points, 3 coefficients)
    assert!(
        (fitted.stats.rmse - 0.01).abs() < 0.003,
        "{}",
        fitted.stats.rmse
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
    let fitted = fit(
        Target::Rupture,
        start::paper_rupture(&pts),
        &pts,
        ResidualKind::Relative,
    )
    .unwrap();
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
