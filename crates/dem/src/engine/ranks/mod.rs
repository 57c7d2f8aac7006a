//! A system cut over ranks: each rank owns a wedge of the simulated part about the vessel axis
//! ([`wedges`]) and steps a [`System`] of its own particles followed by *ghosts*, copies of
//! the particles within a halo of its wedge that other ranks own (or it owns itself, seen
//! through a periodic face). A halo link is (rank, turn): a neighbour rank's particles are
//! ghosts with the identity, a periodic image is a ghost turned by ±α, possibly from the
//! same rank.
//!
//! **Both sides compute a contact across a wedge face** (LAMMPS's `newton off`): each rank
//! has the ghosts on both sides of its wedge, evaluates every pair of its particles and
//! ghosts, and keeps the forces on its own. Each step costs one forward exchange (the
//! ghosts' positions, velocities and angular velocities after the drift) and no return of
//! forces. What this buys is that no contact history ever has to move between ranks:
//!
//! - A contact's history depends on its two particles' states alone, and a ghost's state is
//!   its owner's bit for bit, so a rank that evaluates a pair of two ghosts (it does: the
//!   system does not tell ghosts apart) keeps the very history the owner keeps.
//! - The halo is h = 2 r_max + skin wide. A particle that changes owner at a rebuild moved
//!   less than skin/2 since the last one, so it was within skin/2 of the face then, in the
//!   new owner's halo; each of its contacts is with a particle within 2 r_max + skin/2 of
//!   the face, also in the halo then. So the new owner has evaluated every contact of the
//!   particle since the last rebuild, with the particle's own wall contacts, and takes its
//!   history over from its ghost ([`crate::engine::system::Regrouped::from`]).
//! - A ghost new at a rebuild was beyond the halo at the last one, so more than 2 r_max +
//!   skin/2 from the face now, touching none of the rank's own particles: its fresh history
//!   is never used before its owner's would be.
//!
//! **Wet**, the halo is wider by the farthest a bridge reaches, each rank holds the bridges of
//! its own particles (across faces too, on both ranks), and a particle's film changes on its
//! owner alone; the two ranks of a bridge across a face agree on its volume by one exchange
//! of *offers* a step, and a particle that changes rank takes its liquid along
//! ([`crate::engine::liquid::ranked`] gives the rules, [`liquid`] carries them).
//!
//! The ghosts' own forces are incomplete (their partners beyond the halo are missing) and
//! unused: the next exchange overwrites them. Every rank decides the rebuild together (one
//! `any` per step). Ranks that own no particle are refused, and so is a lost particle (the
//! owned counts summed at every rebuild).

pub mod comm;
mod exchange;
mod liquid;
#[cfg(feature = "mpi")]
pub mod mpi;
mod state;
pub mod wedges;

use crate::engine::particles::Particles;
use crate::engine::system::{Builder, System};
use comm::Comm;
use state::{states, State};
use std::collections::HashMap;
use wedges::{Side, Wedges};

/// Tags of the messages of one exchange: ghosts' full states at a regroup, particles
/// changing owner, ghosts' motion every step (each + 0 to the lower neighbour, + 1 to the
/// upper), what is gathered to rank 0 (+ 0 particles, + 1 reports, + 2 totals, + 3
/// numbers), and, wet, the films' offers every step and the liquid of the particles that
/// change owner (+ 0 lower, + 1 upper).
const GHOSTS: u16 = 0;
const MIGRANTS: u16 = 2;
const MOTION: u16 = 4;
const GATHER: u16 = 6;
const OFFERS: u16 = 10;
const CARRIED: u16 = 12;

/// The first bytes of a rank's checkpoint (changed with its format).
const RANKS_TAG: &[u8; 8] = b"MNSRANK2";

/// The numbers of a particle's full state in a message: id, kind, radius, mass, inertia,
/// position, velocity, angular velocity.
const FULL: usize = 14;
/// The numbers of a ghost's motion in a message: position, velocity, angular velocity.
const MOTION_LEN: usize = 9;

