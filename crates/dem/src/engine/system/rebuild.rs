//! Neighbour-list rebuilds: in a periodic sector the particles that crossed a face turned back
//! into it, the Morton re-sort of the particles, the cell search (and the image search through
//! the faces), contact history carried over to the new lists, and the mesh and wall
//! candidates.

use super::pairs::{ChunkContacts, CHUNK};
use super::{System, WallEntry};
use crate::engine::contact::History;
use crate::engine::neighbor::{image_pairs, Grid};
use crate::engine::sector::Sector;
use crate::engine::walls::Wall;
use rayon::prelude::*;

/// A contact carried over a rebuild: its pair (i, j) of new indices and its history (the
/// spring in i's frame).
type Carried = ((u32, u32), History);

/// For each wall, the triangle each of its triangles becomes turned by +α (meshes in a
/// sector; `None` for the rest).
///
/// # Errors
/// When a mesh lacks the sector's symmetry ([`crate::engine::walls::Mesh::turn_map`]).
pub(super) fn mesh_turns(
    walls: &[WallEntry],
    sector: Option<&Sector>,
) -> crate::Result<Vec<Option<Vec<u32>>>> {
    (walls.iter().enumerate())
        .map(|(w, e)| match (&e.wall, sector) {
            (Wall::Mesh(m), Some(s)) => m
                .turn_map(s)
                .map(Some)
                .map_err(|err| format!("wall {w}: {err}").into()),
            _ => Ok(None),
        })
        .collect()
}

