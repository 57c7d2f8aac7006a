//! Errors of the solver: every failure is a typed value that says why.

use thiserror::Error;

/// A number printed for people: the shortest digits that read back to the same f64, in
/// positional notation between 1e-4 and 1e15 and in scientific notation outside (no
/// 300-digit decimals).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Short(pub f64);

impl std::fmt::Display for Short {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-4..1e15).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// Why a bridge could not be solved.
///
/// Numbers in the variants are dimensionless by r_ij (Eq. 7) unless they say otherwise;
/// angles are in radians.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SolveError {
    /// An input value is outside its valid range.
    #[error("{name} = {} is outside the valid range {range}", Short(*.value))]
    InvalidInput {
        /// Name of the input (as the user knows it).
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        range: &'static str,
    },
    /// The requested separation exceeds the rupture distance: no bridge exists there.
    #[error("no bridge: S = {} exceeds the rupture distance S_B = {} of this volume", Short(*.s), Short(*.s_rupture))]
    NoBridge {
        /// Requested separation S.
        s: f64,
        /// Rupture distance S_B of the constant-volume family.
        s_rupture: f64,
    },
    /// The profile reached the symmetry axis (it pinched off) before meeting particle j.
    #[error("the profile pinches off (reaches the axis) at arc length {arc_length:.3e} before meeting particle j (H* = {h_star:.6e}, beta_i = {beta_i:.6e} rad)")]
    PinchOff {
        /// Arc length at which y reached zero.
        arc_length: f64,
        /// Mean curvature of the shot.
        h_star: f64,
        /// Filling angle of the shot.
        beta_i: f64,
    },
    /// The profile never met particle j within the arc-length bound.
    #[error("the profile does not meet particle j within arc length {arc_length:.3e} (H* = {h_star:.6e}, beta_i = {beta_i:.6e} rad)")]
    EventNotReached {
        /// Arc length integrated.
        arc_length: f64,
        /// Mean curvature of the shot.
        h_star: f64,
        /// Filling angle of the shot.
        beta_i: f64,
    },
    /// The family failed with both end conditions.
    #[error("{0} (tried with both end conditions: the gap one is singular where the profile ends cylinder-like on j, the angle one where it meets j tangentially, theta_j -> 0; large volumes with theta_j near 0 are both, and need a two-sided shot this solver does not have yet)")]
    BothEndConditions(Box<SolveError>),
    /// An iteration found no solution (the message says which).
    #[error("{0}")]
    NoSolution(&'static str),
    /// The ODE integrator failed.
    #[error("profile integration failed: {0}")]
    Integration(String),
    /// Newton's method did not reach the tolerance.
    #[error("{what} did not converge in {iters} iterations (residual {residual:.3e}, tolerance {tol:.1e})")]
    NotConverged {
        /// Which iteration failed.
        what: &'static str,
        /// Iterations taken.
        iters: usize,
        /// Last residual (max norm, scaled).
        residual: f64,
        /// Tolerance asked for.
        tol: f64,
    },
    /// The fold located along the traced family and the one solved directly disagree: the
    /// family is refused rather than reported with an uncertain S_B.
    #[error("the rupture distance is uncertain: the traced fold gives S_B = {traced} and the direct fold solve S_B = {direct}")]
    FoldMismatch {
        /// S_B of the fold located along the traced path.
        traced: f64,
        /// S_B of the fold solved from the extended system.
        direct: f64,
    },
    /// The constant-volume family could not be traced to its fold.
    #[error("continuation of the constant-volume family failed: {0}")]
    Continuation(String),
}

/// Checks that `value` is finite and lies in `[lo, hi)` (or `[lo, hi]` with `closed_hi`).
pub(crate) fn check_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    closed_hi: bool,
    range: &'static str,
) -> Result<f64, SolveError> {
    let ok = value.is_finite() && value >= lo && (value < hi || (closed_hi && value <= hi));
    if ok {
        Ok(value)
    } else {
        Err(SolveError::InvalidInput { name, value, range })
    }
}
