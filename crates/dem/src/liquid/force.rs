//! The force pass of the particle–particle bridges: each bridge's law packed where the pass
//! reads it (the reach, the rupture distance and the prepared force in SI units, 80 bytes,
//! beside the particles' indices, 8), evaluated four bridges at a time in SIMD lanes in fixed
//! chunks (the capillary force along the line of centres, Eq. 7: F = F*·γ·r_ij with S = 0
//! while the particles overlap), then added to each particle in list order, blocks of
//! particles in parallel.
//!
//! A bridge whose model has no prepared form ([`bridge_models::PreparedForce`]: the tabulated
//! solver, Willett's and the toroidal forms) gets its force from the model itself, in the same
//! chunk, after the lanes.

use super::Liquid;
use crate::particles::{Particles, V3};
use bridge_models::{Contact, PreparedForce};
use rayon::prelude::*;
use wide::{f64x4, CmpGt};

/// Bridges per chunk of the parallel pass (a fixed size, so the chunks, and the order of the
/// ruptures found in them, do not depend on the number of threads).
const CHUNK: usize = 1024;

/// What the force pass reads of one bridge besides its particles' indices, fixed at its
/// formation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Hot {
    /// r_a + r_b [m]: the surface separation is s = |x_b − x_a| − reach.
    reach: f64,
    /// S_B·r_ij [m]: the bridge ruptures once s exceeds it.
    rupture_at: f64,
    /// F [N] = offset + exp(Σ_d c[d]·x^d) with x = scale·max(s, 0) + shift (s in m): the
    /// prepared F* in SI units ([`PreparedForce::in_units`]).
    scale: f64,
    shift: f64,
    offset: f64,
    c: [f64; 6],
}

impl Hot {
    /// The hot part of a bridge with reach r_a + r_b [m], rupture distance S_B·r_ij [m] and
    /// prepared force `law` [N at s in m]; without one, the lanes give it no force and its
    /// model's is set after them.
    pub(super) fn new(reach: f64, rupture_at: f64, law: Option<PreparedForce>) -> Self {
        // no law: F = −1 + exp(0) = 0
        let (offset, scale, shift, c) = law.map_or((-1.0, 0.0, 0.0, [0.0; 6]), |l| l.terms());
        Self {
            reach,
            rupture_at,
            scale,
            shift,
            offset,
            c,
        }
    }
}

/// One lane per bridge of `h`: the field `f` of each.
#[inline(always)]
fn lanes(h: &[&Hot; 4], f: impl Fn(&Hot) -> f64) -> f64x4 {
    f64x4::from(h.map(f))
}

/// The forces on the first particle of the bridges with laws `hot` between the particles
/// `ends` [N] at the positions `pos`, into `out`, four bridges at a time (a short last group
/// repeats its last bridge in the spare lanes, whose results are dropped). A bridge past its
/// rupture distance gets no force; its index in `hot`, plus `base`, is pushed to `ruptured`
/// (ascending).
fn chunk_forces(
    (hot, ends): (&[Hot], &[[u32; 2]]),
    pos: &[V3],
    out: &mut [V3],
    base: usize,
    ruptured: &mut Vec<u32>,
) {
    let groups = hot.chunks(4).zip(ends.chunks(4)).zip(out.chunks_mut(4));
    for (g, ((h4, e4), o4)) in groups.enumerate() {
        let n = h4.len();
        let h: [&Hot; 4] = std::array::from_fn(|l| &h4[l.min(n - 1)]);
        let d: [V3; 4] = std::array::from_fn(|l| {
            let [a, b] = e4[l.min(n - 1)];
            pos[b as usize] - pos[a as usize]
        });
        let (dx, dy, dz) = (
            f64x4::from(d.map(|d| d.x)),
            f64x4::from(d.map(|d| d.y)),
            f64x4::from(d.map(|d| d.z)),
        );
        let dist = (dx * dx + dy * dy + dz * dz).sqrt();
        let s = dist - lanes(&h, |h| h.reach);
        let gone = s.cmp_gt(lanes(&h, |h| h.rupture_at));
        let x = lanes(&h, |h| h.scale) * s.max(f64x4::ZERO) + lanes(&h, |h| h.shift);
        // Horner's sum, highest power first (terms beyond a law's degree are zero)
        let mut p = lanes(&h, |h| h.c[5]);
        for k in (0..5).rev() {
            p = p * x + lanes(&h, |h| h.c[k]);
        }
        let f = lanes(&h, |h| h.offset) + p.exp();
        let per_m = gone.blend(f64x4::ZERO, f / dist);
        let (fx, fy, fz) = (
            (dx * per_m).to_array(),
            (dy * per_m).to_array(),
            (dz * per_m).to_array(),
        );
        for (l, o) in o4.iter_mut().enumerate() {
            *o = V3::new(fx[l], fy[l], fz[l]);
        }
        let mut bits = gone.move_mask() as u32 & ((1 << n) - 1);
        while bits != 0 {
            ruptured.push((base + 4 * g + bits.trailing_zeros() as usize) as u32);
            bits &= bits - 1;
        }
    }
}