/// Two images of one particle on a rank are at least the clearance apart; a ghost and the
/// slot it was before are the same numbers. This is the distance, relative to the radius,
/// within which two states of a particle are the same image.
const SAME_IMAGE: f64 = 1e-3;

fn side_tag(base: u16, side: Side) -> u16 {
    base + u16::from(side == Side::Upper)
}

/// One rank's part of a system cut into wedges, with its halo.
pub struct RankSystem<C: Comm> {
    /// The rank's particles and ghosts, and the contact law and walls of the whole.
    pub system: System,
    /// Its halo.
    pub halo: RankHalo<C>,
}

/// The halo of a rank's system: what it sends and receives every step, and the ids of its
/// ghosts. Its methods take the rank's system, which is kept apart from it (a mixing run
/// keeps it in its simulation).
pub struct RankHalo<C: Comm> {
    comm: C,
    wedges: Wedges,
    /// The halo's width h [m].
    reach: f64,
    /// How far beyond contact a bridge may reach [m]: h − 2 r_max (the skin, dry).
    allowance: f64,
    /// The particles of the whole system.
    total: u64,
    /// The particles this rank owns (local ids 0..owned).
    owned: usize,
    /// By local id (the system's particle ids): the particle's id in the whole system.
    gid: Vec<u32>,
    /// By local id: its index in the system now.
    index: Vec<usize>,
    /// Per side (lower, upper): the local ids whose motion goes to the neighbour there, and
    /// the turn by which it is sent.
    sends: [(Vec<u32>, i32); 2],
    /// Per side: the local id of each entry of the neighbour's message (`u32::MAX`: an image
    /// this rank holds already).
    receives: [Vec<u32>; 2],
    /// By local id: the side a ghost came from (0 lower, 1 upper; 2 for an own particle).
    ghost_side: Vec<u8>,
    /// The local ids of each particle id of the whole system that this rank holds.
    copies: HashMap<u32, Vec<u32>>,
    /// Particles this rank took over from a neighbour (or from itself, through a periodic
    /// face) since it was made.
    migrants: u64,
    /// Wall time in the halo since the clock was restarted [s]: its exchanges and
    /// reductions (the messages and the wait for the neighbours) and its regroups.
    halo_s: f64,
}

/// The whole system's sums ([`RankSystem::totals`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Totals {
    /// Kinetic energy, translational + rotational [J].
    pub kinetic_energy: f64,
    /// Particle–particle contacts.
    pub contacts: usize,
    /// Their largest and mean overlap relative to the smaller radius.
    pub max_overlap: f64,
    /// See `max_overlap`.
    pub mean_overlap: f64,
    /// The impeller's (and shaft's) torque about +z on the particles [N m].
    pub impeller_torque: f64,
}

/// One rank's share of the system and of the time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankReport {
    /// Particles the rank owns.
    pub owned: usize,
    /// Ghosts it holds.
    pub ghosts: usize,
    /// Wall time in the halo: its exchanges and reductions, waiting for the neighbours
    /// included, and its regroups at rebuilds [s].
    pub halo_s: f64,
    /// Wall time in the step's own phases (rebuilds, pairs, particle sums and walls,
    /// integration) [s].
    pub compute_s: f64,
}

impl<C: Comm> RankSystem<C> {
    /// This rank's part of the system that `builder` describes ([`RankHalo::new`]).
    ///
    /// # Errors
    /// As [`RankHalo::new`].
    pub fn new(builder: Builder, comm: C, axis_clearance: f64) -> crate::Result<Self> {
        let (system, halo) = RankHalo::new(builder, comm, axis_clearance)?;
        Ok(Self { system, halo })
    }

    /// This rank's part from a checkpoint ([`RankHalo::restore`]).
    ///
    /// # Errors
    /// As [`RankHalo::restore`].
    pub fn restore(r: &mut impl std::io::Read, builder: Builder, comm: C) -> crate::Result<Self> {
        let (system, halo) = RankHalo::restore(r, builder, comm)?;
        Ok(Self { system, halo })
    }

