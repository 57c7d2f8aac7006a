//! One step of the liquid ([`Liquid::apply`], its [`crate::engine::system::ContactHook`]):
//! the bridges of the pairs that stopped touching back to the liquid, formation on the
//! contacts that started, the forces of the bridges it evaluates, ruptures and their liquid's
//! return, the touching bridges handed to the contact law, and the wall bridges.

use super::ranked::Offers;
use super::{force, Events, Liquid};
use crate::engine::particles::Particles;
use crate::engine::system::{Adhesion, System, Touching};
use rayon::prelude::*;

impl Liquid {
    /// One step of `system` with the liquid's forces (formation, force, rupture after the
    /// contact forces, before the second half kick): what happened to the liquid.
    pub fn advance(&mut self, system: &mut System) -> Events {
        system.step(self);
        self.events
    }

    /// One step of the liquid on particles `p`: bridges form where `touching` pairs first
    /// touch (in the first step, on every touching pair; direct pairs, then a sector's image
    /// pairs), living ones rupture past their S_B or add their force to `p.force`.
    ///
    /// With a system's `adhesion`, a bridge whose particles touch hands its force at contact
    /// to the contact law from the next step on ([`crate::engine::contact::adhesion`]: F is constant
    /// while S = 0), and is evaluated here again once its pair parts ([`Touching::stopped`]):
    /// in the benchmark's bed two thirds of the bridges touch. Without one
    /// ([`Adhesion::none`], a liquid on particles of no system), every bridge is evaluated
    /// here.
    ///
    /// Formation scans the fresh contacts chunk by chunk in parallel for pairs with liquid
    /// and no bridge (and bridged pairs touching again), then forms them in pair order (a
    /// formation cannot change whether another pair qualifies: a film with liquid keeps
    /// some, a pair is touched once); the bridges' forces are evaluated in parallel in fixed
    /// chunks and added in list order, the ruptures then handled in list order. So the
    /// result is the same on any thread count.
    pub fn apply(
        &mut self,
        p: &mut Particles,
        touching: &Touching,
        adhesion: &mut Adhesion,
    ) -> Events {
        self.apply_with(p, touching, adhesion, None)
            .expect("a liquid of one process trades no offers, the only failure of a step")
    }

    /// [`Liquid::apply`] on a rank's part: the new bridges' volumes from the films their
    /// particles' owners offer ([`Liquid::form_on_rank`]), through `offers`; every bridge
    /// evaluated by the liquid (no pull handed to the contact law: the contact histories a
    /// particle carries to another rank then hold no liquid).
    ///
    /// # Errors
    /// The offers' exchange, or an offer this rank cannot place.
    pub fn apply_on_rank(
        &mut self,
        p: &mut Particles,
        touching: &Touching,
        offers: &mut dyn Offers,
    ) -> crate::Result<Events> {
        self.apply_with(p, touching, &mut Adhesion::none(), Some(offers))
    }

