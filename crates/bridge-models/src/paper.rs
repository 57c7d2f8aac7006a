//! The paper's regressions (§3.2): force Eq. (15), rupture distance Eq. (16), transfer ratio
//! Eq. (17), for r_i = 2 r_j, θ_i = 0 and θ_j of the smaller sphere.
//!
//! θ_j enters in **radians**: the paper's statements fix it. With θ_j in degrees Eq. (16)
//! would be negative from θ_j = 4° on, and Eq. (15) at θ_j = 60 would give A ≈ −720; in
//! radians Eq. (16) gives S_B = 0.158 at V = 0.01, θ_j = 60°, where the Young–Laplace solver
//! gives 0.163, and 0.214 at θ_j = 0 (solver: 0.213) — see the tests.
//!
//! ```text
//!   F*   = exp(A + B S)                                              (15)
//!   A    = (a₂θ² + a₁θ + a₀) · V^(e₂θ² + e₁θ + e₀)
//!   B    = b₀ + b₁ / V^(p₀ + p₁θ)
//!   S_B  = (c₀ + c₁θ) · V^q                                          (16)
//!   TF_i = C + (1 − C)(1 − 1/(1 + V))^D                              (17)
//!   C    = g₂θ² + g₁θ + g₀,   D = d₂θ² + d₁θ + d₀
//! ```
//!
//! Printed coefficients: a = (−0.2, −0.09, 1.68), e = (−0.0005, 0.0005, −0.0013),
//! b = (−0.1, −1.1), p = (0.52, −0.005), c = (0.936, −0.235), q = 0.32,
//! g = (−0.073, 0.44, 0.53), d = (0.076, −0.186, 0.3).

use serde::{Deserialize, Serialize};

/// Coefficients of the paper's functional form (Eqs. 15–17); polynomials in θ_j [rad] are
/// listed from the θ² term down.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperForm {
    /// A's prefactor polynomial (θ², θ, 1).
    pub a: [f64; 3],
    /// A's exponent of V, polynomial (θ², θ, 1).
    pub a_exp: [f64; 3],
    /// B = b[0] + b[1] / V^(b_exp[0] + b_exp[1] θ).
    pub b: [f64; 2],
    /// B's exponent of V: (constant, θ coefficient).
    pub b_exp: [f64; 2],
    /// S_B prefactor (constant, θ coefficient).
    pub s_b: [f64; 2],
    /// S_B's power of V.
    pub s_b_exp: f64,
    /// C polynomial (θ², θ, 1).
    pub tf_c: [f64; 3],
    /// D polynomial (θ², θ, 1).
    pub tf_d: [f64; 3],
}

fn poly2(c: [f64; 3], t: f64) -> f64 {
    (c[0] * t + c[1]) * t + c[2]
}

/// Where a regression is evaluated: θ_j [rad], V = v/r_ij³ and S = s/r_ij (ignored by the
/// rupture and transfer forms).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// Contact angle of particle j [rad].
    pub theta_j: f64,
    /// Volume V.
    pub v: f64,
    /// Separation S.
    pub s: f64,
}

/// A regression form with a parameter vector: what one fitting problem needs of every form
/// (crate `bridge-fit`), and what the DEM evaluates.
pub trait Regression {
    /// Names of the parameters, in the order of [`Regression::params`].
    fn names(&self) -> Vec<String>;
    /// The parameter vector.
    fn params(&self) -> Vec<f64>;
    /// Sets the parameters from `p` (as long as [`Regression::names`]).
    fn set_params(&mut self, p: &[f64]);
    /// The form's value at `x`.
    fn eval(&self, x: &Inputs) -> f64;
    /// The value at `x` and its gradient by the parameters, written into `grad`.
    fn gradient(&self, x: &Inputs, grad: &mut [f64]) -> f64;
}

/// Eq. (15), F* = exp(A + B S) with A = P_a(θ)·V^(P_e(θ)), B = b₀ + b₁ V^−(p₀ + p₁θ):
/// parameters a (θ², θ, 1), a_exp (θ², θ, 1), b (b₀, b₁), b_exp (p₀, p₁).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperForce {
    /// A's prefactor polynomial (θ², θ, 1).
    pub a: [f64; 3],
    /// A's exponent of V, polynomial (θ², θ, 1).
    pub a_exp: [f64; 3],
    /// (b₀, b₁).
    pub b: [f64; 2],
    /// (p₀, p₁).
    pub b_exp: [f64; 2],
}

