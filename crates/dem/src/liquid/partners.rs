//! The bridge partners of each particle: the ids it has a living bridge with, by its index
//! in the system's arrays, which the formation test reads for every fresh contact.
//!
//! Each particle has a fixed row of [`ROW`] ids, read in one access, in the order the fresh
//! contacts come (their particles' index order); a particle with more partners keeps the
//! rest in a set by particle id, read only when its row is full. In the benchmark's bed
//! (~420 fresh contacts a step, 3.8 bridges a particle on average) the rows replace a list
//! per particle, each in an allocation of its own: formation then took 32–39 µs a step on one
//! thread against 97–125 µs with lists by particle id (`meniscus bench dem --wet`, three
//! alternating runs).

use std::collections::BTreeSet;

/// Ids a particle keeps in its row.
const ROW: usize = 8;

/// An unused place in a row (particle ids are below it).
const EMPTY: u32 = u32::MAX;

/// The partners of every particle (see the module docs).
#[derive(Debug, Clone, Default)]
pub(super) struct Partners {
    /// By particle index: its first partners' ids, from the front, then [`EMPTY`].
    rows: Vec<[u32; ROW]>,
    /// (particle id, partner id) of the partners beyond a full row.
    spill: BTreeSet<(u32, u32)>,
    /// Scratch of [`Partners::permute`].
    spare: Vec<[u32; ROW]>,
}

impl Partners {
    /// `n` particles without partners.
    pub(super) fn new(n: usize) -> Self {
        Self {
            rows: vec![[EMPTY; ROW]; n],
            ..Self::default()
        }
    }

    /// Whether the particle at index `a`, of id `id`, has a bridge with the particle of id
    /// `partner`.
    #[inline]
    pub(super) fn has(&self, a: usize, id: u32, partner: u32) -> bool {
        let row = &self.rows[a];
        row.contains(&partner) || (row[ROW - 1] != EMPTY && self.spill.contains(&(id, partner)))
    }

    /// Notes the bridge of the particle at index `a`, of id `id`, with `partner` (an id).
    pub(super) fn add(&mut self, a: usize, id: u32, partner: u32) {
        let row = &mut self.rows[a];
        match row.iter().position(|&x| x == EMPTY) {
            Some(k) => row[k] = partner,
            None => {
                self.spill.insert((id, partner));
            }
        }
    }

    /// Forgets the bridge of the particle at index `a`, of id `id`, with `partner`; its row
    /// stays packed from the front (refilled from the spill where it has more).
    pub(super) fn remove(&mut self, a: usize, id: u32, partner: u32) {
        let row = &mut self.rows[a];
        let Some(k) = row.iter().position(|&x| x == partner) else {
            self.spill.remove(&(id, partner));
            return;
        };
        let more = self.spill.range((id, 0)..=(id, EMPTY)).next().copied();
        if let Some(moved) = more {
            self.spill.remove(&moved);
            row[k] = moved.1;
        } else {
            let last = row.iter().rposition(|&x| x != EMPTY).unwrap_or(k);
            row[k] = row[last];
            row[last] = EMPTY;
        }
    }

    /// After a re-sort of the particles: `old[i]` is the old index of the particle now at
    /// index i (the spill is by id, so it stays).
    pub(super) fn permute(&mut self, old: impl Iterator<Item = usize>) {
        self.spare.clear();
        self.spare.extend(old.map(|o| self.rows[o]));
        std::mem::swap(&mut self.rows, &mut self.spare);
    }
}

#[cfg(test)]
mod tests {
    use super::{Partners, ROW};
    use std::collections::BTreeSet;

    /// Against a plain set of (id, partner id): random additions and removals among 5
    /// particles (so that rows fill and spill, up to 19 partners each), a re-sort every 50
    /// operations, and after each operation every query agrees with the set.
    #[test]
    fn partners_answer_as_a_set_of_pairs() {
        let n = 5usize;
        let mut ids: Vec<u32> = (0..n as u32).collect(); // id of the particle at each index
        let mut partners = Partners::new(n);
        let mut truth = BTreeSet::new();
        let mut seed = 99u64;
        let mut draw = |m: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % m
        };
        let index = |ids: &[u32], id: u32| ids.iter().position(|&x| x == id).unwrap();
        let mut most = 0;
        for op in 0..4000 {
            let id = draw(n as u64) as u32;
            let partner = 100 + draw(20) as u32;
            let a = index(&ids, id);
            if truth.contains(&(id, partner)) {
                if draw(3) > 0 {
                    partners.remove(a, id, partner);
                    truth.remove(&(id, partner));
                }
            } else if draw(4) > 0 {
                partners.add(a, id, partner);
                truth.insert((id, partner));
            }
            if op % 50 == 49 {
                // a re-sort: index i now holds the particle at old index perm[i]
                let perm = [3, 0, 4, 1, 2];
                partners.permute(perm.iter().copied());
                ids = perm.iter().map(|&o| ids[o]).collect();
            }
            for (a, &id) in ids.iter().enumerate() {
                most = most.max(truth.range((id, 0)..=(id, u32::MAX)).count());
                for partner in 100..120 {
                    let want = truth.contains(&(id, partner));
                    assert_eq!(
                        partners.has(a, id, partner),
                        want,
                        "op {op}: {id}–{partner}"
                    );
                }
            }
        }
        assert!(most > ROW + 4, "the rows spilled ({most} partners at most)");
    }
}
