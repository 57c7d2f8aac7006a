//! A periodic sector: one of `n` identical wedges of a vessel that is n-fold symmetric about
//! the z axis (a flat-bottomed cylinder with an n-blade impeller), with rotational periodic
//! faces. The sector holds the angles [0, α), α = 2π/n; what leaves through one face enters
//! through the other, turned by ∓α, and a particle near a face meets the particles near the
//! other face as their *images*, turned by +α.
//!
//! **One direction of images is enough.** The image of a particle j turned by kα is R(kα)x_j.
//! A particle i of the sector can touch the images k = +1 (j near the face θ = 0, its image
//! beyond the face θ = α) and k = −1 (j near θ = α, its image below θ = 0). The pair (i, j,
//! −1) turned as a whole by +α is the pair (j, i, +1): the same contact, seen from j. So every
//! contact through a face is a pair (i, j) of a particle i and the image of j turned by +α,
//! and only the particles within reach of the face θ = 0 need images. With n = 3 there is no
//! other image (2α ≡ −α), so this holds at any distance from the axis; with n ≥ 4 a particle
//! near the axis could touch images turned by 2α and more, which a shaft of sufficient radius
//! rules out ([`Sector::check_clearance`]). Codes that image a particle against its nearest
//! face only (MercuryDPM's `AngledPeriodicBoundary` takes the smaller of its two face
//! distances) miss the contacts of particles near both faces, at the axis.
//!
//! **State turns with its particle.** A particle that crosses a face is turned back into the
//! sector: position, velocity and angular velocity by the same rotation, and so is every
//! vector it carries in a contact (the tangential springs with particles and walls); a
//! contact's spring is kept in its first particle's frame, so a pair whose first particle
//! turned has its spring turned with it (`System` at its rebuilds).

use crate::engine::particles::{Particles, V3};
use crate::engine::simd::Lanes;
use nalgebra::Vector3;
use simba::simd::SimdValue;

/// A periodic sector of `copies` wedges about the z axis (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sector {
    copies: u32,
    /// α = 2π/copies [rad], and its cosine and sine.
    angle: f64,
    cos: f64,
    sin: f64,
}

impl Sector {
    /// The sector of `copies` wedges (α = 360°/copies), `copies` ≥ 3: with two, the faces
    /// θ = 0 and θ = 180° are one plane through the axis and a particle's image by +α is its
    /// image by −α, which the one-direction images above do not cover.
    ///
    /// # Errors
    /// A message naming the value and the valid range.
    pub fn new(copies: u32) -> crate::Result<Self> {
        if copies < 3 {
            return Err(format!(
                "a periodic sector of {copies} copies ({} deg) is outside the valid range: \
                 3 or more copies (sectors of 120 deg or less)",
                if copies == 0 {
                    0.0
                } else {
                    360.0 / copies as f64
                }
            )
            .into());
        }
        let angle = std::f64::consts::TAU / copies as f64;
        let (sin, cos) = angle.sin_cos();
        Ok(Self {
            copies,
            angle,
            cos,
            sin,
        })
    }

    /// The number of copies that make the whole vessel.
    pub fn copies(&self) -> u32 {
        self.copies
    }

    /// The sector's angle α [rad].
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// `v` turned by +α about z.
    #[inline]
    pub fn turn(&self, v: &V3) -> V3 {
        V3::new(
            self.cos * v.x - self.sin * v.y,
            self.sin * v.x + self.cos * v.y,
            v.z,
        )
    }

    /// `v` turned by −α about z (the inverse of [`Sector::turn`]).
    #[inline]
    pub fn turn_back(&self, v: &V3) -> V3 {
        V3::new(
            self.cos * v.x + self.sin * v.y,
            -self.sin * v.x + self.cos * v.y,
            v.z,
        )
    }

    /// `v` turned by kα about z, k = 0, ±1 (exactly [`Sector::turn`] and
    /// [`Sector::turn_back`]); other k by the sine and cosine of kα.
    pub fn turn_by(&self, v: &V3, k: i32) -> V3 {
        match k.rem_euclid(self.copies as i32) {
            0 => *v,
            1 => self.turn(v),
            m if m == self.copies as i32 - 1 => self.turn_back(v),
            m => {
                let (s, c) = (m as f64 * self.angle).sin_cos();
                V3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
            }
        }
    }

