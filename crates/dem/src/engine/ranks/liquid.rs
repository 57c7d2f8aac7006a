//! The liquid over ranks: a wet step of a rank's part ([`RankHalo::advance_wet`]), the film
//! offers across wedge faces ([`Offers`]), and the liquid that particles take along when they
//! change rank. The rules are [`crate::engine::liquid::ranked`]'s; this module carries them.

use super::comm::{Comm, Message};
use super::wedges::Side;
use super::{side_tag, RankHalo, OFFERS};
use crate::engine::liquid::ranked::{Carried, Offers, OnRank};
use crate::engine::liquid::{Events, Liquid};
use crate::engine::particles::Particles;
use crate::engine::system::{Adhesion, ContactHook, Halo, Regrouped, System, Touching};
use std::collections::HashMap;

/// The numbers of one offer in a message: the giver's id, the taker's id (both in the whole
/// system), the volume [m³].
const OFFER_LEN: usize = 3;

/// A wet step of one rank: its halo, and its liquid as the step's hook.
struct WetStep<'a, C: Comm> {
    halo: &'a mut RankHalo<C>,
    liquid: &'a mut Liquid,
    /// What went wrong in the hook (which cannot fail on its own), reported after the step.
    failed: Option<crate::Error>,
    events: Events,
}

impl<C: Comm> RankHalo<C> {
    /// What the rank's liquid needs to know of its part: its own particles and their ids in
    /// the whole system.
    pub fn on_rank(&self) -> OnRank {
        OnRank {
            owned: self.owned,
            gid: self.gid.clone(),
        }
    }

    /// One wet step of every rank together ([`System::step_in`] with `liquid`, this rank's,
    /// as the hook through [`Liquid::apply_on_rank`]): what happened to the liquid, on this
    /// rank's own particles and its halves of the bridges across faces.
    ///
    /// # Errors
    /// The exchanges', a particle lost, or a bridge that reaches beyond the halo.
    pub fn advance_wet(
        &mut self,
        system: &mut System,
        liquid: &mut Liquid,
    ) -> crate::Result<Events> {
        if !self.wedges.has_halo() {
            system.step(liquid);
            return Ok(liquid.events);
        }
        let mut step = WetStep {
            halo: self,
            liquid,
            failed: None,
            events: Events::default(),
        };
        system.step_in(&mut step)?;
        if let Some(e) = step.failed.take() {
            return Err(e);
        }
        // (the hook reindexed the halo where the step re-sorted the particles)
        let events = step.events;
        step.liquid.events = events;
        Ok(events)
    }
}

impl<C: Comm> Halo for WetStep<'_, C> {
    fn refresh(&mut self, p: &mut Particles, moved: bool) -> crate::Result<bool> {
        self.halo.refresh(p, moved)
    }

    /// The halo's regroup, the leaving particles' liquid sent along, then the liquid rebuilt
    /// on the new part ([`Liquid::regrouped`]).
    fn regroup(&mut self, p: &Particles) -> crate::Result<Regrouped> {
        let t0 = std::time::Instant::now();
        let farthest = self.liquid.farthest_rupture();
        if farthest > self.halo.allowance {
            return Err(format!(
                "a bridge on rank {} ruptures at {farthest:.3e} m, beyond the {:.3e} m the halo \
                 allows: its partner could leave this rank's part (the rupture bound of the \
                 scene's films is too small for this bridge)",
                self.halo.comm.rank(),
                self.halo.allowance
            )
            .into());
        }
        let liquid = &*self.liquid;
        let (r, got) = self.halo.regroup_with(p, |leaving| {
            let mut data = Vec::new();
            for (c, &k) in liquid.carried(p, leaving).iter().zip(leaving) {
                let gid = liquid.ranked().map_or(p.id[k], |r| r.gid[p.id[k] as usize]);
                write_carried(gid, c, &mut data);
            }
            data
        })?;
        let mut arrived = HashMap::new();
        for msg in &got {
            read_carried(msg, &mut arrived)?;
        }
        let on_rank = self.halo.on_rank();
        self.liquid
            .regrouped(p, &r.particles, &r.from, on_rank, &arrived)?;
        self.halo.halo_s += t0.elapsed().as_secs_f64();
        Ok(r)
    }
}

impl<C: Comm> ContactHook for WetStep<'_, C> {
    fn after_contacts(&mut self, p: &mut Particles, contacts: &Touching, _: &mut Adhesion) {
        if self.failed.is_some() {
            return;
        }
        if contacts.reordered {
            // the offers place particles by index: the system re-sorted them in this step
            self.halo.reindex(p);
        }
        match self.liquid.apply_on_rank(p, contacts, self.halo) {
            Ok(ev) => self.events = ev,
            Err(e) => self.failed = Some(e),
        }
    }
}

