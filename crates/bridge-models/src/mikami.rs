//! Mikami, Kamiya & Horio (1998), Chem. Eng. Sci. 53(10), 1927–1940: regressions of
//! Young–Laplace solutions for equal spheres and a sphere on a wall (radius R, the length
//! unit; F scaled by πγR):
//!
//! ```text
//!   F/(πγR) = exp(A·S_R + B) + C,        S_R = s/R,  V_R = v/R³,  θ in rad
//!   sphere–sphere: A = −1.1 V_R^−0.53
//!                  B = (−0.34 lg V_R − 0.96) θ² − 0.019 lg V_R + 0.48
//!                  C = 0.0042 lg V_R + 0.078
//!                  S_B,R = (0.62 θ + 0.99) V_R^0.34
//!   sphere–wall:   A = −1.9 V_R^−0.51
//!                  B = (−0.016 lg V_R − 0.76) θ² − 0.012 lg V_R + 1.2
//!                  C = 0.013 lg V_R + 0.18
//!                  S_B,R = (0.22 θ + 0.95) V_R^0.32
//! ```
//!
//! Two transcription doubts, each resolved (tests in `tests/transcriptions.rs`):
//! * **lg = log₁₀.** Soulié et al. (2006) print the sphere–sphere B and C with ln and
//!   coefficients −0.148, −0.0082, 0.0018: Mikami's −0.34, −0.019, 0.0042 divided by
//!   ln 10 = 2.303 — the same function, so Mikami's are log₁₀ ones. The Young–Laplace solver
//!   agrees: over θ = 0, 20°, V = 1e-4..1e-2 and S ≤ 0.3 S_B the log₁₀ reading is within a
//!   few per cent RMS, the ln one overshoots by 20–40 % at θ = 20°.
//! * **Sphere–wall −0.012, not −0.12.** With −0.12 the force at contact for V_R = 1e-3 is
//!   4.9 πγR, above the ceiling 4πγR cos θ of a sphere on a plane; −0.012 gives 3.6 πγR.
//!
//! In r_ij units: spheres have R = r_ij (equal radii); a sphere on a wall has R = r_ij/2, so
//! V_R = 8V, S_R = 2S and F* = F/(γ r_ij) = (π/2)(exp(A S_R + B) + C).
//!
//! **Validity.** The range is stated in V_R = v/R³ (10⁻⁵ to 0.1, θ ≤ 40°) and is checked in
//! that scale ([`VolumeScale::Sphere`]): at a wall V_R = 8V, so the range ends at V = 0.0125
//! in r_ij units.

use crate::contact::Contact;
use crate::model::{BridgeModel, PreparedForce, Reference, Validity, VolumeScale};

/// Mikami et al. (1998), sphere–sphere (equal radii) or sphere–wall, chosen by the contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Mikami;

struct Coefficients {
    a: [f64; 2],
    b: [f64; 4],
    c: [f64; 2],
    s_b: [f64; 3],
}

const SPHERE: Coefficients = Coefficients {
    a: [-1.1, -0.53],
    b: [-0.34, -0.96, -0.019, 0.48],
    c: [0.0042, 0.078],
    s_b: [0.62, 0.99, 0.34],
};

const WALL: Coefficients = Coefficients {
    a: [-1.9, -0.51],
    b: [-0.016, -0.76, -0.012, 1.2],
    c: [0.013, 0.18],
    s_b: [0.22, 0.95, 0.32],
};

impl Mikami {
    /// (coefficients, R/r_ij) for the contact.
    fn setup(c: &Contact) -> (&'static Coefficients, f64) {
        match c.r_j {
            Some(_) => (&SPHERE, 1.0),
            None => (&WALL, 0.5),
        }
    }

    /// F/(πγR) in Mikami's units, with `log` the logarithm used for lg V_R (log₁₀; the
    /// tests compare ln).
    pub fn reduced_force(c: &Contact, log: fn(f64) -> f64, wall_b2: Option<f64>) -> f64 {
        let ([a, b, cc], r) = Self::terms(c, log, wall_b2);
        (a * (c.s / r) + b).exp() + cc
    }

    /// The terms (A, B, C) of F/(πγR) = exp(A s + B) + C at the contact's volume and angle
    /// (s = S/R in Mikami's units), with R (in r_ij) and the logarithm as for
    /// [`Mikami::reduced_force`].
    fn terms(c: &Contact, log: fn(f64) -> f64, wall_b2: Option<f64>) -> ([f64; 3], f64) {
        let (k, r) = Self::setup(c);
        let v = c.v / r.powi(3);
        let t = c.theta();
        let lg = log(v);
        let b2 = wall_b2.filter(|_| c.r_j.is_none()).unwrap_or(k.b[2]);
        let a = k.a[0] * v.powf(k.a[1]);
        let b = (k.b[0] * lg + k.b[1]) * t * t + b2 * lg + k.b[3];
        ([a, b, k.c[0] * lg + k.c[1]], r)
    }
}

impl BridgeModel for Mikami {
    fn name(&self) -> &str {
        "mikami"
    }

    fn reference(&self) -> Reference {
        Reference::new(
            "Mikami, Kamiya, Horio (1998)",
            "Chem. Eng. Sci. 53(10), 1927-1940",
            "F and S_B regressions for sphere-sphere and sphere-wall (their Eqs. for F*, S_c); \
             lg = log10 (Soulie's ln coefficients are these / ln 10), wall B coefficient \
             -0.012 (-0.12 exceeds the 4 pi gamma R ceiling)",
        )
    }

    fn validity(&self) -> Validity {
        Validity {
            volume: (1e-5, 0.1),
            volume_scale: VolumeScale::Sphere,
            theta_i_deg: (0.0, 40.0),
            theta_j_deg: (0.0, 40.0),
            size_ratio: (1.0, 1.0),
            spheres: true,
            wall: true,
            equal_angles: true,
            source: "equal spheres or sphere-wall, one angle; V_R = v/R^3 and theta ranges \
                     of the regression as commonly quoted (V_R 1e-5..0.1 with R the sphere's \
                     radius, theta <= 40 deg)"
                .into(),
        }
    }

    fn force(&self, c: &Contact) -> Option<f64> {
        let (_, r) = Self::setup(c);
        Some(std::f64::consts::PI * r * Self::reduced_force(c, f64::log10, None))
    }

    /// π r (exp(a S/r + b) + c) = π r c + exp(ln(π r) + b + (a/r) S).
    fn prepare_force(&self, c: &Contact) -> Option<PreparedForce> {
        let ([a, b, cc], r) = Self::terms(c, f64::log10, None);
        let pr = std::f64::consts::PI * r;
        PreparedForce::new(pr * cc, 1.0, 0.0, &[pr.ln() + b, a / r])
    }

    fn rupture(&self, c: &Contact) -> Option<f64> {
        let (k, r) = Self::setup(c);
        let v = c.v / r.powi(3);
        Some(r * (k.s_b[0] * c.theta() + k.s_b[1]) * v.powf(k.s_b[2]))
    }

    fn transfer(&self, c: &Contact) -> Option<f64> {
        // equal spheres split evenly (the paper's Table 2: 50/50 %); no figure for a wall
        c.r_j.map(|_| 0.5)
    }
}
