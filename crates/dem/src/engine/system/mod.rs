//! The simulated system and its time step: velocity Verlet for translation and rotation,
//! forces from the composed contact law over the Verlet pair list and the walls.
//!
//! **Deterministic in parallel**: the pair list is cut into chunks of a fixed size; each chunk
//! detects its contacts and evaluates their law (four contacts per SIMD group, each contact
//! independently) into the chunk's compact contact list. Then contiguous blocks of particles
//! take, from those lists in ascending pair order, the contacts of their particles, and add
//! their wall contacts. Every particle adds its contacts in ascending pair order whatever the
//! blocks, so no floating-point sum depends on the schedule: 1 and 2 threads give
//! bit-identical trajectories.
//!
//! Per step the phases are timed ([`Stats`]): rebuilds (Morton re-sort, cell search, history
//! carried over, mesh candidates), the pair loop, the per-particle sums with the walls, and
//! the velocity-Verlet updates.

mod checkpoint;
mod halo;
mod integrate;
mod laws;
mod pairs;
mod rebuild;
mod touching;
mod walls;

pub use checkpoint::CHECKPOINT_TAG;
pub use halo::{Halo, Regrouped};
pub use laws::Laws;
pub use touching::{Adhesion, ContactHook, Contacts, Slot, Touching};
pub use walls::{WallContacts, WallEntry};

use crate::engine::contact::{Effect, History};
use crate::engine::particles::{Particles, V3};
use crate::engine::sector::Sector;
use integrate::share;
use pairs::{add_contacts, add_image_contacts, larger, ChunkContacts, PairOverlap, CHUNK};
use rayon::prelude::*;
use touching::FnHook;
use walls::{add_wall_contacts, WallEvents, WallScratch};

/// Particle–particle contacts at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactStats {
    /// Pairs in contact.
    pub contacts: usize,
    /// Largest overlap relative to the smaller radius.
    pub max_overlap: f64,
    /// Mean overlap of the contacts relative to the smaller radius.
    pub mean_overlap: f64,
    /// The contact with the largest overlap, and where it is (`None` without contacts).
    pub peak: Option<PeakContact>,
}

/// The sums of [`System::contact_sums`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactSums {
    /// Contacts, each counted once per particle of it that the system owns.
    pub halves: u64,
    /// The overlaps relative to the smaller radius, each weighted as `halves` counts it, over
    /// 2 (the whole system's sum of overlaps when it owns every particle).
    pub weighted: f64,
    /// The largest overlap of a contact with a particle the system owns, and where it is.
    pub peak: Option<PeakContact>,
}

/// The largest particle–particle overlap at one instant, and where it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakContact {
    /// The overlap relative to the smaller radius.
    pub overlap: f64,
    /// The contact point: on the line of centres, midway between the two surfaces [m].
    pub point: V3,
    /// The smaller radius of the pair [m].
    pub smaller_radius: f64,
}

/// Counters of the run, and the wall time spent in each phase of the step (not part of the
/// state: a restored system starts them at zero).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Neighbour-list rebuilds.
    pub rebuilds: u64,
    /// Rebuilds of mesh candidate lists alone (a mesh moved skin/2, the particles did not;
    /// not part of the checkpointed state).
    pub mesh_rebuilds: u64,
    /// Wall time in neighbour-list rebuilds (sort, pair search, history carry-over) [s].
    pub rebuild_s: f64,
    /// Wall time in the pair loop (contact detection and the contact law) [s].
    pub pairs_s: f64,
    /// Wall time in the per-particle sums of pair effects and the wall contacts [s].
    pub particles_s: f64,
    /// Wall time in the velocity-Verlet updates, with the check of displacements since the
    /// last rebuild [s].
    pub integrate_s: f64,
}

