//! The shooting problem: from the contact line on sphere i, integrate the Young–Laplace
//! profile (Eq. 6) in arc length until it meets particle j.
//!
//! Unknowns u = (h, b, σ), scaled (H*, β_i, S) (see [`Scales`]). A shot returns two residuals,
//! a *mismatch* at particle j and the liquid volume V (Eq. 13), with their exact Jacobian in u
//! from the variational equations. Two end conditions are used, each regular where the other
//! is singular ([`EndCondition`]):
//!
//! * [`EndCondition::Gap`] — the separation is an *output*: the integration stops where a
//!   sphere of radius R_j centred on the axis would meet the profile at angle θ_j, and the
//!   mismatch is (S_shot − S)/V^⅓. Regular for every θ_j, θ_j = 0 included (where the
//!   profile is tangent to sphere j), but singular where the end of the profile is
//!   cylinder-like (ψ ≈ 0 with no curvature: the event is tangential);
//! * [`EndCondition::Angle`] — sphere j (or the wall) sits where S puts it; the integration
//!   stops where the profile enters it, and the mismatch is the contact-angle error there
//!   (Eq. 11). Regular for θ_j > 0 of any bridge shape, singular as θ_j → 0.
//!
//! The gap condition:
//!
//! ```text
//!   g(s) = y − R_j cos(θ_j + ψ) = 0
//!   β_j  = π/2 − θ_j − ψ,   S = x + R_j cos β_j − R_j − R_i (1 − cos β_i)
//! ```
//!
//! The first sign change of g (either way) whose implied sphere j does not overlap sphere i
//! (S > −min(R_i, R_j)/2) ends the shot: g also vanishes near the start, for a sphere j
//! placed on top of sphere i (S ≈ −2R_j), and the crossing direction at the true end flips
//! for convex bridges with large θ_j.
//!
//! which is a simple root for every θ_j, θ_j = 0 included (where the profile is tangent to
//! sphere j and a distance-to-sphere event would never change sign). For a wall the event
//! is ψ = π/2 − θ_j and S = x − h_i.
//!
//! The ODE, in arc length s with tangent angle ψ (regular through vertical tangents):
//!
//! ```text
//!   dx/ds = cos ψ,  dy/ds = sin ψ,  dψ/ds = 2H* + cos ψ / y,  dW/ds = π y² cos ψ
//!   x(0) = 0,  y(0) = R_i sin β_i,  ψ(0) = β_i + θ_i − π/2   (Eq. 10),  W(0) = 0
//! ```
//!
//! with V = W − cap_i − cap_j (Eq. 13). It is integrated with `ode_solvers`' DOP853. That
//! crate stops only at the end of the step past an event; the crossing is then located by
//! Newton iterations on the event function, each re-integrating the integrator's own solution
//! from the last accepted state before the crossing (one short step), so the event is found to
//! round-off on the same solution the integrator defines.
//!
//! The angle condition: stop on (x − c_j)² + y² = R_j² with c_j = h_i + S + R_j (on
//! x = h_i + S for a wall) and take β_j = atan2(y, c_j − x), mismatch ψ + β_j + θ_j − π/2.
//! Cap heights are evaluated as 2R sin²(β/2), which has no cancellation for large R.
//!
//! Lengths and volumes are scaled inside the integrator (lengths by the contact radius
//! scale, volumes by V) so that one scalar tolerance means the same relative accuracy for
//! V = 1e-7 and V = 1.

mod events;
mod ode;
mod outputs;
mod scales;

pub use scales::Scales;

use crate::error::SolveError;
use crate::geometry::{cap_height, Geometry};
use events::Tracker;
use nalgebra::SVector;
use ode_solvers::{Dop853, OutputType};
use std::f64::consts::PI;

/// Integrator state: (x, y, ψ, W) scaled, then their derivatives by the two scaled unknowns.
pub(crate) type Z = SVector<f64, 12>;

/// Which end condition closes the shot (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EndCondition {
    /// S is an output: stop where an axis-centred sphere of radius R_j meets the profile at θ_j.
    Gap,
    /// S places particle j: stop where the profile enters it; the mismatch is the angle error.
    Angle,
}

impl EndCondition {
    /// The condition regular for contact angle `theta_j` [rad]: the angle condition from 30°
    /// on, where the gap event can turn tangential (cylinder-like ends), the gap one below.
    pub fn for_theta(theta_j: f64) -> Self {
        if theta_j >= 30f64.to_radians() {
            Self::Angle
        } else {
            Self::Gap
        }
    }

