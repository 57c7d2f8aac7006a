//! Starting coefficients by staged linear fits, so that no fit needs a hand-picked start.
//!
//! The data are grouped by θ_j (and V); each stage is a linear least-squares problem (or a
//! one-dimensional scan of a linear one):
//!
//! * force, Eq. (15): ln F* = A + B S is linear in S at fixed (θ_j, V); then
//!   ln A = ln P_a(θ) + P_e(θ) ln V is linear in ln V at fixed θ_j; B = b₀ + b₁ V^−p is linear
//!   in (b₀, b₁) for each p of a scan; P_a, P_e are fitted by quadratics in θ, p by a line;
//! * rupture, Eq. (16): ln S_B = ln(c₀ + c₁θ) + q ln V is linear in ln V at fixed θ_j;
//! * transfer, Eq. (17): TF − w = C (1 − w) with w = (V/(1 + V))^D is linear in C for each D
//!   of a scan; C and D are then fitted by quadratics in θ.
//!
//! Polynomials drop to the degree the number of distinct θ_j supports (the missing terms
//! start at 0, and the fit then says which coefficient the data do not determine).

use crate::data::Point;
use bridge_models::paper::{PaperForce, PaperRupture, PaperTransfer, Regression};
use bridge_models::poly::{Link, PolyForm};
use nalgebra::{DMatrix, DVector};
use std::collections::BTreeMap;

/// Least squares of `rows`·c ≈ `b` (SVD) for `n` unknowns; zeros where the system is empty
/// or the solve fails.
fn lstsq(n: usize, rows: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    if rows.is_empty() {
        return vec![0.0; n];
    }
    let a = DMatrix::from_fn(rows.len(), n, |i, j| rows[i][j]);
    let rhs = DVector::from_column_slice(b);
    a.svd(true, true)
        .solve(&rhs, 1e-12)
        .map_or(vec![0.0; n], |x| x.iter().copied().collect())
}

/// Sum of squared residuals of `rows`·c against `b`.
fn ssr(rows: &[Vec<f64>], b: &[f64], c: &[f64]) -> f64 {
    rows.iter()
        .zip(b)
        .map(|(r, y)| (r.iter().zip(c).map(|(a, c)| a * c).sum::<f64>() - y).powi(2))
        .sum()
}

/// A polynomial in θ of degree ≤ `max_degree` (≤ 2) through (θ, y), as (θ², θ, 1); the degree
/// is cut to the number of points minus one (one point per θ here).
fn polyfit(pts: &[(f64, f64)], max_degree: usize) -> [f64; 3] {
    let degree = pts.len().saturating_sub(1).min(max_degree);
    let rows: Vec<Vec<f64>> = pts
        .iter()
        .map(|(t, _)| (0..=degree).rev().map(|k| t.powi(k as i32)).collect())
        .collect();
    let c = lstsq(
        degree + 1,
        &rows,
        &pts.iter().map(|p| p.1).collect::<Vec<_>>(),
    );
    let mut out = [0.0; 3];
    out[2 - degree..].copy_from_slice(&c);
    out
}

/// Points grouped by θ_j (keys in ordered bits of θ_j).
fn quadratic(pts: &[(f64, f64)]) -> [f64; 3] {
    polyfit(pts, 2)
}

/// (c₀, c₁) of the line c₀ + c₁θ through (θ, y).
fn line(pts: &[(f64, f64)]) -> [f64; 2] {
    let c = polyfit(pts, 1);
    [c[2], c[1]]
}

fn by_theta(points: &[Point]) -> BTreeMap<u64, Vec<Point>> {
    let mut m: BTreeMap<u64, Vec<Point>> = BTreeMap::new();
    for p in points {
        m.entry(p.x.theta_j.to_bits()).or_default().push(*p);
    }
    m
}