impl PaperForce {
    /// Eq. 15 at fixed θ_j [rad] and V, exp(a + b S), as a function of S alone.
    pub fn prepare(&self, theta_j: f64, v: f64) -> Option<crate::PreparedForce> {
        let a = poly2(self.a, theta_j) * v.powf(poly2(self.a_exp, theta_j));
        let b = self.b[0] + self.b[1] * v.powf(-(self.b_exp[0] + self.b_exp[1] * theta_j));
        crate::PreparedForce::new(0.0, 1.0, 0.0, &[a, b])
    }
}

impl Regression for PaperForce {
    fn names(&self) -> Vec<String> {
        ["a2", "a1", "a0", "e2", "e1", "e0", "b0", "b1", "p0", "p1"]
            .map(String::from)
            .into()
    }
    fn params(&self) -> Vec<f64> {
        [self.a.as_slice(), &self.a_exp, &self.b, &self.b_exp].concat()
    }
    fn set_params(&mut self, p: &[f64]) {
        self.a.copy_from_slice(&p[0..3]);
        self.a_exp.copy_from_slice(&p[3..6]);
        self.b.copy_from_slice(&p[6..8]);
        self.b_exp.copy_from_slice(&p[8..10]);
    }
    fn eval(&self, x: &Inputs) -> f64 {
        let a = poly2(self.a, x.theta_j) * x.v.powf(poly2(self.a_exp, x.theta_j));
        let b = self.b[0] + self.b[1] * x.v.powf(-(self.b_exp[0] + self.b_exp[1] * x.theta_j));
        (a + b * x.s).exp()
    }
    fn gradient(&self, x: &Inputs, g: &mut [f64]) -> f64 {
        let (t, lv) = (x.theta_j, x.v.ln());
        let pa = poly2(self.a, t);
        let va = x.v.powf(poly2(self.a_exp, t));
        let vb = x.v.powf(-(self.b_exp[0] + self.b_exp[1] * t));
        let f = (pa * va + (self.b[0] + self.b[1] * vb) * x.s).exp();
        let powers = [t * t, t, 1.0];
        for k in 0..3 {
            g[k] = f * powers[k] * va;
            g[3 + k] = f * pa * va * lv * powers[k];
        }
        g[6] = f * x.s;
        g[7] = f * x.s * vb;
        g[8] = -f * x.s * self.b[1] * vb * lv;
        g[9] = g[8] * t;
        f
    }
}

/// Eq. (16), S_B = (c₀ + c₁θ)·V^q: parameters (c₀, c₁, q).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperRupture {
    /// (c₀, c₁).
    pub s_b: [f64; 2],
    /// q.
    pub s_b_exp: f64,
}

impl Regression for PaperRupture {
    fn names(&self) -> Vec<String> {
        ["c0", "c1", "q"].map(String::from).into()
    }
    fn params(&self) -> Vec<f64> {
        vec![self.s_b[0], self.s_b[1], self.s_b_exp]
    }
    fn set_params(&mut self, p: &[f64]) {
        self.s_b = [p[0], p[1]];
        self.s_b_exp = p[2];
    }
    fn eval(&self, x: &Inputs) -> f64 {
        (self.s_b[0] + self.s_b[1] * x.theta_j) * x.v.powf(self.s_b_exp)
    }
    fn gradient(&self, x: &Inputs, g: &mut [f64]) -> f64 {
        let vq = x.v.powf(self.s_b_exp);
        let m = self.s_b[0] + self.s_b[1] * x.theta_j;
        g[0] = vq;
        g[1] = x.theta_j * vq;
        g[2] = m * vq * x.v.ln();
        m * vq
    }
}

/// Eq. (17), TF_i = C + (1 − C)(V/(1 + V))^D with C and D quadratic in θ: parameters
/// tf_c (θ², θ, 1), tf_d (θ², θ, 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperTransfer {
    /// C polynomial (θ², θ, 1).
    pub tf_c: [f64; 3],
    /// D polynomial (θ², θ, 1).
    pub tf_d: [f64; 3],
}

impl Regression for PaperTransfer {
    fn names(&self) -> Vec<String> {
        ["g2", "g1", "g0", "d2", "d1", "d0"]
            .map(String::from)
            .into()
    }
    fn params(&self) -> Vec<f64> {
        [self.tf_c, self.tf_d].concat()
    }
    fn set_params(&mut self, p: &[f64]) {
        self.tf_c.copy_from_slice(&p[0..3]);
        self.tf_d.copy_from_slice(&p[3..6]);
    }
    fn eval(&self, x: &Inputs) -> f64 {
        let c = poly2(self.tf_c, x.theta_j);
        // 1 − 1/(1 + V) = V/(1 + V), written without the cancellation at small V
        c + (1.0 - c) * (x.v / (1.0 + x.v)).powf(poly2(self.tf_d, x.theta_j))
    }
    fn gradient(&self, x: &Inputs, g: &mut [f64]) -> f64 {
        let t = x.theta_j;
        let c = poly2(self.tf_c, t);
        let base = x.v / (1.0 + x.v);
        let w = base.powf(poly2(self.tf_d, t));
        let powers = [t * t, t, 1.0];
        for k in 0..3 {
            g[k] = (1.0 - w) * powers[k];
            g[3 + k] = (1.0 - c) * w * base.ln() * powers[k];
        }
        c + (1.0 - c) * w
    }
}

