//! Particle–wall bridges (§3.4): a particle touching a wall forms a bridge with the hemisphere
//! of its film that faces the wall (Eq. 18 with R_j → ∞), pulls towards the wall's closest
//! point with the wall model's force (r_ij = 2r), and on rupture gives all its liquid back to
//! the particle (TF_i = 1: the wall stays dry). As for particle–particle bridges, the force
//! law is prepared at formation where the model can ([`PreparedForce`]: one exp a step
//! instead of the model's powers and logarithms), and while the particle touches the wall the
//! bridge pulls through the wall's contact law ([`crate::engine::system::Adhesion::set_wall`]): set in
//! the step the particle starts touching the wall, taken back when it stops
//! ([`Touching::walls_stopped`]). The liquid then neither finds the wall's closest point nor
//! evaluates the law for a touching bridge, most of them.

use super::{Events, Liquid, WALL_CAP_SHARE};
use crate::engine::particles::{Particles, V3};
use crate::engine::system::{Adhesion, Touching};
use bridge_models::{Contact, PreparedForce};
use rayon::prelude::*;

/// A living particle–wall bridge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallBridge {
    /// The particle id and the wall (its index among the system's walls).
    pub key: (u32, u32),
    /// Its liquid [m³].
    pub volume: f64,
    /// The surface separation at which it ruptures, S_B·r_ij with r_ij = 2r [m].
    pub rupture_at: f64,
    /// Its force [N] at the surface separation [m], prepared at formation (`None`: the model
    /// has no prepared form and is evaluated each step).
    law: Option<PreparedForce>,
    /// Its force while the particle touches the wall (S = 0), F(0) [N]: evaluated once, at
    /// formation, by the same law as at any separation, so the same number: what the wall's
    /// contact law pulls with while the particle touches the wall.
    at_contact: f64,
    /// Whether the wall's contact law pulls with it (the particle touches the wall, and
    /// touched it in an earlier step): the liquid leaves it alone then.
    pub pulled: bool,
}

/// What one particle–wall bridge does in a step.
#[derive(Debug, Clone, Copy)]
enum WallOutcome {
    /// It pulls particle `a` towards the wall with force `f` [N].
    Force { a: usize, f: V3 },
    /// It ruptures; all its liquid returns to the particle (the wall stays dry).
    Rupture,
    /// The wall's contact law pulls with it.
    Pulled,
}

impl Liquid {
    /// The model contact of particle `a` (an index) with a wall at surface separation `s`
    /// [m], with its r_ij = 2r; `None` without wall wetting.
    fn wall_contact(&self, p: &Particles, a: usize, v: f64, s: f64) -> Option<(Contact, f64)> {
        let w = self.wetting.wall.as_ref()?;
        let kind = p.kind[a] as usize;
        Some(Contact::from_physical(
            p.radius[a],
            None,
            self.wetting.angle[kind],
            w.angle[kind],
            v,
            s.max(0.0),
        ))
    }

    /// A bridge of volume `v` [m³] between particle `a` (an index) and wall `w`: its
    /// rupture distance S_B·r_ij [m] and its force law, prepared in SI units where the model
    /// can; `None` without wall wetting.
    pub(super) fn wall_bridge(
        &self,
        p: &Particles,
        a: usize,
        w: u32,
        v: f64,
    ) -> Option<WallBridge> {
        let (c, r_ij) = self.wall_contact(p, a, v, 0.0)?;
        let m = &self.wetting.wall.as_ref()?.model[p.kind[a] as usize];
        let (rupture_at, law) = self.law_at_formation(m.as_ref(), &c, r_ij);
        let mut bridge = WallBridge {
            key: (p.id[a], w),
            volume: v,
            rupture_at,
            law,
            at_contact: 0.0,
            pulled: false,
        };
        bridge.at_contact = self.wall_force(p, a, &bridge, 0.0);
        Some(bridge)
    }

    /// The force [N] of the wall bridge `br` of particle `a` (an index) at surface separation
    /// `s` [m] (S = 0 while they overlap): its prepared law, or its model.
    fn wall_force(&self, q: &Particles, a: usize, br: &WallBridge, s: f64) -> f64 {
        match br.law {
            Some(law) => law.eval(s.max(0.0)),
            None => {
                let (c, r_ij) = self.wall_contact(q, a, br.volume, s).expect("wall wetting");
                let models = &self.wetting.wall.as_ref().expect("wall wetting").model;
                models[q.kind[a] as usize].force(&c).unwrap_or(0.0) * self.wetting.gamma * r_ij
            }
        }
    }