    /// Four vectors, one per lane, each turned by +α about z.
    #[inline(always)]
    pub fn turn_lanes(&self, v: &Vector3<Lanes>) -> Vector3<Lanes> {
        let (c, s) = (Lanes::splat(self.cos), Lanes::splat(self.sin));
        Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
    }

    /// The wedge of the vessel that `p` lies in, m in 0..copies (angles [mα, (m + 1)α));
    /// turned by −mα it is in the sector.
    pub fn wedge(&self, p: &V3) -> u32 {
        let theta = p.y.atan2(p.x).rem_euclid(std::f64::consts::TAU);
        ((theta / self.angle) as u32).min(self.copies - 1)
    }

    /// The distance [m] from `p` (in the sector) to the face θ = 0: to the half-plane
    /// {y = 0, x ≥ 0}.
    pub fn to_first_face(&self, p: &V3) -> f64 {
        if p.x >= 0.0 {
            p.y.abs()
        } else {
            p.x.hypot(p.y)
        }
    }

    /// The distance [m] from `p` (in the sector) to the face θ = α.
    pub fn to_second_face(&self, p: &V3) -> f64 {
        self.to_first_face(&self.turn_back(p))
    }

    /// The whole vessel of the sector's particles `p`: copy k (0..copies) of each particle
    /// turned by kα (position, velocity, angular velocity), with id k·n + id for n particles,
    /// copies in order (for output: a frame of the whole vessel, or a whole-vessel twin).
    pub fn whole(&self, p: &Particles) -> Particles {
        let c = self.copies as usize;
        let n = p.len() as u32;
        let each = |v: &[V3]| -> Vec<V3> {
            (0..c)
                .flat_map(|k| v.iter().map(move |x| self.turn_by(x, k as i32)))
                .collect()
        };
        let repeat = |k: u32| p.id.iter().map(move |&id| k * n + id);
        Particles {
            id: (0..self.copies).flat_map(repeat).collect(),
            kind: p.kind.repeat(c),
            radius: p.radius.repeat(c),
            mass: p.mass.repeat(c),
            inertia: p.inertia.repeat(c),
            pos: each(&p.pos),
            vel: each(&p.vel),
            omega: each(&p.omega),
            force: each(&p.force),
            torque: each(&p.torque),
        }
    }