impl System {
    /// Rebuilds the pair list if some particle has `moved` skin/2 since the last build (or
    /// there is none): turns the particles that left a sector back into it, re-sorts them by
    /// cell, and carries contact history over.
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
        let turns = self.turn_into_sector();
        let p = &mut self.particles;
        let r_max = p.radius.iter().copied().fold(0.0, f64::max);
        let grid = Grid::new(&p.pos, 2.0 * r_max + self.skin);
        // sort by cell in Morton order (stable: ties keep their order), ghosts after the
        // owned particles (the Morton code takes 63 bits at most)
        let owned = self.owned;
        let keys: Vec<u64> = (p.pos.par_iter().enumerate())
            .map(|(k, x)| grid.order(x) | u64::from(k >= owned) << 63)
            .collect();
        let mut perm: Vec<usize> = (0..p.len()).collect();
        perm.par_sort_by_key(|&k| keys[k]);
        p.permute(&perm);
        self.wall_history = perm
            .iter()
            .map(|&k| std::mem::take(&mut self.wall_history[k]))
            .collect();
        let new_pairs = grid.pairs(&p.pos, &p.radius, self.skin);
        let new_images = match &self.sector {
            Some(s) => image_pairs(s, &p.pos, &p.radius, self.skin),
            None => Vec::new(),
        };
        let mut inv = vec![0u32; perm.len()];
        for (k, &o) in perm.iter().enumerate() {
            inv[o] = k as u32;
        }
        // after an adoption the old pairs index the particles before it
        if let Some(adopted) = self.adopted.take() {
            inv = (adopted.iter())
                .map(|&a| if a == u32::MAX { a } else { inv[a as usize] })
                .collect();
        }
        // the old pairs index the particles in the order before `perm`: their history moves to
        // the same pairs in the new order
        let (direct, images) = self.carried(&inv, &turns);
        let (history, in_contact) = carry(&new_pairs, direct);
        let (image_history, image_in_contact) = carry(&new_images, images);
        (self.pairs, self.pair_history) = (new_pairs, history);
        (self.image_pairs, self.image_history) = (new_images, image_history);
        let p = &self.particles;
        for w in &mut self.walls {
            if let Wall::Mesh(m) = &mut w.wall {
                m.build_candidates(&p.pos, &p.radius, self.skin);
            }
        }
        self.reference = p.pos.clone();
        self.chunks = chunks_of(&in_contact);
        self.image_chunks = chunks_of(&image_in_contact);
        self.index_walls();
        self.valid = true;
        self.stats.rebuilds += 1;
    }

    /// In a sector, turns every particle outside it back in (by −mα from wedge m: position,
    /// velocity, angular velocity, and its wall contacts' springs and triangles with it), and
    /// returns each particle's turn, as a multiple of α in 0..copies (empty without a
    /// sector, or when no particle turned).
    fn turn_into_sector(&mut self) -> Vec<u32> {
        let Some(sector) = self.sector else {
            return Vec::new();
        };
        let c = sector.copies();
        let p = &mut self.particles;
        let turns: Vec<u32> = (p.pos.par_iter())
            .map(|x| (c - sector.wedge(x)) % c)
            .collect();
        if turns.iter().all(|&t| t == 0) {
            return Vec::new();
        }
        for (k, &t) in turns.iter().enumerate().filter(|e| *e.1 != 0) {
            let by = |v: &mut crate::engine::particles::V3| *v = sector.turn_by(v, t as i32);
            by(&mut p.pos[k]);
            by(&mut p.vel[k]);
            by(&mut p.omega[k]);
            for (w, key, h) in &mut self.wall_history[k].contacts {
                h.xi = sector.turn_by(&h.xi, t as i32);
                if let Some(map) = &self.mesh_turns[*w as usize] {
                    *key = (0..t).fold(*key, |key, _| map[key as usize]);
                }
            }
        }
        turns
    }

    /// The contacts of the last step (the chunks' in-contact state), with their histories,
    /// for the particles' new indices `inv` (by old index) after they turned by `turns`
    /// (multiples of α, by old index; empty: none turned; `u32::MAX` in `inv`: a particle
    /// gone, whose contacts end): the direct pairs and the image pairs, each sorted.
    ///
    /// A contact of i with j's image turned by kα (k = 0 for a direct pair), of which i turned
    /// by t_i α and j by t_j α, is the contact of i with j's image turned by (k + t_i − t_j)α,
    /// its spring turned with i. Then each is put in its list's form: a direct pair with its
    /// lower index first (swapping the pair negates its spring, i's displacement relative to
    /// j), an image pair by −α as the image pair by +α seen from j (the pair turned by +α: j's
    /// spring is −R(α)ξ).
    fn carried(&self, inv: &[u32], turns: &[u32]) -> (Vec<Carried>, Vec<Carried>) {
        let all: Vec<((u32, u32), History, u32)> =
            (touching(&self.chunks, &self.pairs, &self.pair_history, 0))
                .chain(touching(
                    &self.image_chunks,
                    &self.image_pairs,
                    &self.image_history,
                    1,
                ))
                .collect();
        let copies = self.sector.map_or(1, |s| s.copies());
        let turn = |v: &crate::engine::particles::V3, t: u32| match &self.sector {
            Some(s) if t != 0 => s.turn_by(v, t as i32),
            _ => *v,
        };
        let (mut direct, mut images) = (Vec::new(), Vec::new());
        for ((i, j), h, k) in all {
            let (ti, tj) = turns
                .get(i as usize)
                .zip(turns.get(j as usize))
                .map_or((0, 0), |(&a, &b)| (a, b));
            let (a, b) = (inv[i as usize], inv[j as usize]);
            if a == u32::MAX || b == u32::MAX {
                continue;
            }
            let xi = turn(&h.xi, ti);
            let k = (k + ti + copies - tj) % copies;
            if k == 0 {
                direct.push(if a < b {
                    ((a, b), History { xi, ..h })
                } else {
                    ((b, a), History { xi: -xi, ..h })
                });
            } else if k == 1 {
                images.push(((a, b), History { xi, ..h }));
            } else if k == copies - 1 {
                images.push((
                    (b, a),
                    History {
                        xi: -turn(&xi, 1),
                        ..h
                    },
                ));
            }
            // (no other image can touch: `Sector::check_clearance`)
        }
        direct.par_sort_unstable_by_key(|e| e.0);
        images.par_sort_unstable_by_key(|e| e.0);
        (direct, images)
    }

    /// The pairs' in-contact state of `chunks`, one flag per pair of its list of `len` pairs.
    pub(super) fn in_contact(chunks: &[ChunkContacts], len: usize) -> Vec<bool> {
        let mut on = vec![false; len];
        for (c, chunk) in chunks.iter().enumerate() {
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

/// The contacts of the last step of a pair list (its `chunks`' in-contact state): each pair,
/// its history, and `image` (0 for direct pairs, 1 for image pairs by +α).
fn touching<'a>(
    chunks: &'a [ChunkContacts],
    pairs: &'a [(u32, u32)],
    hist: &'a [History],
    image: u32,
) -> impl ParallelIterator<Item = ((u32, u32), History, u32)> + 'a {
    chunks
        .par_iter()
        .enumerate()
        .flat_map_iter(move |(c, chunk)| {
            chunk.touching.iter().map(move |&e| {
                let k = c * CHUNK + e as usize;
                (pairs[k], hist[k], image)
            })
        })
}

/// The histories of the pairs `pairs` (sorted) from the contacts `old` (sorted) carried over:
/// a pair of both gets its history and is in contact; the rest start afresh. Both lists are
/// merged in one pass per chunk.
fn carry(pairs: &[(u32, u32)], old: Vec<Carried>) -> (Vec<History>, Vec<bool>) {
    let mut history = vec![History::default(); pairs.len()];
    let mut in_contact = vec![false; pairs.len()];
    history
        .par_chunks_mut(CHUNK)
        .zip(in_contact.par_chunks_mut(CHUNK))
        .zip(pairs.par_chunks(CHUNK))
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
    (history, in_contact)
}

/// The per-chunk contact lists of a pair list from its pairs' in-contact state `in_contact`
/// (one flag per pair): the contacts of the last step, whose ends are this step's events.
pub(super) fn chunks_of(in_contact: &[bool]) -> Vec<ChunkContacts> {
    in_contact
        .par_chunks(CHUNK)
        .map(|on| ChunkContacts {
            touching: (0..on.len() as u16).filter(|&e| on[e as usize]).collect(),
            ..ChunkContacts::default()
        })
        .collect()
}
