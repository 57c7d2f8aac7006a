//! Rolling resistance with a constant directional torque (EDEM "type A", LIGGGHTS
//! `rolling_friction cdt`): τ_i = −μ_r F_n R* ω̂_rel, the opposite on j.

use super::{Kinematics, Real};
use crate::material::PairConstants;
use nalgebra::Vector3;
use simba::simd::SimdBool;

/// Relative angular speeds below this [rad/s] get no rolling torque (ω̂ is undefined at 0).
pub const OMEGA_EPS: f64 = 1e-12;

/// The rolling torque on i [N m] for the (non-negative) normal force `f_n` [N].
#[inline]
pub fn cdt<T: Real>(k: &Kinematics<T>, c: &PairConstants<T>, f_n: T) -> Vector3<T> {
    // computed for every contact and selected (no branch: see tangential::mindlin)
    let eps = T::splat(OMEGA_EPS);
    let w = k.omega_rel.norm();
    let scale = c.rolling_friction * f_n * k.r_eff / w.simd_max(eps);
    -k.omega_rel * w.simd_gt(eps).if_else(|| scale, T::zero)
}
