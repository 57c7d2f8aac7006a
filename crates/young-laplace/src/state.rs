//! One bridge state at given (S, V): the shooting residual, its start-up at S = 0, and the
//! reported quantities (force Eq. 14a/b, curvature, filling angles, neck).

use crate::error::SolveError;
use crate::geometry::Geometry;
use crate::newton::{Newton, Residual};
use crate::shooting::{Neck, ShootingProblem, Shot};
use serde::Serialize;
use std::f64::consts::PI;

/// Integrator and corrector tolerances.
///
/// The default, [`Tolerances::for_accuracy`]`(1e-8)`, gave F* and H* within 5e-10, S_B
/// within 5e-11 (relative) and TF_i within 1e-10 (absolute) against a run at 1e-13, over
/// 1,000 random cases (Ψ 1–10 and walls, θ 0–75°, V 1e-5–0.3; `examples/sweep.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerances {
    /// DOP853 relative tolerance (also the absolute one, on scaled variables).
    pub rtol: f64,
    /// Newton tolerance on the scaled residuals ((S − S_t)/V^⅓, (V − V_t)/V).
    pub newton: f64,
    /// Longest continuation step along the family, in the scaled unknowns (see
    /// [`crate::shooting::Scales`]); shorter steps cost more and resolve sharper turns.
    pub max_step: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self::for_accuracy(1e-8)
    }
}

impl Tolerances {
    /// Tolerances from one tolerance parameter `eps`: rtol = eps/1000, Newton tol = eps/100
    /// (clamped to 1e-14 and 1e-13, near round-off). DOP853 is of order 8 and Newton converges
    /// quadratically, so the errors come out far below eps (see the type's docs).
    pub fn for_accuracy(eps: f64) -> Self {
        Self {
            rtol: (eps * 1e-3).max(1e-14),
            newton: (eps * 1e-2).max(1e-13),
            max_step: 0.4,
        }
    }

    /// The same tolerances with the continuation's longest step set to `max_step` (a trace
    /// at a much shorter step is the reference the tests compare the default with).
    pub fn with_max_step(self, max_step: f64) -> Self {
        Self { max_step, ..self }
    }

    pub(crate) fn newton(&self) -> Newton {
        Newton {
            tol: self.newton,
            ..Newton::default()
        }
    }
}

/// Which solution of the constant-volume family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Branch {
    /// Connected to S = 0, the larger neck: the physical bridge.
    Stable,
    /// Beyond the fold: the thinner, unstable solution.
    Unstable,
}

/// Where the neck of a state lies (see [`Neck`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NeckAt {
    /// An interior minimum of the profile (ψ = 0).
    Interior,
    /// The profile is thinnest at its contact line on i.
    ContactLineI,
    /// The profile is thinnest at its contact line on j.
    ContactLineJ,
    /// Both contact lines are equally thin (symmetric bridge without an interior neck).
    Symmetric,
}

/// A solved bridge. Lengths dimensionless by r_ij, volume by r_ij³, force F* = F/(γ r_ij),
/// angles in radians.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BridgeState {
    /// Separation S.
    pub s: f64,
    /// Liquid volume V.
    pub v: f64,
    /// Mean curvature H* (Eq. 6; positive when the liquid is below ambient pressure).
    pub h_star: f64,
    /// Half filling angle on i [rad].
    pub beta_i: f64,
    /// Half filling angle on j [rad]; `None` for a wall.
    pub beta_j: Option<f64>,
    /// Contact-line radius on i, Y(0) = R_i sin β_i (Eq. 10).
    pub y_i: f64,
    /// Axial position D of the contact line on j.
    pub x_j: f64,
    /// Contact-line radius on j, Y(D) (Eq. 11; the wetted radius for a wall).
    pub y_j: f64,
    /// Neck position X and radius Y_min.
    pub x_neck: f64,
    /// Neck radius Y_min.
    pub y_neck: f64,
    /// Where the neck lies.
    pub neck_at: NeckAt,
    /// F* from the contact line on i, Eq. (14b) at X = 0 (exact in the unknowns).
    pub f_star: f64,
    /// F* at the neck, Eq. (14a) (the first integral there when the neck is a contact line).
    pub f_star_neck: f64,
    /// F* from the contact line on j, Eq. (14b) at X = D.
    pub f_star_j: f64,
    /// Arc length of the profile.
    pub arc_length: f64,
    /// Which branch of the family.
    pub branch: Branch,
}

/// The first integral, Eq. (9)/(14b): F* = 2π (y cos ψ + H* y²), valid at every profile point.
pub fn force_from_first_integral(y: f64, psi: f64, h_star: f64) -> f64 {
    2.0 * PI * (y * psi.cos() + h_star * y * y)
}