impl PaperForm {
    /// The coefficients as printed in the paper.
    pub const PUBLISHED: Self = Self {
        a: [-0.2, -0.09, 1.68],
        a_exp: [-0.0005, 0.0005, -0.0013],
        b: [-0.1, -1.1],
        b_exp: [0.52, -0.005],
        s_b: [0.936, -0.235],
        s_b_exp: 0.32,
        tf_c: [-0.073, 0.44, 0.53],
        tf_d: [0.076, -0.186, 0.3],
    };

    /// The force regression, Eq. (15).
    pub fn force_form(&self) -> PaperForce {
        PaperForce {
            a: self.a,
            a_exp: self.a_exp,
            b: self.b,
            b_exp: self.b_exp,
        }
    }

    /// The rupture regression, Eq. (16).
    pub fn rupture_form(&self) -> PaperRupture {
        PaperRupture {
            s_b: self.s_b,
            s_b_exp: self.s_b_exp,
        }
    }

    /// The transfer regression, Eq. (17).
    pub fn transfer_form(&self) -> PaperTransfer {
        PaperTransfer {
            tf_c: self.tf_c,
            tf_d: self.tf_d,
        }
    }

    /// The three regressions joined into one set of coefficients.
    pub fn from_forms(f: &PaperForce, r: &PaperRupture, t: &PaperTransfer) -> Self {
        Self {
            a: f.a,
            a_exp: f.a_exp,
            b: f.b,
            b_exp: f.b_exp,
            s_b: r.s_b,
            s_b_exp: r.s_b_exp,
            tf_c: t.tf_c,
            tf_d: t.tf_d,
        }
    }

    /// F* by Eq. (15) at θ_j [rad], V, S.
    pub fn force(&self, theta_j: f64, v: f64, s: f64) -> f64 {
        self.force_form().eval(&Inputs { theta_j, v, s })
    }

    /// S_B by Eq. (16).
    pub fn rupture(&self, theta_j: f64, v: f64) -> f64 {
        self.rupture_form().eval(&Inputs { theta_j, v, s: 0.0 })
    }

    /// TF_i by Eq. (17).
    pub fn transfer(&self, theta_j: f64, v: f64) -> f64 {
        self.transfer_form().eval(&Inputs { theta_j, v, s: 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic gradient equals central differences of the value: with steps of 1e-6
    /// relative the truncation error is ~1e-12 and the rounding ~1e-10 relative, so 1e-6
    /// (of the largest gradient entry) bounds both.
    fn check_gradient<R: Regression + Clone>(form: R) {
        for &(theta_j, v, s) in &[(0.0, 0.01, 0.05), (0.7, 2e-3, 0.1), (1.0, 0.2, 0.3)] {
            let x = Inputs { theta_j, v, s };
            let mut g = vec![0.0; form.names().len()];
            form.gradient(&x, &mut g);
            let scale = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let base = form.params();
            for k in 0..g.len() {
                let h = 1e-6 * base[k].abs().max(1e-3);
                let value = |d: f64| {
                    let (mut q, mut f) = (base.clone(), form.clone());
                    q[k] += d;
                    f.set_params(&q);
                    f.eval(&x)
                };
                let fd = (value(h) - value(-h)) / (2.0 * h);
                assert!(
                    (g[k] - fd).abs() <= 1e-6 * scale,
                    "d/d{} = {} vs {fd}",
                    form.names()[k],
                    g[k]
                );
            }
        }
    }

    #[test]
    fn gradients_match_central_differences() {
        let p = PaperForm::PUBLISHED;
        check_gradient(p.force_form());
        check_gradient(p.rupture_form());
        check_gradient(p.transfer_form());
        use crate::poly::{Link, PolyForm};
        for (link, sigma) in [(Link::Log, Some([0.0, 2.0])), (Link::Logit, None)] {
            let mut f = PolyForm::new(link, [0.0, 60.0], [1e-3, 0.3], sigma, [3, 3, 3], 4);
            let n = f.coefficients.len();
            let c: Vec<f64> = (0..n).map(|k| 0.3 * ((k as f64) * 1.7).sin()).collect();
            f.set_params(&c);
            check_gradient(f);
        }
    }
}
