//! The bridge partners of each particle: the ids it has a living bridge with, by the
//! particle's index in the system's arrays, and where each bridge is in the bridge list. The
//! formation test reads them for every fresh contact, and a pair that parts finds its bridge
//! through them.
//!
//! Each particle has a fixed row of [`ROW`] ids, read in one access, in the order the fresh
//! contacts come (their particles' index order); a particle with more partners keeps the
//! rest in a map by particle id, read only when its row is full. The rows replace a list per
//! particle, each in an allocation of its own (a third of the formation's cost:
//! `docs/performance.md`).
//!
//! Beside each id the row keeps the bridge's handle, fixed while it lives, and a table gives
//! each handle's place in the bridge list: a re-sort of the list then rewrites that table in
//! one pass, not two row entries a bridge. Handles are a bookkeeping device, not state: which
//! bridge gets which number changes nothing in a run.

use std::collections::BTreeMap;

/// Ids a particle keeps in its row.
const ROW: usize = 8;

/// An unused place in a row (particle ids are below it).
const EMPTY: u32 = u32::MAX;

/// The partners of every particle (see the module docs).
#[derive(Debug, Clone, Default)]
pub(super) struct Partners {
    /// By particle index: its first partners' ids, from the front, then [`EMPTY`]; and the
    /// handles of those bridges.
    rows: Vec<[u32; ROW]>,
    handles: Vec<[u32; ROW]>,
    /// (particle id, partner id) → handle, of the partners beyond a full row.
    spill: BTreeMap<(u32, u32), u32>,
    /// The place in the bridge list of each handle's bridge, and the handles free for reuse.
    place: Vec<u32>,
    free: Vec<u32>,
    /// Scratch of [`Partners::permute`].
    spare: Vec<[u32; ROW]>,
}

impl Partners {
    /// `n` particles without partners.
    pub(super) fn new(n: usize) -> Self {
        Self {
            rows: vec![[EMPTY; ROW]; n],
            handles: vec![[EMPTY; ROW]; n],
            ..Self::default()
        }
    }

    /// The place in the bridge list of the bridge between the particle at index `a`, of id
    /// `id`, and the particle of id `partner`, if they have one.
    #[inline]
    pub(super) fn find(&self, a: usize, id: u32, partner: u32) -> Option<u32> {
        let row = &self.rows[a];
        let handle = match row.iter().position(|&x| x == partner) {
            Some(k) => Some(self.handles[a][k]),
            None if row[ROW - 1] != EMPTY => self.spill.get(&(id, partner)).copied(),
            None => None,
        };
        handle.map(|h| self.place[h as usize])
    }

    /// Notes a bridge at `place` in the list between the particles at indices `ends` of ids
    /// `ids`; returns its handle.
    pub(super) fn add(&mut self, ends: [usize; 2], ids: [u32; 2], place: u32) -> u32 {
        let h = self.free.pop().unwrap_or(self.place.len() as u32);
        match self.place.get_mut(h as usize) {
            Some(p) => *p = place,
            None => self.place.push(place),
        }
        for (a, (id, partner)) in [(ends[0], (ids[0], ids[1])), (ends[1], (ids[1], ids[0]))] {
            let row = &mut self.rows[a];
            match row.iter().position(|&x| x == EMPTY) {
                Some(k) => (row[k], self.handles[a][k]) = (partner, h),
                None => {
                    self.spill.insert((id, partner), h);
                }
            }
        }
        h
    }

    /// The place in the bridge list of the bridge of handle `h`.
    #[inline]
    pub(super) fn place(&self, h: u32) -> usize {
        self.place[h as usize] as usize
    }

    /// The bridge of handle `h` is now at `place` in the list.
    #[inline]
    pub(super) fn moved(&mut self, h: u32, place: u32) {
        self.place[h as usize] = place;
    }

