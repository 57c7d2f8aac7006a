//! The particle–particle pass: the pair list in fixed chunks, each detecting its contacts and
//! evaluating their law four at a time into a compact contact list, and the per-particle sums
//! of those lists in ascending pair order. In a periodic sector the image pairs (i, j) — i
//! and the image of j turned by +α ([`crate::engine::sector`]) — are a second list, evaluated
//! by the same pass with j's body turned, their effects in i's frame, j's turned back.

use super::Laws;
use crate::engine::contact::{Body, Effect, History, Kinematics};
use crate::engine::particles::{Particles, V3};
use crate::engine::sector::Sector;
use crate::engine::simd::{lane3, pack3, unpack3, Lanes};
use simba::simd::{SimdPartialOrd, SimdValue};

/// Pairs per chunk of the parallel pair loop (a fixed size, so the chunks and everything in
/// them do not depend on the number of threads).
pub(super) const CHUNK: usize = 2048;

/// Four particles as the lanes of one contact body.
#[inline(always)]
fn bodies(p: &Particles, k: [usize; 4]) -> Body<Lanes> {
    let [a, b, c, d] = k;
    let s = |x: &[f64]| Lanes::from([x[a], x[b], x[c], x[d]]);
    let v = |x: &[V3]| pack3(k.map(|k| &x[k]));
    Body {
        pos: v(&p.pos),
        vel: v(&p.vel),
        omega: v(&p.omega),
        radius: s(&p.radius),
        mass: s(&p.mass),
    }
}

/// An overlap relative to the smaller radius and its pair (i, j) of particle indices.
pub(super) type PairOverlap = (f64, (u32, u32));

/// The larger overlap of `a` and `b`; `a` where they are equal (so that a fold in pair
/// order keeps the first of equal ones).
pub(super) fn larger(a: PairOverlap, b: PairOverlap) -> PairOverlap {
    if b.0 > a.0 {
        b
    } else {
        a
    }
}

/// The contacts of one chunk of [`CHUNK`] pairs.
#[derive(Debug, Clone, Default)]
pub(super) struct ChunkContacts {
    /// The pairs in contact at the last evaluation (indices within the chunk, ascending): the
    /// pair list's in-contact state, carried through rebuilds and checkpoints. Only these hold
    /// history, which is reset when a pair comes apart.
    pub(super) touching: Vec<u16>,
    /// This step's contacts in pair order: the pair (i, j) and its effect (compact: only
    /// contacts are stored, so that they stay in cache).
    pub(super) pairs: Vec<(u32, u32)>,
    pub(super) effects: Vec<Effect>,
    /// This step's contact events, in pair order: the pairs that touch now and did not in the
    /// last step (`started`, with their places in the chunk), and those that touched then and
    /// do not now (`stopped`; their history is gone with the contact).
    pub(super) started: Vec<(u32, u32)>,
    pub(super) started_at: Vec<u16>,
    pub(super) stopped: Vec<(u32, u32)>,
    /// The largest overlap of this step's contacts relative to the smaller radius (0 without)
    /// and its pair (i, j), the first of the chunk's contacts in pair order with that overlap.
    pub(super) peak: PairOverlap,
    /// The largest j of this step's contacts (0 without): a block of particles from s on
    /// takes nothing from a chunk whose contacts all have j < s (and so i < s).
    pub(super) last_j: u32,
}

