//! Adhesion: the pull of a pendular liquid bridge while its particles touch. The paper puts
//! the surface separation at S = 0 while the particles overlap (§3.4), so the bridge's force
//! is then its contact value F(S = 0) (Eq. 7: F*·γ·r_ij), constant while its volume is; the
//! liquid ([`crate::engine::liquid`]) sets it in the contact's history when the bridge forms or its
//! particles touch again, and evaluates the bridge itself once they part. It acts along the
//! line of centres and leaves the friction limit and the rolling torque alone, as the
//! bridge's force did when the liquid added it apart from the contact law (Eq. 20 sums the
//! two).

use super::{Kinematics, Real};
use nalgebra::Vector3;

/// The bridge's force on i [N]: `pull` [N] (≥ 0 attracts) towards j, along −n.
#[inline]
pub fn bridge<T: Real>(k: &Kinematics<T>, pull: T) -> Vector3<T> {
    k.n * -pull
}