    /// Forgets the bridge of handle `h` between the particles at indices `ends` of ids `ids`;
    /// their rows stay packed from the front (refilled from the spill where they have more).
    pub(super) fn remove(&mut self, ends: [usize; 2], ids: [u32; 2], h: u32) {
        self.free.push(h);
        for (a, (id, partner)) in [(ends[0], (ids[0], ids[1])), (ends[1], (ids[1], ids[0]))] {
            let (row, handles) = (&mut self.rows[a], &mut self.handles[a]);
            let Some(k) = row.iter().position(|&x| x == partner) else {
                self.spill.remove(&(id, partner));
                continue;
            };
            let more = self.spill.range((id, 0)..=(id, EMPTY)).next();
            if let Some((&moved, &handle)) = more {
                self.spill.remove(&moved);
                (row[k], handles[k]) = (moved.1, handle);
            } else {
                let last = row.iter().rposition(|&x| x != EMPTY).unwrap_or(k);
                (row[k], handles[k]) = (row[last], handles[last]);
                (row[last], handles[last]) = (EMPTY, EMPTY);
            }
        }
    }

    /// After a re-sort of the particles: `old[i]` is the old index of the particle now at
    /// index i (the spill is by id, so it stays).
    pub(super) fn permute(&mut self, old: impl Iterator<Item = usize> + Clone) {
        for rows in [&mut self.rows, &mut self.handles] {
            self.spare.clear();
            self.spare.extend(old.clone().map(|o| rows[o]));
            std::mem::swap(rows, &mut self.spare);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Partners, ROW};
    use std::collections::BTreeMap;

    /// Against a plain map of pairs of ids to places: random bridges formed, moved and
    /// removed among 6 particles (so that rows fill and spill, up to 19 partners each; handles
    /// are reused), a re-sort every 50 operations, and after each operation every query, from
    /// either particle, agrees with the map.
    #[test]
    fn partners_answer_as_a_map_of_pairs() {
        let n = 6usize;
        let mut ids: Vec<u32> = (0..n as u32).collect(); // id of the particle at each index
        let mut partners = Partners::new(n + 20);
        let mut truth: BTreeMap<(u32, u32), (u32, u32)> = BTreeMap::new(); // → (place, handle)
        let mut seed = 99u64;
        let mut draw = |m: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % m
        };
        // particles 0..n move in memory; partners n..n + 20 (ids 100..) stay at index n + k
        let index = |ids: &[u32], id: u32| match id {
            100.. => n + (id - 100) as usize,
            _ => ids.iter().position(|&x| x == id).unwrap(),
        };
        let mut most = 0;
        for op in 0..6000 {
            let key = (draw(n as u64) as u32, 100 + draw(20) as u32);
            let place = draw(1000) as u32;
            let ends = [index(&ids, key.0), index(&ids, key.1)];
            let idv = [key.0, key.1];
            if let Some(&(_, h)) = truth.get(&key) {
                match draw(3) {
                    0 => {}
                    1 => {
                        partners.moved(h, place);
                        truth.insert(key, (place, h));
                    }
                    _ => {
                        partners.remove(ends, idv, h);
                        truth.remove(&key);
                    }
                }
            } else if draw(4) > 0 {
                let h = partners.add(ends, idv, place);
                truth.insert(key, (place, h));
            }
            if op % 50 == 49 {
                // a re-sort: index i now holds the particle at old index perm[i]
                let perm = [3, 0, 4, 1, 5, 2];
                let old = perm.iter().copied().chain(n..n + 20);
                partners.permute(old);
                ids = perm.iter().map(|&o| ids[o]).collect();
            }
            for (a, &id) in ids.iter().enumerate() {
                most = most.max(truth.range((id, 0)..=(id, u32::MAX)).count());
                for partner in 100..120 {
                    let want = truth.get(&(id, partner)).map(|t| t.0);
                    assert_eq!(
                        partners.find(a, id, partner),
                        want,
                        "op {op}: {id}–{partner}"
                    );
                    let b = index(&ids, partner);
                    assert_eq!(
                        partners.find(b, partner, id),
                        want,
                        "op {op}: {partner}–{id}"
                    );
                }
            }
        }
        assert!(most > ROW + 4, "the rows spilled ({most} partners at most)");
    }
}
