//! The least-squares problem for argmin: residuals of a form over points, with their
//! Jacobian, in scaled coefficients.
//!
//! The coefficients are optimised as z = p / p₀ (p₀ the start, or 1 where it is zero), so the
//! normal equations JᵀJ that Gauss–Newton inverts are scaled to O(1) columns.

use crate::data::Point;
use argmin::core::{Error, Jacobian, Operator};
use bridge_models::paper::Regression;
use nalgebra::{DMatrix, DVector};

/// How a point's residual is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResidualKind {
    /// (f − y)/y: for F* and S_B, which span decades.
    Relative,
    /// f − y: for TF_i, a share in [0, 1].
    Absolute,
}

/// The residuals of `form` over `points`.
#[derive(Debug, Clone)]
pub struct FitProblem<'a, R> {
    /// The form (its coefficients are overwritten at each evaluation).
    pub form: R,
    /// The data.
    pub points: &'a [Point],
    /// Residual measure.
    pub kind: ResidualKind,
    /// Scale of each coefficient: p = scale ∘ z.
    pub scale: Vec<f64>,
}

impl<'a, R: Regression + Clone> FitProblem<'a, R> {
    /// The problem started at `form`'s coefficients.
    pub fn new(form: R, points: &'a [Point], kind: ResidualKind) -> Self {
        let scale = form
            .params()
            .iter()
            .map(|p| if p.abs() > 1e-12 { p.abs() } else { 1.0 })
            .collect();
        Self {
            form,
            points,
            kind,
            scale,
        }
    }

    /// The form with coefficients p = scale ∘ z.
    pub fn form_at(&self, z: &DVector<f64>) -> R {
        let p: Vec<f64> = z.iter().zip(&self.scale).map(|(z, s)| z * s).collect();
        let mut f = self.form.clone();
        f.set_params(&p);
        f
    }

    /// The start in scaled coefficients (all ±1 or 0).
    pub fn start(&self) -> DVector<f64> {
        DVector::from_iterator(
            self.scale.len(),
            self.form
                .params()
                .iter()
                .zip(&self.scale)
                .map(|(p, s)| p / s),
        )
    }

    fn weight(&self, y: f64) -> f64 {
        match self.kind {
            ResidualKind::Relative => 1.0 / y,
            ResidualKind::Absolute => 1.0,
        }
    }

    /// Residuals at scaled coefficients `z`.
    pub fn residuals(&self, z: &DVector<f64>) -> DVector<f64> {
        let f = self.form_at(z);
        DVector::from_iterator(
            self.points.len(),
            self.points
                .iter()
                .map(|p| (f.eval(&p.x) - p.y) * self.weight(p.y)),
        )
    }

    /// Jacobian of the residuals by the scaled coefficients.
    pub fn jacobian_at(&self, z: &DVector<f64>) -> DMatrix<f64> {
        let f = self.form_at(z);
        let n = self.scale.len();
        let mut j = DMatrix::zeros(self.points.len(), n);
        let mut g = vec![0.0; n];
        for (row, p) in self.points.iter().enumerate() {
            f.gradient(&p.x, &mut g);
            let w = self.weight(p.y);
            for k in 0..n {
                j[(row, k)] = g[k] * w * self.scale[k];
            }
        }
        j
    }
}

impl<R: Regression + Clone> Operator for FitProblem<'_, R> {
    type Param = DVector<f64>;
    type Output = DVector<f64>;
    fn apply(&self, z: &Self::Param) -> Result<Self::Output, Error> {
        Ok(self.residuals(z))
    }
}

impl<R: Regression + Clone> Jacobian for FitProblem<'_, R> {
    type Param = DVector<f64>;
    type Jacobian = DMatrix<f64>;
    fn jacobian(&self, z: &Self::Param) -> Result<Self::Jacobian, Error> {
        Ok(self.jacobian_at(z))
    }
}
