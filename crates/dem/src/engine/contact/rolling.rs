//! Rolling resistance with a constant directional torque (EDEM "type A", LIGGGHTS
//! `rolling_friction cdt`): τ_i = −μ_r F_n,el R* ŵ, the opposite on j, with F_n,el the
//! elastic (Hertz) normal force and ŵ the direction of the *rolling* part of ω_rel, its
//! component in the tangent plane: spin about the normal (torsion) meets no resistance, as in
//! LIGGGHTS's model, which removes the torque's normal part (`rolling_model_cdt.h`).

use super::{Kinematics, Real};
use crate::engine::material::PairConstants;
use nalgebra::Vector3;
use simba::simd::SimdBool;

/// Relative angular speeds below this [rad/s] get no rolling torque (ω̂ is undefined at 0).
pub const OMEGA_EPS: f64 = 1e-12;

/// The rolling torque on i [N m] for the (non-negative) elastic normal force `f_n` [N].
#[inline]
pub fn cdt<T: Real>(k: &Kinematics<T>, c: &PairConstants<T>, f_n: T) -> Vector3<T> {
    // computed for every contact and selected (no branch: see tangential::mindlin)
    let eps = T::splat(OMEGA_EPS);
    let rolling = k.omega_rel - k.n * k.omega_rel.dot(&k.n);
    let w = rolling.norm();
    let scale = c.rolling_friction * f_n * k.r_eff / w.simd_max(eps);
    -rolling * w.simd_gt(eps).if_else(|| scale, T::zero)
}
