//! The ODE of the profile in arc length (Eq. 6 with the volume integral and the variational
//! equations of the unknowns), its initial state on sphere i (Eq. 10), and its integration
//! with `ode_solvers`' DOP853, tracking the end event and the necks.

use super::events::{implied_gap, Tracker};
use super::{ShootingProblem, Z};
use crate::error::SolveError;
use ode_solvers::{Dop853, OutputType, System};
use std::f64::consts::{FRAC_PI_2, PI};

/// Right-hand side in scaled variables; optionally watches steps through a [`Tracker`].
pub(super) struct Rhs<'a> {
    pub(super) two_hl: f64,
    pub(super) two_l_hscale: f64,
    pub(super) k: f64,
    pub(super) tracker: Option<&'a mut Tracker>,
}

impl Rhs<'_> {
    #[inline]
    pub(super) fn eval(&self, z: &Z, dz: &mut Z) {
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

impl ShootingProblem {
    pub(super) fn rhs<'a>(&self, h_star: f64, tracker: Option<&'a mut Tracker>) -> Rhs<'a> {
        let l = self.scales.len;
        Rhs {
            two_hl: 2.0 * h_star * l,
            two_l_hscale: 2.0 * l * self.scales.h,
            k: PI * l.powi(3) / self.scales.vol,
            tracker,
        }
    }

    pub(super) fn initial_state(&self, beta_i: f64) -> Z {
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

    /// Integrates from (s0, z0) to s1 with no event watching, trying a single step first
    /// (s1 − s0 is at most one accepted step of the integration being refined; DOP853's error
    /// control subdivides it if not).
    pub(super) fn advance(&self, h_star: f64, s0: f64, z0: Z, s1: f64) -> Result<Z, SolveError> {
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
}