impl std::ops::AddAssign for Stats {
    /// Adds the counters and times of another run (e.g. of several copies of one state).
    fn add_assign(&mut self, o: Self) {
        self.rebuilds += o.rebuilds;
        self.mesh_rebuilds += o.mesh_rebuilds;
        self.rebuild_s += o.rebuild_s;
        self.pairs_s += o.pairs_s;
        self.particles_s += o.particles_s;
        self.integrate_s += o.integrate_s;
    }
}

/// A DEM system.
#[derive(Debug, Clone)]
pub struct System {
    particles: Particles,
    walls: Vec<WallEntry>,
    laws: Laws,
    gravity: V3,
    dt: f64,
    time: f64,
    step: u64,
    skin: f64,
    /// Counters (free to reset: they are not part of the state).
    pub stats: Stats,
    pairs: Vec<(u32, u32)>,
    pair_history: Vec<History>,
    /// The contacts of each chunk of [`CHUNK`] pairs.
    chunks: Vec<ChunkContacts>,
    /// The periodic sector (`None`: the whole vessel), and for each mesh wall (by wall index)
    /// the triangle each triangle becomes turned by +α (checked at build: the mesh is
    /// symmetric).
    sector: Option<Sector>,
    mesh_turns: Vec<Option<Vec<u32>>>,
    /// In a sector, the image pairs (i, j): i and the image of j turned by +α, ascending,
    /// with their histories (springs in i's frame) and contacts, as the direct pairs'.
    image_pairs: Vec<(u32, u32)>,
    image_history: Vec<History>,
    image_chunks: Vec<ChunkContacts>,
    /// Each particle's wall contacts and its bridges' pulls there (by index).
    wall_history: Vec<WallContacts>,
    /// Per block of particles of the per-particle pass, this step's wall contact events, in
    /// particle order, and the pass's scratch.
    wall_events: Vec<WallEvents>,
    wall_scratch: Vec<WallScratch>,
    /// Each particle's torque about +z from the turning walls in the last force evaluation
    /// [N m] (by index; [`System::impeller_torque`]).
    drive: Vec<f64>,
    /// Scratch: the wall pulls the liquid sets in a step.
    wall_pulls: Vec<(u32, u32, f64)>,
    /// Per particle, the walls it may touch until the next rebuild (bit w for wall w; walls
    /// from 31 on share bit 31): most particles touch none and skip the walls.
    near_walls: Vec<u32>,
    reference: Vec<V3>,
    valid: bool,
    /// Particles [0, owned) are this system's own; the rest are ghosts, copies of other
    /// ranks' particles (or of its own, turned) that a [`Halo`] keeps up to date: re-sorts
    /// keep them after the owned ones (`owned` = the particle count without a halo).
    owned: usize,
    /// After [`System::adopt`], each old particle's index in the adopted set (`u32::MAX`:
    /// gone), for the next rebuild to carry contact history over.
    adopted: Option<Vec<u32>>,
}

/// A checked way to a [`System`]: the particles and the laws, then the walls, the time step,
/// the Verlet skin and gravity (−9.81 m/s² along z unless set), checked at
/// [`Builder::build`], which evaluates the forces once so that the first step starts from
/// them (a system's caches are sized to its particles then: its particles are fixed).
#[derive(Debug, Clone)]
pub struct Builder {
    particles: Particles,
    laws: Laws,
    walls: Vec<WallEntry>,
    dt: f64,
    skin: f64,
    gravity: V3,
    sector: Option<Sector>,
    owned: Option<usize>,
}

impl Builder {
    /// The walls (none unless set).
    pub fn walls(mut self, walls: Vec<WallEntry>) -> Self {
        self.walls = walls;
        self
    }

    /// The time step [s], in (0, ∞).
    pub fn time_step(mut self, dt: f64) -> Self {
        self.dt = dt;
        self
    }

    /// The Verlet skin [m], in [0, ∞).
    pub fn skin(mut self, skin: f64) -> Self {
        self.skin = skin;
        self
    }

