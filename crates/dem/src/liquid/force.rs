//! The force pass of the particle–particle bridges: each bridge's law kept where the pass
//! reads it (the reach, the rupture distance and the prepared force in SI units, eleven
//! numbers, one array per term, beside the particles' indices), evaluated four bridges at a
//! time in SIMD lanes in fixed chunks (the capillary force along the line of centres, Eq. 7:
//! F = F*·γ·r_ij with S = 0 while the particles overlap), then added to each particle in list
//! order, blocks of particles in parallel.
//!
//! The laws are a structure of arrays, not an array of structs: a group of four bridges then
//! reads each term in one load from one sequential stream. Measured on the 2-core development
//! machine with 39,000 bridges of the benchmark's law (a standalone copy of the pass, caches
//! flushed between passes, as in a DEM step that has walked the particles since): 98–154 µs a
//! pass against 343–518 µs for 88-byte structs gathered lane by lane.
//!
//! A bridge whose model has no prepared form ([`bridge_models::PreparedForce`]: the tabulated
//! solver, Willett's and the toroidal forms) gets its force from the model itself, in the same
//! chunk, after the lanes.

use super::Liquid;
use crate::particles::{Particles, V3};
use bridge_models::{Contact, PreparedForce, PREPARED_DEGREE};
use rayon::prelude::*;
use wide::{f64x4, CmpGt};

/// Bridges per chunk of the parallel pass (a fixed size, a multiple of the four lanes, so the
/// chunks, and the order of the ruptures found in them, do not depend on the number of
/// threads).
const CHUNK: usize = 1024;

/// The terms of a bridge's law, one column each in [`Laws`].
const REACH: usize = 0;
const RUPTURE_AT: usize = 1;
const SCALE: usize = 2;
const SHIFT: usize = 3;
const OFFSET: usize = 4;
/// P's coefficient of power d is the column `POWER + d`.
const POWER: usize = 5;
const TERMS: usize = POWER + PREPARED_DEGREE + 1;

/// What the force pass reads of the living bridges besides their particles' indices, fixed at
/// each bridge's formation, in list order, one column per term:
///
/// * the reach r_a + r_b [m] (the surface separation is s = |x_b − x_a| − reach);
/// * the rupture distance S_B·r_ij [m] (the bridge ruptures once s exceeds it);
/// * F [N] = offset + exp(Σ_d c[d]·x^d) with x = scale·max(s, 0) + shift (s in m): the prepared
///   F* in SI units ([`PreparedForce::in_units`]); a bridge without one has F = −1 + exp(0) = 0
///   in the lanes, and its model's force is set after them.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct Laws {
    columns: [Vec<f64>; TERMS],
}

impl Laws {
    /// Appends the law of a bridge with reach r_a + r_b [m], rupture distance S_B·r_ij [m] and
    /// prepared force `law` [N at s in m] (`None`: no prepared form).
    pub(super) fn push(&mut self, reach: f64, rupture_at: f64, law: Option<PreparedForce>) {
        let (offset, scale, shift, c) =
            law.map_or((-1.0, 0.0, 0.0, [0.0; PREPARED_DEGREE + 1]), |l| l.terms());
        let head = [reach, rupture_at, scale, shift, offset];
        for (col, v) in self.columns.iter_mut().zip(head.iter().chain(&c)) {
            col.push(*v);
        }
    }

    /// Removes bridge `k`'s law, the last taking its place.
    pub(super) fn swap_remove(&mut self, k: usize) {
        for col in &mut self.columns {
            col.swap_remove(k);
        }
    }

    /// The laws in the order `order` (old indices, each once).
    pub(super) fn permute(&mut self, order: &[usize]) {
        for col in &mut self.columns {
            *col = order.iter().map(|&k| col[k]).collect();
        }
    }

    /// The number of bridges.
    pub(super) fn len(&self) -> usize {
        self.columns[REACH].len()
    }

    /// Bridge `k`'s reach r_a + r_b [m].
    pub(super) fn reach(&self, k: usize) -> f64 {
        self.columns[REACH][k]
    }

    /// The lanes of term `t` for the bridges `start..start + n` (n ≤ 4; a short group
    /// repeats its last bridge in the spare lanes).
    #[inline(always)]
    fn lanes(&self, t: usize, start: usize, n: usize) -> f64x4 {
        let col = &self.columns[t];
        match col.get(start..start + 4) {
            Some(four) if n == 4 => f64x4::from([four[0], four[1], four[2], four[3]]),
            _ => f64x4::from(std::array::from_fn::<f64, 4, _>(|l| {
                col[start + l.min(n - 1)]
            })),
        }
    }
}

/// The forces on the first particle of the bridges `start..start + ends.len()` of `laws`
/// between the particles `ends` [N] at the positions `pos`, into `out`, four bridges at a time.
/// A bridge past its rupture distance gets no force; its index is pushed to `ruptured`
/// (ascending).
fn chunk_forces(
    laws: &Laws,
    (start, ends): (usize, &[[u32; 2]]),
    pos: &[V3],
    out: &mut [V3],
    ruptured: &mut Vec<u32>,
) {
    for (g, (e4, o4)) in ends.chunks(4).zip(out.chunks_mut(4)).enumerate() {
        let (n, first) = (e4.len(), start + 4 * g);
        let lanes = |t: usize| laws.lanes(t, first, n);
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
        let s = dist - lanes(REACH);
        let gone = s.cmp_gt(lanes(RUPTURE_AT));
        let x = lanes(SCALE) * s.max(f64x4::ZERO) + lanes(SHIFT);
        // Horner's sum, highest power first (terms beyond a law's degree are zero)
        let mut p = lanes(POWER + PREPARED_DEGREE);
        for d in (0..PREPARED_DEGREE).rev() {
            p = p * x + lanes(POWER + d);
        }
        let f = lanes(OFFSET) + p.exp();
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
            ruptured.push((first + bits.trailing_zeros() as usize) as u32);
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
        out.resize(self.laws.len(), V3::zeros());
        let ruptured: Vec<Vec<u32>> = (self.ends.par_chunks(CHUNK))
            .zip(out.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, (ends, out))| {
                let mut ruptured = Vec::new();
                chunk_forces(&self.laws, (c * CHUNK, ends), &q.pos, out, &mut ruptured);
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
        let c = self.contact(q, a, b, self.bridges[k].volume, dist - self.laws.reach(k));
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
