//! One owner for a step and for the state a run resumes from: the system and, wet, its liquid
//! (the step's [`crate::ContactHook`]). A mixing run, the benchmark and the tools step a
//! [`Simulation`]; it checkpoints and restores both parts together.

use crate::engine::liquid::{Events, Liquid};
use crate::engine::particles::Particles;
use crate::engine::sector::Sector;
use crate::engine::system::{Laws, System, WallEntry};

/// A system and, in a wet run, its liquid.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The particles, walls and contact law.
    pub system: System,
    /// The films and bridges of a wet run; `None` dry.
    pub liquid: Option<Liquid>,
}

impl Simulation {
    /// The system `system` with the liquid `liquid` (`None`: dry).
    pub fn new(system: System, liquid: Option<Liquid>) -> Self {
        Self { system, liquid }
    }

    /// One step: the system's, with the liquid's forces beyond contact in a wet run. Returns
    /// what happened to the liquid (`None` dry).
    pub fn step(&mut self) -> Option<Events> {
        match &mut self.liquid {
            None => {
                self.system.advance();
                None
            }
            Some(l) => {
                self.system.step(l);
                Some(l.events)
            }
        }
    }

    /// The wall time spent in the liquid's part of the steps since it was made or restored
    /// [s] (0 dry).
    pub fn liquid_s(&self) -> f64 {
        self.liquid
            .as_ref()
            .map_or(0.0, |l| l.stats.phases().iter().map(|p| p.1).sum())
    }

    /// Writes the state: the system's, then the liquid's in a wet run; restored by
    /// [`Simulation::restore`], the run continues bit-identically.
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn checkpoint(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        self.system.checkpoint(w)?;
        if let Some(l) = &self.liquid {
            l.checkpoint(w)?;
        }
        Ok(())
    }

    /// The state of a [`Simulation::checkpoint`] over the scene's `walls`, `laws` and
    /// periodic `sector`; `wet`
    /// makes the liquid of a wet scene for the restored particles (its wetting; the films and
    /// bridges are then read), `None` for a dry one.
    ///
    /// # Errors
    /// A message saying what does not match or is truncated.
    pub fn restore(
        r: &mut impl std::io::Read,
        walls: Vec<WallEntry>,
        laws: Laws,
        sector: Option<Sector>,
        wet: impl FnOnce(&Particles) -> crate::Result<Option<Liquid>>,
    ) -> crate::Result<Self> {
        let system = System::restore(r, walls, laws, sector)?;
        Self::with_restored_liquid(system, r, wet)
    }

    /// `system` with the liquid that `wet` makes for its particles (`None`: dry), its films
    /// and bridges read from `r` ([`crate::engine::liquid::Liquid::restore`]): the second
    /// part of [`Simulation::restore`], and of a rank's part after its halo and system.
    ///
    /// # Errors
    /// A message saying what does not match or is truncated.
    pub fn with_restored_liquid(
        system: System,
        r: &mut impl std::io::Read,
        wet: impl FnOnce(&Particles) -> crate::Result<Option<Liquid>>,
    ) -> crate::Result<Self> {
        let mut liquid = wet(system.particles())?;
        if let Some(l) = &mut liquid {
            l.restore(system.particles(), r)
                .map_err(|e| format!("its liquid: {e}"))?;
        }
        Ok(Self { system, liquid })
    }
}