impl ChunkContacts {
    /// Detects the contacts among `pairs` (with their histories `hist`) and evaluates their
    /// laws over a step `dt` [s]; with `turn`, the pairs are image pairs: j's image turned by
    /// +α meets i.
    pub(super) fn evaluate(
        &mut self,
        p: &Particles,
        laws: &Laws,
        dt: f64,
        (pairs, turn): (&[(u32, u32)], Option<&Sector>),
        hist: &mut [History],
    ) {
        // detection first, compacting the contacts without a branch per pair (a branch on the
        // outcome would be mispredicted at every other pair); then the law over the contacts
        let mut on_list = [0u16; CHUNK];
        let mut m = 0;
        for (b, word) in pairs.chunks(64).enumerate() {
            // one bit per pair of the word, then the set bits in order
            let mut bits = 0u64;
            for (e, &(i, j)) in word.iter().enumerate() {
                let (i, j) = (i as usize, j as usize);
                let reach = p.radius[i] + p.radius[j];
                let x_j = turn.map_or(p.pos[j], |s| s.turn(&p.pos[j]));
                let d2 = (p.pos[i] - x_j).norm_squared();
                bits |= u64::from((d2 < reach * reach) & (d2 > 0.0)) << e;
            }
            while bits != 0 {
                on_list[m] = (64 * b) as u16 + bits.trailing_zeros() as u16;
                m += 1;
                bits &= bits - 1;
            }
        }
        let on = &on_list[..m];
        // the events: one merge of the last step's contacts with this step's (both ascending:
        // nearly every contact persists, so its branches are predicted); a pair that stops
        // loses its history
        let (touching, stopped) = (&mut self.touching, &mut self.stopped);
        let (started, started_at) = (&mut self.started, &mut self.started_at);
        stopped.clear();
        started.clear();
        started_at.clear();
        let mut stop = |e: u16| {
            stopped.push(pairs[e as usize]);
            hist[e as usize] = History::default();
        };
        let mut a = 0;
        for &e in on {
            while a < touching.len() && touching[a] < e {
                stop(touching[a]);
                a += 1;
            }
            if a < touching.len() && touching[a] == e {
                a += 1;
            } else {
                started.push(pairs[e as usize]);
                started_at.push(e);
            }
        }
        for &e in &touching[a..] {
            stop(e);
        }
        touching.clear();
        touching.extend_from_slice(on);
        // the law four contacts at a time (a short last group repeats its last contact in the
        // spare lanes, whose results are dropped)
        self.pairs.clear();
        self.effects.clear();
        self.peak = (0.0, (0, 0));
        self.last_j = 0;
        for group in on.chunks(4) {
            let e: [usize; 4] = std::array::from_fn(|l| group[l.min(group.len() - 1)] as usize);
            let i = e.map(|e| pairs[e].0 as usize);
            let j = e.map(|e| pairs[e].1 as usize);
            let (bi, mut bj) = (bodies(p, i), bodies(p, j));
            if let Some(s) = turn {
                bj.pos = s.turn_lanes(&bj.pos);
                bj.vel = s.turn_lanes(&bj.vel);
                bj.omega = s.turn_lanes(&bj.omega);
            }
            let k = Kinematics::between(&bi, &bj);
            let rel = (k.overlap / bi.radius.simd_min(bj.radius)).into_arr();
            for (l, &r) in rel[..group.len()].iter().enumerate() {
                self.peak = larger(self.peak, (r, pairs[e[l]]));
            }
            let law = laws.pairs(i.map(|i| p.kind[i]), j.map(|j| p.kind[j]));
            let mut h = History {
                xi: pack3(e.map(|e| &hist[e].xi)),
                adhesion: Lanes::from(e.map(|e| hist[e].adhesion)),
            };
            let ef = law.evaluate(&k, &mut h, Lanes::splat(dt));
            let (xi, f) = (unpack3(&h.xi), unpack3(&ef.force));
            let (t_i, t_j) = (unpack3(&ef.torque[0]), unpack3(&ef.torque[1]));
            for (l, &e) in e.iter().enumerate().take(group.len()) {
                hist[e].xi = lane3(&xi, l);
                self.last_j = self.last_j.max(pairs[e].1);
                self.pairs.push(pairs[e]);
                self.effects.push(Effect {
                    force: lane3(&f, l),
                    torque: [lane3(&t_i, l), lane3(&t_j, l)],
                });
            }
        }
    }
}

