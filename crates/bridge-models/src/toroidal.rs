//! The toroidal (circle) approximation (Fisher 1926; for unequal spheres with θ_i ≠ θ_j as in
//! Lian et al. 1993, Appendix): the meridian is a circle of radius ρ that meets sphere i at
//! filling angle β_i and contact angle θ_i and sphere j (or the wall) at θ_j; β_i solves
//! V(β_i) = V. Lengths by r_ij; sphere i is centred at x = −R_i, sphere j at x = S + R_j.
//!
//! ```text
//!   ρ   = (S + R_i(1 − cos β_i) + R_j(1 − cos β_j)) / (cos(β_i + θ_i) + cos(β_j + θ_j))
//!   β_j : R_i sin β_i + ρ (sin(β_i + θ_i) − sin(β_j + θ_j)) = R_j sin β_j
//!         (closed form: β_j = 2 atan2(B_y, B_x) with A = tan(β_i/2), C = tan((θ_i − θ_j)/2),
//!          B_y = A(R_i + S/2) + C S/2, B_x = R_j + S/2 − A C (R_i + R_j + S/2))
//!   wall: β_j = 0, R_j(1 − cos β_j) → 0
//!   meridian: x = x_c + ρ sin ψ, y = y_c − ρ cos ψ for ψ from ψ_i = β_i + θ_i − π/2
//!             to ψ_j = π/2 − β_j − θ_j;  V = π∫y² dx − cap_i − cap_j in closed form
//!   2H = 1/ρ − 1/y_n (y_n = y_c − ρ, the circle's lowest point);
//!   F* = 2π (y cos ψ + H y²) at the neck (ψ = 0, the gorge method) when it lies on the arc,
//!        else at the thinner contact line.
//! ```
//!
//! Accurate for small volumes only (the meridian of a real bridge is not a circle; the error
//! grows with the contact radius, ~V^¼). Its range is stated in this module's own scale,
//! V = v/r_ij³.

use crate::contact::Contact;
use crate::model::{BridgeModel, Reference, Validity, VolumeScale};
use std::f64::consts::{FRAC_PI_2, PI};

/// The toroidal approximation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Toroidal;

/// The circle bridge for one β_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torus {
    /// Filling angle on i [rad].
    pub beta_i: f64,
    /// Filling angle on j [rad] (0 for a wall).
    pub beta_j: f64,
    /// Meridian radius ρ (negative: convex).
    pub rho: f64,
    /// Volume V.
    pub v: f64,
    /// F*.
    pub f_star: f64,
}

fn cap(r: f64, beta: f64) -> f64 {
    let h = 2.0 * r * (0.5 * beta).sin().powi(2);
    PI * h * h * (3.0 * r - h) / 3.0
}