impl BridgeState {
    /// The state reported for a converged shot (which must carry its neck).
    pub(crate) fn from_shot(g: &Geometry, shot: &Shot, branch: Branch) -> Self {
        let (h, b) = (shot.h_star, shot.beta_i);
        let y_i = g.r_i * b.sin();
        let psi_i = b + g.theta_i - std::f64::consts::FRAC_PI_2;
        let (x_j, y_j, psi_j) = shot.end;
        let f_star = force_from_first_integral(y_i, psi_i, h);
        let f_star_j = force_from_first_integral(y_j, psi_j, h);
        let (x_neck, y_neck, neck_at, f_star_neck) = match shot.neck.expect("neck requested") {
            Neck::Interior { x, y, .. } => (x, y, NeckAt::Interior, 2.0 * PI * y * (1.0 + h * y)),
            Neck::ContactLineI => (0.0, y_i, NeckAt::ContactLineI, f_star),
            Neck::ContactLineJ => (x_j, y_j, NeckAt::ContactLineJ, f_star_j),
            Neck::Symmetric => (0.0, y_i, NeckAt::Symmetric, f_star),
        };
        Self {
            s: shot.s,
            v: shot.v,
            h_star: h,
            beta_i: b,
            beta_j: shot.beta_j,
            y_i,
            x_j,
            y_j,
            x_neck,
            y_neck,
            neck_at,
            f_star,
            f_star_neck,
            f_star_j,
            arc_length: shot.arc_length,
            branch,
        }
    }
}

/// The state residual at fixed S: (mismatch, (V(u) − V_t)/V) in the unknowns (h, b).
pub(crate) struct StateResidual<'a> {
    pub problem: &'a ShootingProblem,
    /// Scaled separation σ = S/V^⅓.
    pub sigma: f64,
    pub v: f64,
    /// Whether each shot locates its neck (so that the converged shot is the state's).
    pub with_neck: bool,
}

impl Residual<2> for StateResidual<'_> {
    type Data = Shot;
    fn eval(&self, u: [f64; 2]) -> Result<([f64; 2], [[f64; 2]; 2], Shot), SolveError> {
        let shot = self
            .problem
            .shoot([u[0], u[1], self.sigma], self.with_neck)?;
        let vs = self.problem.scales.vol;
        let r = [shot.mismatch, (shot.v - self.v) / vs];
        let j = [
            [shot.jac[0][0], shot.jac[0][1]],
            [shot.jac[1][0] / vs, shot.jac[1][1] / vs],
        ];
        Ok((r, j, shot))
    }
}

/// Small-volume guess for (h, b) at S = 0: contact radius a = (2V/π)^¼ (the gap between the
/// surfaces is ρ² in r_ij units), meridian radius a²/(cos θ_i + cos θ_j).
fn small_volume_guess(problem: &ShootingProblem, v: f64) -> [f64; 2] {
    let g = &problem.geom;
    let a = (2.0 * v / PI).powf(0.25);
    let beta = (a / g.r_i).min(1.2);
    let h = ((g.theta_i.cos() + g.theta_j.cos()) / (a * a) - 1.0 / a) / 2.0;
    let u = problem.scales.scale(h, beta, 0.0);
    [u[0], u[1]]
}

fn solve_at_zero(
    problem: &ShootingProblem,
    v: f64,
    guess: [f64; 2],
    newton: &Newton,
    what: &'static str,
) -> Result<[f64; 2], SolveError> {
    let res = StateResidual {
        problem,
        sigma: 0.0,
        v,
        with_neck: false,
    };
    Ok(newton.solve(&res, guess, what)?.0)
}

/// Solves the state at S = 0 for volume `v`, returning the scaled unknowns (h, b, 0): Newton
/// from the small-volume guess, and on failure a homotopy in V from a volume small enough for
/// the guess to be good.
///
/// # Errors
/// The last corrector error when the homotopy also fails.
pub(crate) fn solve_touching(
    problem: &ShootingProblem,
    v: f64,
    newton: &Newton,
) -> Result<[f64; 3], SolveError> {
    let to3 = |u: [f64; 2]| [u[0], u[1], 0.0];
    if let Ok(u) = solve_at_zero(
        problem,
        v,
        small_volume_guess(problem, v),
        newton,
        "bridge at S = 0",
    ) {
        return Ok(to3(u));
    }
    // Homotopy: start at a volume 1e3 times smaller (at most 1e-6), multiply V by ≤ 8 per
    // stage. Unknowns scaled by each stage's scales vary slowly with V, so the previous
    // solution is the guess.
    let mut vk = (v * 1e-3).clamp(1e-9, 1e-6);
    let mut pk = ShootingProblem::new(problem.geom, vk, problem.rtol, problem.end);
    let mut u = solve_at_zero(
        &pk,
        vk,
        small_volume_guess(&pk, vk),
        newton,
        "bridge at S = 0 (homotopy start)",
    )?;
    let mut factor = 4.0;
    while vk < v {
        let vn = (vk * factor).min(v);
        let pn = ShootingProblem::new(problem.geom, vn, problem.rtol, problem.end);
        let (h, b, _) = pk.scales.unscale(to3(u));
        let g = pn.scales.scale(h, b, 0.0);
        match solve_at_zero(&pn, vn, [g[0], g[1]], newton, "bridge at S = 0 (homotopy)") {
            Ok(un) => {
                (u, vk, pk) = (un, vn, pn);
                factor = (factor * 1.5).min(8.0);
            }
            Err(e) if factor < 1.01 => return Err(e),
            Err(_) => factor = factor.sqrt(),
        }
    }
    let (h, b, _) = pk.scales.unscale(to3(u));
    let g = problem.scales.scale(h, b, 0.0);
    Ok(to3(solve_at_zero(
        problem,
        v,
        [g[0], g[1]],
        newton,
        "bridge at S = 0",
    )?))
}
