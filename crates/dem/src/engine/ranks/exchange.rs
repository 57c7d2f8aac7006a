//! The halo's exchanges: the ghosts' motion every step, and at a rebuild the particles that
//! change owner and the new ghosts, with each new particle's index before.

use super::state::{states, State};
use super::wedges::{self, Side};
use super::MIGRANTS;
use super::{comm::Comm, comm::Message, side_tag, RankHalo, CARRIED, FULL, GATHER, GHOSTS};
use super::{MOTION, MOTION_LEN, SAME_IMAGE};
use crate::engine::particles::{Particles, V3};
use crate::engine::system::{Adhesion, ContactHook, Halo, Regrouped, Touching};
use std::collections::HashMap;

impl<C: Comm> RankHalo<C> {
    /// The ranks.
    pub fn comm(&self) -> &C {
        &self.comm
    }

    /// Every rank's numbers `mine`, on rank 0 in rank order (`None` on the others); every
    /// rank calls it.
    ///
    /// # Errors
    /// The exchange's.
    pub fn gather_numbers(&self, mine: Vec<f64>) -> crate::Result<Option<Vec<Vec<f64>>>> {
        self.to_first(GATHER + 3, mine)
    }

    /// Every rank's `mine`, on rank 0 in rank order (`None` on the others).
    pub(super) fn to_first(
        &self,
        tag: u16,
        mine: Vec<f64>,
    ) -> crate::Result<Option<Vec<Vec<f64>>>> {
        let first = self.comm.rank() == 0;
        let expect: Vec<(u32, u16)> = if first {
            (0..self.comm.size()).map(|r| (r, tag)).collect()
        } else {
            Vec::new()
        };
        let got = self.comm.exchange(vec![(0, tag, mine)], &expect)?;
        Ok(first.then_some(got))
    }

    fn links(&self) -> [(Side, wedges::Link); 2] {
        let me = self.comm.rank();
        [Side::Lower, Side::Upper].map(|s| (s, self.wedges.link(me, s)))
    }

    /// What this rank expects in an exchange of `base`-tagged messages from both sides: from
    /// its upper neighbour what that one sent its lower one, and the other way round.
    pub(super) fn expect(&self, base: u16) -> Vec<(u32, u16)> {
        let me = self.comm.rank();
        vec![
            (
                self.wedges.link(me, Side::Upper).rank,
                side_tag(base, Side::Lower),
            ),
            (
                self.wedges.link(me, Side::Lower).rank,
                side_tag(base, Side::Upper),
            ),
        ]
    }

    /// The local particles of the owned states `owned` (with, for each, the index it had
    /// before where `before` holds it) and the ghosts the neighbours send for them; the send
    /// and receive lists of the steps until the next regroup. Returns the particles, how
    /// many are owned, and each one's index before (`u32::MAX`: new here).
    pub(super) fn assemble(
        &mut self,
        owned: Vec<State>,
        before: Option<&Particles>,
    ) -> crate::Result<(Particles, usize, Vec<u32>)> {
        let n_owned = owned.len() as u64;
        if self.comm.sum(n_owned) != self.total {
            return Err(format!(
                "the ranks own {} particles of {}: a particle was lost between wedges",
                self.comm.sum(n_owned),
                self.total
            )
            .into());
        }
        if self.comm.min(n_owned) == 0 {
            return Err(format!(
                "a rank owns no particle ({} ranks for {} particles): use fewer ranks",
                self.comm.size(),
                self.total
            )
            .into());
        }
        // each side: the owned particles within the halo of the neighbour's wedge there,
        // turned as the neighbour sees them
        let mut send = Vec::new();
        for (k, (side, link)) in self.links().into_iter().enumerate() {
            let turn = -link.turn;
            let mut ids = Vec::new();
            let mut data = Vec::new();
            for (o, s) in owned.iter().enumerate() {
                let image = s.turned(&self.wedges, turn);
                if self.wedges.distance(link.rank, &image.pos) <= self.reach {
                    ids.push(o as u32);
                    image.write(&mut data);
                }
            }
            self.sends[k] = (ids, turn);
            send.push((link.rank, side_tag(GHOSTS, side), data));
        }
        let got = self.comm.exchange(send, &self.expect(GHOSTS))?;
        // the images already here: by id, their positions and local ids
        let mut held: HashMap<u32, Vec<(V3, u32)>> = HashMap::new();
        let mut all = owned;
        for (o, s) in all.iter().enumerate() {
            held.entry(s.gid).or_default().push((s.pos, o as u32));
        }
        // received from the upper neighbour (its lower side's message) then the lower
        for (k, msg) in got.iter().enumerate() {
            let mut map = Vec::with_capacity(msg.len() / FULL);
            for s in states(msg) {
                let same = (held.get(&s.gid).into_iter().flatten())
                    .find(|(x, _)| (x - s.pos).norm() <= SAME_IMAGE * s.radius);
                if same.is_some() {
                    map.push(u32::MAX);
                    continue;
                }
                let local = all.len() as u32;
                held.entry(s.gid).or_default().push((s.pos, local));
                map.push(local);
                all.push(s);
            }
            // the upper neighbour's message feeds this rank's upper-side ghosts
            self.receives[1 - k] = map;
        }
        let from = match before {
            None => vec![u32::MAX; all.len()],
            Some(p) => self.origins(&all, p),
        };
        let mut particles = Particles::default();
        for s in &all {
            s.push(&mut particles);
        }
        self.gid = all.iter().map(|s| s.gid).collect();
        self.owned = n_owned as usize;
        self.index_ghosts();
        Ok((particles, n_owned as usize, from))
    }