    /// Gravity [m/s²], finite.
    pub fn gravity(mut self, g: V3) -> Self {
        self.gravity = g;
        self
    }

    /// A periodic sector about the z axis (`None`, the default: the whole vessel). The walls
    /// must have its symmetry (meshes are checked at [`Builder::build`]); particles outside
    /// it are turned into it at the first rebuild.
    pub fn sector(mut self, sector: Option<Sector>) -> Self {
        self.sector = sector;
        self
    }

    /// The particles from `owned` on are ghosts kept up to date by a [`Halo`] (see
    /// [`System::step_in`]); without it every particle is the system's own.
    pub fn owned(mut self, owned: usize) -> Self {
        self.owned = Some(owned);
        self
    }

    /// The particles, laws, walls, time step [s], skin [m], gravity [m/s²] and sector set so
    /// far (for [`crate::engine::ranks`], which builds one system per rank from them).
    pub fn into_parts(
        self,
    ) -> (
        Particles,
        Laws,
        Vec<WallEntry>,
        f64,
        f64,
        V3,
        Option<Sector>,
    ) {
        (
            self.particles,
            self.laws,
            self.walls,
            self.dt,
            self.skin,
            self.gravity,
            self.sector,
        )
    }

    /// Checks that `walls` have the symmetry of `sector` (every mesh is n-fold symmetric
    /// about z: [`crate::engine::walls::Mesh::turn_map`]; the analytic walls are).
    ///
    /// # Errors
    /// The wall and the triangle without an image.
    pub fn check_walls(walls: &[WallEntry], sector: Option<&Sector>) -> crate::Result<()> {
        rebuild::mesh_turns(walls, sector).map(|_| ())
    }

    /// The system, its forces evaluated.
    ///
    /// # Errors
    /// A message naming the value out of its range: the time step, the skin, gravity, or a
    /// particle array that does not match the others, a radius or mass that is not positive;
    /// in a sector, a mesh wall without the sector's symmetry.
    pub fn build(self) -> crate::Result<System> {
        let range = |what: &str, v: f64, ok: bool, r: &str| {
            if ok {
                Ok(())
            } else {
                Err(format!("{what} = {v} is outside the valid range {r}"))
            }
        };
        range(
            "time step [s]",
            self.dt,
            self.dt > 0.0 && self.dt.is_finite(),
            "(0, inf)",
        )?;
        let skin = self.skin;
        range(
            "skin [m]",
            skin,
            skin >= 0.0 && skin.is_finite(),
            "[0, inf)",
        )?;
        let g = self.gravity.norm();
        range("|gravity| [m/s^2]", g, g.is_finite(), "[0, inf)")?;
        self.particles.check()?;
        let n = self.particles.len();
        let owned = self.owned.unwrap_or(n);
        if owned > n {
            return Err(format!("{owned} owned particles of {n}: at most all of them").into());
        }
        let mesh_turns = rebuild::mesh_turns(&self.walls, self.sector.as_ref())?;
        let mut s = System {
            particles: self.particles,
            walls: self.walls,
            laws: self.laws,
            gravity: self.gravity,
            dt: self.dt,
            time: 0.0,
            step: 0,
            skin,
            stats: Stats::default(),
            pairs: Vec::new(),
            pair_history: Vec::new(),
            chunks: Vec::new(),
            sector: self.sector,
            mesh_turns,
            image_pairs: Vec::new(),
            image_history: Vec::new(),
            image_chunks: Vec::new(),
            wall_history: vec![WallContacts::default(); n],
            wall_events: Vec::new(),
            wall_scratch: Vec::new(),
            drive: Vec::new(),
            wall_pulls: Vec::new(),
            near_walls: vec![u32::MAX; n],
            reference: Vec::new(),
            valid: false,
            owned,
            adopted: None,
        };
        s.compute_forces(true);
        Ok(s)
    }
}

