//! A system that is one rank's part of a larger one: its own particles and, after them, the
//! ghosts that a [`Halo`] copies from their owners (other ranks' particles near this rank's
//! part, or this rank's own turned through a periodic face). The system steps them all like
//! any particles; the halo overwrites the ghosts after every drift and hands the system a new
//! particle set at every rebuild ([`crate::engine::ranks`] says why that is enough).

use super::ContactHook;
use super::System;
use crate::engine::particles::Particles;

/// The particles of a system after a regroup: its own first, then its ghosts.
#[derive(Debug, Clone, Default)]
pub struct Regrouped {
    /// The new particles (ids 0..n, as any particle set's).
    pub particles: Particles,
    /// How many of them, from the first, are the system's own.
    pub owned: usize,
    /// For each new particle, the index it had in the system before (its contact history,
    /// with particles and walls, carries over), `u32::MAX` for a particle new to it.
    pub from: Vec<u32>,
}

/// Keeps a system's ghosts up to date ([`System::step_in`]).
pub trait Halo {
    /// After the drift: overwrites the ghosts' positions, velocities and angular velocities
    /// with their owners', and says whether the pair lists are rebuilt in this step, which
    /// every rank must agree on: `moved` (some particle of this system moved skin/2 since the
    /// last rebuild) on any rank.
    ///
    /// # Errors
    /// What went wrong with the exchange.
    fn refresh(&mut self, p: &mut Particles, moved: bool) -> crate::Result<bool>;

    /// At a rebuild: the new particle set of the system whose particles are now `p`: the
    /// particles that left its part given to their new owners and those that entered taken
    /// over, and the ghosts of the new parts.
    ///
    /// # Errors
    /// What went wrong with the exchange, or a particle lost.
    fn regroup(&mut self, p: &Particles) -> crate::Result<Regrouped>;
}

impl System {
    /// Particles [0, owned) are this system's own, the rest ghosts.
    pub fn owned(&self) -> usize {
        self.owned
    }

    /// Sets how many particles, from the first, are the system's own (a restored rank's
    /// part: the system's checkpoint does not hold it).
    ///
    /// # Errors
    /// More than the particles.
    pub(crate) fn set_owned(&mut self, owned: usize) -> crate::Result<()> {
        if owned > self.particles.len() {
            return Err(format!(
                "{owned} owned particles of {}: at most all of them",
                self.particles.len()
            )
            .into());
        }
        self.owned = owned;
        Ok(())
    }

    /// One velocity-Verlet step of `dt` of a system whose ghosts `halo` keeps: the first half
    /// kick and the drift, the halo's refresh (and at a rebuild its regroup, with every
    /// contact whose two particles stay carried over), the contact forces, the halo as the
    /// step's hook (its liquid, wet), the second half kick. The ghosts' forces are computed and not used: the next refresh overwrites
    /// them.
    ///
    /// # Errors
    /// The halo's.
    pub fn step_in(&mut self, halo: &mut (impl Halo + ContactHook)) -> crate::Result<()> {
        let moved = self.kick_and_drift();
        let rebuild = halo.refresh(&mut self.particles, moved)?;
        if rebuild {
            let r = halo.regroup(&self.particles)?;
            self.adopt(r)?;
        }
        self.forces_and_kick(rebuild, halo);
        Ok(())
    }

    /// Takes the particles of a regroup; the next force evaluation rebuilds the pair lists
    /// and carries the contacts of the particles that stayed over.
    fn adopt(&mut self, r: Regrouped) -> crate::Result<()> {
        let (n, old) = (r.particles.len(), self.particles.len());
        if self.sector.is_some() || r.from.len() != n || r.owned > n {
            return Err(format!(
                "a regroup of {n} particles ({} owned, {} origins) into a system of {old} \
                 {}: a system with a halo has no sector of its own, and one origin per particle",
                r.owned,
                r.from.len(),
                if self.sector.is_some() {
                    "with a sector"
                } else {
                    "without a sector"
                }
            )
            .into());
        }
        r.particles.check()?;
        let mut adopted = vec![u32::MAX; old];
        let mut walls = Vec::with_capacity(n);
        for (k, &o) in r.from.iter().enumerate() {
            if o == u32::MAX {
                walls.push(Default::default());
                continue;
            }
            let slot = adopted.get_mut(o as usize).filter(|a| **a == u32::MAX);
            let Some(slot) = slot else {
                return Err(format!(
                    "a regroup gives particle {k} the origin {o}: outside 0..{old} or repeated"
                )
                .into());
            };
            *slot = k as u32;
            walls.push(std::mem::take(&mut self.wall_history[o as usize]));
        }
        self.particles = r.particles;
        self.owned = r.owned;
        self.wall_history = walls;
        self.adopted = Some(adopted);
        self.valid = false;
        Ok(())
    }
}
