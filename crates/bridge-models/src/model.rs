//! The interface every bridge model implements: a contact in, F*, S_B and TF_i out, with the
//! model's reference and validity range.

use crate::contact::Contact;
use thiserror::Error;

/// Where a model comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reference {
    /// Authors and year, e.g. "Mikami, Kamiya, Horio (1998)".
    pub authors: String,
    /// Journal, volume, pages.
    pub journal: String,
    /// Equations implemented, and how transcription doubts were resolved.
    pub equations: String,
}

impl Reference {
    /// A reference from static texts.
    pub fn new(authors: &str, journal: &str, equations: &str) -> Self {
        Self {
            authors: authors.into(),
            journal: journal.into(),
            equations: equations.into(),
        }
    }
}

/// The length by which a model's source scales the liquid volume when it states its range:
/// the range is checked in that scale, not in r_ij³ (a sphere on a wall has r_ij = 2R, so a
/// range stated in v/R³ read as v/r_ij³ would admit volumes 8× too large).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VolumeScale {
    /// The harmonic radius r_ij = 2 r_i r_j/(r_i + r_j) (Eq. 7; 2 r_i at a wall): the
    /// contact's own V = v/r_ij³.
    Harmonic,
    /// Particle i's radius R = r_i: the one radius of two equal spheres (R = r_ij) or of a
    /// sphere on a wall (R = r_ij/2, so v/R³ = 8V).
    Sphere,
    /// The larger of the two radii (R = r_i at a wall).
    Larger,
}

impl VolumeScale {
    /// The scale's length in units of r_ij.
    pub fn length(self, c: &Contact) -> f64 {
        match self {
            Self::Harmonic => 1.0,
            Self::Sphere => c.r_i,
            Self::Larger => c.radii_max_min().0,
        }
    }

    /// The contact's volume in this scale, v/L³ = V/(L/r_ij)³.
    pub fn volume(self, c: &Contact) -> f64 {
        c.v / self.length(c).powi(3)
    }

    /// The volume's symbol and its length, in words.
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Harmonic => "V = v/r_ij^3",
            Self::Sphere => "v/R^3 (R the sphere's radius, r_ij/2 at a wall)",
            Self::Larger => "v/R^3 (R the larger radius)",
        }
    }
}

/// The domain a model was fitted or derived on: lengths by r_ij = 2 r_i r_j/(r_i + r_j)
/// (2 r_i for a wall), the volume in the scale its source states it in.
#[derive(Debug, Clone, PartialEq)]
pub struct Validity {
    /// The volume range in [`Validity::volume_scale`], inclusive.
    pub volume: (f64, f64),
    /// The length the source scales the volume by.
    pub volume_scale: VolumeScale,
    /// Contact angle on i [deg], inclusive.
    pub theta_i_deg: (f64, f64),
    /// Contact angle on j [deg], inclusive.
    pub theta_j_deg: (f64, f64),
    /// Size ratio max(r_i, r_j)/min(r_i, r_j), inclusive (ignored for a wall).
    pub size_ratio: (f64, f64),
    /// Sphere–sphere contacts are covered.
    pub spheres: bool,
    /// Sphere–wall contacts are covered.
    pub wall: bool,
    /// Only equal contact angles θ_i = θ_j are covered.
    pub equal_angles: bool,
    /// Where the range comes from.
    pub source: String,
}

/// A number for people: the fewest significant digits (up to 15) that read back within
/// 1e-13 relative, so that an angle converted to radians and back prints as 60, not
/// 59.99999999999999; positional between 1e-4 and 1e15, scientific outside.
pub fn readable(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let close = (1..=15)
        .map(|p| format!("{:.*e}", p - 1, v))
        .find_map(|t| {
            let back: f64 = t.parse().ok()?;
            ((back - v).abs() <= 1e-13 * v.abs()).then_some(back)
        })
        .unwrap_or(v);
    if (1e-4..1e15).contains(&close.abs()) {
        format!("{close}")
    } else {
        format!("{close:e}")
    }
}

/// A contact outside a model's validity range.
#[derive(Debug, Clone, PartialEq, Error)]
#[error(
    "model {model}: {quantity} = {} is outside its validity range {range} ({source_note})",
    readable(*.value)
)]
pub struct OutOfRange {
    /// The model.
    pub model: String,
    /// The quantity, as named in [`Validity`].
    pub quantity: &'static str,
    /// The value of the contact.
    pub value: f64,
    /// The range, in words.
    pub range: String,
    /// Where the range comes from.
    pub source_note: String,
}