impl System {
    /// A [`Builder`] of a system of `particles` under `laws`.
    pub fn builder(particles: Particles, laws: Laws) -> Builder {
        Builder {
            particles,
            laws,
            walls: Vec::new(),
            dt: f64::NAN,
            skin: 0.0,
            gravity: V3::new(0.0, 0.0, -9.81),
            sector: None,
            owned: None,
        }
    }

    /// The particles (their order changes at neighbour rebuilds; `id` names each).
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// The particles, leaving the system.
    pub fn into_particles(self) -> Particles {
        self.particles
    }

    /// Sets the velocity [m/s] and angular velocity [rad/s] of particle `k` (an index); the
    /// forces of this instant stay those of the old velocities (damping) until the next step.
    pub fn set_velocity(&mut self, k: usize, v: V3, omega: V3) {
        self.particles.vel[k] = v;
        self.particles.omega[k] = omega;
    }

    /// The walls.
    pub fn walls(&self) -> &[WallEntry] {
        &self.walls
    }

    /// The contact laws.
    pub fn laws(&self) -> &Laws {
        &self.laws
    }

    /// Gravity [m/s²].
    pub fn gravity(&self) -> V3 {
        self.gravity
    }

    /// The time step [s].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// The Verlet skin [m].
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// The periodic sector (`None`: the whole vessel).
    pub fn sector(&self) -> Option<&Sector> {
        self.sector.as_ref()
    }

    /// Sets the clock back to t = 0, step 0, keeping the state (a settled bed starts its
    /// mixing at 0); moving walls take their position at t = 0.
    pub fn restart_clock(&mut self) {
        self.time = 0.0;
        self.step = 0;
        for w in &mut self.walls {
            w.wall.set_time(0.0);
        }
    }

    /// Evaluates every force and torque at the current state, after a rebuild if some
    /// particle has `moved` skin/2 since the last.
    fn compute_forces(&mut self, moved: bool) {
        for w in &mut self.walls {
            w.wall.set_time(self.time);
        }
        let t0 = std::time::Instant::now();
        self.maybe_rebuild(moved);
        let t1 = std::time::Instant::now();
        self.stats.rebuild_s += (t1 - t0).as_secs_f64();
        let p = &self.particles;
        let laws = &self.laws;
        let dt = self.dt;
        // one pass over the pairs, in fixed chunks (each a task of its own: the chunks' costs
        // differ by a factor of two, and rayon's default split leaves too few tasks to
        // balance them)
        self.chunks
            .par_iter_mut()
            .zip(self.pairs.par_chunks(CHUNK))
            .zip(self.pair_history.par_chunks_mut(CHUNK))
            .with_max_len(1)
            .for_each(|((c, pairs), hist)| c.evaluate(p, laws, dt, (pairs, None), hist));
        if let Some(sector) = &self.sector {
            (self.image_chunks.par_iter_mut())
                .zip(self.image_pairs.par_chunks(CHUNK))
                .zip(self.image_history.par_chunks_mut(CHUNK))
                .with_max_len(1)
                .for_each(|((c, pairs), hist)| {
                    c.evaluate(p, laws, dt, (pairs, Some(sector)), hist)
                });
        }
        let t2 = std::time::Instant::now();
        self.stats.pairs_s += (t2 - t1).as_secs_f64();
        let (chunks, images, sector) = (&self.chunks, &self.image_chunks, &self.sector);
        let (walls, g) = (&self.walls, self.gravity);
        let near_walls = &self.near_walls;
        let mut force = std::mem::take(&mut self.particles.force);
        let mut torque = std::mem::take(&mut self.particles.torque);
        let p = &self.particles;
        // particles in contiguous blocks, one per thread (see `add_contacts`)
        let per = share(p.len());
        let blocks = p.len().div_ceil(per);
        self.wall_events.resize(blocks, WallEvents::default());
        self.wall_scratch.resize(blocks, WallScratch::default());
        self.drive.resize(p.len(), 0.0);
        force
            .par_chunks_mut(per)
            .zip(torque.par_chunks_mut(per))
            .zip(self.wall_history.par_chunks_mut(per))
            .zip(self.wall_events.par_iter_mut())
            .zip(self.wall_scratch.par_iter_mut())
            .zip(self.drive.par_chunks_mut(per))
            .enumerate()
            .for_each(|(b, (((((f, t), wh), events), scratch), drive))| {
                events.started.clear();
                events.stopped.clear();
                let s = b * per;
                for (k, (f, t)) in f.iter_mut().zip(t.iter_mut()).enumerate() {
                    *f = g * p.mass[s + k];
                    *t = V3::zeros();
                }
                add_contacts(chunks, s, f, t);
                if let Some(sector) = sector {
                    add_image_contacts(images, sector, s, f, t);
                }
                let each = f.iter_mut().zip(t).zip(wh).zip(drive.iter_mut());
                for (o, (((f, t), wh), drive)) in each.enumerate() {
                    let k = s + o;
                    if near_walls[k] == 0 {
                        *drive = 0.0;
                        // (most particles: nothing to write)
                        if !wh.contacts.is_empty() {
                            for &(w, _, _) in &wh.contacts {
                                if events.stopped.last() != Some(&(k as u32, w)) {
                                    events.stopped.push((k as u32, w));
                                }
                            }
                            wh.contacts.clear();
                            wh.pulls.clear();
                        }
                    } else {
                        let near = near_walls[k];
                        add_wall_contacts(
                            p, k, walls, near, laws, dt, wh, scratch, events, f, t, drive,
                        );
                    }
                }
            });
        self.particles.force = force;
        self.particles.torque = torque;
        self.stats.particles_s += t2.elapsed().as_secs_f64();
    }