    /// One step of every rank together, dry ([`RankHalo::advance`]).
    ///
    /// # Errors
    /// As [`RankHalo::advance`].
    pub fn advance(&mut self) -> crate::Result<()> {
        self.halo.advance(&mut self.system)
    }

    /// The whole system's particles on rank 0 ([`RankHalo::gather`]).
    ///
    /// # Errors
    /// The exchange's.
    pub fn gather(&self) -> crate::Result<Option<Particles>> {
        self.halo.gather(&self.system)
    }

    /// The changes of rank so far, over all ranks ([`RankHalo::migrants`]).
    pub fn migrants(&self) -> u64 {
        self.halo.migrants()
    }

    /// Writes this rank's part ([`RankHalo::checkpoint`]).
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn checkpoint(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        self.halo.checkpoint(&self.system, w)
    }

    /// Restarts the clocks ([`RankHalo::restart_clock`]).
    pub fn restart_clock(&mut self) {
        self.halo.restart_clock(&mut self.system);
    }

    /// Every rank's report on rank 0 ([`RankHalo::reports`]).
    ///
    /// # Errors
    /// The exchange's.
    pub fn reports(&self) -> crate::Result<Option<Vec<RankReport>>> {
        self.halo.reports(&self.system)
    }

    /// The whole system's sums on rank 0 ([`RankHalo::totals`]).
    ///
    /// # Errors
    /// The exchange's.
    pub fn totals(&self) -> crate::Result<Option<Totals>> {
        self.halo.totals(&self.system)
    }

    /// The particles of the whole system.
    pub fn total(&self) -> u64 {
        self.halo.total()
    }

    /// The particles this rank owns, and the ghosts it holds.
    pub fn counts(&self) -> (usize, usize) {
        self.halo.counts(&self.system)
    }
}

impl<C: Comm> RankHalo<C> {
    /// This rank's part of the system that `builder` describes (every rank gives the same
    /// builder, with all the particles): the particles of its wedge (turned into the
    /// simulated part where they are outside it) and its ghosts. `axis_clearance` [m] is
    /// how near the axis a particle's centre can come (a shaft's radius plus the smallest
    /// particle radius; 0 without a shaft). Dry: [`RankHalo::with_bridges`] with no bridges.
    ///
    /// # Errors
    /// Wedges too narrow for the clearance, a rank without particles, or the builder's
    /// own errors.
    pub fn new(builder: Builder, comm: C, axis_clearance: f64) -> crate::Result<(System, Self)> {
        Self::with_bridges(builder, comm, axis_clearance, 0.0)
    }

    /// As [`RankHalo::new`], with bridges that live up to `bridge_reach` [m] beyond contact
    /// ([`crate::engine::liquid::Liquid::rupture_bound`]): the halo is h = 2 r_max +
    /// max(skin, bridge_reach) wide, so that at every regroup each bridge's partners are in
    /// its particle's part, and contacts as in the dry case.
    ///
    /// # Errors
    /// As [`RankHalo::new`].
    pub fn with_bridges(
        builder: Builder,
        comm: C,
        axis_clearance: f64,
        bridge_reach: f64,
    ) -> crate::Result<(System, Self)> {
        let (all, laws, walls, dt, skin, gravity, sector) = builder.into_parts();
        let wedges = Wedges::new(sector, comm.size())?;
        let r_max = all.radius.iter().copied().fold(0.0, f64::max);
        let allowance = skin.max(bridge_reach);
        let reach = 2.0 * r_max + allowance;
        wedges.check_clearance(axis_clearance, reach)?;
        let me = comm.rank();
        let owned: Vec<State> = (0..all.len())
            .filter_map(|k| {
                let (rank, turn) = wedges.home(&all.pos[k]);
                (rank == me).then(|| State::of(&all, k, all.id[k]).turned(&wedges, turn))
            })
            .collect();
        let mut halo = RankHalo {
            comm,
            wedges,
            reach,
            allowance,
            total: all.len() as u64,
            owned: 0,
            gid: Vec::new(),
            index: Vec::new(),
            sends: [(Vec::new(), 0), (Vec::new(), 0)],
            receives: [Vec::new(), Vec::new()],
            ghost_side: Vec::new(),
            copies: HashMap::new(),
            migrants: 0,
            halo_s: 0.0,
        };
        let (particles, n_owned, _) = halo.assemble(owned, None)?;
        let system = System::builder(particles, laws)
            .walls(walls)
            .time_step(dt)
            .skin(skin)
            .gravity(gravity)
            .owned(n_owned)
            .build()?;
        halo.reindex(system.particles());
        Ok((system, halo))
    }