    /// The other condition (the fallback).
    pub fn other(self) -> Self {
        match self {
            Self::Gap => Self::Angle,
            Self::Angle => Self::Gap,
        }
    }
}

/// Where the neck (the thinnest section, where rupture happens) lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Neck {
    /// An interior minimum of y, where ψ = 0: position x, radius y, and W = π∫₀ˣ y² dx.
    Interior {
        /// Axial position of the neck.
        x: f64,
        /// Neck radius Y_min.
        y: f64,
        /// π∫₀ˣ y² dx up to the neck.
        w: f64,
    },
    /// No interior minimum and the profile is thinnest at the contact line on i.
    ContactLineI,
    /// No interior minimum and the profile is thinnest at the contact line on j.
    ContactLineJ,
    /// No interior minimum and both contact lines are equally thin: a symmetric bridge.
    Symmetric,
}

/// Result of one shot for given (H*, β_i).
#[derive(Debug, Clone, PartialEq)]
pub struct Shot {
    /// Mean curvature H* (Eq. 6; > 0 when the liquid is below ambient pressure).
    pub h_star: f64,
    /// Half filling angle on i [rad].
    pub beta_i: f64,
    /// Separation S: the one the shot implies ([`EndCondition::Gap`]) or the one asked for.
    pub s: f64,
    /// Mismatch at particle j: (S_shot − S)/V^⅓ or the contact-angle error [rad].
    pub mismatch: f64,
    /// Volume V the shot implies (Eq. 13).
    pub v: f64,
    /// Half filling angle on j [rad]; `None` for a wall.
    pub beta_j: Option<f64>,
    /// Contact-line position D and radius y(D) on j, and the tangent angle there.
    pub end: (f64, f64, f64),
    /// Arc length of the profile.
    pub arc_length: f64,
    /// Jacobian of (mismatch, V) by the scaled unknowns (h, b, σ) of [`Scales`].
    pub jac: [[f64; 3]; 2],
    /// The neck, when asked for.
    pub neck: Option<Neck>,
}

/// The shooting problem for one geometry and one volume scale.
#[derive(Debug, Clone, Copy)]
pub struct ShootingProblem {
    /// Geometry of the bridge.
    pub geom: Geometry,
    /// Scales of unknowns and integrator.
    pub scales: Scales,
    /// Relative (and scaled absolute) tolerance of the DOP853 integrator.
    pub rtol: f64,
    /// End condition of every shot.
    pub end: EndCondition,
}

impl ShootingProblem {
    /// A shooting problem for `geom` with the scales of volume `v`.
    pub fn new(geom: Geometry, v: f64, rtol: f64, end: EndCondition) -> Self {
        Self {
            geom,
            scales: Scales::new(&geom, v),
            rtol,
            end,
        }
    }

    /// Upper bound on the scaled arc length of any bridge profile: once around both spheres
    /// (sphere j capped at 10 R_i) plus 10, and at most 100 contact-radius scales (a bridge
    /// spans about S_B/a ~ V^(1/12) of them, its profile a few; the cap keeps Newton iterates
    /// far from a bridge, whose profiles spiral, from costing thousands of steps at tiny V).
    fn s_max(&self) -> f64 {
        let r_j = self
            .geom
            .r_j()
            .unwrap_or(10.0 * self.geom.r_i)
            .min(10.0 * self.geom.r_i);
        ((2.0 * PI * (self.geom.r_i + r_j) + 10.0) / self.scales.len).min(100.0)
    }

