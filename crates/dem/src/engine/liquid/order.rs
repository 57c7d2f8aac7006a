//! The bridges' order: in their particles' memory order, put back in it when the system
//! re-sorts its particles, with the index of each particle id (and, in a periodic sector,
//! each bridge's image anew).

use super::formation::nearest_turn;
use super::{Bridge, Liquid};
use crate::engine::particles::Particles;

impl Liquid {
    /// After the system re-sorted its particles: the index of each id, and each part of the
    /// bridge list in the new memory order of its bridges' particles (pairs are unique, so
    /// the order is a function of the state).
    pub(super) fn resort(&mut self, p: &Particles) {
        std::mem::swap(&mut self.index, &mut self.resort_buffers.old_index);
        self.reindex(p);
        let buf = &mut self.resort_buffers;
        let (old, index) = (&buf.old_index, &self.index);
        if old.len() == p.len() {
            // each particle's partners to its new index (before the first step they are all
            // empty, and there is no old index)
            (self.partners).permute(p.id.iter().map(|&id| old[id as usize]));
        }
        // (lower, higher) index of each bridge, then a counting sort by the lower one and
        // each bucket (a particle's few bridges) by the higher: O(bridges + particles)
        let keys = &mut buf.keys;
        keys.clear();
        keys.extend(self.bridges.iter().map(|br| {
            let (a, b) = (index[br.key.0 as usize], index[br.key.1 as usize]);
            [a.min(b) as u32, a.max(b) as u32]
        }));
        let start = &mut buf.start;
        start.clear();
        start.resize(p.len() + 1, 0);
        for k in keys.iter() {
            start[k[0] as usize + 1] += 1;
        }
        for i in 0..p.len() {
            start[i + 1] += start[i];
        }
        let (order, next) = (&mut buf.order, &mut buf.next);
        order.clear();
        order.resize(keys.len(), 0);
        next.clone_from(start);
        for (k, key) in keys.iter().enumerate() {
            order[next[key[0] as usize]] = k;
            next[key[0] as usize] += 1;
        }
        for w in start.windows(2) {
            order[w[0]..w[1]].sort_unstable_by_key(|&k| keys[k][1]);
        }
        // each of the list's two parts in that order
        let (split, b) = (&mut buf.split, self.pulled_from);
        split.clear();
        split.extend(order.iter().filter(|&&k| k < b));
        split.extend(order.iter().filter(|&&k| k >= b));
        std::mem::swap(order, split);
        // into the buffers and back, every list keeping its capacity (see `Laws::permute`)
        self.laws.permute(order, &mut buf.column);
        buf.bridges.clear();
        (buf.bridges).extend(order.iter().map(|&k| self.bridges[k]));
        std::mem::swap(&mut self.bridges, &mut buf.bridges);
        self.ends.clear();
        (self.ends).extend(
            (self.bridges.iter())
                .map(|br| [br.key.0, br.key.1].map(|id| index[id as usize] as u32)),
        );
        for (k, br) in self.bridges.iter().enumerate() {
            self.partners.moved(br.handle, k as u32);
        }
        // each bridge's image anew: particles that left a sector were turned back into it
        let (sector, ends, turns) = (self.sector, &self.ends, &mut self.turns);
        turns.clear();
        turns.extend(ends.iter().map(|e| {
            let [a, b] = e.map(|k| &p.pos[k as usize]);
            nearest_turn(sector.as_ref(), a, b)
        }));
        self.turned = turns.iter().filter(|&&t| t != 0).count();
    }

    /// The index of each particle id of `p`.
    pub(super) fn reindex(&mut self, p: &Particles) {
        p.index_of_ids(&mut self.index);
    }
}

/// The buffers of [`Liquid::resort`], kept from one re-sort to the next (not part of the
/// state), so that the bridge lists keep their capacity: lists collected to their exact
/// length would be reallocated whole by the next formation.
#[derive(Debug, Clone, Default)]
pub(super) struct ResortBuffers {
    /// The index of each particle id before the re-sort.
    old_index: Vec<usize>,
    /// Each bridge's (lower, higher) particle index after it.
    keys: Vec<[u32; 2]>,
    /// The counting sort's bucket starts and next free places, and the new order.
    start: Vec<usize>,
    next: Vec<usize>,
    order: Vec<usize>,
    /// The order within each part of the list.
    split: Vec<usize>,
    /// The bridges and a law column in the new order, swapped with the old.
    bridges: Vec<Bridge>,
    column: Vec<f64>,
}
