//! Hertz's normal force (the paper's Eq. 2, elastic term): F = (4/3) E* √R* δ^{3/2}.

use super::Kinematics;
use crate::material::PairConstants;

/// Hertz's elastic normal force and its stiffness at one overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// Elastic normal force F = (4/3) E* √(R* δ) δ [N].
    pub force: f64,
    /// Normal stiffness S_n = dF/dδ = 2 E* √(R* δ) [N/m].
    pub stiffness: f64,
    /// √(R* δ), the contact radius [m] (shared with the tangential spring).
    pub root: f64,
}

/// The elastic normal force of contact `k`.
#[inline]
pub fn hertz(k: &Kinematics, c: &PairConstants) -> Hertz {
    let root = (k.r_eff * k.overlap).sqrt();
    Hertz {
        force: 4.0 / 3.0 * c.e_star * root * k.overlap,
        stiffness: 2.0 * c.e_star * root,
        root,
    }
}
