//! The tabulated Young–Laplace model (`[form.table]`): interpolation of a solver table
//! (`meniscus tabulate` / `meniscus fit`) in (θ_j, ln V, √(1 − S/S_B)), the accuracy end of
//! the speed–error trade-off.
//!
//! * S_B(θ_j, V): bicubic Lagrange interpolation of ln S_B on the 4 × 4 nearest nodes in
//!   (θ_j, ln V);
//! * F*(θ_j, V, S): tricubic Lagrange interpolation of ln F* on the 4 × 4 × 4 nearest nodes
//!   in (θ_j, ln V, w) with w = √(1 − S/S_B). At the fold S(τ) is quadratic and F*(τ) linear
//!   in the path parameter, so F* has a square-root singularity in S at S_B; in w it is
//!   smooth, and cubics converge at their full order up to the rupture distance;
//! * TF_i(θ_j, V): bicubic, clamped to [0, 1].
//!
//! Each axis may be non-uniform (Lagrange weights on the actual nodes); node lookup is a
//! binary search. Outside the table's range the end cubics extrapolate (and the model's
//! validity range, the table's, says so).

use crate::paper::Inputs;
use std::path::Path;

/// A solver table ready for interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct TableModel {
    /// θ_j nodes [rad], increasing.
    theta: Vec<f64>,
    /// ln V nodes, increasing.
    ln_v: Vec<f64>,
    /// w = √(1 − S/S_B) nodes, increasing.
    w: Vec<f64>,
    /// ln F* at [θ][V][w], flat.
    ln_f: Vec<f64>,
    /// ln S_B at [θ][V], flat.
    ln_sb: Vec<f64>,
    /// TF_i at [θ][V], flat.
    tf: Vec<f64>,
}

/// The 4 nodes around `x` (clamped to the axis) and their Lagrange weights.
#[inline]
fn stencil(nodes: &[f64], x: f64) -> (usize, [f64; 4]) {
    let n = nodes.len();
    let k = nodes.partition_point(|&v| v <= x).clamp(2, n - 2) - 2;
    let p = &nodes[k..k + 4];
    let mut w = [1.0; 4];
    for i in 0..4 {
        for j in 0..4 {
            if i != j {
                w[i] *= (x - p[j]) / (p[i] - p[j]);
            }
        }
    }
    (k, w)
}