impl<C: Comm> Offers for RankHalo<C> {
    /// Each offer to the rank the ghost came from (the neighbour across the side it was
    /// received on); each offer received placed on the own particle of the taker's id and
    /// the image of the giver nearest to it.
    fn trade(
        &mut self,
        p: &Particles,
        out: &[(usize, usize, f64)],
    ) -> crate::Result<Vec<(usize, usize, f64)>> {
        let t0 = std::time::Instant::now();
        let mut data: [Vec<f64>; 2] = Default::default();
        for &(ghost, own, v) in out {
            let (g, o) = (p.id[ghost] as usize, p.id[own] as usize);
            let side = self.ghost_side.get(g).copied().unwrap_or(u8::MAX);
            if side > 1 || o >= self.owned {
                return Err(format!(
                    "an offer from particle {} to particle {}, which is not a ghost here",
                    self.gid[o], self.gid[g]
                )
                .into());
            }
            data[side as usize].extend_from_slice(&[
                f64::from(self.gid[o]),
                f64::from(self.gid[g]),
                v,
            ]);
        }
        let send: Vec<Message> = [Side::Lower, Side::Upper]
            .into_iter()
            .zip(data)
            .map(|(side, d)| {
                let link = self.wedges.link(self.comm.rank(), side);
                (link.rank, side_tag(OFFERS, side), d)
            })
            .collect();
        let got = self.comm.exchange(send, &self.expect(OFFERS))?;
        let mut placed = Vec::new();
        for msg in &got {
            if msg.len() % OFFER_LEN != 0 {
                return Err("a neighbour's offers are not whole records".into());
            }
            for x in msg.chunks_exact(OFFER_LEN) {
                let (giver, taker) = (x[0] as u32, x[1] as u32);
                let local = |g: u32| self.copies.get(&g).into_iter().flatten().copied();
                let own = local(taker)
                    .find(|&l| (l as usize) < self.owned)
                    .map(|l| self.index[l as usize]);
                let Some(own) = own else {
                    return Err(format!(
                        "an offer to particle {taker}, which is not rank {}'s",
                        self.comm.rank()
                    )
                    .into());
                };
                let d = |l: u32| (p.pos[self.index[l as usize]] - p.pos[own]).norm_squared();
                let ghost = local(giver)
                    .filter(|&l| (l as usize) >= self.owned)
                    .min_by(|&a, &b| d(a).total_cmp(&d(b)));
                let Some(ghost) = ghost else {
                    return Err(format!(
                        "an offer from particle {giver}, which is not a ghost of rank {}",
                        self.comm.rank()
                    )
                    .into());
                };
                placed.push((self.index[ghost as usize], own, x[2]));
            }
        }
        self.halo_s += t0.elapsed().as_secs_f64();
        Ok(placed)
    }
}

/// Appends a particle's carried liquid to a message: its id, film, bridge and wall-bridge
/// counts, then (partner id, volume) and (wall, volume) pairs.
fn write_carried(gid: u32, c: &Carried, out: &mut Vec<f64>) {
    out.extend_from_slice(&[
        f64::from(gid),
        c.film,
        c.bridges.len() as f64,
        c.walls.len() as f64,
    ]);
    for &(q, v) in c.bridges.iter().chain(&c.walls) {
        out.extend_from_slice(&[f64::from(q), v]);
    }
}

/// Reads the carried liquid of a message of [`write_carried`] records into `into`, by id.
fn read_carried(mut msg: &[f64], into: &mut HashMap<u32, Carried>) -> crate::Result<()> {
    let bad = || crate::Error::from("a neighbour's carried liquid is not whole records");
    while !msg.is_empty() {
        let head = msg.get(..4).ok_or_else(bad)?;
        let (nb, nw) = (head[2] as usize, head[3] as usize);
        let body = msg.get(4..4 + 2 * (nb + nw)).ok_or_else(bad)?;
        let pairs: Vec<(u32, f64)> = body.chunks_exact(2).map(|x| (x[0] as u32, x[1])).collect();
        let c = Carried {
            film: head[1],
            bridges: pairs[..nb].to_vec(),
            walls: pairs[nb..].to_vec(),
        };
        into.insert(head[0] as u32, c);
        msg = &msg[4 + 2 * (nb + nw)..];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Carried liquid reads back as written, several particles in one message.
    #[test]
    fn carried_liquid_reads_back() {
        let a = Carried {
            film: 1.5e-9,
            bridges: vec![(7, 2e-10), (9, 3e-10)],
            walls: vec![(2, 4e-10)],
        };
        let b = Carried::default();
        let mut msg = Vec::new();
        write_carried(3, &a, &mut msg);
        write_carried(11, &b, &mut msg);
        let mut got = HashMap::new();
        read_carried(&msg, &mut got).unwrap();
        assert_eq!(got.len(), 2);
        assert_eq!(got[&3], a);
        assert_eq!(got[&11], b);
        assert!(read_carried(&msg[..msg.len() - 1], &mut HashMap::new()).is_err());
    }
}
