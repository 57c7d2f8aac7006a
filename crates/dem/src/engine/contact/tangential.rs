//! Mindlin's no-slip tangential spring with history and a Coulomb limit (EDEM/LIGGGHTS
//! "tangential history"): S_t = 8 G* √(R* δ), ξ accumulates the tangential displacement
//! (kept in the tangent plane), F_t = −S_t ξ − η_t v_t, |F_t| ≤ μ F_n; when sliding, ξ is
//! reset to the spring length that carries the limit force.

use super::{select3, History, Kinematics, Real};
use crate::engine::material::PairConstants;
use nalgebra::Vector3;
use simba::simd::SimdBool;

/// The tangential stiffness S_t = 8 G* √(R* δ) [N/m] from `root` = √(R* δ) [m].
#[inline]
pub fn stiffness<T: Real>(c: &PairConstants<T>, root: T) -> T {
    T::splat(8.0) * c.g_star * root
}

/// The tangential force on i [N], updating ξ over `dt` [s]; `s_t` [N/m] and `eta_t` [kg/s]
/// are the spring's stiffness and damping coefficient, `v_n` the normal relative velocity
/// [m/s] and `f_n` the (non-negative) normal force that sets the Coulomb limit [N].
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn mindlin<T: Real>(
    k: &Kinematics<T>,
    c: &PairConstants<T>,
    h: &mut History<T>,
    s_t: T,
    eta_t: T,
    v_n: T,
    f_n: T,
    dt: T,
) -> Vector3<T> {
    // Written without data-dependent branches (both sides are computed and one is selected):
    // a mispredicted branch per contact would serialise the contacts of the pair loop, and
    // the lanes of a SIMD group may take different sides.
    let (zero, one, tiny) = (T::zero(), T::one(), T::splat(f64::MIN_POSITIVE));
    let v_t = k.v_rel - k.n * v_n;
    // rotate the old spring into the current tangent plane, keeping its length
    let xi_old = h.xi;
    let old2 = xi_old.norm_squared();
    let projected = xi_old - k.n * xi_old.dot(&k.n);
    let new2 = projected.norm_squared();
    let keep = (old2 / new2.simd_max(tiny)).simd_sqrt();
    let mut xi = projected * new2.simd_gt(zero).if_else(|| keep, || zero);
    xi += v_t * dt;
    let f = xi * -s_t - v_t * eta_t;
    let limit = c.friction * f_n;
    let mag2 = f.norm_squared();
    let sliding = mag2.simd_gt(limit * limit);
    // sliding: the force at the Coulomb limit, and the spring that carries it
    let f = f * sliding.if_else(|| limit / mag2.simd_sqrt().simd_max(tiny), || one);
    h.xi = select3(sliding, f * (-one / s_t), xi);
    f
}