    /// [`Liquid::apply`], forming on a rank through `offers` where given.
    fn apply_with(
        &mut self,
        p: &mut Particles,
        touching: &Touching,
        adhesion: &mut Adhesion,
        offers: Option<&mut dyn Offers>,
    ) -> crate::Result<Events> {
        let mut clock = std::time::Instant::now();
        let mut lap = || {
            let now = std::time::Instant::now();
            let s = (now - clock).as_secs_f64();
            clock = now;
            s
        };
        if touching.sector.is_some() {
            self.sector = touching.sector;
        }
        if touching.reordered || self.index.len() != p.len() {
            self.resort(p);
        }
        self.stats.resort_s += lap();
        let mut ev = Events::default();
        let handing = adhesion.is_some();
        if !handing {
            // without a system every bridge is the liquid's (a list handed over before, then
            // stepped alone, is evaluated whole)
            self.pulled_from = self.bridges.len();
        }
        // the bridges of the pairs that stopped touching back to the liquid
        let sets = [&touching.pairs, &touching.images];
        for &(a, b) in sets
            .iter()
            .flat_map(|s| s.stopped.iter().copied().flatten())
        {
            let (a, b) = (a as usize, b as usize);
            if let Some(k) = self.partners.find(a, p.id[a], p.id[b]) {
                if k as usize >= self.pulled_from {
                    self.swap(k as usize, self.pulled_from);
                    self.pulled_from += 1;
                }
            }
        }
        let first = !self.primed;
        self.primed = true;
        let mut handoff = std::mem::take(&mut self.handoff);
        handoff.clear();
        // on a rank: the pairs that may form a bridge, formed once their owners offered
        let mut on_rank = Vec::new();
        // the direct pairs, then the image pairs through a sector's faces
        for set in sets {
            let candidates = if first { &set.chunks } else { &set.started };
            // per chunk: (place in it, the pair's bridge if it has one) of the pairs that
            // form a bridge, or touch again with one the liquid evaluates
            let fresh: Vec<Vec<(usize, Option<u32>)>> = {
                let (film, partners, q) = (&self.film, &self.partners, &*p);
                let pulled_from = self.pulled_from;
                candidates
                    .par_iter()
                    .map(|pairs| {
                        (pairs.iter().enumerate())
                            .filter_map(|(k, &(a, b))| {
                                // the partners first: most fresh pairs already have a bridge
                                let (a, b) = (a as usize, b as usize);
                                let (ia, ib) = (q.id[a], q.id[b]);
                                match partners.find(a, ia, ib) {
                                    Some(br) => (handing && (br as usize) < pulled_from)
                                        .then_some((k, Some(br))),
                                    None => (film[ia as usize] > 0.0 || film[ib as usize] > 0.0)
                                        .then_some((k, None)),
                                }
                            })
                            .collect()
                    })
                    .collect()
            };
            for (c, chunk) in fresh.into_iter().enumerate() {
                for (k, bridge) in chunk {
                    let place = match bridge {
                        Some(br) => Some(br),
                        None if offers.is_some() => {
                            on_rank.push(candidates[c][k]);
                            None
                        }
                        None => self.form(p, candidates[c][k], &mut ev),
                    };
                    if let (Some(br), true) = (place, handing) {
                        let handle = self.bridges[br as usize].handle;
                        handoff.push((handle, set.slot(c, k, !first)));
                    }
                }
            }
        }
        if let Some(o) = offers {
            self.form_on_rank(p, &on_rank, o, &mut ev)?;
        }
        self.stats.formation_s += lap();
        // the forces in parallel, added in list order; then the ruptures in list order
        let (mut forces, mut spans) = (std::mem::take(&mut self.forces), Vec::new());
        let ruptured = self.bridge_forces(p, self.pulled_from, &mut forces, &mut spans);
        self.stats.forces_s += lap();
        let block = p.len().div_ceil(rayon::current_num_threads()).max(1);
        let ends = &self.ends[..self.pulled_from];
        let turns = self.images().map(|(t, s)| (&t[..self.pulled_from], s));
        force::add_forces((ends, turns), &forces, &spans, block, &mut p.force);
        self.forces = forces;
        self.stats.sums_s += lap();
        // (a bridge touching now cannot be past its rupture distance, unless a model's S_B is
        // negative: then it ruptures and hands nothing over)
        handoff
            .retain(|&(h, _)| (ruptured.binary_search(&(self.partners.place(h) as u32))).is_err());
        for &k in &ruptured {
            let tf_a = self.transfer(p, k as usize);
            let br = &self.bridges[k as usize];
            let (ia, ib) = br.key;
            let ends = [self.index[ia as usize], self.index[ib as usize]];
            self.partners.remove(ends, [ia, ib], br.handle);
            let to_a = tf_a * br.volume;
            self.film[ia as usize] += to_a;
            self.film[ib as usize] += br.volume - to_a;
            self.general -= usize::from(!br.prepared);
        }
        // each ruptured bridge replaced by the last of the first part, and that by the last
        // bridge (from the back, so a moved bridge lives)
        for &k in ruptured.iter().rev() {
            self.pulled_from -= 1;
            self.swap(k as usize, self.pulled_from);
            self.swap(self.pulled_from, self.bridges.len() - 1);
            self.bridges.pop();
            self.ends.pop();
            self.laws.pop();
            self.turned -= usize::from(self.turns.pop().is_some_and(|t| t != 0));
        }
        ev.ruptured = ruptured.len();
        // the touching pairs' pulls to the contact law (a pull of 0 would not report its
        // contact's end, so such a bridge stays with the liquid)
        for &(handle, slot) in &handoff {
            let k = self.partners.place(handle);
            let pull = self.bridges[k].at_contact;
            if k < self.pulled_from && pull != 0.0 && pull.is_finite() {
                self.pulled_from -= 1;
                self.swap(k, self.pulled_from);
                adhesion.set(slot, pull);
            }
        }
        self.handoff = handoff;
        self.stats.rupture_s += lap();
        if self.wetting.wall.is_some() {
            self.apply_walls(p, touching, adhesion, first, &mut ev);
        }
        self.stats.walls_s += lap();
        Ok(ev)
    }

    /// The bridges' turns and the sector, where some bridge passes through a face (`None`
    /// otherwise: the force pass then reads no turns).
    pub(super) fn images(&self) -> Option<(&[i8], &crate::engine::sector::Sector)> {
        (self.sector.as_ref())
            .filter(|_| self.turned > 0)
            .map(|s| (&self.turns[..], s))
    }

    /// Swaps the bridges at places `i` and `j` of the list.
    pub(super) fn swap(&mut self, i: usize, j: usize) {
        if i != j {
            self.bridges.swap(i, j);
            self.ends.swap(i, j);
            self.laws.swap(i, j);
            self.turns.swap(i, j);
            self.partners.moved(self.bridges[i].handle, i as u32);
            self.partners.moved(self.bridges[j].handle, j as u32);
        }
    }
}