impl Validity {
    /// Sphere–sphere models with one contact angle θ_i = θ_j ∈ [0, `theta_max_deg`], the
    /// volume range in V = v/r_ij³ (see [`Validity::volume_scale`] for another scale).
    pub fn one_angle_spheres(
        volume: (f64, f64),
        theta_max_deg: f64,
        size_ratio: (f64, f64),
        source: &str,
    ) -> Self {
        Self {
            volume,
            volume_scale: VolumeScale::Harmonic,
            theta_i_deg: (0.0, theta_max_deg),
            theta_j_deg: (0.0, theta_max_deg),
            size_ratio,
            spheres: true,
            wall: false,
            equal_angles: true,
            source: source.into(),
        }
    }

    /// Checks a contact against the range (the volume in the source's scale).
    ///
    /// # Errors
    /// The first quantity outside it.
    pub fn check(&self, model: &str, c: &Contact) -> Result<(), OutOfRange> {
        let out = |quantity, value, range: String| OutOfRange {
            model: model.into(),
            quantity,
            value,
            range,
            source_note: self.source.clone(),
        };
        match c.r_j {
            None if !self.wall => {
                return Err(out("wall contact", 1.0, "spheres only".into()));
            }
            Some(r_j) if !self.spheres => {
                return Err(out("sphere radius R_j", r_j, "walls only".into()));
            }
            Some(r_j) => {
                let ratio = c.r_i.max(r_j) / c.r_i.min(r_j);
                let (lo, hi) = self.size_ratio;
                if !(lo * (1.0 - 1e-12)..=hi * (1.0 + 1e-12)).contains(&ratio) {
                    return Err(out("size ratio", ratio, format!("[{lo}, {hi}]")));
                }
            }
            None => {}
        }
        let (lo, hi) = self.volume;
        let v = self.volume_scale.volume(c);
        if !(lo..=hi).contains(&v) {
            return Err(out(
                self.volume_scale.symbol(),
                v,
                format!("[{lo:e}, {hi:e}]"),
            ));
        }
        for (name, t, (lo, hi)) in [
            ("theta_i [deg]", c.theta_i, self.theta_i_deg),
            ("theta_j [deg]", c.theta_j, self.theta_j_deg),
        ] {
            let d = t.to_degrees();
            if !(lo - 1e-9..=hi + 1e-9).contains(&d) {
                return Err(out(name, d, format!("[{lo}, {hi}]")));
            }
        }
        if self.equal_angles && (c.theta_i - c.theta_j).abs() > 1e-12 {
            return Err(out(
                "theta_j - theta_i [deg]",
                (c.theta_j - c.theta_i).to_degrees(),
                "0 (equal contact angles only)".into(),
            ));
        }
        Ok(())
    }
}

/// Highest power of the polynomial of a [`PreparedForce`].
pub const PREPARED_DEGREE: usize = 5;

/// One bridge's force law, F*(S) = offset + exp(P(scale·S + shift)) with P a polynomial of
/// degree ≤ [`PREPARED_DEGREE`], at fixed radii, contact angles and volume: the shape of
/// Mikami et al.'s and Soulié et al.'s forces, of the paper's Eq. 15 and of the link-
/// polynomial fits. A DEM bridge keeps its volume and angles for its life, so it prepares
/// this once, at formation, and pays a Horner sum and one exp per step instead of the
/// model's powers and logarithms (equal to [`BridgeModel::force`] to rounding, ~1e-15
/// relative; the tests hold every preparing model to 1e-13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedForce {
    offset: f64,
    scale: f64,
    shift: f64,
    /// P's coefficients, constant term first (zero beyond its degree).
    c: [f64; PREPARED_DEGREE + 1],
    degree: u8,
}

impl PreparedForce {
    /// offset + exp(Σ_d c[d]·(scale·S + shift)^d); `None` if P's degree exceeds
    /// [`PREPARED_DEGREE`].
    pub fn new(offset: f64, scale: f64, shift: f64, c: &[f64]) -> Option<Self> {
        let degree = c.len().checked_sub(1)?;
        (degree <= PREPARED_DEGREE).then(|| {
            let mut k = [0.0; PREPARED_DEGREE + 1];
            k[..c.len()].copy_from_slice(c);
            Self {
                offset,
                scale,
                shift,
                c: k,
                degree: degree as u8,
            }
        })
    }