/// Start for Eq. (15) from force points.
pub fn paper_force(points: &[Point]) -> PaperForce {
    let (mut pa, mut pe, mut pp, mut b0s, mut b1s) = (vec![], vec![], vec![], vec![], vec![]);
    for group in by_theta(points).values() {
        let theta = group[0].x.theta_j;
        // A, B per volume: ln F* = A + B S
        let mut by_v: BTreeMap<u64, Vec<Point>> = BTreeMap::new();
        for p in group {
            by_v.entry(p.x.v.to_bits()).or_default().push(*p);
        }
        let mut ab = Vec::new();
        for pts in by_v.values().filter(|p| p.len() >= 2) {
            let rows: Vec<Vec<f64>> = pts.iter().map(|p| vec![1.0, p.x.s]).collect();
            let c = lstsq(2, &rows, &pts.iter().map(|p| p.y.ln()).collect::<Vec<_>>());
            ab.push((pts[0].x.v, c[0], c[1]));
        }
        // ln A = ln P_a + P_e ln V (where A > 0)
        let pos: Vec<_> = ab.iter().filter(|x| x.1 > 0.0).collect();
        if pos.len() >= 2 {
            let rows: Vec<Vec<f64>> = pos.iter().map(|x| vec![1.0, x.0.ln()]).collect();
            let c = lstsq(2, &rows, &pos.iter().map(|x| x.1.ln()).collect::<Vec<_>>());
            pa.push((theta, c[0].exp()));
            pe.push((theta, c[1]));
        }
        // B = b0 + b1 V^-p: scan p, linear in (b0, b1)
        if ab.len() >= 3 {
            let b: Vec<f64> = ab.iter().map(|x| x.2).collect();
            let best = (0..=200)
                .map(|k| -0.5 + 0.01 * k as f64)
                .map(|p| {
                    let rows: Vec<Vec<f64>> = ab.iter().map(|x| vec![1.0, x.0.powf(-p)]).collect();
                    let c = lstsq(2, &rows, &b);
                    (ssr(&rows, &b, &c), p, c)
                })
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .expect("the scan has points");
            pp.push((theta, best.1));
            b0s.push(best.2[0]);
            b1s.push(best.2[1]);
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    PaperForce {
        a: quadratic(&pa),
        a_exp: quadratic(&pe),
        b: [mean(&b0s), mean(&b1s)],
        b_exp: line(&pp),
    }
}

/// Start for Eq. (16) from rupture points.
pub fn paper_rupture(points: &[Point]) -> PaperRupture {
    let (mut m, mut q) = (vec![], vec![]);
    for group in by_theta(points).values().filter(|g| g.len() >= 2) {
        let rows: Vec<Vec<f64>> = group.iter().map(|p| vec![1.0, p.x.v.ln()]).collect();
        let c = lstsq(
            2,
            &rows,
            &group.iter().map(|p| p.y.ln()).collect::<Vec<_>>(),
        );
        m.push((group[0].x.theta_j, c[0].exp()));
        q.push(c[1]);
    }
    PaperRupture {
        s_b: line(&m),
        s_b_exp: q.iter().sum::<f64>() / q.len().max(1) as f64,
    }
}

/// Start for Eq. (17) from transfer points.
pub fn paper_transfer(points: &[Point]) -> PaperTransfer {
    let (mut cs, mut ds) = (vec![], vec![]);
    for group in by_theta(points).values().filter(|g| g.len() >= 2) {
        let best = (0..=120)
            .map(|k| 10f64.powf(-2.0 + 2.5 * k as f64 / 120.0))
            .map(|d| {
                let w: Vec<f64> = group
                    .iter()
                    .map(|p| (p.x.v / (1.0 + p.x.v)).powf(d))
                    .collect();
                let rows: Vec<Vec<f64>> = w.iter().map(|w| vec![1.0 - w]).collect();
                let b: Vec<f64> = group.iter().zip(&w).map(|(p, w)| p.y - w).collect();
                let c = lstsq(1, &rows, &b);
                (ssr(&rows, &b, &c), d, c[0])
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("the scan has points");
        cs.push((group[0].x.theta_j, best.2));
        ds.push((group[0].x.theta_j, best.1));
    }
    PaperTransfer {
        tf_c: quadratic(&cs),
        tf_d: quadratic(&ds),
    }
}

/// Start for a link-polynomial ([`PolyForm`]): the linear least-squares fit of link(y) on the
/// form's monomials (ln y for the log link, ln(y/(1 − y)) for the logit). The monomials are
/// read off the form's gradient at zero coefficients, where it is m_k times the link's slope
/// (1 for the log link, ¼ for the logit).
pub fn poly(template: &PolyForm, points: &[Point]) -> PolyForm {
    let mut zero = template.clone();
    zero.coefficients.iter_mut().for_each(|c| *c = 0.0);
    let slope = match template.link {
        Link::Log => 1.0,
        Link::Logit => 0.25,
    };
    let rows: Vec<Vec<f64>> = points
        .iter()
        .map(|p| {
            let mut g = vec![0.0; zero.coefficients.len()];
            zero.gradient(&p.x, &mut g);
            g.iter().map(|v| v / slope).collect()
        })
        .collect();
    let b: Vec<f64> = points
        .iter()
        .map(|p| match template.link {
            Link::Log => p.y.ln(),
            // TF_i can be exactly 0 or 1 (neck at a contact line): kept finite
            Link::Logit => {
                let y = p.y.clamp(1e-9, 1.0 - 1e-9);
                (y / (1.0 - y)).ln()
            }
        })
        .collect();
    let mut out = zero;
    out.set_params(&lstsq(out.coefficients.len(), &rows, &b));
    out
}
