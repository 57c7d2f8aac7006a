//! The contact law, composed of sub-models as in LAMMPS's granular package: [`normal`]
//! (Hertz), [`damping`] (Tsuji/EDEM), [`tangential`] (Mindlin spring with history and
//! Coulomb limit) and [`rolling`] (constant directional torque, EDEM "type A"). Adhesion
//! (liquid bridges) is the wet issue's sub-model and joins [`ContactLaw::evaluate`] there.
//!
//! Conventions: `n` is the unit normal pointing from j to i, δ > 0 the overlap, forces are on
//! i (j gets the opposite), SI units.

pub mod damping;
pub mod normal;
pub mod rolling;
pub mod tangential;

use crate::material::PairConstants;
use nalgebra::Vector3;

/// The state of one contact at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Unit normal from j to i.
    pub n: Vector3<f64>,
    /// Overlap δ [m] (> 0 in contact).
    pub overlap: f64,
    /// Velocity of i relative to j at the contact point [m/s].
    pub v_rel: Vector3<f64>,
    /// ω_i − ω_j [rad/s].
    pub omega_rel: Vector3<f64>,
    /// Effective radius R* = r_i r_j/(r_i + r_j) (r_i for a wall) [m].
    pub r_eff: f64,
    /// Effective mass m* = m_i m_j/(m_i + m_j) (m_i for a wall) [kg].
    pub m_eff: f64,
    /// Lever arm of i: distance from its centre to the contact point [m].
    pub arm_i: f64,
    /// Lever arm of j (0 for a wall) [m].
    pub arm_j: f64,
}

/// History carried by a contact from step to step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct History {
    /// Tangential spring displacement ξ [m].
    pub xi: Vector3<f64>,
}

/// What a contact does to its two bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Effect {
    /// Force on i [N] (j gets −force).
    pub force: Vector3<f64>,
    /// Torques on i (`torque[0]`) and on j (`torque[1]`) [N m].
    pub torque: [Vector3<f64>; 2],
}

impl Effect {
    /// No force, no torque.
    pub const NONE: Effect = Effect {
        force: Vector3::new(0.0, 0.0, 0.0),
        torque: [Vector3::new(0.0, 0.0, 0.0); 2],
    };
}

/// The composed law for one pair of materials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// The pair's effective constants.
    pub constants: PairConstants,
    /// Whether the tangential sub-model is on.
    pub tangential: bool,
    /// Whether the rolling sub-model is on.
    pub rolling: bool,
}

impl ContactLaw {
    /// Hertz + Tsuji damping + Mindlin tangential + CDT rolling.
    pub fn hertz_mindlin(constants: PairConstants) -> Self {
        Self {
            constants,
            tangential: true,
            rolling: true,
        }
    }

    /// The contact's effect over a step of `dt` [s], updating its history.
    ///
    /// The sub-models share the contact's intermediate quantities: √(R* δ) (Hertz, Mindlin) and
    /// √(S_n m*) (both dampings: S_t/S_n = 4G*/E* is a constant of the pair), so one contact
    /// costs three square roots and a division besides the kinematics.
    #[inline]
    pub fn evaluate(&self, k: &Kinematics, h: &mut History, dt: f64) -> Effect {
        let c = &self.constants;
        let hz = normal::hertz(k, c);
        let eta_n = damping::coefficient(c, hz.stiffness, k.m_eff);
        let v_n = k.v_rel.dot(&k.n);
        let f_n = hz.force - eta_n * v_n;
        let mut force = k.n * f_n;
        let mut torque_i = Vector3::zeros();
        let mut torque_j = Vector3::zeros();
        if self.tangential {
            let s_t = tangential::stiffness(c, hz.root);
            let eta_t = eta_n * c.damping_ratio_t_n;
            let f_t = tangential::mindlin(k, c, h, s_t, eta_t, v_n, f_n.max(0.0), dt);
            force += f_t;
            let t = k.n.cross(&f_t);
            torque_i -= t * k.arm_i;
            torque_j -= t * k.arm_j;
        } else {
            h.xi = Vector3::zeros();
        }
        if self.rolling {
            let t = rolling::cdt(k, c, f_n.max(0.0));
            torque_i += t;
            torque_j -= t;
        }
        Effect {
            force,
            torque: [torque_i, torque_j],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Interaction, Material};

    /// The shared √(S_n m*) gives the tangential damping of its own definition
    /// −2√(5/6) β √(S_t m*), to round-off.
    #[test]
    fn tangential_damping_from_the_normal_one() {
        let glass = Material::from_shear(2.16e8, 0.25, 2500.0);
        let steel = Material::from_shear(8e10, 0.3, 7800.0);
        let x = Interaction {
            restitution: 0.6,
            friction: 0.5,
            rolling_friction: 0.005,
        };
        let c = PairConstants::new(&glass, &steel, &x);
        let (root, m) = (3.7e-5, 2.1e-6);
        let s_n = 2.0 * c.e_star * root;
        let direct = damping::coefficient(&c, tangential::stiffness(&c, root), m);
        let shared = damping::coefficient(&c, s_n, m) * c.damping_ratio_t_n;
        assert!(
            (shared / direct - 1.0).abs() < 1e-14,
            "{shared} vs {direct}"
        );
    }
}