    /// The torque about the +z axis [N m] that the turning walls (the impeller and its shaft,
    /// [`crate::Wall::turns`]) exerted on the particles in the last force evaluation: the
    /// torque that drives the bed, which the motor supplies (of the simulated part: a sector's
    /// is one copy's share; of a rank's part, its own particles' share). The particles'
    /// contributions summed in index order (the same on any thread count); 0 before the
    /// first step.
    pub fn impeller_torque(&self) -> f64 {
        self.drive.iter().take(self.owned).sum()
    }

    /// The largest particle–particle overlap among the contacts of the last force evaluation
    /// (the current positions; image pairs through a sector's faces included), and where it
    /// is; `None` without contacts. Kept by the pair loop, so a caller can follow it every
    /// step (the largest overlap between two samples) without a pass of its own over the
    /// pairs. Of equal overlaps, the first in pair order, direct pairs before images.
    pub fn peak_contact(&self) -> Option<PeakContact> {
        let fold = |c: &[ChunkContacts]| c.iter().map(|c| c.peak).fold((0.0, (0, 0)), larger);
        let (direct, image) = (fold(&self.chunks), fold(&self.image_chunks));
        let (peak, turned) = if image.0 > direct.0 {
            (image, true)
        } else {
            (direct, false)
        };
        (peak.0 > 0.0).then(|| self.contact_at(peak, turned))
    }

    /// The position [m] of particle `j` (an index) as partner of a pair: its own, or in an
    /// image pair (`turned`) its image turned by +α.
    fn partner(&self, j: usize, turned: bool) -> V3 {
        match (&self.sector, turned) {
            (Some(s), true) => s.turn(&self.particles.pos[j]),
            _ => self.particles.pos[j],
        }
    }

    /// The [`PeakContact`] of the pair (i, j) (particle indices; `turned`: an image pair) with
    /// the overlap `overlap`.
    fn contact_at(&self, (overlap, (i, j)): PairOverlap, turned: bool) -> PeakContact {
        let p = &self.particles;
        let (i, j) = (i as usize, j as usize);
        let x_j = self.partner(j, turned);
        let n = (x_j - p.pos[i]).normalize();
        let (on_i, on_j) = (p.pos[i] + n * p.radius[i], x_j - n * p.radius[j]);
        PeakContact {
            overlap,
            point: 0.5 * (on_i + on_j),
            smaller_radius: p.radius[i].min(p.radius[j]),
        }
    }