    /// Shoots the profile for scaled unknowns `u` (see [`Scales`]).
    ///
    /// # Errors
    /// [`SolveError::PinchOff`], [`SolveError::EventNotReached`] or
    /// [`SolveError::Integration`] when the shot defines no bridge.
    pub fn shoot(&self, u: [f64; 3], with_neck: bool) -> Result<Shot, SolveError> {
        let (h_star, beta_i, s_target) = self.scales.unscale(u);
        if !(beta_i > 0.0 && beta_i < PI && h_star.is_finite()) {
            return Err(SolveError::InvalidInput {
                name: "beta_i (shot)",
                value: beta_i,
                range: "(0, pi)",
            });
        }
        let z0 = self.initial_state(beta_i);
        let (event, dpos) = self.end_event(beta_i, s_target);
        let g = &self.geom;
        let r_min = g.r_j().map_or(g.r_i, |r_j| r_j.min(g.r_i));
        let mut tracker = Tracker {
            event,
            s_floor: match self.end {
                EndCondition::Gap => -0.5 * r_min,
                EndCondition::Angle => f64::NEG_INFINITY,
            },
            gap: (
                self.scales.len,
                g.r_j(),
                g.theta_j,
                cap_height(g.r_i, beta_i),
            ),
            track_neck: with_neck,
            prev: (0.0, z0, event.g(&z0)),
            hit: None,
            necks: Vec::new(),
            pinched: false,
            last_s: 0.0,
        };
        let s_max = self.s_max();
        let result = {
            let mut solver = Dop853::new(
                self.rhs(h_star, Some(&mut tracker)),
                0.0,
                s_max,
                0.0,
                z0,
                self.rtol,
                self.rtol,
            );
            solver.set_output(OutputType::Sparse);
            solver.integrate()
        };
        let l = self.scales.len;
        let Some(bracket) = tracker.hit else {
            let arc_length = tracker.last_s * l;
            return Err(if tracker.pinched || result.is_err() {
                SolveError::PinchOff {
                    arc_length,
                    h_star,
                    beta_i,
                }
            } else {
                SolveError::EventNotReached {
                    arc_length,
                    h_star,
                    beta_i,
                }
            });
        };
        let (s_end, z) = self.refine(h_star, event, bracket)?;
        let mut shot = self.outputs([h_star, beta_i, s_target], (event, dpos), s_end, &z);
        if with_neck {
            shot.neck = Some(self.neck(h_star, &tracker.necks, z0[1], z[1])?);
        }
        Ok(shot)
    }

    /// Profile points (x, y, ψ) of the shot `u` (lengths by r_ij, tangent angle ψ in radians),
    /// `n` ≥ 2 points evenly spaced in arc length from the contact line on i to the one on j.
    /// Each point is integrated from the one before (DOP853 at the shot's tolerance); the
    /// first is the initial state and the last is the shot's end event itself, so both
    /// contact lines are exact for any `n`.
    ///
    /// # Errors
    /// As [`ShootingProblem::shoot`].
    pub fn profile(&self, u: [f64; 3], n: usize) -> Result<Vec<[f64; 3]>, SolveError> {
        let shot = self.shoot(u, false)?;
        let l = self.scales.len;
        let s_end = shot.arc_length / l;
        let n = n.max(2);
        let mut z = self.initial_state(shot.beta_i);
        let mut pts = Vec::with_capacity(n);
        pts.push([z[0] * l, z[1] * l, z[2]]);
        for k in 1..n - 1 {
            let (s0, s1) = (
                s_end * (k - 1) as f64 / (n - 1) as f64,
                s_end * k as f64 / (n - 1) as f64,
            );
            z = self.advance(shot.h_star, s0, z, s1)?;
            pts.push([z[0] * l, z[1] * l, z[2]]);
        }
        pts.push([shot.end.0, shot.end.1, shot.end.2]);
        Ok(pts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The variational Jacobian equals central differences of the shot: with δ = 2e-5 on O(1)
    /// scaled unknowns the truncation error is ~δ²·|f‴| ≲ 1e-8 and the integrator's noise
    /// ~1e-12/δ = 5e-8, so 1e-6 relative bounds both.
    #[test]
    fn jacobian_matches_central_differences() {
        let geom = Geometry::spheres(2.0, 1.0, 10f64.to_radians(), 40f64.to_radians()).unwrap();
        for end in [EndCondition::Gap, EndCondition::Angle] {
            let p = ShootingProblem::new(geom, 0.01, 1e-12, end);
            // a bridge state of the family (the Jacobian is tested off it too: S perturbed)
            let st = crate::Bridge::new(geom, 0.01, crate::Tolerances::default())
                .unwrap()
                .family()
                .unwrap()
                .state(0.05, crate::Branch::Stable)
                .unwrap();
            let u = p.scales.scale(st.h_star, st.beta_i, 0.06);
            let shot = p.shoot(u, false).unwrap();
            for k in 0..3 {
                let d = 2e-5;
                let (mut up, mut um) = (u, u);
                up[k] += d;
                um[k] -= d;
                let (sp, sm) = (p.shoot(up, false).unwrap(), p.shoot(um, false).unwrap());
                let fd = [
                    (sp.mismatch - sm.mismatch) / (2.0 * d),
                    (sp.v - sm.v) / (2.0 * d),
                ];
                for (r, (row, fd)) in shot.jac.iter().zip(fd).enumerate() {
                    let scale = row[k].abs().max(if r == 0 { 1.0 } else { shot.v });
                    assert!(
                        (row[k] - fd).abs() < 1e-6 * scale,
                        "{end:?} d{r}/du{k}: {} vs {fd}",
                        row[k]
                    );
                }
            }
        }
    }
}
