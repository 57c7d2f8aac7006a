//! The force pass of the particle–particle bridges: each bridge's law kept where the pass
//! reads it (the reach, the rupture distance and the prepared force in SI units, up to eleven
//! numbers, one array per term, beside the particles' indices), evaluated four bridges at a
//! time in SIMD lanes in fixed chunks (the capillary force along the line of centres, Eq. 7:
//! F = F*·γ·r_ij with S = 0 while the particles overlap), then added to each particle in list
//! order, blocks of particles in parallel. In a step it reads only the bridges the liquid
//! evaluates itself, the first part of the list (those whose particles touch pull through the
//! contact law, see the parent module).
//!
//! The laws are a structure of arrays, not an array of structs: a group of four bridges then
//! reads each term in one load from one sequential stream (several times faster than
//! gathering structs lane by lane: `docs/performance.md`).
//!
//! The pass reads the coefficients up to the highest degree among the living bridges' laws,
//! not to [`PREPARED_DEGREE`]: the laws of Mikami et al., Soulié et al. and the paper's Eq. 15
//! are of degree 1, and with them the pass loads 7 terms a bridge instead of 11. Nor does it
//! read the shift column while no living law has a shift (those three laws have none; the
//! link-polynomial fits have one): 6 terms a bridge.
//!
//! A bridge whose model has no prepared form ([`bridge_models::PreparedForce`]: the tabulated
//! solver, Willett's and the toroidal forms) gets its force from the model itself, in the same
//! chunk, after the lanes.

use super::Liquid;
use crate::engine::particles::{Particles, V3};
use crate::engine::sector::Sector;
use bridge_models::{Contact, PreparedForce, PREPARED_DEGREE};
use rayon::prelude::*;
use wide::{f64x4, CmpGt};

/// Bridges per chunk of the parallel pass (a fixed size, a multiple of the four lanes, so the
/// chunks, and the order of the ruptures found in them, do not depend on the number of
/// threads).
const CHUNK: usize = 1024;

/// Bridges per group of [`add_forces`] (a divisor of [`CHUNK`]): each group's [`Span`] is
/// kept, and a block of particles skips the groups it does not meet.
pub(super) const GROUP: usize = 128;

/// The least and the largest particle index among the bridges of one group of [`GROUP`]:
/// a block of particles outside it takes nothing from the group.
pub(super) type Span = [u32; 2];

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
    /// The highest degree of P among the laws pushed since the list was made: the pass
    /// reads no column beyond it (they hold zeros), so Mikami's, Soulié's and the paper's
    /// laws (degree 1) cost 7 loads a bridge, not 11.
    degree: usize,
    /// Whether a law pushed since the list was made has a shift: without, the pass reads
    /// no shift column (it holds zeros, and x + 0 is x), so those laws cost 6 loads.
    shifted: bool,
}

/// F = offset + exp(P(scale·s⁺ + shift)) [N] in four lanes, `term(t)` giving the lanes of
/// column t and `s_plus` the separations max(s, 0) [m]; Horner's sum to the power `degree`
/// (terms beyond a law's own degree are zero: skipping them adds no term, so changes no bit),
/// the shift added only if `shifted` (adding a zero shift changes no bit either).
#[inline(always)]
fn law_force(
    term: impl Fn(usize) -> f64x4,
    s_plus: f64x4,
    (degree, shifted): (usize, bool),
) -> f64x4 {
    let scaled = term(SCALE) * s_plus;
    let x = if shifted {
        scaled + term(SHIFT)
    } else {
        scaled
    };
    let mut p = term(POWER + degree);
    for d in (0..degree).rev() {
        p = p * x + term(POWER + d);
    }
    term(OFFSET) + p.exp()
}