    /// The particle–wall part of [`Liquid::apply`]: bridges form where a particle with
    /// liquid touches a wall it has none with, taking [`WALL_CAP_SHARE`] of its film; living
    /// ones rupture past their S_B, all their liquid back to the particle (TF_i = 1, §3.4),
    /// or pull the particle towards the wall's closest point. A bridge whose particle starts
    /// touching its wall (formed there, or touching it again) hands its force at contact to
    /// the wall's contact law through `adhesion` and is left alone until the particle stops
    /// touching the wall; without a system ([`Adhesion::none`]) the liquid evaluates them all.
    pub(super) fn apply_walls(
        &mut self,
        p: &mut Particles,
        touching: &Touching,
        adhesion: &mut Adhesion,
        first: bool,
        ev: &mut Events,
    ) {
        let handing = adhesion.is_some();
        let find = |bridges: &[WallBridge], key: (u32, u32)| {
            bridges.binary_search_by_key(&key, |b| b.key).ok()
        };
        // the bridges of the particles that stopped touching their walls back to the liquid
        for &(k, w) in touching.walls_stopped.iter().copied().flatten() {
            if let Some(b) = find(&self.wall_bridges, (p.id[k as usize], w)) {
                self.wall_bridges[b].pulled = false;
            }
        }
        if !handing {
            self.wall_bridges.iter_mut().for_each(|b| b.pulled = false);
        }
        // the first step: every wall contact; then the ones that start
        let contacts: Vec<(usize, u32)> = if first {
            (0..p.len())
                .flat_map(|k| touching.walls_of(k).map(move |w| (k, w as u32)))
                .collect()
        } else {
            let started = touching.walls_started.iter().copied().flatten();
            started.map(|&(k, w)| (k as usize, w)).collect()
        };
        let mut formed: Vec<WallBridge> = Vec::new();
        for &(a, w) in &contacts {
            let id = p.id[a] as usize;
            // (on a rank, a ghost's wall bridges are its owner's)
            if !self.is_own(p, a)
                || self.film[id] <= 0.0
                || find(&self.wall_bridges, (id as u32, w)).is_some()
            {
                continue;
            }
            let volume = self.film[id] * WALL_CAP_SHARE;
            if volume < self.wetting.min_volume * (2.0 * p.radius[a]).powi(3) {
                continue;
            }
            let Some(bridge) = self.wall_bridge(p, a, w, volume) else {
                continue;
            };
            self.film[id] -= volume;
            let n = self.wetting.angle.len();
            self.note(
                n * n + usize::from(p.kind[a]),
                volume / (2.0 * p.radius[a]).powi(3),
            );
            formed.push(bridge);
        }
        if !formed.is_empty() {
            ev.wall_formed = formed.len();
            formed.sort_unstable_by_key(|b| b.key);
            self.wall_bridges = merge(std::mem::take(&mut self.wall_bridges), formed);
        }
        let outcomes: Vec<WallOutcome> = {
            let (this, q) = (&*self, &*p);
            this.wall_bridges
                .par_iter()
                .map(|br| {
                    if br.pulled {
                        return WallOutcome::Pulled;
                    }
                    let a = this.index[br.key.0 as usize];
                    let (s, n) =
                        touching.walls[br.key.1 as usize]
                            .wall
                            .gap(a, q.pos[a], q.radius[a]);
                    if s > br.rupture_at {
                        return WallOutcome::Rupture;
                    }
                    let f = if s <= 0.0 {
                        br.at_contact
                    } else {
                        this.wall_force(q, a, br, s)
                    };
                    WallOutcome::Force { a, f: -n * f }
                })
                .collect()
        };
        for (br, o) in self.wall_bridges.iter().zip(&outcomes) {
            match *o {
                WallOutcome::Force { a, f } => p.force[a] += f,
                WallOutcome::Rupture => {
                    self.film[br.key.0 as usize] += br.volume;
                    ev.wall_ruptured += 1;
                }
                WallOutcome::Pulled => {}
            }
        }
        if ev.wall_ruptured > 0 {
            keep(&mut self.wall_bridges, &outcomes, |o| {
                !matches!(o, WallOutcome::Rupture)
            });
        }
        // the bridges of the contacts that started: their pulls to the walls' contact laws (a
        // pull of 0 stays with the liquid, which would not learn of its contact's end)
        if handing {
            for &(a, w) in &contacts {
                if let Some(b) = find(&self.wall_bridges, (p.id[a], w)) {
                    let br = &mut self.wall_bridges[b];
                    if !br.pulled && br.at_contact != 0.0 && br.at_contact.is_finite() {
                        br.pulled = true;
                        adhesion.set_wall(a, w, br.at_contact);
                    }
                }
            }
        }
    }
}

/// Keeps the bridges whose outcome (`outcomes[k]` for `bridges[k]`) says they live.
fn keep<B, O>(bridges: &mut Vec<B>, outcomes: &[O], lives: impl Fn(&O) -> bool) {
    let mut k = 0;
    bridges.retain(|_| {
        k += 1;
        lives(&outcomes[k - 1])
    });
}

/// The union of two key-ordered wall-bridge lists with no key in common, in key order.
fn merge(old: Vec<WallBridge>, new: Vec<WallBridge>) -> Vec<WallBridge> {
    let mut out = Vec::with_capacity(old.len() + new.len());
    let (mut a, mut b) = (old.into_iter().peekable(), new.into_iter().peekable());
    loop {
        let take_a = match (a.peek(), b.peek()) {
            (Some(x), Some(y)) => x.key < y.key,
            (Some(_), None) => true,
            (None, Some(_)) => false,
            (None, None) => return out,
        };
        out.extend(if take_a { a.next() } else { b.next() });
    }
}