    /// Checks that particles at least `rho_min` [m] from the axis meet no images but those
    /// turned by ±α within `reach` [m] (a contact's or a bridge's length, centre to centre),
    /// and none of themselves: the images of a particle at ρ are 2ρ sin(α/2) from it, and
    /// with four copies or more the images turned by 2α or more are at least
    /// ρ·min(1, sin α) from every particle of the sector.
    ///
    /// # Errors
    /// A message with the clearance needed and the one given.
    pub fn check_clearance(&self, rho_min: f64, reach: f64) -> crate::Result<()> {
        let own = 2.0 * rho_min * (0.5 * self.angle).sin();
        let far = if self.copies >= 4 {
            rho_min * self.angle.sin().min(1.0)
        } else {
            f64::INFINITY
        };
        if own > reach && far > reach {
            return Ok(());
        }
        let need = reach
            / (2.0 * (0.5 * self.angle).sin()).min(if self.copies >= 4 {
                self.angle.sin().min(1.0)
            } else {
                f64::INFINITY
            });
        Err(format!(
            "a periodic sector of {:.1} deg needs its particles at least {:.3} mm from the \
             axis (so that none meets its own image, or an image beyond the next sector, \
             within a reach of {:.3} mm); they can come within {:.3} mm (a shaft of that \
             radius plus the smallest particle radius): use a wider shaft, or the whole \
             vessel",
            self.angle.to_degrees(),
            1e3 * need,
            1e3 * reach,
            1e3 * rho_min
        )
        .into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A turn by +α then −α is the identity to round-off, kα for k = copies is a full turn,
    /// and the lanes turn as the scalar does, lane by lane, bit for bit.
    #[test]
    fn turns_compose_and_lanes_agree() {
        let s = Sector::new(3).unwrap();
        let v = V3::new(0.03, -0.011, 0.007);
        assert!((s.turn_back(&s.turn(&v)) - v).norm() < 1e-17);
        assert!((s.turn_by(&s.turn_by(&v, 1), 2) - v).norm() < 1e-17);
        assert_eq!(s.turn_by(&v, -1), s.turn_back(&v));
        assert_eq!(s.turn_by(&v, 4), s.turn(&v));
        // 120°: (1, 0) → (−1/2, √3/2)
        let e = s.turn(&V3::x());
        assert!((e - V3::new(-0.5, 0.75f64.sqrt(), 0.0)).norm() < 1e-15);
        let vs = [v, 2.0 * v, V3::new(-0.01, 0.02, 0.0), V3::z()];
        let lanes = crate::engine::simd::pack3(vs.each_ref());
        let turned = crate::engine::simd::unpack3(&s.turn_lanes(&lanes));
        for (l, v) in vs.iter().enumerate() {
            assert_eq!(crate::engine::simd::lane3(&turned, l), s.turn(v));
        }
    }

    /// Wedges: a point at 10° is in wedge 0, at 130° in wedge 1, at −10° in the last; turned
    /// by −mα it lands in [0, α). Face distances: a point at angle φ and radius ρ is ρ sin φ
    /// from the first face and ρ sin(α − φ) from the second (both below 90°).
    #[test]
    fn wedges_and_face_distances() {
        let s = Sector::new(3).unwrap();
        let at = |deg: f64, rho: f64| {
            let a = deg.to_radians();
            V3::new(rho * a.cos(), rho * a.sin(), 0.0)
        };
        assert_eq!(s.wedge(&at(10.0, 0.02)), 0);
        assert_eq!(s.wedge(&at(130.0, 0.02)), 1);
        assert_eq!(s.wedge(&at(-10.0, 0.02)), 2);
        for deg in [-10.0, 130.0, 250.0] {
            let p = at(deg, 0.02);
            let back = s.turn_by(&p, -(s.wedge(&p) as i32));
            assert_eq!(s.wedge(&back), 0, "{deg}");
        }
        let p = at(30.0, 0.02);
        assert!((s.to_first_face(&p) - 0.02 * 0.5).abs() < 1e-15);
        assert!((s.to_second_face(&p) - 0.02 * 90f64.to_radians().sin()).abs() < 1e-15);
        // beyond 90° from a face the nearest point of the face is on the axis
        assert!((s.to_first_face(&at(100.0, 0.02)) - 0.02).abs() < 1e-15);
    }

    /// Fewer than 3 copies are refused, and the clearance check asks for 2ρ sin(α/2) > reach
    /// (and ρ sin α > reach from four copies on).
    #[test]
    fn refusals_name_the_limits() {
        let e = Sector::new(2).unwrap_err().to_string();
        assert!(e.contains("3 or more copies"), "{e}");
        let s = Sector::new(3).unwrap();
        // 2ρ sin 60° = √3 ρ: ρ = 1 mm clears 1.7 mm, not 1.8 mm
        assert!(s.check_clearance(1e-3, 1.7e-3).is_ok());
        let e = s.check_clearance(1e-3, 1.8e-3).unwrap_err().to_string();
        assert!(e.contains("1.039 mm"), "{e}");
        // eight copies: ρ sin 45° = 0.707 ρ binds before 2ρ sin 22.5° = 0.765 ρ
        let s = Sector::new(8).unwrap();
        assert!(s.check_clearance(1e-3, 0.70e-3).is_ok());
        assert!(s.check_clearance(1e-3, 0.72e-3).is_err());
    }

    /// The whole vessel of a sector's particles: each copy k in wedge k, its vectors turned by
    /// kα (so its speed and spin unchanged), ids k·n + id making a valid particle set.
    #[test]
    fn the_whole_vessel_holds_each_copy_in_its_wedge() {
        let s = Sector::new(3).unwrap();
        let mut p = Particles::default();
        p.push(0, 1e-3, 2500.0, V3::new(0.01, 0.002, 0.003));
        p.push(1, 5e-4, 2500.0, V3::new(-0.004, 0.009, 0.001));
        p.vel[1] = V3::new(0.1, -0.2, 0.3);
        p.omega[0] = V3::new(5.0, 0.0, -1.0);
        p.id = vec![1, 0];
        let w = s.whole(&p);
        w.check().unwrap();
        assert_eq!(w.len(), 6);
        for k in 0..3 {
            for i in 0..2 {
                let c = 2 * k + i;
                assert_eq!(w.id[c], 2 * k as u32 + p.id[i]);
                assert_eq!(s.wedge(&w.pos[c]), k as u32);
                assert!((w.vel[c].norm() - p.vel[i].norm()).abs() < 1e-15);
                assert_eq!(w.omega[c].z, p.omega[i].z);
                assert_eq!(w.pos[c], s.turn_by(&p.pos[i], k as i32));
            }
        }
    }
}
