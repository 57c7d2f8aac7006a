//! Where a shot ends: the end event of each end condition (the gap or the angle at particle j,
//! see the module docs of [`super`]), the tracker that watches it and the necks during the
//! integration, and the Newton refinement of a crossing on the integrator's own solution.

use super::{EndCondition, ShootingProblem, Z};
use crate::error::SolveError;
use crate::geometry::{cap_height, Partner};
use std::f64::consts::FRAC_PI_2;

/// Bracket [s_a, s_b] of a crossing with the states at both ends.
pub(super) type Bracket = (f64, Z, f64, Z);

/// What ends the integration (lengths scaled by L).
#[derive(Debug, Clone, Copy)]
pub(super) enum Event {
    /// Gap condition on a sphere: g = ỹ − ρ cos(θ_j + ψ), ρ = R_j / L.
    Sphere { rho: f64, theta_j: f64 },
    /// Gap condition on a wall: g = ψ − (π/2 − θ_j).
    WallTangent { psi_end: f64 },
    /// Angle condition on a sphere of radius ρ whose pole (nearest point) is at x̃ = p:
    /// with δ = x̃ − p, g = δ − (ỹ² + δ²)/(2ρ) = ((x̃ − c̃)² + ỹ² − ρ²)/(−2ρ), written without
    /// the cancellation of the squared form (ρ can be 10³ times the profile's size).
    Distance { p: f64, rho: f64 },
    /// Angle condition on a wall at x̃_w: g = x̃ − x̃_w.
    Plane { x_w: f64 },
    /// g = ψ (the neck, a minimum of y).
    Neck,
}

impl Event {
    pub(super) fn g(&self, z: &Z) -> f64 {
        match *self {
            Event::Sphere { rho, theta_j } => z[1] - rho * (theta_j + z[2]).cos(),
            Event::WallTangent { psi_end } => z[2] - psi_end,
            Event::Distance { p, rho } => {
                let d = z[0] - p;
                d - (z[1] * z[1] + d * d) / (2.0 * rho)
            }
            Event::Plane { x_w } => z[0] - x_w,
            Event::Neck => z[2],
        }
    }

    /// ∇g in (x̃, ỹ, ψ, W̃).
    pub(super) fn grad(&self, z: &Z) -> [f64; 4] {
        match *self {
            Event::Sphere { rho, theta_j } => [0.0, 1.0, rho * (theta_j + z[2]).sin(), 0.0],
            Event::Distance { p, rho } => [1.0 - (z[0] - p) / rho, -z[1] / rho, 0.0, 0.0],
            Event::Plane { .. } => [1.0, 0.0, 0.0, 0.0],
            Event::WallTangent { .. } | Event::Neck => [0.0, 0.0, 1.0, 0.0],
        }
    }

    /// ∂g/∂P for the position P̃ of particle j (its pole p or the wall x̃_w); zero for gap
    /// conditions.
    pub(super) fn d_position(&self, z: &Z) -> f64 {
        match *self {
            Event::Distance { p, rho } => -(1.0 - (z[0] - p) / rho),
            Event::Plane { .. } => -1.0,
            _ => 0.0,
        }
    }
}

/// Watches accepted steps for the end event, necks and pinch-off.
pub(super) struct Tracker {
    pub(super) event: Event,
    /// Lowest implied S for an end-event crossing to count (gap condition only).
    pub(super) s_floor: f64,
    /// (L, R_j or None for a wall, θ_j, h_i): what the implied S needs.
    pub(super) gap: (f64, Option<f64>, f64, f64),
    pub(super) track_neck: bool,
    pub(super) prev: (f64, Z, f64),
    pub(super) hit: Option<Bracket>,
    pub(super) necks: Vec<Bracket>,
    pub(super) pinched: bool,
    pub(super) last_s: f64,
}

/// The gap S implied by ending the profile at state `z` under the gap condition;
/// `gap` = (L, R_j, θ_j, h_i).
pub(super) fn implied_gap(gap: (f64, Option<f64>, f64, f64), z: &Z) -> f64 {
    let (l, r_j, theta_j, h_i) = gap;
    match r_j {
        Some(r_j) => z[0] * l - cap_height(r_j, FRAC_PI_2 - theta_j - z[2]) - h_i,
        None => z[0] * l - h_i,
    }
}

impl ShootingProblem {
    /// The end event, and the scaled position P̃ of particle j with dP̃/db, dP̃/dσ.
    pub(super) fn end_event(&self, beta_i: f64, s: f64) -> (Event, [f64; 2]) {
        let (g, sc) = (&self.geom, &self.scales);
        let l = sc.len;
        let h_i = cap_height(g.r_i, beta_i);
        let dpos = [g.r_i * beta_i.sin() * sc.b / l, sc.s / l];
        match (self.end, g.partner) {
            (EndCondition::Gap, Partner::Sphere { radius }) => (
                Event::Sphere {
                    rho: radius / l,
                    theta_j: g.theta_j,
                },
                [0.0; 2],
            ),
            (EndCondition::Gap, Partner::Wall) => (
                Event::WallTangent {
                    psi_end: FRAC_PI_2 - g.theta_j,
                },
                [0.0; 2],
            ),
            (EndCondition::Angle, Partner::Sphere { radius }) => (
                Event::Distance {
                    p: (h_i + s) / l,
                    rho: radius / l,
                },
                dpos,
            ),
            (EndCondition::Angle, Partner::Wall) => (Event::Plane { x_w: (h_i + s) / l }, dpos),
        }
    }

    /// Locates the root of `event` in the bracket to round-off: safeguarded Newton on s with
    /// g' = ∇g·f, re-integrating from the bracket's left end each time.
    pub(super) fn refine(
        &self,
        h_star: f64,
        event: Event,
        b: Bracket,
    ) -> Result<(f64, Z), SolveError> {
        let (s_a, z_a, mut s_hi, z_b) = b;
        let mut s_lo = s_a;
        // orient g so that it is negative at the bracket's left end
        let side = if event.g(&z_a) < 0.0 { 1.0 } else { -1.0 };
        let rhs = self.rhs(h_star, None);
        let (mut s, mut z) = (s_hi, z_b);
        let mut dz = Z::zeros();
        for _ in 0..60 {
            let g = side * event.g(&z);
            if g == 0.0 {
                break;
            }
            if g < 0.0 {
                s_lo = s;
            } else {
                s_hi = s;
            }
            rhs.eval(&z, &mut dz);
            let gr = event.grad(&z);
            let dg: f64 = side * (0..4).map(|k| gr[k] * dz[k]).sum::<f64>();
            let mut s_new = s - g / dg;
            // converged: the Newton correction is at round-off of s
            if (s_new - s).abs() <= 4.0 * f64::EPSILON * s.abs().max(1e-300) {
                break;
            }
            if !(s_new > s_lo && s_new < s_hi) {
                s_new = 0.5 * (s_lo + s_hi);
            }
            if s_hi - s_lo <= 4.0 * f64::EPSILON * s.abs() {
                break;
            }
            z = self.advance(h_star, s_a, z_a, s_new)?;
            s = s_new;
        }
        Ok((s, z))
    }
}
