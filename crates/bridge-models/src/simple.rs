//! Closed forms with few terms: Lian et al. (1993) rupture distance; Rabinovich et al. (2005)
//! and Lambert et al. (2008) forces; Weigert & Ripperger (1999); Soulié et al. (2006).
//! Lengths by r_ij (R = 2 r_i r_j/(r_i + r_j) = r_ij where the authors use one radius).
//!
//! ```text
//!   Lian 1993:       S_B = (1 + θ/2) V^⅓                                  (equal spheres)
//!   Rabinovich 2005: d = (S/2)(√(1 + 2V/(π S²)) − 1),  α = √(2d)           (Eqs. 19, 20, A3)
//!                    F* = 2π [cos θ/(1 + S/(2d)) + sin α sin(θ + α)]
//!   Lambert 2008:    F* = 2π cos θ/(1 + S/(2d))                           (Eq. 65)
//!   Weigert 1999:    C_a = 1 + 3S, C_t = 1 + 1.1 sin θ, sin β = (V/(0.96 C_a C_t))^¼   (15–17)
//!                    r₁ = (2(1 − cos β) + S)/(2 cos(β + θ)),  r₂ = sin β + r₁(sin(β + θ) − 1)
//!                    F* = π sin²β (1/r₁ − 1/r₂) + 2π sin β sin(β + θ)      (21, 22)
//!   Soulié 2006:     V₂ = v/r₂³ (r₂ the larger radius), F* = π√(R₁R₂)(c + exp(a S/R₂ + b))
//!                    a = −1.1 V₂^−0.53, b = (−0.148 ln V₂ − 0.96)θ² − 0.0082 ln V₂ + 0.48,
//!                    c = 0.0018 ln V₂ + 0.078
//! ```
//!
//! Each model's volume range is stated in the scale its authors use: v/r_ij³ for Lian,
//! Rabinovich, Lambert and Weigert (one radius, or Rabinovich's harmonic R), v/R₂³ for Soulié
//! ([`VolumeScale::Larger`]).
//!
//! Rabinovich's α from his Eq. (A3), √((S/R)(√(1 + 2V/(πRS²)) − 1)), is √(2d) in these
//! units. At S → 0, d → √(V/2π) and S/(2d) → 0: Lambert gives 2π cos θ, Rabinovich adds
//! the meniscus term with α → (2V/π)^¼ (evaluated so at S = 0, for continuity).

use crate::contact::Contact;
use crate::model::{BridgeModel, Reference, Validity, VolumeScale};
use std::f64::consts::PI;

/// Lian, Thornton & Adams (1993): the rupture distance only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Lian;

impl BridgeModel for Lian {
    fn name(&self) -> &str {
        "lian"
    }
    fn reference(&self) -> Reference {
        Reference::new(
            "Lian, Thornton, Adams (1993)",
            "J. Colloid Interface Sci. 161, 138-147",
            "S_B = (1 + theta/2) V^(1/3), theta in rad (their Eq. 21)",
        )
    }
    fn validity(&self) -> Validity {
        Validity::one_angle_spheres(
            (1e-6, 0.1),
            40.0,
            (1.0, 1.0),
            "equal spheres, one angle, small volumes (within a few % for theta <= 40 deg)",
        )
    }
    fn force(&self, _c: &Contact) -> Option<f64> {
        None
    }
    fn rupture(&self, c: &Contact) -> Option<f64> {
        Some((1.0 + 0.5 * c.theta()) * c.v.cbrt())
    }
}

/// Rabinovich et al. (2005), with the meniscus term; `lambert = true` drops it (Lambert 2008).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rabinovich {
    /// Lambert et al. (2008)'s simplification.
    pub lambert: bool,
}

impl Rabinovich {
    /// (the gap term, α); at S = 0 their limits S → 0⁺ (1 and (2V/π)^¼), so that the force
    /// is continuous there (Yade sets α = 0 at contact, which makes it jump).
    fn terms(c: &Contact) -> (f64, f64) {
        if c.s <= 0.0 {
            return (1.0, (2.0 * c.v / PI).powf(0.25));
        }
        let d = 0.5 * c.s * ((1.0 + 2.0 * c.v / (PI * c.s * c.s)).sqrt() - 1.0);
        (1.0 / (1.0 + c.s / (2.0 * d)), (2.0 * d).sqrt())
    }
}