impl Laws {
    /// Appends the law of a bridge with reach r_a + r_b [m], rupture distance S_B·r_ij [m] and
    /// prepared force `law` [N at s in m] (`None`: no prepared form).
    pub(super) fn push(&mut self, reach: f64, rupture_at: f64, law: Option<PreparedForce>) {
        let (offset, scale, shift, c) =
            law.map_or((-1.0, 0.0, 0.0, [0.0; PREPARED_DEGREE + 1]), |l| l.terms());
        self.degree = self.degree.max(law.map_or(0, |l| l.degree()));
        self.shifted |= shift != 0.0;
        let head = [reach, rupture_at, scale, shift, offset];
        for (col, v) in self.columns.iter_mut().zip(head.iter().chain(&c)) {
            col.push(*v);
        }
    }

    /// Swaps the laws of bridges `i` and `j`.
    pub(super) fn swap(&mut self, i: usize, j: usize) {
        for col in &mut self.columns {
            col.swap(i, j);
        }
    }

    /// Removes the last bridge's law.
    pub(super) fn pop(&mut self) {
        for col in &mut self.columns {
            col.pop();
        }
    }

    /// The laws in the order `order` (old indices, each once), each column through `spare`
    /// and back, so that the columns keep their capacity (see `ResortBuffers`).
    pub(super) fn permute(&mut self, order: &[usize], spare: &mut Vec<f64>) {
        for col in &mut self.columns {
            spare.clear();
            spare.extend(order.iter().map(|&k| col[k]));
            std::mem::swap(col, spare);
        }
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

/// The bridges' turns and the sector of a periodic sector's liquid where some bridge passes
/// through a face (`None`: no bridge does, and the pass reads no turns).
pub(super) type Turns<'a> = Option<(&'a [i8], &'a Sector)>;

/// The vectors from the first to the second particle of four bridges [m] at the positions
/// `pos` (`far(l)`: lane l's second particle as its bridge meets it), by coordinate, and
/// their lengths. (Written out lane by lane: `[T; 4]::map` was not inlined here, and its
/// results made a round trip through the stack, the hottest load of this pass in a profile.)
#[inline(always)]
fn spans(pos: &[V3], e: [[u32; 2]; 4], far: impl Fn(usize) -> V3) -> ([f64x4; 3], f64x4) {
    let d = |l: usize| far(l) - pos[e[l][0] as usize];
    let (d0, d1, d2, d3) = (d(0), d(1), d(2), d(3));
    let dx = f64x4::from([d0.x, d1.x, d2.x, d3.x]);
    let dy = f64x4::from([d0.y, d1.y, d2.y, d3.y]);
    let dz = f64x4::from([d0.z, d1.z, d2.z, d3.z]);
    ([dx, dy, dz], (dx * dx + dy * dy + dz * dz).sqrt())
}

/// Writes the force `per_m`·d [N] of lane l to `out(l)` for the lanes below `n`.
#[inline(always)]
fn write(d: [f64x4; 3], per_m: f64x4, n: usize, mut out: impl FnMut(usize, V3)) {
    let (fx, fy, fz) = (
        (d[0] * per_m).to_array(),
        (d[1] * per_m).to_array(),
        (d[2] * per_m).to_array(),
    );
    for l in 0..n {
        out(l, V3::new(fx[l], fy[l], fz[l]));
    }
}

/// The forces on the first particle of the bridges `start..start + ends.len()` of `laws`
/// between the particles `ends` [N] at the positions `pos`, into `out`, four bridges at a time.
/// A bridge past its rupture distance gets no force; its index is pushed to `ruptured`
/// (ascending).
fn chunk_forces(
    laws: &Laws,
    (start, ends, turns): (usize, &[[u32; 2]], Turns),
    pos: &[V3],
    out: &mut [V3],
    ruptured: &mut Vec<u32>,
) {
    for (g, (e4, o4)) in ends.chunks(4).zip(out.chunks_mut(4)).enumerate() {
        let (n, first) = (e4.len(), start + 4 * g);
        let lanes = |t: usize| laws.lanes(t, first, n);
        let e = |l: usize| e4[l.min(n - 1)];
        let far = |l: usize| {
            let x = pos[e(l)[1] as usize];
            match turns.map(|(t, s)| (t[first + l.min(n - 1)], s)) {
                Some((t, s)) if t != 0 => s.turn_by(&x, i32::from(t)),
                _ => x,
            }
        };
        let (d, dist) = spans(pos, [e(0), e(1), e(2), e(3)], far);
        let s = dist - lanes(REACH);
        let gone = s.cmp_gt(lanes(RUPTURE_AT));
        let f = law_force(lanes, s.max(f64x4::ZERO), (laws.degree, laws.shifted));
        let per_m = gone.blend(f64x4::ZERO, f / dist);
        write(d, per_m, n, |l, f| o4[l] = f);
        let mut bits = gone.move_mask() as u32 & ((1 << n) - 1);
        while bits != 0 {
            ruptured.push((first + bits.trailing_zeros() as usize) as u32);
            bits &= bits - 1;
        }
    }
}

impl Liquid {
    /// The force of the first `n` living bridges on their first particle at the positions of
    /// `q` [N], into `out` (in list order; the second particle takes the opposite), the
    /// [`Span`] of each group of [`GROUP`] bridges into `spans`, and the bridges past their
    /// rupture distance (their list indices, ascending; they get no force). Chunks in
    /// parallel.
    pub(super) fn bridge_forces(
        &self,
        q: &Particles,
        n: usize,
        out: &mut Vec<V3>,
        spans: &mut Vec<Span>,
    ) -> Vec<u32> {
        out.resize(n, V3::zeros());
        let turns = self.images();
        let parts: Vec<(Vec<u32>, Vec<Span>)> = (self.ends[..n].par_chunks(CHUNK))
            .zip(out.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, (ends, out))| {
                let mut ruptured = Vec::new();
                let list = (c * CHUNK, ends, turns);
                chunk_forces(&self.laws, list, &q.pos, out, &mut ruptured);
                if self.general > 0 {
                    for (k, o) in out.iter_mut().enumerate() {
                        let k = c * CHUNK + k;
                        if !self.bridges[k].prepared && !ruptured.contains(&(k as u32)) {
                            *o = self.model_force(q, k);
                        }
                    }
                }
                let span = |g: &[[u32; 2]]| {
                    (g.iter().flatten()).fold([u32::MAX, 0], |[lo, hi], &k| [lo.min(k), hi.max(k)])
                };
                (ruptured, ends.chunks(GROUP).map(span).collect())
            })
            .collect();
        spans.clear();
        spans.extend(parts.iter().flat_map(|p| p.1.iter().copied()));
        parts.into_iter().flat_map(|p| p.0).collect()
    }

    /// Bridge `k`'s particles (indices), the vector between them (first to second, as the
    /// bridge meets it) [m], its
    /// length [m], and its model contact there (oriented as the model's i, with r_ij [m] and
    /// whether the orientation swapped them).
    fn state(&self, q: &Particles, k: usize) -> ([usize; 2], V3, f64, (Contact, f64, bool)) {
        let [a, b] = self.ends[k].map(|k| k as usize);
        let d = self.far_end(q, k) - q.pos[a];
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
/// the opposite, turned back by its bridge's turn in a sector, `turns`) to the particles'
/// `force` [N]: blocks of `size` particles in parallel, each
/// scanning the groups of [`GROUP`] bridges whose [`Span`] (`spans`) meets it and adding
/// what falls in it, so that every particle adds its bridges in list order, whatever the
/// blocks (the same sums as one pass in list order).
///
/// The bridges are in their particles' memory order (but those formed since the last
/// re-sort), yet a bridge's two particles can lie thousands apart in memory (Morton order
/// jumps between neighbouring cells), so the spans are wide: in the benchmark's bed after
/// 120 wet steps (189 groups) they were 300–6,200 of the 20,000 particles wide, and of two
/// blocks the lower read 103 groups, the upper 117 (spans of whole chunks of [`CHUNK`]:
/// 1,400–20,000 wide, the upper block reading 18 of 24 chunks; before spans, each block read
/// all of them).
pub(super) fn add_forces(
    (ends, turns): (&[[u32; 2]], Turns),
    forces: &[V3],
    spans: &[Span],
    size: usize,
    force: &mut [V3],
) {
    force
        .par_chunks_mut(size)
        .enumerate()
        .for_each(|(block, out)| {
            let s = block * size;
            let block = s..s + out.len();
            let groups = ends.chunks(GROUP).zip(forces.chunks(GROUP)).zip(spans);
            for (g, ((ends, forces), &[lo, hi])) in groups.enumerate() {
                if (hi as usize) < s || lo as usize >= block.end {
                    continue;
                }
                for (e, (&[a, b], f)) in ends.iter().zip(forces).enumerate() {
                    let (a, b) = (a as usize, b as usize);
                    if block.contains(&a) {
                        out[a - s] += f;
                    }
                    if block.contains(&b) {
                        out[b - s] -= match turns.map(|(t, s)| (t[g * GROUP + e], s)) {
                            Some((t, s)) if t != 0 => s.turn_by(f, -i32::from(t)),
                            _ => *f,
                        };
                    }
                }
            }
        });
}

#[cfg(test)]
mod tests {
    use super::{add_forces, chunk_forces, Laws, GROUP, PREPARED_DEGREE};
    use crate::engine::particles::V3;
    use bridge_models::PreparedForce;

    /// Blocks of particles add the same sums, bit for bit, as one pass over the bridges in
    /// list order, whatever the blocks' size (every size from 1 to all the particles, on 2
    /// threads): bridges in their particles' memory order, then a tail of bridges formed
    /// since (any two particles), as after formations.
    #[test]
    fn blocks_add_bridge_forces_as_one_pass_in_list_order() {
        let n = 1500u32;
        let mut ends: Vec<[u32; 2]> = (0..n)
            .flat_map(|i| [1, 3, 8].map(|d| [i, i + d]))
            .filter(|e| e[1] < n)
            .collect();
        let mut k = 7u64;
        for _ in 0..200 {
            k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let (a, b) = ((k >> 33) as u32 % n, (k >> 13) as u32 % n);
            if a != b {
                ends.push([a, b]);
            }
        }
        let forces: Vec<V3> = (0..ends.len())
            .map(|k| V3::new(1.0 / (k + 1) as f64, 0.3 * k as f64, -(k as f64).sqrt()))
            .collect();
        let spans: Vec<[u32; 2]> = (ends.chunks(GROUP))
            .map(|c| {
                let all: Vec<u32> = c.iter().flatten().copied().collect();
                [*all.iter().min().unwrap(), *all.iter().max().unwrap()]
            })
            .collect();
        let mut one_pass = vec![V3::zeros(); n as usize];
        for (&[a, b], f) in ends.iter().zip(&forces) {
            one_pass[a as usize] += f;
            one_pass[b as usize] -= f;
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        for size in 1..=n as usize {
            let mut blocks = vec![V3::zeros(); n as usize];
            pool.install(|| add_forces((&ends, None), &forces, &spans, size, &mut blocks));
            assert_eq!(blocks, one_pass, "blocks of {size}");
        }
    }

    /// The forces of `ends` at `pos` under `laws` (none of them past its rupture distance).
    fn forces_of(laws: &Laws, ends: &[[u32; 2]], pos: &[V3]) -> Vec<V3> {
        let (mut out, mut ruptured) = (vec![V3::zeros(); ends.len()], Vec::new());
        chunk_forces(laws, (0, ends, None), pos, &mut out, &mut ruptured);
        assert!(ruptured.is_empty());
        out
    }

    /// Each force is its prepared law, evaluated by [`PreparedForce::eval`] at the pair's
    /// surface separation (reach 2 mm), along the line of centres: the SIMD exp against the
    /// scalar one differ by a few ulps, so 1e-14 relative.
    fn assert_laws_hold(forces: &[V3], prepared: &[PreparedForce], pos: &[V3]) {
        for (k, f) in forces.iter().enumerate() {
            let d = pos[k + 1] - pos[k];
            let expected = prepared[k].eval((d.norm() - 2e-3).max(0.0));
            assert!(
                (f.norm() / expected - 1.0).abs() < 1e-14,
                "{k}: {} {expected}",
                f.norm()
            );
            assert!((f.normalize() - d.normalize()).norm() < 1e-14);
        }
    }

    /// Nine particles in a row, 2.05 mm apart (reach 2 mm: every pair stretched by 50 µm,
    /// some a little more), and the eight bridges between neighbours.
    fn row() -> (Vec<V3>, Vec<[u32; 2]>) {
        let pos: Vec<V3> = (0..9)
            .map(|k| V3::new(2.05e-3 * k as f64, 1e-5 * (k % 3) as f64, 0.0))
            .collect();
        (pos, (0..8).map(|k| [k, k + 1]).collect())
    }

    /// The list of `n` laws `law(k)` (dimensionless), each in units of r_ij = 1 mm and
    /// γ·r_ij = 2e-3 N, with reach 2 mm and rupture distance 1 mm; and the laws themselves.
    fn laws_of(
        n: usize,
        law: impl Fn(usize) -> Option<PreparedForce>,
    ) -> (Laws, Vec<PreparedForce>) {
        let mut laws = Laws::default();
        let prepared: Vec<PreparedForce> = (0..n)
            .map(|k| law(k).unwrap().in_units(1e-3, 2e-3))
            .collect();
        for &l in &prepared {
            laws.push(2e-3, 1e-3, Some(l));
        }
        (laws, prepared)
    }

    /// Reading a list of degree-1 laws without shifts to the highest degree (zeros beyond
    /// each law's own) and with their (zero) shifts gives the same forces, bit for bit, as
    /// reading them to degree 1 without; and each force is the prepared law itself,
    /// F = offset + exp(c₀ + c₁·scale·s), along the line of centres.
    #[test]
    fn reading_past_the_laws_degree_or_a_zero_shift_changes_no_bit() {
        let (pos, ends) = row();
        let (laws, prepared) = laws_of(ends.len(), |k| {
            PreparedForce::new(1e-4 * k as f64, 1.0, 0.0, &[-7.0 - 0.1 * k as f64, -900.0])
        });
        assert_eq!((laws.degree, laws.shifted), (1, false));
        let to_one = forces_of(&laws, &ends, &pos);
        let mut to_five = laws.clone();
        (to_five.degree, to_five.shifted) = (PREPARED_DEGREE, true);
        assert_eq!(forces_of(&to_five, &ends, &pos), to_one);
        assert_laws_hold(&to_one, &prepared, &pos);
    }

    /// Laws with shifts (the link-polynomial fits' form, degree 3) among laws without: the
    /// list reads the shifts, and every force is still its own law.
    #[test]
    fn shifted_laws_are_read_with_their_shift() {
        let (pos, ends) = row();
        let (laws, prepared) = laws_of(ends.len(), |k| {
            if k % 2 == 0 {
                PreparedForce::new(0.0, 2.0, 0.0, &[-7.0, -900.0])
            } else {
                let c = [-7.0, -0.5, 0.2, -0.01 * k as f64];
                PreparedForce::new(0.0, 2.0, -1.0 + 0.1 * k as f64, &c)
            }
        });
        assert_eq!((laws.degree, laws.shifted), (3, true));
        assert_laws_hold(&forces_of(&laws, &ends, &pos), &prepared, &pos);
    }
}