    /// The side each ghost came from, and the local ids of each particle id held.
    pub(super) fn index_ghosts(&mut self) {
        self.ghost_side = vec![2; self.gid.len()];
        for (side, map) in self.receives.iter().enumerate() {
            for &l in map.iter().filter(|&&l| l != u32::MAX) {
                self.ghost_side[l as usize] = side as u8;
            }
        }
        self.copies.clear();
        for (l, &g) in self.gid.iter().enumerate() {
            self.copies.entry(g).or_default().push(l as u32);
        }
    }

    /// For each state of `all`, the index of the same image among the system's particles
    /// `p` now (`u32::MAX`: none).
    fn origins(&self, all: &[State], p: &Particles) -> Vec<u32> {
        let mut by_gid: HashMap<u32, Vec<usize>> = HashMap::new();
        for k in 0..p.len() {
            by_gid
                .entry(self.gid[p.id[k] as usize])
                .or_default()
                .push(k);
        }
        (all.iter())
            .map(|s| {
                (by_gid.get(&s.gid).into_iter().flatten())
                    .find(|&&k| (p.pos[k] - s.pos).norm() <= SAME_IMAGE * s.radius)
                    .map_or(u32::MAX, |&k| k as u32)
            })
            .collect()
    }

    /// The index of each local id in the system's particles `p`.
    pub(super) fn reindex(&mut self, p: &Particles) {
        p.index_of_ids(&mut self.index);
    }
}

impl<C: Comm> Halo for RankHalo<C> {
    fn refresh(&mut self, p: &mut Particles, moved: bool) -> crate::Result<bool> {
        let mut send = Vec::with_capacity(2);
        for (k, (side, link)) in self.links().into_iter().enumerate() {
            let (ids, turn) = &self.sends[k];
            let mut data = Vec::with_capacity(ids.len() * MOTION_LEN);
            for &id in ids {
                let i = self.index[id as usize];
                for v in [p.pos[i], p.vel[i], p.omega[i]] {
                    data.extend_from_slice(self.wedges.turn(&v, *turn).as_slice());
                }
            }
            send.push((link.rank, side_tag(MOTION, side), data));
        }
        let t0 = std::time::Instant::now();
        let got = self.comm.exchange(send, &self.expect(MOTION))?;
        self.halo_s += t0.elapsed().as_secs_f64();
        for (k, msg) in got.iter().enumerate() {
            let map = &self.receives[1 - k];
            if msg.len() != map.len() * MOTION_LEN {
                return Err(format!(
                    "a neighbour sent the motion of {} ghosts where {} were agreed",
                    msg.len() / MOTION_LEN,
                    map.len()
                )
                .into());
            }
            for (x, &local) in msg.chunks_exact(MOTION_LEN).zip(map) {
                if local == u32::MAX {
                    continue;
                }
                let i = self.index[local as usize];
                p.pos[i] = V3::new(x[0], x[1], x[2]);
                p.vel[i] = V3::new(x[3], x[4], x[5]);
                p.omega[i] = V3::new(x[6], x[7], x[8]);
            }
        }
        let t0 = std::time::Instant::now();
        let any = self.comm.any(moved);
        self.halo_s += t0.elapsed().as_secs_f64();
        Ok(any)
    }