impl BridgeModel for Rabinovich {
    fn name(&self) -> &str {
        if self.lambert {
            "lambert"
        } else {
            "rabinovich"
        }
    }
    fn reference(&self) -> Reference {
        if self.lambert {
            Reference::new(
                "Lambert, Chau, Delchambre, Regnier (2008)",
                "Langmuir 24, 3157-3163",
                "Eq. 65 (Rabinovich's force without the meniscus term)",
            )
        } else {
            Reference::new(
                "Rabinovich, Esayanur, Moudgil (2005)",
                "Langmuir 21, 10992-10997",
                "Eqs. 19, 20, A3; R = 2 r_i r_j/(r_i + r_j)",
            )
        }
    }
    fn validity(&self) -> Validity {
        Validity::one_angle_spheres(
            (1e-6, 0.1),
            60.0,
            (1.0, 10.0),
            "toroidal small-volume derivation, one angle (range assumed)",
        )
    }
    fn force(&self, c: &Contact) -> Option<f64> {
        let t = c.theta();
        let (gap, alpha) = Self::terms(c);
        let meniscus = if self.lambert {
            0.0
        } else {
            alpha.sin() * (t + alpha).sin()
        };
        Some(2.0 * PI * (t.cos() * gap + meniscus))
    }
}

/// Weigert & Ripperger (1999).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Weigert;

impl BridgeModel for Weigert {
    fn name(&self) -> &str {
        "weigert"
    }
    fn reference(&self) -> Reference {
        Reference::new(
            "Weigert, Ripperger (1999)",
            "Part. Part. Syst. Charact. 16, 238-242",
            "Eqs. 5, 6, 15-17, 21, 22 (toroidal, beta from the volume fit)",
        )
    }
    fn validity(&self) -> Validity {
        Validity::one_angle_spheres(
            (1e-5, 0.1),
            40.0,
            (1.0, 1.0),
            "equal spheres, one angle (range assumed)",
        )
    }
    fn force(&self, c: &Contact) -> Option<f64> {
        let t = c.theta();
        let ca = 1.0 + 3.0 * c.s;
        let ct = 1.0 + 1.1 * t.sin();
        let beta = (c.v / (0.96 * ca * ct)).powf(0.25).min(1.0).asin();
        let r1 = (2.0 * (1.0 - beta.cos()) + c.s) / (2.0 * (beta + t).cos());
        let r2 = beta.sin() + r1 * ((beta + t).sin() - 1.0);
        Some(
            PI * beta.sin().powi(2) * (1.0 / r1 - 1.0 / r2)
                + 2.0 * PI * beta.sin() * (beta + t).sin(),
        )
    }
}

/// The terms of Soulié et al.'s F* = π√(r₁r₂)(c + exp(a S/r₂ + b)) at the contact's volume
/// and angle: ([π√(r₁r₂), a, b, c], r₂), r₂ the larger radius (in r_ij).
fn soulie_terms(c: &Contact) -> ([f64; 4], f64) {
    let (r2, r1) = c.radii_max_min();
    let t = c.theta();
    let l = (c.v / r2.powi(3)).ln();
    let a = -1.1 * (c.v / r2.powi(3)).powf(-0.53);
    let b = (-0.148 * l - 0.96) * t * t - 0.0082 * l + 0.48;
    let cc = 0.0018 * l + 0.078;
    ([PI * (r1 * r2).sqrt(), a, b, cc], r2)
}

/// Soulié, Cherblanc, El Youssoufi, Saix (2006).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Soulie;

impl BridgeModel for Soulie {
    fn name(&self) -> &str {
        "soulie"
    }
    fn reference(&self) -> Reference {
        Reference::new(
            "Soulie, Cherblanc, El Youssoufi, Saix (2006)",
            "Int. J. Numer. Anal. Meth. Geomech. 30, 213-228",
            "Eqs. 16-19; V and S scaled by the larger radius R2, ln",
        )
    }
    fn validity(&self) -> Validity {
        Validity {
            volume_scale: VolumeScale::Larger,
            ..Validity::one_angle_spheres(
                (1e-5, 0.1),
                50.0,
                (1.0, 4.0),
                "polydisperse, one angle; V_2 = v/R_2^3 (R_2 the larger radius) from 1e-5 \
                 to 0.1, the range of Mikami et al.'s fit that theirs rescales (assumed)",
            )
        }
    }
    fn force(&self, c: &Contact) -> Option<f64> {
        let ([pr, a, b, cc], r2) = soulie_terms(c);
        Some(pr * (cc + (a * c.s / r2 + b).exp()))
    }
    /// π√(r₁r₂)(c + exp(a S/r₂ + b)) = π√(r₁r₂)c + exp(ln(π√(r₁r₂)) + b + (a/r₂) S).
    fn prepare_force(&self, c: &Contact) -> Option<crate::PreparedForce> {
        let ([pr, a, b, cc], r2) = soulie_terms(c);
        crate::PreparedForce::new(pr * cc, 1.0, 0.0, &[pr.ln() + b, a / r2])
    }
}