/// Adds to the forces `f` [N] and torques `t` [N m] of particles `s..s + f.len()` their
/// contacts from `chunks`.
///
/// The block takes the contacts where one of its particles is j, then i, from the contact
/// lists in ascending pair order (every contact of a particle as j precedes those as i, since
/// j > i and the list is sorted by i), so each particle adds its contacts in ascending pair
/// order, whatever the blocks. Chunks with no contact reaching the block are skipped.
pub(super) fn add_contacts(chunks: &[ChunkContacts], s: usize, f: &mut [V3], t: &mut [V3]) {
    let e = s + f.len();
    for c in chunks.iter().filter(|c| c.last_j as usize >= s) {
        for (&(i, j), x) in c.pairs.iter().zip(&c.effects) {
            let (i, j) = (i as usize, j as usize);
            if i >= e {
                return;
            }
            if (s..e).contains(&j) {
                f[j - s] -= x.force;
                t[j - s] += x.torque[1];
            }
            if i >= s {
                f[i - s] += x.force;
                t[i - s] += x.torque[0];
            }
        }
    }
}

/// Adds to the forces `f` [N] and torques `t` [N m] of particles `s..s + f.len()` the image
/// contacts of `chunks` (pairs of i and the image of j turned by +α by `sector`; effects in
/// i's frame, so j takes the force and torque turned back by −α), in list order. Every block
/// scans the whole list (a sector's faces hold a few per cent of its contacts), so each
/// particle adds its image contacts in list order, whatever the blocks.
pub(super) fn add_image_contacts(
    chunks: &[ChunkContacts],
    sector: &Sector,
    s: usize,
    f: &mut [V3],
    t: &mut [V3],
) {
    let block = s..s + f.len();
    for c in chunks {
        for (&(i, j), x) in c.pairs.iter().zip(&c.effects) {
            let (i, j) = (i as usize, j as usize);
            if block.contains(&i) {
                f[i - s] += x.force;
                t[i - s] += x.torque[0];
            }
            if block.contains(&j) {
                f[j - s] -= sector.turn_back(&x.force);
                t[j - s] += sector.turn_back(&x.torque[1]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{add_contacts, ChunkContacts};
    use crate::engine::contact::Effect;
    use crate::engine::particles::V3;

    /// Blocks of particles take the same sums, bit for bit, as one pass over every contact in
    /// pair order, whatever the chunks they skip: contacts near the diagonal (as after a
    /// Morton sort) in three chunks, the first of which reaches no particle of the upper
    /// block, summed by blocks cut at every index.
    #[test]
    fn blocks_sum_as_one_pass_in_pair_order() {
        let n = 40usize;
        let contacts: Vec<(u32, u32)> = (0..n as u32)
            .flat_map(|i| [1, 2, 5].map(|d| (i, i + d)))
            .filter(|&(_, j)| (j as usize) < n)
            .collect();
        let effect = |k: usize| Effect {
            force: V3::new(0.1 + k as f64, 1.0 / (k + 1) as f64, -0.3 * k as f64),
            torque: [
                V3::new(k as f64, 0.5, 0.0),
                V3::new(0.0, -(k as f64).sqrt(), 1.0),
            ],
        };
        let chunks: Vec<ChunkContacts> = (contacts.chunks(30).enumerate())
            .map(|(c, pairs)| ChunkContacts {
                pairs: pairs.to_vec(),
                effects: (0..pairs.len()).map(|k| effect(30 * c + k)).collect(),
                last_j: pairs.iter().map(|p| p.1).max().unwrap(),
                ..ChunkContacts::default()
            })
            .collect();
        assert!(
            chunks[0].last_j < 20,
            "the first chunk ends below the block at 20"
        );
        let (mut f, mut t) = (vec![V3::zeros(); n], vec![V3::zeros(); n]);
        for (k, &(i, j)) in contacts.iter().enumerate() {
            let (i, j, x) = (i as usize, j as usize, effect(k));
            f[i] += x.force;
            f[j] -= x.force;
            t[i] += x.torque[0];
            t[j] += x.torque[1];
        }
        for cut in 0..n {
            let (mut fb, mut tb) = (vec![V3::zeros(); n], vec![V3::zeros(); n]);
            let (f_lo, f_hi) = fb.split_at_mut(cut);
            let (t_lo, t_hi) = tb.split_at_mut(cut);
            add_contacts(&chunks, 0, f_lo, t_lo);
            add_contacts(&chunks, cut, f_hi, t_hi);
            assert_eq!((&fb, &tb), (&f, &t), "blocks cut at {cut}");
        }
    }
}
