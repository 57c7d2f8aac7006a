//! The paper's own procedure (§3.1), implemented as described, as the benchmark baseline.
//!
//! * The profile Y(X) is marched from the contact line on i with the truncated Taylor series
//!   of Eq. (8) at a fixed step ΔX, Ẏ alongside by the same series truncated one order
//!   earlier (Ẏ_{k+1} = Ẏ_k + ΔX Ÿ_k: the paper gives no other, and it makes the march first
//!   order in ΔX overall), with Ÿ from Eq. (6)
//!   in Cartesian form, Ÿ = (1 + Ẏ²)/Y + 2H*(1 + Ẏ²)^{3/2}, from Eq. (10) at X = 0, until it
//!   enters particle j (the last step shortened to the crossing, found by linear
//!   interpolation of the distance). V by the trapezoidal rule of Eq. (13).
//! * H* by Newton iterations (forward-difference derivative) until the contact angle on j is
//!   met to 1e-6 rad (Eq. 11).
//! * Y(0) (that is β_i) by interval halving until V is met to 1e-6 (relative here: the paper
//!   does not say, and V spans 1e-7..1).
//! * S stepped up from 0; where no solution exists the step is halved, until it is below
//!   1e-6 of S: the last S with a solution is S_B.
//!
//! Being a Cartesian march, it cannot pass a vertical tangent (convex bridges, β + θ > 90°):
//! such shots fail and count as "no solution".
//!
//! A finding, not a bug of this transcription: the nesting (H* solved for each β_i, then β_i
//! for V) breaks where the constant-volume family crosses the fold of the angle condition in
//! H* at fixed β_i — below that β_i the Newton on H* has no root, above it two. In the paper's
//! case (r_i = 2 r_j, θ_j = 20°, V = 0.01) that happens at S = 0.907 S_B: the procedure as
//! described finds no solution beyond, for any ΔX, and reports S_B 9 % short. Continuing
//! would need the other root of the inner Newton, which the description does not provide
//! for; `meniscus bench solver` reports this error as measured.

use crate::error::SolveError;
use crate::geometry::{cap_height, cap_volume, Geometry, Partner};
use std::f64::consts::{FRAC_PI_2, PI};

/// Settings of the paper's procedure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperMethod {
    /// Fixed step ΔX of Eq. (8), dimensionless by r_ij.
    pub dx: f64,
    /// Tolerance on the contact angle on j [rad] (the paper: 1e-6).
    pub angle_tol: f64,
    /// Tolerance on the volume, relative (the paper: 1e-6).
    pub volume_tol: f64,
    /// Resolution of S_B, relative to S (the step halving stops below it).
    pub s_tol: f64,
}

impl PaperMethod {
    /// The paper's tolerances with step `dx`.
    pub fn new(dx: f64) -> Self {
        Self {
            dx,
            angle_tol: 1e-6,
            volume_tol: 1e-6,
            s_tol: 1e-6,
        }
    }
}

/// A solution of the paper's procedure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperState {
    /// Separation S.
    pub s: f64,
    /// Mean curvature H*.
    pub h_star: f64,
    /// Half filling angle on i [rad].
    pub beta_i: f64,
    /// F* at the contact line on i (Eq. 14b).
    pub f_star: f64,
    /// Neck radius (smallest Y of the march).
    pub y_neck: f64,
    /// TF_i: the share of V on the i side of the neck.
    pub transfer_ratio_i: f64,
}

/// One march of Eq. (8).
struct March {
    /// Contact-angle error on j [rad].
    mismatch: f64,
    v: f64,
    y_neck: f64,
    /// V of the part x ≤ x_neck.
    v_i: f64,
}