    /// One step of every rank together ([`System::step_in`]), dry.
    ///
    /// # Errors
    /// The exchange's, or a particle lost.
    pub fn advance(&mut self, system: &mut System) -> crate::Result<()> {
        if !self.wedges.has_halo() {
            system.advance();
            return Ok(());
        }
        let rebuilds = system.stats.rebuilds;
        system.step_in(self)?;
        if system.stats.rebuilds != rebuilds {
            self.reindex(system.particles());
        }
        Ok(())
    }

    /// The whole system's particles, gathered on rank 0 (ids the whole system's, in id
    /// order; forces and torques zero); `None` on the other ranks.
    ///
    /// # Errors
    /// The exchange's.
    pub fn gather(&self, system: &System) -> crate::Result<Option<Particles>> {
        let h = self;
        let p = system.particles();
        let mut mine = Vec::with_capacity(system.owned() * FULL);
        for k in 0..system.owned() {
            State::of(p, k, h.gid[p.id[k] as usize]).write(&mut mine);
        }
        let Some(got) = h.to_first(GATHER, mine)? else {
            return Ok(None);
        };
        let mut all: Vec<State> = got.iter().flat_map(|x| states(x)).collect();
        all.sort_by_key(|s| s.gid);
        let mut out = Particles::default();
        for s in &all {
            s.push(&mut out);
        }
        out.id = all.iter().map(|s| s.gid).collect();
        Ok(Some(out))
    }

    /// The particles that changed owner (or turned through a periodic face) at this rank's
    /// rebuilds, summed over the ranks (every rank calls it).
    pub fn migrants(&self) -> u64 {
        self.comm.sum(self.migrants)
    }

    /// Writes this rank's part: the rank and rank count, the halo's lists, then its system
    /// ([`System::checkpoint`]); restored by [`RankHalo::restore`] on the same rank
    /// with the same rank count, the run continues bit-identically.
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn checkpoint(&self, system: &System, w: &mut impl std::io::Write) -> std::io::Result<()> {
        use crate::io::checkpoint::Writer;
        let h = self;
        let mut o = Writer(w);
        o.tag(RANKS_TAG)?;
        o.u64s(&[
            u64::from(h.comm.rank()),
            u64::from(h.comm.size()),
            h.total,
            h.owned as u64,
            h.migrants,
        ])?;
        o.f64s(&[h.reach, h.allowance])?;
        o.u32s(&h.gid)?;
        for (ids, turn) in &h.sends {
            o.u32s(ids)?;
            o.u64s(&[*turn as i64 as u64])?;
        }
        for map in &h.receives {
            o.u32s(map)?;
        }
        system.checkpoint(w)
    }

