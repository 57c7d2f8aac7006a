//! The report of a fit beside its coefficients: a form's figures over points, the domain a
//! solver table spans, and a tabulated model's errors against the solver between its nodes.

use crate::data::Point;
use crate::problem::ResidualKind;
use bridge_models::fitted::Domain;
use bridge_models::paper::{Inputs, Regression};
use bridge_models::table::TableModel;
use young_laplace::tabulate::{tabulate, Case, Row, Silent};
use young_laplace::{Geometry, Tolerances};

/// A form's figures over points: (max |error|, RMS error) in the residual measure and R² of
/// the values.
pub fn score<R: Regression + ?Sized>(
    form: &R,
    points: &[Point],
    kind: ResidualKind,
) -> (f64, f64, f64) {
    let n = points.len() as f64;
    let mean = points.iter().map(|p| p.y).sum::<f64>() / n;
    let (mut max, mut sum, mut sse, mut sst) = (0.0f64, 0.0, 0.0, 0.0);
    for p in points {
        let f = form.eval(&p.x);
        let e = match kind {
            ResidualKind::Relative => (f - p.y) / p.y,
            ResidualKind::Absolute => f - p.y,
        };
        max = max.max(e.abs());
        sum += e * e;
        sse += (f - p.y).powi(2);
        sst += (p.y - mean).powi(2);
    }
    (max, (sum / n).sqrt(), 1.0 - sse / sst)
}

/// The domain the rows span.
pub fn domain(rows: &[Row]) -> Result<Domain, String> {
    let ok: Vec<&Row> = rows.iter().filter(|r| r.status.is_ok()).collect();
    let range = |f: &dyn Fn(&Row) -> f64| {
        ok.iter()
            .map(|r| f(r))
            .fold([f64::INFINITY, f64::NEG_INFINITY], |m, v| {
                [m[0].min(v), m[1].max(v)]
            })
    };
    let wall = ok.iter().any(|r| r.r_j.is_none());
    let ratio = range(&|r: &Row| r.r_j.map_or(1.0, |r_j| r.r_i.max(r_j) / r.r_i.min(r_j)));
    let theta_i = range(&|r: &Row| r.theta_i_deg);
    if theta_i[0] != theta_i[1] || ratio[1] - ratio[0] > 1e-9 {
        return Err(format!(
            "the table holds more than one geometry (size ratio {ratio:?}, theta_i {theta_i:?} \
             deg); the forms take theta_j, V and S only: fit one pair at a time"
        ));
    }
    Ok(Domain {
        size_ratio: ratio,
        theta_i_deg: theta_i,
        theta_j_deg: range(&|r: &Row| r.theta_j_deg),
        volume: range(&|r: &Row| r.v),
        wall,
    })
}

/// The tabulated model's largest errors against the solver halfway between its nodes: at
/// every θ_j and V midpoint (arithmetic in θ_j, geometric in V) and every midpoint of the
/// fractions: [F* relative, S_B relative, TF_i absolute].
pub fn table_errors(model: &TableModel, rows: &[Row], tol: Tolerances) -> Result<[f64; 3], String> {
    let axis = |f: &dyn Fn(&Row) -> f64| {
        let mut v: Vec<f64> = rows.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let mids = |v: &[f64], geometric: bool| -> Vec<f64> {
        v.windows(2)
            .map(|w| {
                if geometric {
                    (w[0] * w[1]).sqrt()
                } else {
                    0.5 * (w[0] + w[1])
                }
            })
            .collect()
    };
    let r = &rows[0];
    let theta_i = r.theta_i_deg.to_radians();
    let mut cases = Vec::new();
    for tj in mids(&axis(&|r| r.theta_j_deg), false) {
        let geom = match r.r_j {
            Some(r_j) => Geometry::spheres(r.r_i, r_j, theta_i, tj.to_radians())
                .map_err(|e| e.to_string())?,
            None => {
                Geometry::sphere_wall(1.0, theta_i, tj.to_radians()).map_err(|e| e.to_string())?
            }
        };
        for v in mids(&axis(&|r| r.v), true) {
            cases.push(Case {
                geom,
                psi: r.psi,
                theta_deg: (r.theta_i_deg, tj),
                volume: v,
            });
        }
    }
    let fractions = mids(&axis(&|r| r.s_fraction), false);
    let mut e = [0.0f64; 3];
    for row in tabulate(&cases, &fractions, tol, &Silent) {
        let (Some(s), Some(f), Some(s_b), Some(tf)) =
            (row.s, row.f_star, row.s_rupture, row.transfer_ratio_i)
        else {
            continue;
        };
        let x = Inputs {
            theta_j: row.theta_j_deg.to_radians(),
            v: row.v,
            s,
        };
        e[0] = e[0].max((model.force(&x) / f - 1.0).abs());
        e[1] = e[1].max((model.rupture(&x) / s_b - 1.0).abs());
        e[2] = e[2].max((model.transfer(&x) - tf).abs());
    }
    Ok(e)
}