/// The torus bridge at filling angle `beta_i`; `None` where the construction fails (no
/// circle, or a meridian that turns back in x).
pub fn torus(c: &Contact, beta_i: f64) -> Option<Torus> {
    let (ti, tj, s, r_i) = (c.theta_i, c.theta_j, c.s, c.r_i);
    let beta_j = match c.r_j {
        Some(r_j) => {
            let a = (0.5 * beta_i).tan();
            let cc = (0.5 * (ti - tj)).tan();
            let by = a * (r_i + 0.5 * s) + cc * 0.5 * s;
            let bx = r_j + 0.5 * s - a * cc * (r_i + r_j + 0.5 * s);
            2.0 * by.atan2(bx)
        }
        None => 0.0,
    };
    let h_j = c
        .r_j
        .map_or(0.0, |r_j| 2.0 * r_j * (0.5 * beta_j).sin().powi(2));
    let h_i = 2.0 * r_i * (0.5 * beta_i).sin().powi(2);
    let denom = (beta_i + ti).cos() + (beta_j + tj).cos();
    let rho = (s + h_i + h_j) / denom;
    let (psi_i, psi_j) = (beta_i + ti - FRAC_PI_2, FRAC_PI_2 - beta_j - tj);
    let sphere_ok = c.r_j.is_none() || beta_j > 0.0;
    // |ψ| = π/2 (θ = 0 on a wall: the meridian meets it at a right angle) is a valid end
    if !(rho.is_finite() && sphere_ok && psi_i.abs() < FRAC_PI_2 && psi_j.abs() <= FRAC_PI_2) {
        return None;
    }
    // the centre is at P_i + ρ(−sin ψ_i, cos ψ_i); only its height enters below
    let y_i = r_i * beta_i.sin();
    let y_c = y_i + rho * psi_i.cos();
    // ∫ y² dx over ψ (dx = ρ cos ψ dψ)
    let prim = |p: f64| {
        rho * (y_c * y_c * p.sin() - 2.0 * y_c * rho * (0.5 * p + 0.25 * (2.0 * p).sin())
            + rho * rho * (p.sin() - p.sin().powi(3) / 3.0))
    };
    let caps = cap(r_i, beta_i) + c.r_j.map_or(0.0, |r_j| cap(r_j, beta_j));
    let v = PI * (prim(psi_j) - prim(psi_i)) - caps;
    let y_n = y_c - rho;
    if y_n.is_nan() || y_n <= 0.0 {
        return None;
    }
    let h2 = 1.0 / rho - 1.0 / y_n;
    let (lo, hi) = (psi_i.min(psi_j), psi_i.max(psi_j));
    let (y, psi) = if lo <= 0.0 && 0.0 <= hi {
        (y_n, 0.0)
    } else {
        let y_j = y_c - rho * psi_j.cos();
        if y_i <= y_j {
            (y_i, psi_i)
        } else {
            (y_j, psi_j)
        }
    };
    Some(Torus {
        beta_i,
        beta_j,
        rho,
        v,
        f_star: 2.0 * PI * (y * psi.cos() + 0.5 * h2 * y * y),
    })
}

/// The torus of volume `c.v`: the first sign change of V(β_i) − V on a 64-point logarithmic
/// scan of β_i ∈ [1e-4, 1.5], refined by bisection to 1e-13 in β_i.
pub fn solve(c: &Contact) -> Option<Torus> {
    let f = |b: f64| torus(c, b).map(|t| t.v - c.v);
    let n = 64;
    let mut prev: Option<(f64, f64)> = None;
    for k in 0..=n {
        let b = 1e-4 * 15000f64.powf(k as f64 / n as f64);
        let Some(fb) = f(b) else {
            prev = None;
            continue;
        };
        if let Some((a, fa)) = prev {
            if fa.signum() != fb.signum() {
                let (mut lo, mut hi, mut flo) = (a, b, fa);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    let fm = f(mid)?;
                    if fm.signum() == flo.signum() {
                        (lo, flo) = (mid, fm);
                    } else {
                        hi = mid;
                    }
                    if hi - lo < 1e-13 {
                        break;
                    }
                }
                return torus(c, 0.5 * (lo + hi));
            }
        }
        prev = Some((b, fb));
    }
    None
}

impl BridgeModel for Toroidal {
    fn name(&self) -> &str {
        "toroidal"
    }
    fn reference(&self) -> Reference {
        Reference::new(
            "Fisher (1926); Lian, Thornton, Adams (1993) for unequal spheres and angles",
            "J. Agric. Sci. 16, 492-505; J. Colloid Interface Sci. 161, 138-147",
            "circular meridian meeting both particles at their contact angles, beta_i from \
             V(beta_i) = V; force by the gorge method",
        )
    }
    fn validity(&self) -> Validity {
        Validity {
            volume: (1e-7, 0.01),
            volume_scale: VolumeScale::Harmonic,
            theta_i_deg: (0.0, 80.0),
            theta_j_deg: (0.0, 80.0),
            size_ratio: (1.0, 1000.0),
            spheres: true,
            wall: true,
            equal_angles: false,
            source: "small volumes: the meridian is not a circle (error ~V^(1/4))".into(),
        }
    }
    fn force(&self, c: &Contact) -> Option<f64> {
        solve(c).map(|t| t.f_star)
    }
}
