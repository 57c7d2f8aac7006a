//! The rupture state: the fold of the constant-volume family (largest S, where the stable and
//! unstable branches meet), its force and the liquid transfer ratio there.

use crate::error::SolveError;
use crate::family::FamilyTrace;
use crate::state::{Branch, BridgeState};
use crate::transfer::transfer_ratio_i;
use serde::Serialize;

/// The bridge at its rupture distance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rupture {
    /// Rupture distance S_B = s_B / r_ij.
    pub s_rupture: f64,
    /// TF_i = V_i / V, the share of the liquid that stays on particle i (split at the neck).
    pub transfer_ratio_i: f64,
    /// The state at the fold (labelled stable: it is the limit of the stable branch).
    pub state: BridgeState,
    /// |ΔS_B|/S_B between the traced fold and the one solved directly (see
    /// [`FamilyTrace::fold_disagreement`]).
    pub fold_disagreement: f64,
}

impl FamilyTrace {
    /// The rupture state of the family: S_B, TF_i and the bridge at the fold.
    ///
    /// # Errors
    /// A shooting error at the fold (not expected once the family is traced).
    pub fn rupture(&self) -> Result<Rupture, SolveError> {
        let f = self.fold_point();
        let shot = self.shoot(f.u, true)?;
        let geom = &self.bridge().geom;
        // at a symmetry-breaking bifurcation the asymmetric mode is the corrector's null
        // direction, so the computed state is mirror-symmetric only to ~tol/σ_min (2e-5 in
        // TF_i measured); the bridge itself is symmetric there and splits evenly
        let mirror = geom.r_j() == Some(geom.r_i) && geom.theta_i == geom.theta_j;
        let tf = if self.ends_at_branch_point() && mirror {
            0.5
        } else {
            transfer_ratio_i(geom, &shot).expect("neck requested")
        };
        Ok(Rupture {
            s_rupture: shot.s,
            transfer_ratio_i: tf,
            state: BridgeState::from_shot(geom, &shot, Branch::Stable),
            fold_disagreement: self.fold_disagreement(),
        })
    }
}