    /// Particle–particle contacts now (image pairs through a sector's faces included), with
    /// the largest and the mean overlap relative to the smaller radius (summed in fixed
    /// chunks, direct pairs then images: the same on any thread count) and where the largest
    /// is (of equal ones, the first in pair order, direct pairs before images).
    pub fn contact_stats(&self) -> ContactStats {
        let s = self.contact_sums();
        let contacts = (s.halves / 2) as usize;
        ContactStats {
            contacts,
            max_overlap: s.peak.map_or(0.0, |c| c.overlap),
            mean_overlap: if s.halves > 0 {
                s.weighted / (0.5 * s.halves as f64)
            } else {
                0.0
            },
            peak: s.peak,
        }
    }

    /// The sums behind [`System::contact_stats`], each contact counted twice when the system
    /// owns both its particles, once when it owns one and not at all between two ghosts: so
    /// that the sums of the ranks of a system cut over ranks count each contact twice, as the
    /// sums of the whole system do.
    pub fn contact_sums(&self) -> ContactSums {
        let (p, owned) = (&self.particles, self.owned);
        let over = |pairs: &[(u32, u32)], turned: bool| {
            let parts: Vec<(u64, PairOverlap, f64)> = (pairs.par_chunks(CHUNK))
                .map(|pairs| {
                    pairs
                        .iter()
                        .filter_map(|&(i, j)| {
                            let (a, b) = (i as usize, j as usize);
                            let w = u64::from(a < owned) + u64::from(b < owned);
                            let d = p.radius[a] + p.radius[b]
                                - (p.pos[a] - self.partner(b, turned)).norm();
                            (d > 0.0 && w > 0)
                                .then(|| (w, (d / p.radius[a].min(p.radius[b]), (i, j))))
                        })
                        .fold((0, (0.0, (0, 0)), 0.0), |(n, m, s), (w, d)| {
                            (n + w, larger(m, d), s + w as f64 * d.0)
                        })
                })
                .collect();
            (parts.iter()).fold((0, (0.0, (0, 0)), 0.0), |(n, m, s), &(a, b, c)| {
                (n + a, larger(m, b), s + c)
            })
        };
        let (direct, image) = (over(&self.pairs, false), over(&self.image_pairs, true));
        let halves = direct.0 + image.0;
        let (peak, turned) = if image.1 .0 > direct.1 .0 {
            (image.1, true)
        } else {
            (direct.1, false)
        };
        ContactSums {
            halves,
            weighted: 0.5 * (direct.2 + image.2),
            peak: (halves > 0).then(|| self.contact_at(peak, turned)),
        }
    }

