//! The contact law, composed of sub-models as in LAMMPS's granular package: [`normal`]
//! (Hertz), [`damping`] (Tsuji/EDEM), [`tangential`] (Mindlin spring with history and
//! Coulomb limit), [`rolling`] (constant directional torque, EDEM "type A") and [`adhesion`]
//! (a liquid bridge's pull while its particles touch, kept in the contact's history).
//!
//! The law is written once, generic over its scalar `T`: `f64` for one contact (walls), and
//! [`Lanes`] for four particle–particle contacts at once. Every lane does the same IEEE
//! operations as the scalar law, with selections in place of branches, so the two agree
//! to the bit (up to the sign of a zero).
//!
//! Conventions: `n` is the unit normal pointing from j to i, δ > 0 the overlap, forces are on
//! i (j gets the opposite), SI units.

pub mod adhesion;
pub mod damping;
pub mod normal;
pub mod rolling;
pub mod tangential;

use crate::engine::material::PairConstants;
pub use crate::engine::simd::{Lanes, Real};
use nalgebra::Vector3;

/// What a contact needs of one body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body<T = f64> {
    /// Centre [m].
    pub pos: Vector3<T>,
    /// Velocity [m/s].
    pub vel: Vector3<T>,
    /// Angular velocity [rad/s].
    pub omega: Vector3<T>,
    /// Radius [m].
    pub radius: T,
    /// Mass [kg].
    pub mass: T,
}

/// The state of one contact at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics<T = f64> {
    /// Unit normal from j to i.
    pub n: Vector3<T>,
    /// Overlap δ [m] (> 0 in contact).
    pub overlap: T,
    /// Velocity of i relative to j at the contact point [m/s].
    pub v_rel: Vector3<T>,
    /// ω_i − ω_j [rad/s].
    pub omega_rel: Vector3<T>,
    /// Effective radius R* = r_i r_j/(r_i + r_j) (r_i for a wall) [m].
    pub r_eff: T,
    /// Effective mass m* = m_i m_j/(m_i + m_j) (m_i for a wall) [kg].
    pub m_eff: T,
    /// Lever arm of i: distance from its centre to the contact point [m].
    pub arm_i: T,
    /// Lever arm of j (0 for a wall) [m].
    pub arm_j: T,
}

impl<T: Real> Kinematics<T> {
    /// The contact of spheres `i` and `j`, which overlap (their distance is in (0, r_i + r_j));
    /// the contact point is halfway through the overlap.
    #[inline]
    pub fn between(i: &Body<T>, j: &Body<T>) -> Self {
        let d = i.pos - j.pos;
        let dist = d.norm_squared().simd_sqrt();
        let overlap = (i.radius + j.radius) - dist;
        let n = d * (T::one() / dist);
        let half = T::splat(0.5) * overlap;
        let (a_i, a_j) = (i.radius - half, j.radius - half);
        let v_i = i.vel + i.omega.cross(&(-n * a_i));
        let v_j = j.vel + j.omega.cross(&(n * a_j));
        Self {
            n,
            overlap,
            v_rel: v_i - v_j,
            omega_rel: i.omega - j.omega,
            r_eff: i.radius * j.radius / (i.radius + j.radius),
            m_eff: i.mass * j.mass / (i.mass + j.mass),
            arm_i: a_i,
            arm_j: a_j,
        }
    }
}

/// History carried by a contact from step to step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct History<T = f64> {
    /// Tangential spring displacement ξ [m].
    pub xi: Vector3<T>,
    /// The pull of the contact's liquid bridge [N] ([`adhesion`]; 0 without one).
    pub adhesion: T,
}

impl<T: Real> Default for History<T> {
    /// No spring, no bridge.
    fn default() -> Self {
        Self {
            xi: Vector3::zeros(),
            adhesion: T::zero(),
        }
    }
}

/// What a contact does to its two bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Effect<T = f64> {
    /// Force on i [N] (j gets −force).
    pub force: Vector3<T>,
    /// Torques on i (`torque[0]`) and on j (`torque[1]`) [N m].
    pub torque: [Vector3<T>; 2],
}