    /// The same law in physical units: F = `force`·F*(s/`length`) at the surface separation
    /// s, so that with `length` = r_ij [m] and `force` = γ·r_ij [N] (Eq. 7) it gives the force
    /// [N] at s [m]. The factor enters the exponent (c₀ + ln `force`) and the offset, the
    /// length the scale: still one Horner sum and one exp. `force` must be positive.
    pub fn in_units(&self, length: f64, force: f64) -> Self {
        let mut c = self.c;
        c[0] += force.ln();
        Self {
            offset: self.offset * force,
            scale: self.scale / length,
            c,
            ..*self
        }
    }

    /// The law's terms (offset, scale, shift, P's coefficients constant term first, zero
    /// beyond its degree): F* = offset + exp(Σ_d c[d]·(scale·S + shift)^d), for an
    /// evaluation of many laws at once (the DEM's, in SIMD lanes).
    pub fn terms(&self) -> (f64, f64, f64, [f64; PREPARED_DEGREE + 1]) {
        (self.offset, self.scale, self.shift, self.c)
    }

    /// P's degree: the coefficients of [`PreparedForce::terms`] beyond it are zero.
    pub fn degree(&self) -> usize {
        usize::from(self.degree)
    }

    /// F* at the separation S (dimensionless by r_ij).
    #[inline]
    pub fn eval(&self, s: f64) -> f64 {
        let x = self.scale * s + self.shift;
        let d = self.degree as usize;
        let mut acc = self.c[d];
        for k in (0..d).rev() {
            acc = acc * x + self.c[k];
        }
        self.offset + acc.exp()
    }
}

/// A closed-form liquid-bridge model. All methods are pure and allocation-free; inputs and
/// outputs are dimensionless by r_ij (F* = F/(γ r_ij)), angles in radians.
///
/// Outside [`BridgeModel::validity`] the methods still evaluate the formula (the caller
/// decides, with [`BridgeModel::check`], whether that is a warning or an error).
pub trait BridgeModel: Send + Sync {
    /// Short name, used on the command line.
    fn name(&self) -> &str;
    /// The publication.
    fn reference(&self) -> Reference;
    /// Where the model holds.
    fn validity(&self) -> Validity;
    /// F* = F/(γ r_ij) at the contact's separation; `None` if the model has no force.
    fn force(&self, c: &Contact) -> Option<f64>;
    /// Rupture distance S_B = s_B/r_ij; `None` if the model has none.
    fn rupture(&self, _c: &Contact) -> Option<f64> {
        None
    }
    /// Transfer ratio TF_i = V_i/V at rupture; `None` if the model has none.
    fn transfer(&self, _c: &Contact) -> Option<f64> {
        None
    }
    /// The force at this contact's radii, angles and volume as a function of S alone, where
    /// the model has the shape F* = offset + exp(P(S)) ([`PreparedForce`]); `None` otherwise
    /// (the caller evaluates [`BridgeModel::force`]).
    fn prepare_force(&self, _c: &Contact) -> Option<PreparedForce> {
        None
    }
    /// F* as a DEM sees it: 0 past the model's own rupture distance (there is no bridge
    /// there), the model's force before it; `None` where the model has no force.
    fn bridge_force(&self, c: &Contact) -> Option<f64> {
        match self.rupture(c) {
            Some(s_b) if c.s > s_b => Some(0.0),
            _ => self.force(c),
        }
    }
    /// Checks the contact against the validity range.
    ///
    /// # Errors
    /// [`OutOfRange`] naming the quantity and the range.
    fn check(&self, c: &Contact) -> Result<(), OutOfRange> {
        self.validity().check(self.name(), c)
    }
}

#[cfg(test)]
mod tests {
    use super::readable;

    #[test]
    fn readable_numbers_drop_conversion_noise() {
        assert_eq!(readable(60f64.to_radians().to_degrees()), "60");
        assert_eq!(readable(59.99999999999999), "60");
        assert_eq!(readable(0.1 + 0.2), "0.3");
        assert_eq!(readable(1.25e-301), "1.25e-301");
        // digits beyond 1e-13 relative are dropped
        assert_eq!(readable(1.999160369437447), "1.9991603694374");
    }
}
