//! The tabulated model (`[form.table]`) against the solver it tabulates: equal to it at the
//! table's nodes, and between them within the error of cubic interpolation, which falls at
//! least 8× when the node spacing halves (tricubic Lagrange: error ∝ h⁴, 16× in the limit).

use bridge_models::paper::Inputs;
use bridge_models::table::TableModel;
use std::fmt::Write;
use young_laplace::tabulate::{tabulate, Case, Row, Silent};
use young_laplace::{Geometry, Tolerances};

/// The paper's pair (Ψ = 2, θ_i = 0) tabulated at `thetas` [deg], `volumes` and `fractions`
/// of each family's S_B.
fn solve(thetas: &[f64], volumes: &[f64], fractions: &[f64]) -> Vec<Row> {
    let cases: Vec<Case> = thetas
        .iter()
        .flat_map(|&t| {
            volumes.iter().map(move |&v| Case {
                geom: Geometry::spheres(2.0, 1.0, 0.0, t.to_radians()).unwrap(),
                psi: 2.0,
                theta_deg: (0.0, t),
                volume: v,
            })
        })
        .collect();
    tabulate(&cases, fractions, Tolerances::default(), &Silent)
}

/// The rows as the table CSV the model reads.
fn table(rows: &[Row], name: &str) -> TableModel {
    let mut csv = String::from("theta_j_deg,V,s_fraction,F_star,S_B,TF_i,status\n");
    for r in rows {
        assert!(r.status.is_ok(), "{r:?}");
        writeln!(
            csv,
            "{},{},{},{},{},{},ok",
            r.theta_j_deg,
            r.v,
            r.s_fraction,
            r.f_star.unwrap(),
            r.s_rupture.unwrap(),
            r.transfer_ratio_i.unwrap()
        )
        .unwrap();
    }
    let path = std::env::temp_dir().join(format!("table-{name}-{}.csv", std::process::id()));
    std::fs::write(&path, csv).unwrap();
    let model = TableModel::from_csv(&path).unwrap();
    std::fs::remove_file(&path).ok();
    model
}

fn inputs(r: &Row) -> Inputs {
    Inputs {
        theta_j: r.theta_j_deg.to_radians(),
        v: r.v,
        s: r.s.unwrap(),
    }
}

/// The largest errors of `model` against the solver's rows: [F* relative, S_B relative,
/// TF_i absolute].
fn errors(model: &TableModel, rows: &[Row]) -> [f64; 3] {
    rows.iter().fold([0.0f64; 3], |e, r| {
        let x = inputs(r);
        [
            e[0].max((model.force(&x) / r.f_star.unwrap() - 1.0).abs()),
            e[1].max((model.rupture(&x) / r.s_rupture.unwrap() - 1.0).abs()),
            e[2].max((model.transfer(&x) - r.transfer_ratio_i.unwrap()).abs()),
        ]
    })
}

/// `n` values from `a` to `b`, even (or even in the logarithm).
fn grid(a: f64, b: f64, n: usize, log: bool) -> Vec<f64> {
    (0..n)
        .map(|k| {
            let f = k as f64 / (n - 1) as f64;
            if log {
                (a.ln() + f * (b.ln() - a.ln())).exp()
            } else {
                a + f * (b - a)
            }
        })
        .collect()
}

/// The midpoints of consecutive values (geometric in V).
fn mids(v: &[f64], log: bool) -> Vec<f64> {
    v.windows(2)
        .map(|w| {
            if log {
                (w[0] * w[1]).sqrt()
            } else {
                0.5 * (w[0] + w[1])
            }
        })
        .collect()
}

#[test]
fn equal_to_the_solver_at_its_nodes_and_cubic_between_them() {
    // fractions of S_B even from contact to rupture, as `meniscus fit --form table` tabulates
    // (the force's steep fall at small S needs nodes there; w = √(1 − S/S_B) is the table's
    // axis, smooth through the fold)
    let fractions = |n: usize| grid(0.0, 1.0, n, false);
    let mut mid_errors = Vec::new();
    for n in [7usize, 13] {
        let (t, v, f) = (
            grid(0.0, 40.0, n, false),
            grid(1e-3, 0.1, n + 1, true),
            fractions(n),
        );
        let nodes = solve(&t, &v, &f);
        let model = table(&nodes, &n.to_string());
        // at a node the Lagrange weights are 1 and 0; the node sits at its nominal fraction,
        // the row at the S the solver reached (to its tolerance, 1e-8 by default: at S = 0 it
        // reports ~1e-12), so the two agree to the solver's tolerance; at the fold, w =
        // √(1 − S/S_B) turns the rounding of S/S_B (1e-16) into w ~ 1e-8, and F* is linear in
        // w there: 1e-6 bounds it
        let (fold, inner): (Vec<Row>, Vec<Row>) =
            nodes.iter().cloned().partition(|r| r.s_fraction == 1.0);
        let (at, at_fold) = (errors(&model, &inner), errors(&model, &fold));
        assert!(
            at.iter().all(|&e| e < 1e-8) && at_fold.iter().all(|&e| e < 1e-6),
            "{n} nodes a side: at the nodes {at:?}, at the fold {at_fold:?}"
        );
        // between the nodes, in the middle of every cell
        let fm: Vec<f64> = mids(&f, false);
        let between = solve(&mids(&t, false), &mids(&v, true), &fm);
        mid_errors.push(errors(&model, &between));
    }
    let [coarse, fine] = [mid_errors[0], mid_errors[1]];
    for k in 0..3 {
        assert!(
            fine[k] * 8.0 < coarse[k],
            "quantity {k}: {:e} between the nodes of the fine grid against {:e} of the coarse",
            fine[k],
            coarse[k]
        );
    }
}