/// The composed law for one pair of materials (or, with [`Lanes`], four pairs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw<T = f64> {
    /// The pair's effective constants.
    pub constants: PairConstants<T>,
}

impl ContactLaw {
    /// Hertz + Tsuji damping + Mindlin tangential + CDT rolling (with zero friction or
    /// rolling friction the corresponding sub-model gives nothing).
    pub fn hertz_mindlin(constants: PairConstants) -> Self {
        Self { constants }
    }
}

impl ContactLaw<Lanes> {
    /// One law in every lane.
    pub fn splat(law: &ContactLaw) -> Self {
        Self::gather([law; 4])
    }

    /// The laws of four contacts, one per lane.
    #[inline]
    pub fn gather(laws: [&ContactLaw; 4]) -> Self {
        Self {
            constants: PairConstants::gather(laws.map(|l| &l.constants)),
        }
    }
}

/// `a` where `c` holds, else `b`, per component.
#[inline]
pub fn select3<T: Real>(c: T::SimdBool, a: Vector3<T>, b: Vector3<T>) -> Vector3<T> {
    a.zip_map(&b, |x, y| x.select(c, y))
}

impl<T: Real> ContactLaw<T> {
    /// The contact's effect over a step of `dt` [s], updating its history.
    ///
    /// The sub-models share the contact's intermediate quantities: √(R* δ) (Hertz, Mindlin) and
    /// √(S_n m*) (both dampings: S_t/S_n = 4G*/E* is a constant of the pair), so one contact
    /// costs three square roots and a division besides the kinematics.
    #[inline]
    pub fn evaluate(&self, k: &Kinematics<T>, h: &mut History<T>, dt: T) -> Effect<T> {
        let c = &self.constants;
        let zero = T::zero();
        let hz = normal::hertz(k, c);
        let eta_n = damping::coefficient(c, hz.stiffness, k.m_eff);
        let v_n = k.v_rel.dot(&k.n);
        let f_n = hz.force - eta_n * v_n;
        let pressing = f_n.simd_max(zero);
        let mut force = k.n * f_n;
        let mut torque_i = Vector3::zeros();
        let mut torque_j = Vector3::zeros();
        let s_t = tangential::stiffness(c, hz.root);
        let eta_t = eta_n * c.damping_ratio_t_n;
        let f_t = tangential::mindlin(k, c, h, s_t, eta_t, v_n, pressing, dt);
        force += f_t;
        let t = k.n.cross(&f_t);
        torque_i -= t * k.arm_i;
        torque_j -= t * k.arm_j;
        let t = rolling::cdt(k, c, hz.force);
        torque_i += t;
        torque_j -= t;
        force += adhesion::bridge(k, h.adhesion);
        Effect {
            force,
            torque: [torque_i, torque_j],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::material::{Interaction, Material};
    use crate::engine::simd::{lane3, pack3, unpack3};
    use simba::simd::SimdValue;

    /// Glass (G = 216 MPa) and steel, with e = 0.6, μ = 0.5, μ_r = 0.005.
    fn glass_and_steel() -> (Material, Material, Interaction) {
        let x = Interaction {
            restitution: 0.6,
            friction: 0.5,
            rolling_friction: 0.005,
        };
        (
            Material::from_shear(2.16e8, 0.25, 2500.0),
            Material::from_shear(8e10, 0.3, 7800.0),
            x,
        )
    }

    /// Off contact (spheres 1 µm apart) Hertz's law gives no force and no stiffness, where
    /// its √(R* δ) would be NaN; in contact, (4/3) E* √R* δ^{3/2} (Eq. 2) itself.
    #[test]
    fn hertz_is_zero_off_contact() {
        let (glass, _, x) = glass_and_steel();
        let c = PairConstants::new(&glass, &glass, &x);
        let ball = |z: f64| Body {
            pos: Vector3::new(0.0, 0.0, z),
            vel: Vector3::zeros(),
            omega: Vector3::zeros(),
            radius: 1e-3,
            mass: 1e-5,
        };
        let apart = Kinematics::between(&ball(2e-3 + 1e-6), &ball(0.0));
        assert!(apart.overlap < 0.0);
        let h = normal::hertz(&apart, &c);
        assert_eq!((h.force, h.stiffness), (0.0, 0.0));
        let touching = Kinematics::between(&ball(2e-3 - 1e-6), &ball(0.0));
        let want = 4.0 / 3.0 * c.e_star * (0.5e-3f64).sqrt() * touching.overlap.powf(1.5);
        // the same product in another order (√(R* δ)·δ against √R*·δ^1.5): a few roundings
        let got = normal::hertz(&touching, &c).force;
        assert!((got - want).abs() <= 1e-12 * want, "{got} vs {want}");
    }

    /// Four contacts in the lanes of [`Lanes`] give exactly the scalar law's effects and
    /// histories, lane by lane (bit for bit: each lane does the same IEEE operations, so there
    /// is no tolerance): sticking and sliding springs, a fresh contact, no spin, and two
    /// different pairs of materials in one group, with and without a bridge's pull. The scalar
    /// law is the reference that the
    /// physics tests (`tests/physics.rs`: restitution, Hertz peak force and contact time,
    /// energy, Coulomb and rolling decelerations) check against analytic values.
    #[test]
    fn lanes_agree_with_the_scalar_law() {
        let (glass, steel, x) = glass_and_steel();
        let laws = [
            ContactLaw::hertz_mindlin(PairConstants::new(&glass, &glass, &x)),
            ContactLaw::hertz_mindlin(PairConstants::new(&glass, &steel, &x)),
        ];
        let v = |[a, b, c]: [f64; 3]| Vector3::new(a, b, c);
        let body = |pos, vel, omega, radius: f64| Body {
            pos: v(pos),
            vel: v(vel),
            omega: v(omega),
            radius,
            mass: 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3),
        };
        let still = |radius| body([0.0; 3], [0.0; 3], [0.0; 3], radius);
        // (i, j, spring, law): overlaps 0.1–4 % of r, spins 0 to 300 rad/s
        let cases = [
            (
                body([0.0, 0.0, 1.83e-3], [0.01, 0.0, -0.2], [0.0; 3], 0.92e-3),
                still(0.92e-3),
                v([0.0; 3]),
                0,
            ),
            (
                body(
                    [1e-4, 2e-4, 1.36e-3],
                    [0.3, -0.1, 0.0],
                    [10.0, 0.0, 300.0],
                    0.92e-3,
                ),
                body([0.0; 3], [-0.2, 0.0, 0.1], [0.0, 50.0, 0.0], 0.46e-3),
                v([2e-6, -1e-6, 0.0]),
                1,
            ),
            (
                body([9.1e-4, 0.0, 0.0], [0.0; 3], [0.0; 3], 0.46e-3),
                still(0.46e-3),
                v([0.0, 1e-9, 0.0]),
                0,
            ),
            (
                body(
                    [1.25e-3, 1.2e-3, 0.5e-3],
                    [0.0, 1.0, 0.0],
                    [-5.0, 5.0, 5.0],
                    0.92e-3,
                ),
                body([0.0; 3], [0.0; 3], [1.0, 0.0, 0.0], 0.92e-3),
                v([4e-5, 0.0, 1e-5]),
                1,
            ),
        ];
        let lanes1 = |f: &dyn Fn(usize) -> f64| Lanes::from(std::array::from_fn(f));
        let packed = |side: &dyn Fn(usize) -> Body| {
            let b: [Body; 4] = std::array::from_fn(side);
            Body {
                pos: pack3(b.each_ref().map(|b| &b.pos)),
                vel: pack3(b.each_ref().map(|b| &b.vel)),
                omega: pack3(b.each_ref().map(|b| &b.omega)),
                radius: lanes1(&|l| b[l].radius),
                mass: lanes1(&|l| b[l].mass),
            }
        };
        let k = Kinematics::between(&packed(&|l| cases[l].0), &packed(&|l| cases[l].1));
        let law = ContactLaw::gather(std::array::from_fn(|l| &laws[cases[l].3]));
        // bridges' pulls [N] in two lanes (the order of the bed's contact forces)
        let pull = [0.0, 2.7e-4, 0.0, 1.1e-3];
        let mut h = History {
            xi: pack3(cases.each_ref().map(|c| &c.2)),
            adhesion: Lanes::from(pull),
        };
        let dt = 1e-6;
        let ef = law.evaluate(&k, &mut h, Lanes::splat(dt));
        let mut sliding = 0;
        for (l, (i, j, xi, which)) in cases.iter().enumerate() {
            let mut hs = History {
                xi: *xi,
                adhesion: pull[l],
            };
            let ks = Kinematics::between(i, j);
            assert!(ks.overlap > 0.0 && ks.overlap < 0.05 * j.radius, "case {l}");
            let e = laws[*which].evaluate(&ks, &mut hs, dt);
            let at = |v: &Vector3<Lanes>| lane3(&unpack3(v), l);
            let bits = |v: Vector3<f64>| v.map(f64::to_bits);
            assert_eq!(bits(at(&ef.force)), bits(e.force), "force, case {l}");
            assert_eq!(
                bits(at(&ef.torque[0])),
                bits(e.torque[0]),
                "torque i, case {l}"
            );
            assert_eq!(
                bits(at(&ef.torque[1])),
                bits(e.torque[1]),
                "torque j, case {l}"
            );
            assert_eq!(bits(at(&h.xi)), bits(hs.xi), "spring, case {l}");
            // the Coulomb limit is the contact's normal force without the bridge's pull
            let along = e.force.dot(&ks.n);
            let (e_n, e_t) = (along + pull[l], (e.force - ks.n * along).norm());
            sliding += usize::from((e_t - 0.5 * e_n).abs() < 1e-9 * e_n.abs());
        }
        // the cases cover both sides of the Coulomb limit
        assert!((1..4).contains(&sliding), "{sliding} of 4 sliding");
    }

    /// A bridge's pull adds −n·pull to the force and changes nothing else: the same torques
    /// and spring, bit for bit, and the force's change is the pull along the line of centres
    /// to round-off (1e-15 relative to the contact force, whose sum it joins).
    #[test]
    fn a_bridge_pulls_along_the_line_of_centres_alone() {
        let (glass, _, x) = glass_and_steel();
        let law = ContactLaw::hertz_mindlin(PairConstants::new(&glass, &glass, &x));
        let body = |pos: Vector3<f64>, vel: Vector3<f64>| Body {
            pos,
            vel,
            omega: Vector3::new(3.0, -1.0, 20.0),
            radius: 1e-3,
            mass: 1e-5,
        };
        let k = Kinematics::between(
            &body(
                Vector3::new(1e-4, 0.0, 1.99e-3),
                Vector3::new(0.1, 0.0, -0.05),
            ),
            &body(Vector3::zeros(), Vector3::zeros()),
        );
        let spring = Vector3::new(1e-7, -2e-7, 0.0);
        let dt = 1e-6;
        let mut dry = History {
            xi: spring,
            adhesion: 0.0,
        };
        let pull = 4.2e-4;
        let mut wet = History {
            xi: spring,
            adhesion: pull,
        };
        let (a, b) = (
            law.evaluate(&k, &mut dry, dt),
            law.evaluate(&k, &mut wet, dt),
        );
        assert_eq!((a.torque, dry.xi), (b.torque, wet.xi));
        let change = b.force - a.force;
        assert!(
            (change + k.n * pull).norm() <= 1e-15 * a.force.norm(),
            "{change:?}"
        );
    }

    /// The shared √(S_n m*) gives the tangential damping of its own definition
    /// −2√(5/6) β √(S_t m*), to round-off.
    #[test]
    fn tangential_damping_from_the_normal_one() {
        let (glass, steel, x) = glass_and_steel();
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