    fn regroup(&mut self, p: &Particles) -> crate::Result<Regrouped> {
        let t0 = std::time::Instant::now();
        let r = self.regroup_now(p, None);
        self.halo_s += t0.elapsed().as_secs_f64();
        Ok(r?.0)
    }
}

/// What the particles that leave for one side take along: the numbers for their indices.
type Carry<'a> = dyn Fn(&[usize]) -> Vec<f64> + 'a;

/// The dry step of a rank: nothing beyond contact.
impl<C: Comm> ContactHook for RankHalo<C> {
    fn after_contacts(&mut self, _: &mut Particles, _: &Touching, _: &mut Adhesion) {}
}

impl<C: Comm> RankHalo<C> {
    /// [`Halo::regroup`], untimed, with what `carry` gives for the particles that leave (the
    /// numbers for the indices of those going to one side), sent along: returns the regroup
    /// and what arrived from each side.
    pub(super) fn regroup_with(
        &mut self,
        p: &Particles,
        carry: impl Fn(&[usize]) -> Vec<f64>,
    ) -> crate::Result<(Regrouped, Vec<Vec<f64>>)> {
        self.regroup_now(p, Some(&carry))
    }

    /// [`Halo::regroup`], untimed, carrying as [`RankHalo::regroup_with`] where `carry` is
    /// given.
    fn regroup_now(
        &mut self,
        p: &Particles,
        carry: Option<&Carry>,
    ) -> crate::Result<(Regrouped, Vec<Vec<f64>>)> {
        let me = self.comm.rank();
        // the owned particles have the first local ids
        let owned = (0..p.len()).filter(|&k| (p.id[k] as usize) < self.owned);
        let mut staying = Vec::new();
        let mut leaving: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
        let mut leaving_at: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
        let links = self.links();
        let copies = |t: i32| t.rem_euclid(self.wedges.copies());
        for k in owned {
            let s = State::of(p, k, self.gid[p.id[k] as usize]);
            let (rank, turn) = self.wedges.home(&s.pos);
            if rank == me && turn == 0 {
                staying.push(s);
                continue;
            }
            let side = (0..2)
                .find(|&e| links[e].1.rank == rank && copies(-links[e].1.turn) == copies(turn));
            let Some(e) = side else {
                return Err(format!(
                    "particle {} at ({:.4}, {:.4}, {:.4}) m moved beyond the wedges next to \
                     rank {me}'s since the last rebuild: wedges too narrow for the motion",
                    s.gid, s.pos.x, s.pos.y, s.pos.z
                )
                .into());
            };
            s.turned(&self.wedges, turn).write(&mut leaving[e]);
            leaving_at[e].push(k);
        }
        let send: Vec<Message> = (links.iter().zip(leaving))
            .map(|((side, link), data)| (link.rank, side_tag(MIGRANTS, *side), data))
            .collect();
        let got = self.comm.exchange(send, &self.expect(MIGRANTS))?;
        let carried = match carry {
            None => Vec::new(),
            Some(carry) => {
                let send: Vec<Message> = (links.iter().zip(&leaving_at))
                    .map(|((side, link), at)| (link.rank, side_tag(CARRIED, *side), carry(at)))
                    .collect();
                self.comm.exchange(send, &self.expect(CARRIED))?
            }
        };
        let arrived = staying.len();
        staying.extend(got.iter().flat_map(|x| states(x)));
        self.migrants += (staying.len() - arrived) as u64;
        let (particles, owned, from) = self.assemble(staying, Some(p))?;
        let r = Regrouped {
            particles,
            owned,
            from,
        };
        Ok((r, carried))
    }
}
