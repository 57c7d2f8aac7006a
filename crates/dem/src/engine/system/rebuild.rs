//! Neighbour-list rebuilds: the Morton re-sort of the particles, the cell search, contact
//! history carried over to the new list, and the mesh and wall candidates.

use super::pairs::{ChunkContacts, CHUNK};
use super::System;
use crate::engine::contact::History;
use crate::engine::neighbor::Grid;
use crate::engine::walls::Wall;
use rayon::prelude::*;

impl System {
    /// Rebuilds the pair list if some particle has `moved` skin/2 since the last build (or
    /// there is none): re-sorts particles by cell, and carries contact history over.
    pub(super) fn maybe_rebuild(&mut self, moved: bool) {
        let n = self.particles.len();
        let still_valid = self.valid && self.reference.len() == n && !moved;
        if still_valid {
            // the particles are within skin/2 of where the lists were built: a mesh that has
            // moved skin/2 gets new candidates for those positions (a particle then moves
            // < skin/2 and the mesh < skin/2, so a triangle beyond r + skin cannot be reached)
            let mut moved = false;
            for w in &mut self.walls {
                if let Wall::Mesh(m) = &mut w.wall {
                    if m.needs_rebuild(self.skin, n) {
                        m.build_candidates(&self.reference, &self.particles.radius, self.skin);
                        moved = true;
                    }
                }
            }
            if moved {
                self.index_walls();
                self.stats.mesh_rebuilds += 1;
            }
            return;
        }
        let p = &mut self.particles;
        let r_max = p.radius.iter().copied().fold(0.0, f64::max);
        let grid = Grid::new(&p.pos, 2.0 * r_max + self.skin);
        // sort by cell in Morton order (stable: ties keep their order)
        let keys: Vec<u64> = p.pos.par_iter().map(|x| grid.order(x)).collect();
        let mut perm: Vec<usize> = (0..p.len()).collect();
        perm.par_sort_by_key(|&k| keys[k]);
        p.permute(&perm);
        self.wall_history = perm
            .iter()
            .map(|&k| std::mem::take(&mut self.wall_history[k]))
            .collect();
        // the old pairs index the particles in the order before `perm`: their history moves to
        // the same pairs in the new order (both lists sorted, merged in one pass)
        let new_pairs = grid.pairs(&p.pos, &p.radius, self.skin);
        let mut inv = vec![0u32; perm.len()];
        for (k, &o) in perm.iter().enumerate() {
            inv[o] = k as u32;
        }
        // the pairs in contact (the chunks' in-contact state), with their history
        let mut old: Vec<((u32, u32), History)> = (self.chunks.par_iter().enumerate())
            .flat_map_iter(|(c, chunk)| {
                let (pairs, hist, inv) = (&self.pairs, &self.pair_history, &inv);
                chunk.touching.iter().map(move |&e| {
                    let k = c * CHUNK + e as usize;
                    let (i, j) = pairs[k];
                    let (a, b) = (inv[i as usize], inv[j as usize]);
                    let h = hist[k];
                    if a < b {
                        ((a, b), h)
                    } else {
                        ((b, a), History { xi: -h.xi, ..h })
                    }
                })
            })
            .collect();
        old.par_sort_unstable_by_key(|e| e.0);
        self.pair_history = vec![History::default(); new_pairs.len()];
        let mut in_contact = vec![false; new_pairs.len()];
        self.pair_history
            .par_chunks_mut(CHUNK)
            .zip(in_contact.par_chunks_mut(CHUNK))
            .zip(new_pairs.par_chunks(CHUNK))
            .for_each(|((hist, on), pairs)| {
                let mut a = old.partition_point(|e| e.0 < pairs[0]);
                for ((h, on), pair) in hist.iter_mut().zip(on).zip(pairs) {
                    while a < old.len() && old[a].0 < *pair {
                        a += 1;
                    }
                    if a < old.len() && old[a].0 == *pair {
                        *h = old[a].1;
                        *on = true;
                    }
                }
            });
        self.pairs = new_pairs;
        for w in &mut self.walls {
            if let Wall::Mesh(m) = &mut w.wall {
                m.build_candidates(&p.pos, &p.radius, self.skin);
            }
        }
        self.reference = p.pos.clone();
        self.index_pairs(&in_contact);
        self.index_walls();
        self.valid = true;
        self.stats.rebuilds += 1;
    }

    /// The per-chunk contact lists from the pairs' in-contact state `in_contact` (one flag per
    /// pair of the list): the contacts of the last step, whose ends are this step's events.
    pub(super) fn index_pairs(&mut self, in_contact: &[bool]) {
        self.chunks = in_contact
            .par_chunks(CHUNK)
            .map(|on| ChunkContacts {
                touching: (0..on.len() as u16).filter(|&e| on[e as usize]).collect(),
                ..ChunkContacts::default()
            })
            .collect();
    }

    /// The pairs' in-contact state, one flag per pair of the list.
    pub(super) fn in_contact(&self) -> Vec<bool> {
        let mut on = vec![false; self.pairs.len()];
        for (c, chunk) in self.chunks.iter().enumerate() {
            for &e in &chunk.touching {
                on[c * CHUNK + e as usize] = true;
            }
        }
        on
    }

    /// The walls each particle may touch before it has moved skin/2 from its position at the
    /// last rebuild.
    pub(super) fn index_walls(&mut self) {
        let (p, walls, skin) = (&self.particles, &self.walls, self.skin);
        self.near_walls = self
            .reference
            .par_iter()
            .enumerate()
            .map(|(k, x)| {
                walls.iter().enumerate().fold(0u32, |m, (w, e)| {
                    if e.wall.near(k, *x, p.radius[k], skin) {
                        m | 1 << w.min(31)
                    } else {
                        m
                    }
                })
            })
            .collect();
    }
}