impl TableModel {
    /// Reads a table CSV (columns `theta_j_deg`, `V`, `s_fraction`, `F_star`, `S_B`, `TF_i`,
    /// `status`) on a full grid: every (θ_j, V) with every fraction, at least 4 distinct values
    /// of each, every row solved.
    ///
    /// # Errors
    /// A message naming the file and the column, row or grid property at fault.
    pub fn from_csv(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the table: {e}", path.display()))?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines
            .next()
            .ok_or_else(|| format!("{}: the table is empty", path.display()))?
            .split(',')
            .collect();
        let col = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .ok_or_else(|| format!("{}: the table has no column `{name}`", path.display()))
        };
        let cols = [
            col("theta_j_deg")?,
            col("V")?,
            col("s_fraction")?,
            col("F_star")?,
            col("S_B")?,
            col("TF_i")?,
        ];
        let status = col("status")?;
        let mut rows: Vec<[f64; 6]> = Vec::new();
        for (k, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.get(status) != Some(&"ok") {
                return Err(format!(
                    "{}: row {} is not solved (status `{}`); the tabulated model needs a full grid",
                    path.display(),
                    k + 1,
                    cells.get(status).unwrap_or(&"")
                ));
            }
            let mut r = [0.0; 6];
            for (v, &c) in r.iter_mut().zip(&cols) {
                *v = cells
                    .get(c)
                    .and_then(|s| s.parse::<f64>().ok())
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        format!(
                            "{}: row {} column `{}` is not a finite number",
                            path.display(),
                            k + 1,
                            header[c]
                        )
                    })?;
            }
            rows.push(r);
        }
        let axis = |k: usize| {
            let mut v: Vec<f64> = rows.iter().map(|r| r[k]).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        };
        let (th, vs, fr) = (axis(0), axis(1), axis(2));
        let (nt, nv, nf) = (th.len(), vs.len(), fr.len());
        if nt < 4 || nv < 4 || nf < 4 || rows.len() != nt * nv * nf {
            return Err(format!(
                "{}: not a full grid of at least 4 values per axis: {nt} theta_j x {nv} V x {nf} fractions for {} rows",
                path.display(),
                rows.len()
            ));
        }
        let index =
            |axis: &[f64], x: f64| axis.iter().position(|v| *v == x).expect("from the axis");
        let mut ln_f = vec![f64::NAN; nt * nv * nf];
        let (mut ln_sb, mut tf) = (vec![f64::NAN; nt * nv], vec![f64::NAN; nt * nv]);
        for r in &rows {
            let (i, j) = (index(&th, r[0]), index(&vs, r[1]));
            // fractions ascend, w descends: store by w ascending
            let k = nf - 1 - index(&fr, r[2]);
            ln_f[(i * nv + j) * nf + k] = r[3].ln();
            ln_sb[i * nv + j] = r[4].ln();
            tf[i * nv + j] = r[5];
        }
        if ln_f.iter().chain(&ln_sb).any(|v| !v.is_finite()) {
            return Err(format!(
                "{}: F_star and S_B must be positive",
                path.display()
            ));
        }
        Ok(Self {
            theta: th.iter().map(|t| t.to_radians()).collect(),
            ln_v: vs.iter().map(|v| v.ln()).collect(),
            w: fr.iter().rev().map(|f| (1.0 - f).max(0.0).sqrt()).collect(),
            ln_f,
            ln_sb,
            tf,
        })
    }

    /// The table's ranges: θ_j [deg], V and S/S_B.
    pub fn ranges(&self) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let ends = |v: &[f64]| [v[0], v[v.len() - 1]];
        let [t0, t1] = ends(&self.theta);
        let [l0, l1] = ends(&self.ln_v);
        let [w0, w1] = ends(&self.w);
        (
            [t0.to_degrees(), t1.to_degrees()],
            [l0.exp(), l1.exp()],
            [1.0 - w1 * w1, 1.0 - w0 * w0],
        )
    }

    fn bicubic(&self, values: &[f64], x: &Inputs) -> f64 {
        let (i, wi) = stencil(&self.theta, x.theta_j);
        let (j, wj) = stencil(&self.ln_v, x.v.ln());
        let nv = self.ln_v.len();
        let mut sum = 0.0;
        for (a, wa) in wi.iter().enumerate() {
            let row = &values[(i + a) * nv + j..(i + a) * nv + j + 4];
            sum += wa * (row[0] * wj[0] + row[1] * wj[1] + row[2] * wj[2] + row[3] * wj[3]);
        }
        sum
    }

    /// S_B at θ_j, V.
    pub fn rupture(&self, x: &Inputs) -> f64 {
        self.bicubic(&self.ln_sb, x).exp()
    }

    /// TF_i at θ_j, V, within [0, 1].
    pub fn transfer(&self, x: &Inputs) -> f64 {
        self.bicubic(&self.tf, x).clamp(0.0, 1.0)
    }

    /// F* at θ_j, V, S (S ≤ S_B; beyond it there is no bridge and this is 0). S_B itself is
    /// on the bridge to rounding (1e-12 relative): the interpolated S_B can round below the
    /// solver's.
    pub fn force(&self, x: &Inputs) -> f64 {
        let s_b = self.rupture(x);
        if x.s > s_b * (1.0 + 1e-12) {
            return 0.0;
        }
        let w = (1.0 - x.s / s_b).max(0.0).sqrt();
        let (i, wi) = stencil(&self.theta, x.theta_j);
        let (j, wj) = stencil(&self.ln_v, x.v.ln());
        let (k, wk) = stencil(&self.w, w);
        let (nv, nf) = (self.ln_v.len(), self.w.len());
        let mut sum = 0.0;
        for (a, wa) in wi.iter().enumerate() {
            for (b, wb) in wj.iter().enumerate() {
                let o = ((i + a) * nv + j + b) * nf + k;
                let c = &self.ln_f[o..o + 4];
                sum += wa * wb * (c[0] * wk[0] + c[1] * wk[1] + c[2] * wk[2] + c[3] * wk[3]);
            }
        }
        sum.exp()
    }
}

#[cfg(test)]
mod tests {
    use super::stencil;

    /// Cubic Lagrange weights reproduce cubics exactly (on non-uniform nodes) and sum to 1.
    #[test]
    fn stencils_are_exact_for_cubics() {
        let nodes = [0.0, 0.3, 0.5, 1.2, 1.3, 2.0];
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x - 0.25 * x.powi(3);
        for x in [0.1, 0.4, 1.25, 1.9, 2.2] {
            let (k, w) = stencil(&nodes, x);
            let v: f64 = (0..4).map(|i| w[i] * f(nodes[k + i])).sum();
            assert!((v - f(x)).abs() < 1e-12, "{x}: {v} vs {}", f(x));
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
    }
}