    /// This rank's part from a [`RankHalo::checkpoint`], over the walls, laws and sector
    /// of `builder` (its particles are not used), on `comm`.
    ///
    /// # Errors
    /// A checkpoint written on another rank or for another rank count (the message names
    /// both), or one that is truncated or does not match.
    pub fn restore(
        r: &mut impl std::io::Read,
        builder: Builder,
        comm: C,
    ) -> crate::Result<(System, Self)> {
        use crate::io::checkpoint::Reader;
        let (_, laws, walls, _, _, _, sector) = builder.into_parts();
        let mut i = Reader(r);
        i.tag(RANKS_TAG)?;
        let [rank, size, total, owned, migrants] = i.u64_array()?;
        if (rank, size) != (u64::from(comm.rank()), u64::from(comm.size())) {
            return Err(format!(
                "a checkpoint of rank {rank} of {size} cannot resume on rank {} of {}: resume \
                 on {size} ranks",
                comm.rank(),
                comm.size()
            )
            .into());
        }
        let [reach, allowance] = i.f64_array()?;
        let gid = i.u32s()?;
        let mut sends: [(Vec<u32>, i32); 2] = Default::default();
        for s in &mut sends {
            let ids = i.u32s()?;
            let [turn] = i.u64_array()?;
            *s = (ids, turn as i64 as i32);
        }
        let receives = [i.u32s()?, i.u32s()?];
        let mut system = System::restore(r, walls, laws, None)?;
        system.set_owned(owned as usize)?;
        let n = system.particles().len();
        let bad = |k: &u32| *k as usize >= n;
        if gid.len() != n || sends.iter().any(|s| s.0.iter().any(bad)) {
            return Err(format!(
                "the halo's lists do not match the system's {n} particles: a damaged checkpoint"
            )
            .into());
        }
        let wedges = Wedges::new(sector, comm.size())?;
        let mut halo = RankHalo {
            comm,
            wedges,
            reach,
            allowance,
            total,
            owned: owned as usize,
            gid,
            index: Vec::new(),
            sends,
            receives,
            ghost_side: Vec::new(),
            copies: HashMap::new(),
            migrants,
            halo_s: 0.0,
        };
        halo.index_ghosts();
        halo.reindex(system.particles());
        Ok((system, halo))
    }

    /// Restarts the clocks of the step's phases and of the halo.
    pub fn restart_clock(&mut self, system: &mut System) {
        self.halo_s = 0.0;
        system.stats = Default::default();
    }

    /// Every rank's [`RankReport`], on rank 0 in rank order (`None` on the others).
    ///
    /// # Errors
    /// The exchange's.
    pub fn reports(&self, system: &System) -> crate::Result<Option<Vec<RankReport>>> {
        let (owned, ghosts) = self.counts(system);
        let st = &system.stats;
        let compute = st.rebuild_s + st.pairs_s + st.particles_s + st.integrate_s;
        let mine = vec![owned as f64, ghosts as f64, self.halo_s, compute];
        let Some(got) = self.to_first(GATHER + 1, mine)? else {
            return Ok(None);
        };
        Ok(Some(
            (got.iter())
                .map(|x| RankReport {
                    owned: x[0] as usize,
                    ghosts: x[1] as usize,
                    halo_s: x[2],
                    compute_s: x[3],
                })
                .collect(),
        ))
    }

    /// The whole system's kinetic energy [J] and particle–particle contacts (with the
    /// largest and mean overlap relative to the smaller radius, as
    /// [`System::contact_stats`]), and the impeller's torque on its particles in the last
    /// step [N m]: on rank 0, each rank's sums added in rank order; `None` on the others.
    ///
    /// # Errors
    /// The exchange's.
    pub fn totals(&self, system: &System) -> crate::Result<Option<Totals>> {
        let s = system;
        let c = s.contact_sums();
        let ke = s.particles().kinetic_energy_of_first(s.owned());
        let peak = c.peak.map_or(0.0, |p| p.overlap);
        let mine = vec![ke, c.halves as f64, c.weighted, peak, s.impeller_torque()];
        let Some(got) = self.to_first(GATHER + 2, mine)? else {
            return Ok(None);
        };
        let sum = |k: usize| got.iter().map(|x| x[k]).sum::<f64>();
        let halves = sum(1);
        Ok(Some(Totals {
            kinetic_energy: sum(0),
            contacts: (halves / 2.0) as usize,
            max_overlap: got.iter().map(|x| x[3]).fold(0.0, f64::max),
            mean_overlap: if halves > 0.0 {
                sum(2) / (0.5 * halves)
            } else {
                0.0
            },
            impeller_torque: sum(4),
        }))
    }

    /// The particles of the whole system.
    pub fn total(&self) -> u64 {
        self.total
    }

    /// The particles this rank owns, and the ghosts it holds.
    pub fn counts(&self, system: &System) -> (usize, usize) {
        let owned = system.owned();
        (owned, system.particles().len() - owned)
    }
}
