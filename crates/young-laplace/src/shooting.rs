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

use crate::error::SolveError;
use crate::geometry::{cap_height, cap_volume_beta, cap_volume_beta_derivative, Geometry, Partner};
use nalgebra::SVector;
use ode_solvers::{Dop853, OutputType, System};
use std::f64::consts::{FRAC_PI_2, PI};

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

/// Integrator state: (x, y, ψ, W) scaled, then their derivatives by the two scaled unknowns.
pub(crate) type Z = SVector<f64, 12>;

/// Scales that make the unknowns and residuals O(1) for any volume.
///
/// For small V: contact radius a ~ (2V/π)^¼, β_i ~ a/R_i, H* ~ 1/a², S_B ~ V^⅓ (issue notes:
/// H* ~ V^−½, β ~ V^¼, S_B ~ V^⅓).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// Length scale of the profile (contact radius estimate), also the integrator's.
    pub len: f64,
    /// Volume scale: the target V.
    pub vol: f64,
    /// Scale of H*: H* = h · scale.
    pub h: f64,
    /// Scale of β_i [rad]: β_i = b · scale.
    pub b: f64,
    /// Scale of separations: V^⅓.
    pub s: f64,
}

impl Scales {
    /// Scales for a bridge of volume `v` on `geom`.
    pub fn new(geom: &Geometry, v: f64) -> Self {
        let a = (2.0 * v / PI).powf(0.25).min(1.0);
        Self {
            len: a,
            vol: v,
            h: 1.0 / (a * a),
            b: (a / geom.r_i).min(1.0),
            s: v.cbrt(),
        }
    }

    /// Physical (H*, β_i, S) from scaled unknowns.
    pub fn unscale(&self, u: [f64; 3]) -> (f64, f64, f64) {
        (u[0] * self.h, u[1] * self.b, u[2] * self.s)
    }

    /// Scaled unknowns from physical (H*, β_i, S).
    pub fn scale(&self, h_star: f64, beta_i: f64, s: f64) -> [f64; 3] {
        [h_star / self.h, beta_i / self.b, s / self.s]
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

/// What ends the integration (lengths scaled by L).
#[derive(Debug, Clone, Copy)]
enum Event {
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
    fn g(&self, z: &Z) -> f64 {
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
    fn grad(&self, z: &Z) -> [f64; 4] {
        match *self {
            Event::Sphere { rho, theta_j } => [0.0, 1.0, rho * (theta_j + z[2]).sin(), 0.0],
            Event::Distance { p, rho } => [1.0 - (z[0] - p) / rho, -z[1] / rho, 0.0, 0.0],
            Event::Plane { .. } => [1.0, 0.0, 0.0, 0.0],
            Event::WallTangent { .. } | Event::Neck => [0.0, 0.0, 1.0, 0.0],
        }
    }

    /// ∂g/∂P for the position P̃ of particle j (its pole p or the wall x̃_w); zero for gap
    /// conditions.
    fn d_position(&self, z: &Z) -> f64 {
        match *self {
            Event::Distance { p, rho } => -(1.0 - (z[0] - p) / rho),
            Event::Plane { .. } => -1.0,
            _ => 0.0,
        }
    }
}

/// Bracket [s_a, s_b] of a crossing with the states at both ends.
type Bracket = (f64, Z, f64, Z);

/// Watches accepted steps for the end event, necks and pinch-off.
struct Tracker {
    event: Event,
    /// Lowest implied S for an end-event crossing to count (gap condition only).
    s_floor: f64,
    /// (L, R_j or None for a wall, θ_j, h_i): what the implied S needs.
    gap: (f64, Option<f64>, f64, f64),
    track_neck: bool,
    prev: (f64, Z, f64),
    hit: Option<Bracket>,
    necks: Vec<Bracket>,
    pinched: bool,
    last_s: f64,
}

/// The gap S implied by ending the profile at state `z` under the gap condition;
/// `gap` = (L, R_j, θ_j, h_i).
fn implied_gap(gap: (f64, Option<f64>, f64, f64), z: &Z) -> f64 {
    let (l, r_j, theta_j, h_i) = gap;
    match r_j {
        Some(r_j) => z[0] * l - cap_height(r_j, FRAC_PI_2 - theta_j - z[2]) - h_i,
        None => z[0] * l - h_i,
    }
}

/// Right-hand side in scaled variables; optionally watches steps through a [`Tracker`].
struct Rhs<'a> {
    two_hl: f64,
    two_l_hscale: f64,
    k: f64,
    tracker: Option<&'a mut Tracker>,
}

impl Rhs<'_> {
    #[inline]
    fn eval(&self, z: &Z, dz: &mut Z) {
        let (sn, c) = z[2].sin_cos();
        let y = z[1];
        dz[0] = c;
        dz[1] = sn;
        dz[2] = self.two_hl + c / y;
        dz[3] = self.k * y * y * c;
        for col in 0..2 {
            let o = 4 + 4 * col;
            let (dy, dp) = (z[o + 1], z[o + 2]);
            dz[o] = -sn * dp;
            dz[o + 1] = c * dp;
            dz[o + 2] =
                -c / (y * y) * dy - sn / y * dp + if col == 0 { self.two_l_hscale } else { 0.0 };
            dz[o + 3] = self.k * (2.0 * y * c * dy - y * y * sn * dp);
        }
    }
}

impl System<f64, Z> for Rhs<'_> {
    fn system(&self, _s: f64, z: &Z, dz: &mut Z) {
        self.eval(z, dz);
    }