    /// Heap bytes held by the particle arrays, the pair list with its history and scratch, and
    /// the wall-contact history (capacities, not lengths).
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        let p = &self.particles;
        let v3 = size_of::<V3>();
        p.id.capacity() * 4
            + p.kind.capacity()
            + (p.radius.capacity() + p.mass.capacity() + p.inertia.capacity()) * 8
            + (p.pos.capacity() + p.vel.capacity() + p.omega.capacity()) * v3
            + (p.force.capacity() + p.torque.capacity()) * v3
            + (self.pairs.capacity() + self.image_pairs.capacity()) * size_of::<(u32, u32)>()
            + (self.pair_history.capacity() + self.image_history.capacity()) * size_of::<History>()
            + (self.chunks.capacity() + self.image_chunks.capacity()) * size_of::<ChunkContacts>()
            + (self.chunks.iter().chain(&self.image_chunks))
                .map(|c| {
                    c.touching.capacity() * 2
                        + c.pairs.capacity() * size_of::<(u32, u32)>()
                        + c.effects.capacity() * size_of::<Effect>()
                        + (c.started.capacity() + c.stopped.capacity()) * size_of::<(u32, u32)>()
                        + c.started_at.capacity() * 2
                })
                .sum::<usize>()
            + self.reference.capacity() * v3
            + self.near_walls.capacity() * 4
            + self.wall_history.capacity() * size_of::<WallContacts>()
            + self
                .wall_history
                .iter()
                .map(|w| {
                    w.contacts.capacity() * size_of::<(u32, u32, History)>()
                        + w.pulls.capacity() * size_of::<(u32, f64)>()
                })
                .sum::<usize>()
    }

    /// Drops the bridges' pulls from every contact (a dry copy of a wet system: its contacts
    /// then pull no more than the liquid's own pass would, i.e. not at all).
    pub fn dry_up(&mut self) {
        for h in self.pair_history.iter_mut().chain(&mut self.image_history) {
            h.adhesion = 0.0;
        }
        for w in &mut self.wall_history {
            w.pulls.clear();
        }
    }

    /// One velocity-Verlet step of `dt`, dry (the hook `()`).
    pub fn advance(&mut self) {
        self.step(&mut ());
    }

    /// One velocity-Verlet step of `dt` with the forces beyond contact of a closure: the
    /// [`ContactHook`] that calls `extra` (for a test's or a tool's one-off forces).
    pub fn advance_with(&mut self, extra: impl FnMut(&mut Particles, &Touching, &mut Adhesion)) {
        self.step(&mut FnHook(extra));
    }

    /// One velocity-Verlet step of `dt`: the first half kick and the drift, the contact forces
    /// (rebuilding the pair list where particles moved skin/2), then `hook` with this step's
    /// contacts and their events ([`ContactHook::after_contacts`]), then the second half kick.
    pub fn step(&mut self, hook: &mut impl ContactHook) {
        let moved = self.kick_and_drift();
        self.forces_and_kick(moved, hook);
    }

    /// The step's first part: the first half kick and the drift; whether some particle moved
    /// skin/2 since the last rebuild.
    fn kick_and_drift(&mut self) -> bool {
        let t0 = std::time::Instant::now();
        self.kick();
        let dt = self.dt;
        let moved = self.drift();
        self.time += dt;
        self.step += 1;
        self.stats.integrate_s += t0.elapsed().as_secs_f64();
        moved
    }

    /// The step's second part: the contact forces (after a rebuild if `moved`), `hook`, and
    /// the second half kick.
    fn forces_and_kick(&mut self, moved: bool, hook: &mut impl ContactHook) {
        let rebuilds = self.stats.rebuilds;
        self.compute_forces(moved);
        let touching = Touching {
            pairs: Contacts::of(&self.chunks, false),
            images: Contacts::of(&self.image_chunks, true),
            sector: self.sector,
            reordered: self.stats.rebuilds != rebuilds,
            walls: &self.walls,
            wall_contacts: &self.wall_history,
            walls_started: (self.wall_events.iter())
                .map(|w| w.started.as_slice())
                .collect(),
            walls_stopped: (self.wall_events.iter())
                .map(|w| w.stopped.as_slice())
                .collect(),
        };
        let mut wall_pulls = std::mem::take(&mut self.wall_pulls);
        wall_pulls.clear();
        let mut adhesion = Adhesion::new(
            &mut self.pair_history,
            &mut self.image_history,
            &mut wall_pulls,
        );
        hook.after_contacts(&mut self.particles, &touching, &mut adhesion);
        for &(k, w, pull) in &wall_pulls {
            self.wall_history[k as usize].pulls.push((w, pull));
        }
        self.wall_pulls = wall_pulls;
        let t1 = std::time::Instant::now();
        self.kick();
        self.stats.integrate_s += t1.elapsed().as_secs_f64();
    }
}
