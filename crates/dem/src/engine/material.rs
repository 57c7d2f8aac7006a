//! Materials and the effective properties of a contacting pair (the paper's Table 1 gives G
//! and ν; E = 2G(1 + ν)).

use crate::engine::simd::Lanes;
use serde::{Deserialize, Serialize};

/// Steel's density [kg/m³], the walls' (Table 1's steel): a wall moves as prescribed, so its
/// density never enters a force; it completes the wall's [`Material`].
pub const STEEL_DENSITY_KG_M3: f64 = 7800.0;

/// An elastic, frictional material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Young's modulus E [Pa].
    pub youngs_modulus: f64,
    /// Poisson's ratio ν [-].
    pub poisson_ratio: f64,
    /// Density ρ [kg/m³] (unused for walls).
    pub density: f64,
}

impl Material {
    /// A material from its shear modulus G [Pa] and ν: E = 2G(1 + ν).
    pub fn from_shear(shear_modulus: f64, poisson_ratio: f64, density: f64) -> Self {
        Self {
            youngs_modulus: 2.0 * shear_modulus * (1.0 + poisson_ratio),
            poisson_ratio,
            density,
        }
    }

    /// G = E / (2(1 + ν)).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// Interaction coefficients of a pair of materials.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interaction {
    /// Coefficient of restitution e ∈ (0, 1].
    pub restitution: f64,
    /// Sliding friction μ.
    pub friction: f64,
    /// Rolling friction μ_r (constant directional torque).
    pub rolling_friction: f64,
}

/// The effective constants of a pair (Hertz–Mindlin); with `T` = [`Lanes`], of four pairs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairConstants<T = f64> {
    /// E* = 1/((1 − ν_i²)/E_i + (1 − ν_j²)/E_j) [Pa].
    pub e_star: T,
    /// G* = 1/(2(2 − ν_i)(1 + ν_i)/E_i + 2(2 − ν_j)(1 + ν_j)/E_j) [Pa].
    pub g_star: T,
    /// β = ln e / √(ln² e + π²) (Tsuji/EDEM damping), ≤ 0.
    pub beta: T,
    /// Sliding friction μ.
    pub friction: T,
    /// Rolling friction μ_r.
    pub rolling_friction: T,
    /// √(S_t/S_n) = √(8G*/(2E*)): the tangential damping coefficient over the normal one at
    /// the same overlap (both are ∝ √(S m*)).
    pub damping_ratio_t_n: T,
}

impl PairConstants {
    /// The constants of materials `a`, `b` with interaction `x`.
    pub fn new(a: &Material, b: &Material, x: &Interaction) -> Self {
        let inv_e = |m: &Material| (1.0 - m.poisson_ratio.powi(2)) / m.youngs_modulus;
        let inv_g = |m: &Material| {
            2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus
        };
        let ln_e = x.restitution.ln();
        let e_star = 1.0 / (inv_e(a) + inv_e(b));
        let g_star = 1.0 / (inv_g(a) + inv_g(b));
        Self {
            e_star,
            g_star,
            damping_ratio_t_n: (8.0 * g_star / (2.0 * e_star)).sqrt(),
            beta: ln_e / (ln_e * ln_e + std::f64::consts::PI.powi(2)).sqrt(),
            friction: x.friction,
            rolling_friction: x.rolling_friction,
        }
    }
}

impl PairConstants<Lanes> {
    /// The constants of four pairs, one per lane.
    #[inline]
    pub fn gather(c: [&PairConstants; 4]) -> Self {
        let lanes = |f: fn(&PairConstants) -> f64| Lanes::from(c.map(f));
        Self {
            e_star: lanes(|c| c.e_star),
            g_star: lanes(|c| c.g_star),
            beta: lanes(|c| c.beta),
            friction: lanes(|c| c.friction),
            rolling_friction: lanes(|c| c.rolling_friction),
            damping_ratio_t_n: lanes(|c| c.damping_ratio_t_n),
        }
    }
}