    fn solout(&mut self, s: f64, z: &Z, _dz: &Z) -> bool {
        let Some(t) = self.tracker.as_deref_mut() else {
            return false;
        };
        t.last_s = s;
        let g = t.event.g(z);
        let (s_a, z_a, g_a) = t.prev;
        if t.track_neck && z_a[2] < 0.0 && z[2] >= 0.0 {
            t.necks.push((s_a, z_a, s, *z));
        }
        let crossed = (g_a < 0.0 && g >= 0.0) || (g_a > 0.0 && g <= 0.0);
        if crossed && implied_gap(t.gap, z) > t.s_floor {
            t.hit = Some((s_a, z_a, s, *z));
            return true;
        }
        if z[1].is_nan() || z[1] <= 1e-9 || !z.iter().all(|v| v.is_finite()) {
            t.pinched = true;
            return true;
        }
        if z[2].abs() > 2.0 * PI {
            // the profile curls over itself: no physical bridge on this shot
            return true;
        }
        t.prev = (s, *z, g);
        false
    }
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

    fn rhs<'a>(&self, h_star: f64, tracker: Option<&'a mut Tracker>) -> Rhs<'a> {
        let l = self.scales.len;
        Rhs {
            two_hl: 2.0 * h_star * l,
            two_l_hscale: 2.0 * l * self.scales.h,
            k: PI * l.powi(3) / self.scales.vol,
            tracker,
        }
    }

    fn initial_state(&self, beta_i: f64) -> Z {
        let l = self.scales.len;
        let r_i = self.geom.r_i;
        let mut z = Z::zeros();
        z[1] = r_i * beta_i.sin() / l;
        z[2] = beta_i + self.geom.theta_i - FRAC_PI_2;
        // d/db of the initial state (d/dβ times the β scale)
        z[9] = self.scales.b * r_i * beta_i.cos() / l;
        z[10] = self.scales.b;
        z
    }

    /// The end event, and the scaled position P̃ of particle j with dP̃/db, dP̃/dσ.
    fn end_event(&self, beta_i: f64, s: f64) -> (Event, [f64; 2]) {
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

    /// Integrates from (s0, z0) to s1 with no event watching, trying a single step first
    /// (s1 − s0 is at most one accepted step of the integration being refined; DOP853's error
    /// control subdivides it if not).
    fn advance(&self, h_star: f64, s0: f64, z0: Z, s1: f64) -> Result<Z, SolveError> {
        if s1 == s0 {
            return Ok(z0);
        }
        let mut solver = Dop853::from_param(
            self.rhs(h_star, None),
            s0,
            s1,
            0.0,
            z0,
            self.rtol,
            self.rtol,
            0.9,
            0.0,
            0.333,
            6.0,
            s1 - s0,
            s1 - s0,
            100_000,
            1000,
            OutputType::Sparse,
        );
        solver
            .integrate()
            .map_err(|e| SolveError::Integration(e.to_string()))?;
        Ok(*solver
            .y_out()
            .last()
            .expect("the integrator stores the final state"))
    }

    /// Locates the root of `event` in the bracket to round-off: safeguarded Newton on s with
    /// g' = ∇g·f, re-integrating from the bracket's left end each time.
    fn refine(&self, h_star: f64, event: Event, b: Bracket) -> Result<(f64, Z), SolveError> {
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

    /// Mismatch, V and their Jacobian at the end event; `phys` = (H*, β_i, S asked for).
    fn outputs(&self, phys: [f64; 3], end: (Event, [f64; 2]), s_end: f64, z: &Z) -> Shot {
        let [h_star, beta_i, s_target] = phys;
        let (event, dpos) = end;
        let g = &self.geom;
        let sc = &self.scales;
        let l = sc.len;
        let (x, y, psi) = (z[0] * l, z[1] * l, z[2]);
        let w = z[3] * sc.vol;
        let h_i = cap_height(g.r_i, beta_i);
        let cap_i = cap_volume_beta(g.r_i, beta_i);
        // per output Q ∈ {mismatch, V}: ∇_ζ Q, ∂Q/∂P̃, explicit ∂Q/∂(h, b, σ)
        let (s, mismatch, v): (f64, f64, f64);
        let beta_j: Option<f64>;
        let dq: [[f64; 4]; 2];
        let (dq_pos, dq_u): ([f64; 2], [[f64; 3]; 2]);
        let cap_i_b = -cap_volume_beta_derivative(g.r_i, beta_i) * sc.b;
        match (event, g.partner) {
            (Event::Sphere { theta_j, .. }, Partner::Sphere { radius: r_j }) => {
                let bj = FRAC_PI_2 - theta_j - psi;
                s = x - cap_height(r_j, bj) - h_i;
                mismatch = (s - s_target) / sc.s;
                v = w - cap_i - cap_volume_beta(r_j, bj);
                beta_j = Some(bj);
                dq = [
                    [l / sc.s, 0.0, r_j * (theta_j + psi).cos() / sc.s, 0.0],
                    [0.0, 0.0, cap_volume_beta_derivative(r_j, bj), sc.vol],
                ];
                dq_pos = [0.0; 2];
                dq_u = [
                    [0.0, -g.r_i * beta_i.sin() * sc.b / sc.s, -1.0],
                    [0.0, cap_i_b, 0.0],
                ];
            }
            (Event::WallTangent { .. }, _) => {
                s = x - h_i;
                mismatch = (s - s_target) / sc.s;
                v = w - cap_i;
                beta_j = None;
                dq = [[l / sc.s, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, sc.vol]];
                dq_pos = [0.0; 2];
                dq_u = [
                    [0.0, -g.r_i * beta_i.sin() * sc.b / sc.s, -1.0],
                    [0.0, cap_i_b, 0.0],
                ];
            }
            (Event::Distance { p, rho }, Partner::Sphere { radius: r_j }) => {
                let (xx, yy) = (rho - (z[0] - p), z[1]);
                let rho2 = xx * xx + yy * yy;
                let bj = yy.atan2(xx);
                s = s_target;
                mismatch = psi + bj + g.theta_j - FRAC_PI_2;
                let cj = cap_volume_beta_derivative(r_j, bj);
                v = w - cap_i - cap_volume_beta(r_j, bj);
                beta_j = Some(bj);
                dq = [
                    [yy / rho2, xx / rho2, 1.0, 0.0],
                    [-cj * yy / rho2, -cj * xx / rho2, 0.0, sc.vol],
                ];
                // ∂/∂p: X = ρ − x̃ + p, so ∂X/∂p = 1 (as ∂X/∂c̃)
                dq_pos = [-yy / rho2, cj * yy / rho2];
                dq_u = [[0.0; 3], [0.0, cap_i_b, 0.0]];
            }
            (Event::Plane { .. }, _) => {
                s = s_target;
                mismatch = psi - (FRAC_PI_2 - g.theta_j);
                v = w - cap_i;
                beta_j = None;
                dq = [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, sc.vol]];
                dq_pos = [0.0; 2];
                dq_u = [[0.0; 3], [0.0, cap_i_b, 0.0]];
            }
            _ => unreachable!("end events match the partner by construction"),
        }
        let mut f = Z::zeros();
        self.rhs(h_star, None).eval(z, &mut f);
        let gr = event.grad(z);
        let g_pos = event.d_position(z);
        let gf: f64 = (0..4).map(|k| gr[k] * f[k]).sum();
        let mut jac = [[0.0; 3]; 2];
        for p in 0..3 {
            // sensitivities of the state (σ does not enter the ODE) and of the position P̃
            let zp: [f64; 4] = if p < 2 {
                std::array::from_fn(|k| z[4 + 4 * p + k])
            } else {
                [0.0; 4]
            };
            let pos_p = if p == 0 { 0.0 } else { dpos[p - 1] };
            let dsdp = -((0..4).map(|k| gr[k] * zp[k]).sum::<f64>() + g_pos * pos_p) / gf;
            for q in 0..2 {
                jac[q][p] = (0..4)
                    .map(|k| dq[q][k] * (zp[k] + f[k] * dsdp))
                    .sum::<f64>()
                    + dq_pos[q] * pos_p
                    + dq_u[q][p];
            }
        }
        Shot {
            h_star,
            beta_i,
            s,
            mismatch,
            v,
            beta_j,
            end: (x, y, psi),
            arc_length: s_end * l,
            jac,
            neck: None,
        }
    }

    /// The deepest interior minimum of y, or the thinner contact line if there is none.
    /// `y0`, `y_end` are the scaled contact-line radii.
    fn neck(
        &self,
        h_star: f64,
        brackets: &[Bracket],
        y0: f64,
        y_end: f64,
    ) -> Result<Neck, SolveError> {
        let l = self.scales.len;
        let mut best: Option<(f64, f64, f64)> = None;
        for b in brackets {
            let (_, z) = self.refine(h_star, Event::Neck, *b)?;
            let y = z[1] * l;
            if best.is_none_or(|(_, yb, _)| y < yb) {
                best = Some((z[0] * l, y, z[3] * self.scales.vol));
            }
        }
        Ok(match best {
            Some((x, y, w)) if y <= y0.min(y_end) * l => Neck::Interior { x, y, w },
            // equal contact-line radii (to 1e-9): a symmetric bridge, split at its middle
            _ if (y0 - y_end).abs() <= 1e-9 * y0.max(y_end) => Neck::Symmetric,
            _ if y0 < y_end => Neck::ContactLineI,
            _ => Neck::ContactLineJ,
        })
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