impl Liquid {
    /// The force of every living bridge on its first particle at the positions of `q` [N],
    /// into `out` (in list order; the second particle takes the opposite), and the bridges
    /// past their rupture distance (their list indices, ascending; they get no force).
    /// Chunks in parallel.
    pub(super) fn bridge_forces(&self, q: &Particles, out: &mut Vec<V3>) -> Vec<u32> {
        out.resize(self.hot.len(), V3::zeros());
        let ruptured: Vec<Vec<u32>> = (self.hot.par_chunks(CHUNK))
            .zip(self.ends.par_chunks(CHUNK))
            .zip(out.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, ((hot, ends), out))| {
                let mut ruptured = Vec::new();
                chunk_forces((hot, ends), &q.pos, out, c * CHUNK, &mut ruptured);
                if self.general > 0 {
                    for (k, o) in out.iter_mut().enumerate() {
                        let k = c * CHUNK + k;
                        if !self.bridges[k].prepared && !ruptured.contains(&(k as u32)) {
                            *o = self.model_force(q, k);
                        }
                    }
                }
                ruptured
            })
            .collect();
        ruptured.concat()
    }

    /// Bridge `k`'s particles (indices), the vector between them (first to second) [m], its
    /// length [m], and its model contact there (oriented as the model's i, with r_ij [m] and
    /// whether the orientation swapped them).
    fn state(&self, q: &Particles, k: usize) -> ([usize; 2], V3, f64, (Contact, f64, bool)) {
        let [a, b] = self.ends[k].map(|k| k as usize);
        let d = q.pos[b] - q.pos[a];
        let dist = d.norm();
        let c = self.contact(q, a, b, self.bridges[k].volume, dist - self.hot[k].reach);
        ([a, b], d, dist, c)
    }

    /// The force on the first particle of a living bridge without a prepared law, from its
    /// model [N].
    fn model_force(&self, q: &Particles, k: usize) -> V3 {
        let ([a, b], d, dist, (c, r_ij, _)) = self.state(q, k);
        let m = &self.wetting.model[q.kind[a] as usize][q.kind[b] as usize];
        d * (m.force(&c).unwrap_or(0.0) * self.wetting.gamma * r_ij / dist)
    }

    /// The share of a ruptured bridge's liquid that returns to its first particle: TF_i of
    /// its model (Eq. 17) oriented to the pair (½ for a model without one).
    pub(super) fn transfer(&self, q: &Particles, k: usize) -> f64 {
        let ([a, b], _, _, (c, _, swap)) = self.state(q, k);
        let m = &self.wetting.model[q.kind[a] as usize][q.kind[b] as usize];
        let tf = m.transfer(&c).unwrap_or(0.5).clamp(0.0, 1.0);
        if swap {
            1.0 - tf
        } else {
            tf
        }
    }
}

/// Adds the bridges' forces `forces` (on the first of each pair of `ends`; the second takes
/// the opposite) to the particles' `force` [N]: blocks of particles in parallel, each
/// scanning the whole list and adding what falls in it, so that every particle adds its
/// bridges in list order, whatever the blocks (the same sums as one pass in list order).
pub(super) fn add_forces(ends: &[[u32; 2]], forces: &[V3], force: &mut [V3]) {
    let size = force.len().div_ceil(rayon::current_num_threads()).max(1);
    force
        .par_chunks_mut(size)
        .enumerate()
        .for_each(|(block, out)| {
            let s = block * size;
            let block = s..s + out.len();
            for (&[a, b], f) in ends.iter().zip(forces) {
                let (a, b) = (a as usize, b as usize);
                if block.contains(&a) {
                    out[a - s] += f;
                }
                if block.contains(&b) {
                    out[b - s] -= f;
                }
            }
        });
}
