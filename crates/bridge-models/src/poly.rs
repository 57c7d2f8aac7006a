//! Link-polynomial regressions: the "better forms" fitted by `bridge-fit` (`meniscus fit
//! --form poly`), smooth in every input and cheap to evaluate.
//!
//! ```text
//!   y = link⁻¹( Σ_k c_k · t^a_k · l^b_k · s^d_k )
//!   t = 2(θ_j − θ₀)/(θ₁ − θ₀) − 1,  l = 2(ln V − ln V₀)/(ln V₁ − ln V₀) − 1,
//!   s = 2(σ − σ₀)/(σ₁ − σ₀) − 1,   σ = S / V^⅓
//! ```
//!
//! with the exponents (a, b, d) of a total degree ≤ n (and per-variable caps), the ranges
//! [θ₀, θ₁] (degrees in the file), [V₀, V₁] and [σ₀, σ₁] the fitted domain's, and the link
//! ln for F* and S_B (positive by construction, relative errors uniform) or the logit for
//! TF_i (inside (0, 1) by construction). σ = S/V^⅓ follows the rupture distance's scaling
//! (S_B ~ V^⅓), so the force needs no S_B of its own. Monomials on [−1, 1] keep the normal
//! equations well conditioned up to degree ~6.

use crate::paper::{Inputs, Regression};
use serde::{Deserialize, Serialize};

/// How the polynomial maps to the value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Link {
    /// y = exp(p): positive values spanning decades (F*, S_B).
    Log,
    /// y = 1/(1 + exp(−p)): shares in (0, 1) (TF_i).
    Logit,
}

/// A link-polynomial in (θ_j, ln V, S/V^⅓).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolyForm {
    /// The link.
    pub link: Link,
    /// θ_j range [deg] that maps to t ∈ [−1, 1].
    pub theta_j_deg: [f64; 2],
    /// V range that maps (in ln V) to l ∈ [−1, 1].
    pub volume: [f64; 2],
    /// σ = S/V^⅓ range that maps to s ∈ [−1, 1]; absent for forms without S (S_B, TF_i).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<[f64; 2]>,
    /// Exponents (of t, l, s) of each term.
    pub exponents: Vec<[u8; 3]>,
    /// Coefficients of the terms.
    pub coefficients: Vec<f64>,
}

impl PolyForm {
    /// All terms with exponents a ≤ max[0], b ≤ max[1], d ≤ max[2] and a + b + d ≤ `total`,
    /// with zero coefficients.
    pub fn new(
        link: Link,
        theta_j_deg: [f64; 2],
        volume: [f64; 2],
        sigma: Option<[f64; 2]>,
        max: [u8; 3],
        total: u8,
    ) -> Self {
        let mut exponents = Vec::new();
        let d_max = if sigma.is_some() { max[2] } else { 0 };
        for a in 0..=max[0] {
            for b in 0..=max[1] {
                for d in 0..=d_max {
                    if a + b + d <= total {
                        exponents.push([a, b, d]);
                    }
                }
            }
        }
        let coefficients = vec![0.0; exponents.len()];
        Self {
            link,
            theta_j_deg,
            volume,
            sigma,
            exponents,
            coefficients,
        }
    }

    /// The normalised variables (t, l, s) of `x`.
    fn normalised(&self, x: &Inputs) -> [f64; 3] {
        let map = |v: f64, r: [f64; 2]| 2.0 * (v - r[0]) / (r[1] - r[0]) - 1.0;
        let t = map(
            x.theta_j,
            [
                self.theta_j_deg[0].to_radians(),
                self.theta_j_deg[1].to_radians(),
            ],
        );
        let l = map(x.v.ln(), [self.volume[0].ln(), self.volume[1].ln()]);
        let s = self.sigma.map_or(0.0, |r| map(x.s / x.v.cbrt(), r));
        [t, l, s]
    }

    /// Evaluates the terms' monomials at `x` through `f(k, monomial)`, returning the
    /// polynomial's value.
    fn polynomial(&self, x: &Inputs, mut f: impl FnMut(usize, f64)) -> f64 {
        let [t, l, s] = self.normalised(x);
        // powers up to the largest exponent (≤ 8 by the file check)
        let pw = |v: f64| {
            let mut p = [1.0; 9];
            for k in 1..9 {
                p[k] = p[k - 1] * v;
            }
            p
        };
        let (pt, pl, ps) = (pw(t), pw(l), pw(s));
        let mut sum = 0.0;
        for (k, (e, c)) in self.exponents.iter().zip(&self.coefficients).enumerate() {
            let m = pt[e[0] as usize] * pl[e[1] as usize] * ps[e[2] as usize];
            f(k, m);
            sum += c * m;
        }
        sum
    }

