//! Rolling resistance with a constant directional torque (EDEM "type A", LIGGGHTS
//! `rolling_friction cdt`): τ_i = −μ_r F_n R* ω̂_rel, the opposite on j.

use super::Kinematics;
use crate::material::PairConstants;
use nalgebra::Vector3;

/// Relative angular speeds below this [rad/s] get no rolling torque (ω̂ is undefined at 0).
pub const OMEGA_EPS: f64 = 1e-12;

/// The rolling torque on i [N m].
#[inline]
pub fn cdt(k: &Kinematics, c: &PairConstants, f_n: f64) -> Vector3<f64> {
    // computed for every contact and selected (no branch: see tangential::mindlin)
    let w = k.omega_rel.norm();
    let scale = c.rolling_friction * f_n * k.r_eff / w.max(OMEGA_EPS);
    -k.omega_rel * if w > OMEGA_EPS { scale } else { 0.0 }
}
