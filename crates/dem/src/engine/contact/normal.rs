//! Hertz's normal force (the paper's Eq. 2, elastic term): F = (4/3) E* √R* δ^{3/2}.

use super::{Kinematics, Real};
use crate::engine::material::PairConstants;

/// Hertz's elastic normal force and its stiffness at one overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz<T = f64> {
    /// Elastic normal force F = (4/3) E* √(R* δ) δ [N].
    pub force: T,
    /// Normal stiffness S_n = dF/dδ = 2 E* √(R* δ) [N/m].
    pub stiffness: T,
    /// √(R* δ), the contact radius [m] (shared with the tangential spring).
    pub root: T,
}

/// The elastic normal force of contact `k`; zero off contact (δ ≤ 0: no force, no stiffness,
/// where the formula's √(R* δ) would be NaN).
#[inline]
pub fn hertz<T: Real>(k: &Kinematics<T>, c: &PairConstants<T>) -> Hertz<T> {
    let overlap = k.overlap.simd_max(T::zero());
    let root = (k.r_eff * overlap).simd_sqrt();
    Hertz {
        force: T::splat(4.0 / 3.0) * c.e_star * root * overlap,
        stiffness: T::splat(2.0) * c.e_star * root,
        root,
    }
}
