//! Mindlin's no-slip tangential spring with history and a Coulomb limit (EDEM/LIGGGHTS
//! "tangential history"): S_t = 8 G* √(R* δ), ξ accumulates the tangential displacement
//! (kept in the tangent plane), F_t = −S_t ξ − η_t v_t, |F_t| ≤ μ F_n; when sliding, ξ is
//! reset to the spring length that carries the limit force.

use super::{History, Kinematics};
use crate::material::PairConstants;
use nalgebra::Vector3;

/// The tangential stiffness S_t = 8 G* √(R* δ) [N/m] from `root` = √(R* δ) [m].
#[inline]
pub fn stiffness(c: &PairConstants, root: f64) -> f64 {
    8.0 * c.g_star * root
}

/// The tangential force on i [N], updating ξ over `dt` [s]; `s_t` [N/m] and `eta_t` [kg/s]
/// are the spring's stiffness and damping coefficient, `v_n` the normal relative velocity
/// [m/s] and `f_n` the (non-negative) normal force that sets the Coulomb limit [N].
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn mindlin(
    k: &Kinematics,
    c: &PairConstants,
    h: &mut History,
    s_t: f64,
    eta_t: f64,
    v_n: f64,
    f_n: f64,
    dt: f64,
) -> Vector3<f64> {
    // Written without data-dependent branches (both sides are computed and one is selected):
    // a mispredicted branch per contact would serialise the contacts of the pair loop.
    let v_t = k.v_rel - k.n * v_n;
    // rotate the old spring into the current tangent plane, keeping its length
    let xi_old = h.xi;
    let old2 = xi_old.norm_squared();
    let projected = xi_old - k.n * xi_old.dot(&k.n);
    let new2 = projected.norm_squared();
    let keep = (old2 / new2.max(f64::MIN_POSITIVE)).sqrt();
    let mut xi = projected * if new2 > 0.0 { keep } else { 0.0 };
    xi += v_t * dt;
    let f = -s_t * xi - eta_t * v_t;
    let limit = c.friction * f_n;
    let mag2 = f.norm_squared();
    let sliding = mag2 > limit * limit;
    // sliding: the force at the Coulomb limit, and the spring that carries it
    let f = f * if sliding {
        limit / mag2.sqrt().max(f64::MIN_POSITIVE)
    } else {
        1.0
    };
    h.xi = if sliding { f * (-1.0 / s_t) } else { xi };
    f
}
