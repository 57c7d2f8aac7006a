//! The scaling of the shooting unknowns: u = (h, b, σ) for (H*, β_i, S), and the length and
//! volume scales the integrator works in, so that one tolerance means the same relative
//! accuracy for V = 1e-7 and V = 1.

use crate::geometry::Geometry;
use std::f64::consts::PI;

/// Scales that make the unknowns and residuals O(1) for any volume.
///
/// For small V: contact radius a ~ (2V/π)^¼, β_i ~ a/R_i, H* ~ 1/a², S_B ~ V^⅓ (issue notes:
/// H* ~ V^−½, β ~ V^¼, S_B ~ V^⅓).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// Length scale of the profile (contact radius estimate), also the integrator's.
    pub len: f64,
    /// Volume scale: the target V.
    pub vol: f64,
    /// Scale of H*: H* = h · scale.
    pub h: f64,
    /// Scale of β_i [rad]: β_i = b · scale.
    pub b: f64,
    /// Scale of separations: V^⅓.
    pub s: f64,
}

impl Scales {
    /// Scales for a bridge of volume `v` on `geom`.
    pub fn new(geom: &Geometry, v: f64) -> Self {
        let a = (2.0 * v / PI).powf(0.25).min(1.0);
        Self {
            len: a,
            vol: v,
            h: 1.0 / (a * a),
            b: (a / geom.r_i).min(1.0),
            s: v.cbrt(),
        }
    }

    /// Physical (H*, β_i, S) from scaled unknowns.
    pub fn unscale(&self, u: [f64; 3]) -> (f64, f64, f64) {
        (u[0] * self.h, u[1] * self.b, u[2] * self.s)
    }

    /// Scaled unknowns from physical (H*, β_i, S).
    pub fn scale(&self, h_star: f64, beta_i: f64, s: f64) -> [f64; 3] {
        [h_star / self.h, beta_i / self.b, s / self.s]
    }
}
