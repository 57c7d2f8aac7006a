//! Normal damping of Tsuji et al. (1992) in EDEM's form (the paper's Eq. 2, dissipative
//! term): F_d = −2 √(5/6) β √(S_n m*) v_n with β = ln e/√(ln² e + π²), which gives a
//! coefficient of restitution close to e independent of the impact velocity. The tangential
//! damping has the same form with S_t.

use super::Real;
use crate::engine::material::PairConstants;

/// The damping coefficient η = −2 √(5/6) β √(S m*) ≥ 0 [kg/s] for stiffness `s` [N/m] and
/// effective mass `m_eff` [kg]; the damping force is −η v along the direction of v.
#[inline]
pub fn coefficient<T: Real>(c: &PairConstants<T>, s: T, m_eff: T) -> T {
    T::splat(-2.0 * (5.0f64 / 6.0).sqrt()) * c.beta * (s * m_eff).simd_sqrt()
}