    fn inverse_link(&self, p: f64) -> f64 {
        match self.link {
            Link::Log => p.exp(),
            Link::Logit => 1.0 / (1.0 + (-p).exp()),
        }
    }

    /// Whether the exponents and coefficients agree and every exponent is at most 8.
    pub fn is_consistent(&self) -> bool {
        self.exponents.len() == self.coefficients.len()
            && self.exponents.iter().flatten().all(|&e| e <= 8)
            && self.coefficients.iter().all(|c| c.is_finite())
    }
}

impl PolyForm {
    /// A log-link form of S at fixed θ_j [rad] and V, exp(Σ_d C_d s^d) with s the normalised
    /// σ = S/V^⅓ and C_d = Σ c_k t^a l^b over the terms of d_k = d, as a function of S alone;
    /// `None` for other links, forms without S, or a degree in s above
    /// [`crate::model::PREPARED_DEGREE`].
    pub fn prepare(&self, theta_j: f64, v: f64) -> Option<crate::PreparedForce> {
        let sigma = self.sigma?;
        if self.link != Link::Log {
            return None;
        }
        let [t, l, _] = self.normalised(&Inputs { theta_j, v, s: 0.0 });
        let degree = self.exponents.iter().map(|e| e[2] as usize).max()?;
        let mut c = vec![0.0; degree + 1];
        for (e, k) in self.exponents.iter().zip(&self.coefficients) {
            c[e[2] as usize] += k * t.powi(i32::from(e[0])) * l.powi(i32::from(e[1]));
        }
        // s = 2(S/V^⅓ − σ₀)/(σ₁ − σ₀) − 1
        let span = sigma[1] - sigma[0];
        crate::PreparedForce::new(
            0.0,
            2.0 / (span * v.cbrt()),
            -2.0 * sigma[0] / span - 1.0,
            &c,
        )
    }
}

impl Regression for PolyForm {
    fn names(&self) -> Vec<String> {
        self.exponents
            .iter()
            .map(|e| format!("c[t^{} l^{} s^{}]", e[0], e[1], e[2]))
            .collect()
    }
    fn params(&self) -> Vec<f64> {
        self.coefficients.clone()
    }
    fn set_params(&mut self, p: &[f64]) {
        self.coefficients.copy_from_slice(p);
    }
    fn eval(&self, x: &Inputs) -> f64 {
        self.inverse_link(self.polynomial(x, |_, _| {}))
    }
    fn gradient(&self, x: &Inputs, g: &mut [f64]) -> f64 {
        let p = self.polynomial(x, |k, m| g[k] = m);
        let y = self.inverse_link(p);
        let dy = match self.link {
            Link::Log => y,
            Link::Logit => y * (1.0 - y),
        };
        g.iter_mut().for_each(|v| *v *= dy);
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pure constant term reproduces its link: exp(c) and the logistic of c, anywhere.
    #[test]
    fn constant_terms_give_their_link() {
        let mut f = PolyForm::new(
            Link::Log,
            [0.0, 60.0],
            [1e-3, 0.3],
            Some([0.0, 2.0]),
            [2, 2, 2],
            3,
        );
        let mut g = PolyForm::new(Link::Logit, [0.0, 60.0], [1e-3, 0.3], None, [2, 2, 0], 2);
        f.coefficients[0] = 0.5;
        g.coefficients[0] = 0.5;
        let x = Inputs {
            theta_j: 0.3,
            v: 0.01,
            s: 0.1,
        };
        assert_eq!(f.eval(&x), 0.5f64.exp());
        assert!((g.eval(&x) - 1.0 / (1.0 + (-0.5f64).exp())).abs() < 1e-15);
        // exponents: total degree 3 with caps (2, 2, 2): 17 terms; without σ, degree 2: 6
        assert_eq!(f.exponents.len(), 17);
        assert_eq!(g.exponents.len(), 6);
        assert_eq!(f.exponents[0], [0, 0, 0]);
    }
}