impl PaperMethod {
    fn march(&self, g: &Geometry, s: f64, h: f64, beta_i: f64) -> Option<March> {
        let h_i = cap_height(g.r_i, beta_i);
        let mut y = g.r_i * beta_i.sin();
        let mut yd = -1.0 / (beta_i + g.theta_i).tan();
        // distance to particle j (> 0 outside it) at (x, y)
        let outside = |x: f64, y: f64| match g.partner {
            Partner::Sphere { radius } => {
                let c = h_i + s + radius;
                ((c - x).powi(2) + y * y).sqrt() - radius
            }
            Partner::Wall => h_i + s - x,
        };
        let ydd = |y: f64, yd: f64| {
            let q = 1.0 + yd * yd;
            q / y + 2.0 * h * q * q.sqrt()
        };
        let (mut x, mut w) = (0.0, 0.0);
        let (mut y_neck, mut x_neck, mut w_neck) = (y, 0.0, 0.0);
        let x_max = h_i + s + g.r_j().map_or(0.0, |r| 2.0 * r) + 1.0;
        let mut d = outside(x, y);
        while x < x_max {
            let a = ydd(y, yd);
            let (y1, yd1) = (
                y + self.dx * yd + 0.5 * self.dx * self.dx * a,
                yd + self.dx * a,
            );
            if !(y1 > 0.0 && y1.is_finite() && yd1.is_finite()) {
                return None;
            }
            let d1 = outside(x + self.dx, y1);
            let step = if d1 <= 0.0 {
                self.dx * d / (d - d1)
            } else {
                self.dx
            };
            let (y1, yd1) = if d1 <= 0.0 {
                (y + step * yd + 0.5 * step * step * a, yd + step * a)
            } else {
                (y1, yd1)
            };
            w += 0.5 * PI * (y * y + y1 * y1) * step;
            x += step;
            (y, yd) = (y1, yd1);
            if y < y_neck {
                (y_neck, x_neck, w_neck) = (y, x, w);
            }
            if d1 <= 0.0 {
                let (beta_j, v_caps, slice_j) = match g.partner {
                    Partner::Sphere { radius } => {
                        let c = h_i + s + radius;
                        let beta_j = y.atan2(c - x);
                        let h_j = cap_height(radius, beta_j);
                        let slice = cap_volume(radius, (x_neck - h_i - s).clamp(0.0, h_j));
                        (beta_j, cap_volume(radius, h_j), slice)
                    }
                    Partner::Wall => (0.0, 0.0, 0.0),
                };
                let psi = yd.atan();
                let cap_i = cap_volume(g.r_i, h_i);
                let slice_i = cap_i - cap_volume(g.r_i, (h_i - x_neck).clamp(0.0, h_i));
                let v = w - cap_i - v_caps;
                return Some(March {
                    mismatch: psi + beta_j + g.theta_j - FRAC_PI_2,
                    v,
                    y_neck,
                    v_i: w_neck - slice_i - slice_j,
                });
            }
            d = d1;
        }
        None
    }

    /// Newton on H* (forward-difference derivative) for the contact angle on j at fixed β_i.
    /// A march that fails (the profile turns vertical before it meets j: H* too large) is
    /// retried halfway back to the last H* that marched, or at 0.7 H* from the start — the
    /// paper states no safeguard; this is the least that lets its Newton run.
    fn solve_h(&self, g: &Geometry, s: f64, beta_i: f64, h0: f64) -> Option<(f64, March)> {
        let mut h = h0;
        let mut good: Option<f64> = None;
        for _ in 0..60 {
            let Some(m) = self.march(g, s, h, beta_i) else {
                h = match good {
                    Some(hg) => 0.5 * (h + hg),
                    None => 0.7 * h,
                };
                continue;
            };
            good = Some(h);
            if m.mismatch.abs() <= self.angle_tol {
                return Some((h, m));
            }
            let dh = 1e-7 * h.abs().max(1.0);
            let m2 = self.march(g, s, h + dh, beta_i)?;
            let slope = (m2.mismatch - m.mismatch) / dh;
            if slope == 0.0 || !slope.is_finite() {
                return None;
            }
            h -= m.mismatch / slope;
        }
        None
    }

