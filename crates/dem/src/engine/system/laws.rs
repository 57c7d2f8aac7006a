//! The contact laws of a system: one per pair of particle kinds (the distinct ones, and each
//! in every SIMD lane) and one per kind with each wall material.

use crate::engine::contact::ContactLaw;
use crate::engine::material::{Interaction, Material, PairConstants};
use crate::engine::simd::Lanes;

/// The contact laws of every pair of particle kinds and of every kind with every wall
/// material.
#[derive(Debug, Clone, PartialEq)]
pub struct Laws {
    kinds: usize,
    /// Per pair of kinds (row-major), the index of its law in `distinct`.
    particle: Vec<u32>,
    /// The distinct particle–particle laws, and each of them in every lane.
    distinct: Vec<ContactLaw>,
    splat: Vec<ContactLaw<Lanes>>,
    wall: Vec<ContactLaw>,
}

impl Laws {
    /// Hertz–Mindlin laws for particle materials `kinds`, wall materials `walls`, with the
    /// interaction of particle kinds `pp(a, b)` and of a kind with a wall `pw(a, w)`.
    pub fn hertz_mindlin(
        kinds: &[Material],
        walls: &[Material],
        pp: impl Fn(usize, usize) -> Interaction,
        pw: impl Fn(usize, usize) -> Interaction,
    ) -> Self {
        // the law of every (particle kind, partner material) in row-major order
        fn table(
            kinds: &[Material],
            partners: &[Material],
            x: impl Fn(usize, usize) -> Interaction,
        ) -> Vec<ContactLaw> {
            kinds
                .iter()
                .enumerate()
                .flat_map(|(a, ma)| {
                    let x = &x;
                    partners.iter().enumerate().map(move |(b, mb)| {
                        ContactLaw::hertz_mindlin(PairConstants::new(ma, mb, &x(a, b)))
                    })
                })
                .collect()
        }
        let mut distinct: Vec<ContactLaw> = Vec::new();
        let particle = table(kinds, kinds, pp)
            .into_iter()
            .map(|law| {
                let k = distinct.iter().position(|d| *d == law).unwrap_or_else(|| {
                    distinct.push(law);
                    distinct.len() - 1
                });
                k as u32
            })
            .collect();
        Self {
            kinds: kinds.len(),
            particle,
            splat: distinct.iter().map(ContactLaw::splat).collect(),
            distinct,
            wall: table(kinds, walls, pw),
        }
    }

    /// The index in `distinct` of the law between particle kinds `a` and `b`.
    fn pair_index(&self, a: u8, b: u8) -> usize {
        self.particle[a as usize * self.kinds + b as usize] as usize
    }

    /// The law between particle kinds `a` and `b`.
    pub fn pair(&self, a: u8, b: u8) -> &ContactLaw {
        &self.distinct[self.pair_index(a, b)]
    }

    /// The laws between particle kinds `a[l]` and `b[l]`, lane by lane (most groups have one
    /// law in all their lanes, which is then taken whole).
    #[inline]
    pub fn pairs(&self, a: [u8; 4], b: [u8; 4]) -> ContactLaw<Lanes> {
        let id: [usize; 4] = std::array::from_fn(|l| self.pair_index(a[l], b[l]));
        if id.iter().all(|&k| k == id[0]) {
            self.splat[id[0]]
        } else {
            ContactLaw::gather(id.map(|k| &self.distinct[k]))
        }
    }

    /// The law between particle kind `a` and wall material `w`.
    pub fn with_wall(&self, a: u8, w: usize) -> &ContactLaw {
        let walls = self.wall.len() / self.kinds.max(1);
        &self.wall[a as usize * walls + w]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two kinds of different materials: each lane of [`Laws::pairs`] holds the constants of
    /// its own pair of kinds, whether the lanes share one law (taken whole) or not (gathered).
    /// The expected E* = 1/((1 − ν_a²)/E_a + (1 − ν_b²)/E_b) and β = ln e/√(ln² e + π²) come
    /// from their definitions (relative tolerance 1e-14: a few roundings of the same formula
    /// written in another order).
    #[test]
    fn lanes_take_the_law_of_their_pair_of_kinds() {
        let mats = [
            Material::from_shear(2.16e8, 0.25, 2500.0),
            Material::from_shear(8e10, 0.3, 7800.0),
        ];
        let e = |a: usize, b: usize| 0.5 + 0.1 * (a + b) as f64;
        let x = |a: usize, b: usize| Interaction {
            restitution: e(a, b),
            friction: 0.5,
            rolling_friction: 0.005,
        };
        let laws = Laws::hertz_mindlin(&mats, &mats[1..], x, |a, _| x(a, a));
        assert_eq!(laws.distinct.len(), 3, "(0,0), (0,1) = (1,0), (1,1)");
        let e_star = |a: usize, b: usize| {
            let c = |m: &Material| (1.0 - m.poisson_ratio.powi(2)) / m.youngs_modulus;
            1.0 / (c(&mats[a]) + c(&mats[b]))
        };
        let beta = |a: usize, b: usize| {
            let l = e(a, b).ln();
            l / (l * l + std::f64::consts::PI.powi(2)).sqrt()
        };
        let close = |got: f64, want: f64| (got / want - 1.0).abs() < 1e-14;
        for (a, b) in [
            ([0u8, 1, 1, 0], [0u8, 0, 1, 1]),
            ([1; 4], [1; 4]),
            ([0; 4], [1; 4]),
        ] {
            let c = laws.pairs(a, b).constants;
            let (got_e, got_b) = (c.e_star.into_arr(), c.beta.into_arr());
            for l in 0..4 {
                let (i, j) = (a[l] as usize, b[l] as usize);
                assert!(
                    close(got_e[l], e_star(i, j)),
                    "E*, lane {l} of {a:?} with {b:?}"
                );
                assert!(
                    close(got_b[l], beta(i, j)),
                    "beta, lane {l} of {a:?} with {b:?}"
                );
            }
        }
        assert_ne!(laws.pair(0, 0), laws.pair(1, 1));
        assert_eq!(laws.pair(0, 1), laws.pair(1, 0));
    }
}