    /// The state at separation `s` from a guess (H*, β_i): interval halving on β_i, each β_i
    /// with its Newton-solved H*. The interval is the nearest sign change of V(β_i) − V
    /// around the guess (widening steps on both sides): V(β_i) at fixed S is not monotone
    /// (the stable and unstable solutions sit on either side of its extremum), and β_i not
    /// monotone along the family.
    fn solve_state(&self, g: &Geometry, v: f64, s: f64, guess: (f64, f64)) -> Option<PaperState> {
        let (h0, b0) = guess;
        let eval = |b: f64, h: f64| self.solve_h(g, s, b, h);
        let done = |b: f64, h: f64, m: &March| {
            let y0 = g.r_i * b.sin();
            PaperState {
                s,
                h_star: h,
                beta_i: b,
                f_star: 2.0 * PI * (y0 * (b + g.theta_i).sin() + h * y0 * y0),
                y_neck: m.y_neck,
                transfer_ratio_i: m.v_i / m.v,
            }
        };
        // β_i at distances 0, ±w, ±2w, ±4w, … from the guess: the first that marches is the
        // anchor, the first after it with V − V of the other sign closes the interval. Every
        // Newton on H* starts from the guess's H*: the angle condition has two roots in H*
        // near the fold, and the guess (the previous S) is nearest the one of its branch.
        let offsets = std::iter::once(0.0).chain((0..12).flat_map(|k| {
            let w = 0.005 * b0 * f64::from(1u32 << k);
            [-w, w]
        }));
        let mut anchor: Option<(f64, f64, f64)> = None;
        let mut other = None;
        for d in offsets {
            let b = b0 + d;
            if b <= 0.0 || b >= PI {
                continue;
            }
            let Some((h, m)) = eval(b, h0) else {
                continue;
            };
            let f = m.v - v;
            match anchor {
                None if f.abs() <= self.volume_tol * v => return Some(done(b, h, &m)),
                None => anchor = Some((b, h, f)),
                Some((_, _, fa)) if f.signum() != fa.signum() => {
                    other = Some((b, h));
                    break;
                }
                Some(_) => {}
            }
        }
        let (b0, _, f0) = anchor?;
        let (b1, _) = other?;
        let (mut a, mut fa, mut c) = (b0, f0, b1);
        for _ in 0..100 {
            let mid = 0.5 * (a + c);
            let (h, m) = eval(mid, h0)?;
            let f = m.v - v;
            if f.abs() <= self.volume_tol * v {
                return Some(done(mid, h, &m));
            }
            if f.signum() == fa.signum() {
                (a, fa) = (mid, f);
            } else {
                c = mid;
            }
        }
        None
    }

    /// The state at S = 0 for volume `v`, from the small-volume (toroidal) guess.
    ///
    /// # Errors
    /// [`SolveError::NotConverged`] when the procedure finds no solution.
    pub fn touching(&self, g: &Geometry, v: f64) -> Result<PaperState, SolveError> {
        let a = (2.0 * v / PI).powf(0.25);
        let guess = (
            ((g.theta_i.cos() + g.theta_j.cos()) / (a * a) - 1.0 / a) / 2.0,
            (a / g.r_i).min(1.2),
        );
        self.solve_state(g, v, 0.0, guess)
            .ok_or(SolveError::NoSolution(
                "the paper's procedure found no bridge at S = 0",
            ))
    }

    /// The state at separation `s` continuing from a solved state `from` (at a nearby S).
    pub fn state_from(
        &self,
        g: &Geometry,
        v: f64,
        s: f64,
        from: &PaperState,
    ) -> Option<PaperState> {
        self.solve_state(g, v, s, (from.h_star, from.beta_i))
    }

    /// S stepped up from 0 until no solution exists, the step halved there down to
    /// `s_tol`·S: returns the last state with a solution (at S_B) and the number of states
    /// solved on the way.
    ///
    /// # Errors
    /// As [`PaperMethod::touching`].
    pub fn rupture(&self, g: &Geometry, v: f64) -> Result<(PaperState, usize), SolveError> {
        let mut last = self.touching(g, v)?;
        let mut ds = 0.05 * (1.0 + 0.5 * g.theta_i.max(g.theta_j)) * v.cbrt();
        let mut n = 1;
        while ds > self.s_tol * last.s.max(ds) {
            match self.state_from(g, v, last.s + ds, &last) {
                Some(st) => {
                    last = st;
                    n += 1;
                }
                None => ds *= 0.5,
            }
        }
        Ok((last, n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's procedure converges, as ΔX → 0, to the solver's answer, at first order
    /// (the Ẏ update of the march): the error at ΔX/2 is about half the one at ΔX.
    #[test]
    fn converges_to_the_solver_at_first_order() {
        let g = Geometry::spheres(1.5, 0.75, 0.0, 20f64.to_radians()).unwrap();
        let v = 0.01;
        let exact = crate::Bridge::new(g, v, crate::Tolerances::default())
            .unwrap()
            .family()
            .unwrap()
            .state(0.0, crate::Branch::Stable)
            .unwrap();
        let err = |dx: f64| {
            let st = PaperMethod::new(dx).touching(&g, v).unwrap();
            (st.f_star - exact.f_star) / exact.f_star
        };
        let (e1, e2) = (err(5e-4), err(2.5e-4));
        let order = (e1 / e2).log2();
        assert!(
            (0.8..1.3).contains(&order),
            "errors {e1:e}, {e2:e}: order {order}"
        );
    }
}
