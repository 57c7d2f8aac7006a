//! A mixing run: from the settled bed, the impeller turns at the scene's speed; every
//! `sample_every_s` the mixing index is sampled, every `vtk_every_s` a frame is due, every
//! `checkpoint_every_s` the run's state (system, liquid, sampling generator, schedule), from
//! which it continues bit-identically. The run writes nothing itself: it hands each sample,
//! frame and checkpoint to a [`RunObserver`] (the files of a run folder:
//! [`crate::io::folder::RunFolder`]).

use crate::engine::particles::{Particles, V3};
use crate::engine::ranks::comm::Comm;
use crate::engine::ranks::RankHalo;
use crate::engine::simulation::Simulation;
use crate::engine::system::{PeakContact, System};
use crate::engine::walls::Spin;
use crate::io::hash::fnv1a;
use crate::mixer::rsd::{mixing_index, SplitMix64};
use crate::mixer::scene::{Scene, ADDITIVE};
use std::path::Path;

mod liquid;
pub use liquid::{LIQUID_BALANCE, LIQUID_COLUMNS, LIQUID_HEADER};

/// One sample of the run's time series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    /// Mixing time [s].
    pub t: f64,
    /// RSD (Eq. 4).
    pub rsd: f64,
    /// RSD_r (Eq. 5).
    pub rsd_random: f64,
    /// Kinetic energy [J].
    pub kinetic_energy: f64,
    /// Particle–particle contacts.
    pub contacts: usize,
    /// Largest overlap relative to the smaller radius.
    pub max_overlap: f64,
    /// Mean overlap of the contacts relative to the smaller radius.
    pub mean_overlap: f64,
    /// The largest overlap relative to the smaller radius at any step since the last sample,
    /// this one's included: the jams that last less than a sampling interval.
    pub peak_overlap: f64,
    /// When and where that overlap was (`None` without contacts).
    pub peak_at: Option<PeakAt>,
    /// The impeller's torque on the bed about its axis, in the sense of rotation [N m], the
    /// mean over the steps since the last sample, of the whole vessel (a sector's times its
    /// copies); `None` before the first step.
    pub impeller_torque: Option<f64>,
}

/// When and where the largest overlap of a sampling interval was.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakAt {
    /// Mixing time [s].
    pub t: f64,
    /// The contact point, in the lab frame (the floor at z = 0, the axis at x = y = 0) [m].
    pub point: V3,
    /// The contact point's angle ahead of the blade behind it, in the sense of rotation, in
    /// the impeller's frame [rad], in [0, 2π/blades): small just in front of a blade's face,
    /// close to 2π/blades just behind a blade. (The parametric impeller's blades lie at
    /// 2πb/blades in its frame; for an STL impeller this is its frame's angle modulo
    /// 2π/blades.)
    pub blade_angle: f64,
    /// The smaller radius of the pair [m].
    pub smaller_radius: f64,
}

impl PeakAt {
    /// The record of the contact `c` at mixing time `t` [s] with the impeller, of `blades`
    /// blades, turning by `spin` from angle 0 at t = 0.
    pub fn new(c: &PeakContact, t: f64, spin: Spin, blades: usize) -> Self {
        let sector = std::f64::consts::TAU / blades.max(1) as f64;
        let phi = c.point.y.atan2(c.point.x) - spin.angle(t);
        Self {
            t,
            point: c.point,
            blade_angle: phi.rem_euclid(sector),
            smaller_radius: c.smaller_radius,
        }
    }
}

/// The CSV header of the time series (units in the names; the `peak_*` columns after
/// `peak_overlap_rel` say when and where that overlap was: [`PeakAt`]; the last is
/// [`Record::impeller_torque`]). Kinetic energy and contacts are the simulated part's (a
/// sector's own), the torque the whole vessel's.
pub const CSV_HEADER: &str =
    "t_s,RSD,RSD_r,kinetic_energy_J,contacts,max_overlap_rel,mean_overlap_rel,peak_overlap_rel,\
     peak_t_s,peak_z_mm,peak_r_mm,peak_blade_angle_deg,peak_smaller_radius_mm,\
     impeller_torque_N_m";

impl Record {
    /// The CSV row (the `peak_*` cells empty without contacts, the torque's before the first
    /// step).
    pub fn csv(&self) -> String {
        let at = self.peak_at.map_or_else(
            || ",,,,".to_string(),
            |a| {
                format!(
                    "{},{},{},{},{}",
                    a.t,
                    1e3 * a.point.z,
                    1e3 * a.point.x.hypot(a.point.y),
                    a.blade_angle.to_degrees(),
                    1e3 * a.smaller_radius
                )
            },
        );
        let torque = self
            .impeller_torque
            .map_or(String::new(), |t| t.to_string());
        format!(
            "{},{},{},{},{},{},{},{},{at},{torque}",
            self.t,
            self.rsd,
            self.rsd_random,
            self.kinetic_energy,
            self.contacts,
            self.max_overlap,
            self.mean_overlap,
            self.peak_overlap
        )
    }
}

/// A mixing run in progress: the scene, its simulation, the sampling generator and the
/// schedule of samples, frames and checkpoints (in steps).
pub struct MixRun {
    /// The scene.
    pub scene: Scene,
    /// The system and its liquid.
    pub sim: Simulation,
    /// The sampling generator.
    pub rng: SplitMix64,
    next_sample: u64,
    next_vtk: u64,
    next_checkpoint: u64,
    /// The largest overlap (relative to the smaller radius) at the steps since the last
    /// sample, and when and where it was.
    peak_overlap: f64,
    peak_at: Option<PeakAt>,
    /// The impeller's torque [N m] summed over the steps since the last sample, and those
    /// steps.
    torque_sum: f64,
    torque_steps: u64,
    /// On MPI ranks, this rank's halo (its part of the system is `sim.system`): samples and
    /// frames gather the whole on rank 0, each rank checkpoints its own part. `None` on one
    /// process.
    pub ranks: Option<RankHalo<Box<dyn Comm + Send>>>,
}

/// The numbers of one rank's peak of a sampling interval and its torque sum, gathered at a
/// sample: overlap, time, point, smaller radius, torque sum.
const PEAK_NUMBERS: usize = 7;

/// Where a run's outputs go, as its schedule produces them.
pub trait RunObserver {
    /// A sample of the time series, and in a wet run the liquid's state then (a row in the
    /// order of [`LIQUID_HEADER`]).
    ///
    /// # Errors
    /// When the output cannot be written.
    fn sample(
        &mut self,
        run: &MixRun,
        record: &Record,
        liquid: Option<&[f64; LIQUID_COLUMNS]>,
    ) -> crate::Result<()>;
    /// The liquid's state right after the first step, where the settled bed's bridges form
    /// (wet runs).
    ///
    /// # Errors
    /// As [`RunObserver::sample`].
    fn first_step(&mut self, run: &MixRun, liquid: &[f64; LIQUID_COLUMNS]) -> crate::Result<()>;
    /// A frame of the particles and the geometry now.
    ///
    /// # Errors
    /// As [`RunObserver::sample`].
    fn frame(&mut self, run: &MixRun) -> crate::Result<()>;
    /// The run's state to resume from ([`MixRun::checkpoint_bytes`]).
    ///
    /// # Errors
    /// As [`RunObserver::sample`].
    fn checkpoint(&mut self, run: &MixRun) -> crate::Result<()>;
}

/// Mixed into the scene's seed for the generator that places the mixing index's samples, so
/// that it draws apart from the fill's (seeded with the scene's seed itself).
const SAMPLING_STREAM: u64 = 0x5eed;

/// The run checkpoint's tag: format and version (before the system's own).
const RUN_TAG: &[u8; 8] = b"MNSRUN07";

/// The run checkpoint's counters after its tag: 64-bit words.
const RUN_WORDS: usize = 13;

/// The scene a run was started with, kept in its folder so that it resumes from itself.
pub const RUN_SCENE: &str = "scene.toml";

/// The key of a scene's settled state: the checkpoint format and everything that shapes the
/// bed, not the name, the speed or the mixing time (so the scenes of one vessel at several
/// speeds share one bed).
pub fn settled_key(s: &Scene) -> String {
    let i = &s.impeller;
    let shape = format!(
        "{}|{:?}|{:?}|{:?}|{:?}|{:?}|{}|{}|{}|{:?}",
        String::from_utf8_lossy(crate::engine::system::CHECKPOINT_TAG),
        s.vessel,
        (
            i.hub_radius_mm,
            i.tip_radius_mm,
            i.height_mm,
            i.thickness_mm,
            i.pitch_deg
        ),
        (
            i.floor_clearance_mm,
            i.blades,
            i.stl.as_ref().map(|f| s.file_identity(f)),
            i.shaft_radius_mm
        ),
        s.species,
        s.materials,
        s.time.rayleigh_fraction,
        s.time.settle_s,
        s.seed,
        s.contact
    );
    format!("bed-{:016x}", fnv1a(shape.as_bytes()))
}

impl MixRun {
    /// Steps between samples, VTK frames and checkpoints, rounded.
    fn every(&self, seconds: f64) -> u64 {
        ((seconds / self.sim.system.dt()).round() as u64).max(1)
    }

    /// The first step after the current one at which an output due every `seconds` falls:
    /// the k-th is at step round(k · seconds / dt), on the mixing clock's grid, so that the
    /// k-th sample does not drift from k · `seconds` by the rounding of every interval, and a
    /// run stopped at a multiple of `seconds` (`meniscus mix --for-s`) ends on its sample.
    /// An interval shorter than a step gives every step.
    fn due_after(&self, seconds: f64) -> u64 {
        let now = self.sim.system.steps();
        let per = (seconds / self.sim.system.dt()).max(1.0);
        let at = |k: u64| (k as f64 * per).round() as u64;
        let mut k = (now as f64 / per).floor() as u64;
        while at(k) <= now {
            k += 1;
        }
        at(k)
    }

    /// A new run from the settled bed read from `settled` (a system checkpoint at mixing
    /// time 0).
    ///
    /// # Errors
    /// When the checkpoint does not fit the scene, or the scene's liquid cannot be made.
    pub fn start(scene: Scene, settled: &mut impl std::io::Read) -> crate::Result<Self> {
        Self::start_on(scene, settled, None)
    }

    /// As [`MixRun::start`], on the MPI ranks of `comm` when it has more than one (every
    /// rank reads the same settled bed and keeps the part of its wedge, and its particles'
    /// liquid, wet).
    ///
    /// # Errors
    /// As [`MixRun::start`], or the ranks' own errors.
    pub fn start_on(
        scene: Scene,
        settled: &mut impl std::io::Read,
        comm: Option<Box<dyn Comm + Send>>,
    ) -> crate::Result<Self> {
        let comm = Self::on_ranks(comm);
        let walls = || scene.walls(scene.spin());
        let system = System::restore(settled, walls()?, scene.laws(), scene.sector())?;
        let rng = SplitMix64(scene.seed ^ SAMPLING_STREAM);
        let (system, ranks) = match comm {
            None => (system, None),
            Some(comm) => {
                let all = system.into_particles();
                let reach = match scene.liquid(&all)? {
                    Some(l) => l.rupture_bound(&all)?,
                    None => 0.0,
                };
                let b = scene.builder(all, walls()?);
                let (system, halo) =
                    RankHalo::with_bridges(b, comm, scene.axis_clearance(), reach)?;
                (system, Some(halo))
            }
        };
        let liquid = scene.liquid(system.particles())?;
        let liquid = match &ranks {
            None => liquid,
            Some(h) => liquid.map(|l| l.on_rank(h.on_rank())),
        };
        let mut run = Self {
            scene,
            sim: Simulation::new(system, liquid),
            rng,
            next_sample: 0,
            next_vtk: 0,
            next_checkpoint: 0,
            peak_overlap: 0.0,
            peak_at: None,
            torque_sum: 0.0,
            torque_steps: 0,
            ranks,
        };
        run.next_checkpoint = run.due_after(run.scene.time.checkpoint_every_s);
        Ok(run)
    }

    /// `comm` if it has more than one rank.
    fn on_ranks(comm: Option<Box<dyn Comm + Send>>) -> Option<Box<dyn Comm + Send>> {
        comm.filter(|c| c.size() > 1)
    }

    /// This rank and the rank count, on MPI ranks (`None` on one process).
    pub fn rank(&self) -> Option<(u32, u32)> {
        (self.ranks.as_ref()).map(|h| (h.comm().rank(), h.comm().size()))
    }

    /// The run of a [`MixRun::checkpoint_bytes`] (read from `path`, named in messages). The
    /// checkpoint must be intact (its checksum) and written for this scene (its hash).
    ///
    /// # Errors
    /// When it is not a run checkpoint of this version, is damaged, or belongs to another
    /// scene: the message names the file and both hashes.
    pub fn from_checkpoint(scene: Scene, bytes: &[u8], path: &Path) -> crate::Result<Self> {
        Self::from_checkpoint_on(scene, bytes, path, None)
    }

    /// As [`MixRun::from_checkpoint`], on the MPI ranks of `comm` when it has more than one:
    /// `bytes` this rank's checkpoint.
    ///
    /// # Errors
    /// As [`MixRun::from_checkpoint`], or a checkpoint of another rank or rank count.
    pub fn from_checkpoint_on(
        scene: Scene,
        bytes: &[u8],
        path: &Path,
        comm: Option<Box<dyn Comm + Send>>,
    ) -> crate::Result<Self> {
        let corrupt = |why: &str| format!("{}: the checkpoint is unusable: {why}", path.display());
        if bytes.len() < 16 + 8 * RUN_WORDS || &bytes[..8] != RUN_TAG {
            return Err(corrupt("not a run checkpoint of this version (or truncated)").into());
        }
        let (body, sum) = bytes.split_at(bytes.len() - 8);
        let stored = u64::from_le_bytes(sum.try_into().expect("8 bytes"));
        if fnv1a(body) != stored {
            return Err(corrupt(&format!(
                "its checksum does not match its contents ({:016x} stored, {:016x} computed): \
                 the file was altered or damaged",
                stored,
                fnv1a(body)
            ))
            .into());
        }
        let word =
            |k: usize| u64::from_le_bytes(body[8 + 8 * k..16 + 8 * k].try_into().expect("8 bytes"));
        if word(4) != scene.hash() {
            return Err(format!(
                "{}: the checkpoint was written for another scene (scene hash {:016x}), not for \
                 this one ({:016x}); resume with the run's own scene ({} in the run folder) or \
                 start a new run",
                path.display(),
                word(4),
                scene.hash(),
                RUN_SCENE
            )
            .into());
        }
        let f = |k: usize| f64::from_bits(word(k));
        let peak_at = (!f(6).is_nan()).then(|| {
            let c = PeakContact {
                overlap: f(5),
                point: V3::new(f(7), f(8), f(9)),
                smaller_radius: f(10),
            };
            PeakAt::new(&c, f(6), scene.spin(), scene.impeller.blades)
        });
        let mut rest = &body[8 + 8 * RUN_WORDS..];
        let (walls, laws) = (scene.walls(scene.spin())?, scene.laws());
        let (sim, ranks) = match Self::on_ranks(comm) {
            None => (
                Simulation::restore(&mut rest, walls, laws, scene.sector(), |p| scene.liquid(p))
                    .map_err(|e| corrupt(&e.to_string()))?,
                None,
            ),
            Some(comm) => {
                let b = scene.builder(Particles::default(), walls);
                let (system, halo) =
                    RankHalo::restore(&mut rest, b, comm).map_err(|e| corrupt(&e.to_string()))?;
                let wet = |p: &Particles| Ok(scene.liquid(p)?.map(|l| l.on_rank(halo.on_rank())));
                let sim = Simulation::with_restored_liquid(system, &mut rest, wet)
                    .map_err(|e| corrupt(&e.to_string()))?;
                (sim, Some(halo))
            }
        };
        Ok(Self {
            scene,
            sim,
            rng: SplitMix64(word(0)),
            next_sample: word(1),
            next_vtk: word(2),
            next_checkpoint: word(3),
            peak_overlap: f64::from_bits(word(5)),
            peak_at,
            torque_sum: f(11),
            torque_steps: word(12),
            ranks,
        })
    }

    /// The run's state: the run tag, its counters, the scene's hash, the largest overlap and
    /// the impeller torque's sum since the last sample, the simulation, then an FNV-1a
    /// checksum of all that.
    pub fn checkpoint_bytes(&self) -> Vec<u8> {
        let mut buf = Vec::new();
        buf.extend_from_slice(RUN_TAG);
        let at = self
            .peak_at
            .map_or([f64::NAN; 4], |a| [a.t, a.point.x, a.point.y, a.point.z]);
        let r = self.peak_at.map_or(f64::NAN, |a| a.smaller_radius);
        let words: [u64; RUN_WORDS] = [
            self.rng.0,
            self.next_sample,
            self.next_vtk,
            self.next_checkpoint,
            self.scene.hash(),
            self.peak_overlap.to_bits(),
            at[0].to_bits(),
            at[1].to_bits(),
            at[2].to_bits(),
            at[3].to_bits(),
            r.to_bits(),
            self.torque_sum.to_bits(),
            self.torque_steps,
        ];
        for w in words {
            buf.extend_from_slice(&w.to_le_bytes());
        }
        match &self.ranks {
            Some(h) => h.checkpoint(&self.sim.system, &mut buf).and_then(|()| {
                (self.sim.liquid.as_ref()).map_or(Ok(()), |l| l.checkpoint(&mut buf))
            }),
            None => self.sim.checkpoint(&mut buf),
        }
        .expect("writing to memory does not fail");
        let sum = fnv1a(&buf);
        buf.extend_from_slice(&sum.to_le_bytes());
        buf
    }

    /// Whether the mixing time is reached.
    pub fn done(&self) -> bool {
        self.sim.system.time() >= self.scene.time.mix_s - 0.5 * self.sim.system.dt()
    }

    /// Advances one step, handing samples, frames and checkpoints to `obs` on schedule;
    /// returns the sample taken, if any. The step that reaches the mixing time also samples
    /// its end and gives its frame, unless the last lies within half an interval of it (the
    /// schedules are whole steps of `sample_every_s` and `vtk_every_s`, which need not divide
    /// the mixing time).
    ///
    /// # Errors
    /// The observer's.
    pub fn step(&mut self, obs: &mut impl RunObserver) -> crate::Result<Option<Record>> {
        let mut record = self.outputs_due(obs)?;
        match (&mut self.ranks, &mut self.sim.liquid) {
            (Some(h), None) => h.advance(&mut self.sim.system)?,
            (Some(h), Some(l)) => {
                h.advance_wet(&mut self.sim.system, l)?;
            }
            (None, _) => {
                self.sim.step();
            }
        }
        self.torque_sum += self.sim.system.impeller_torque();
        self.torque_steps += 1;
        if let Some(c) = self.sim.system.peak_contact() {
            self.note_peak(&c);
        }
        if self.sim.system.steps() == 1 && self.next_sample != 1 {
            // the bridges form in the first step: its state is the liquid's first after t = 0,
            // so that the series does not draw a ramp to the first sampling interval
            if let Some(row) = self.liquid_now()? {
                obs.first_step(self, &row)?;
            }
        }
        if self.done() {
            let (sample, vtk) = (self.scene.time.sample_every_s, self.scene.time.vtk_every_s);
            if self.ends_off_schedule(self.next_sample, sample) {
                record = self.record(obs)?;
            }
            if vtk > 0.0 && self.ends_off_schedule(self.next_vtk, vtk) {
                obs.frame(self)?;
                self.next_vtk = self.due_after(vtk);
            }
        }
        Ok(record)
    }

    /// Hands `obs` the sample, frame and checkpoint due at the current step, if any, and
    /// schedules the next; returns the sample taken. [`MixRun::step`] calls it before it
    /// advances; a caller that stops stepping (`meniscus mix --for-s`) calls it once more, so
    /// that the outputs of the step it stopped at are not left to the next segment. A second
    /// call at the same step gives nothing: the schedule has moved on.
    ///
    /// # Errors
    /// The observer's.
    pub fn outputs_due(&mut self, obs: &mut impl RunObserver) -> crate::Result<Option<Record>> {
        let mut record = None;
        if self.sim.system.steps() == self.next_sample {
            record = self.record(obs)?;
        }
        if self.scene.time.vtk_every_s > 0.0 && self.sim.system.steps() == self.next_vtk {
            obs.frame(self)?;
            self.next_vtk = self.due_after(self.scene.time.vtk_every_s);
        }
        if self.sim.system.steps() == self.next_checkpoint {
            obs.checkpoint(self)?;
            self.next_checkpoint = self.due_after(self.scene.time.checkpoint_every_s);
        }
        Ok(record)
    }

    /// Whether an output due every `seconds`, next at step `next`, was last given more than
    /// half an interval before the current step.
    fn ends_off_schedule(&self, next: u64, seconds: f64) -> bool {
        2 * self.sim.system.steps() + self.every(seconds) > 2 * next
    }

    /// Takes a sample now (on ranks, every rank takes part; the sample is rank 0's), hands
    /// it (and the liquid's state) to `obs`, and schedules the next.
    fn record(&mut self, obs: &mut impl RunObserver) -> crate::Result<Option<Record>> {
        let r = self.sample()?;
        let liquid = self.liquid_now()?;
        if let Some(r) = &r {
            obs.sample(self, r, liquid.as_ref())?;
        }
        self.next_sample = self.due_after(self.scene.time.sample_every_s);
        Ok(r)
    }

    /// The particles of the simulated part now, for output: the system's on one process; on
    /// ranks, gathered on rank 0 in id order (`None` on the others; every rank calls it).
    ///
    /// # Errors
    /// The ranks' exchange.
    pub fn output_particles(&self) -> crate::Result<Option<std::borrow::Cow<'_, Particles>>> {
        match &self.ranks {
            None => Ok(Some(std::borrow::Cow::Borrowed(
                self.sim.system.particles(),
            ))),
            Some(h) => Ok(h.gather(&self.sim.system)?.map(std::borrow::Cow::Owned)),
        }
    }

    /// The sample now (`None` on ranks other than 0).
    fn sample(&mut self) -> crate::Result<Option<Record>> {
        let c = self.sim.system.contact_stats();
        if let Some(peak) = &c.peak {
            self.note_peak(peak);
        }
        let (mut peak_overlap, mut peak_at) =
            (std::mem::take(&mut self.peak_overlap), self.peak_at.take());
        let steps = std::mem::take(&mut self.torque_steps);
        let mut torque_sum = std::mem::take(&mut self.torque_sum);
        let (mut kinetic_energy, mut contacts) = (0.0, (c.contacts, c.max_overlap, c.mean_overlap));
        if let Some(h) = &self.ranks {
            let a = peak_at.map_or([f64::NAN; 5], |a| {
                [a.t, a.point.x, a.point.y, a.point.z, a.smaller_radius]
            });
            let mine = [&[peak_overlap][..], &a[..], &[torque_sum][..]].concat();
            debug_assert_eq!(mine.len(), PEAK_NUMBERS);
            let (numbers, totals) = (h.gather_numbers(mine)?, h.totals(&self.sim.system)?);
            // on rank 0: the largest of the ranks' peaks, their torques summed
            if let (Some(numbers), Some(t)) = (numbers, totals) {
                torque_sum = numbers.iter().map(|x| x[6]).sum();
                (peak_overlap, peak_at) = (0.0, None);
                for x in numbers.iter().filter(|x| !x[1].is_nan()) {
                    if x[0] > peak_overlap {
                        let c = PeakContact {
                            overlap: x[0],
                            point: V3::new(x[2], x[3], x[4]),
                            smaller_radius: x[5],
                        };
                        let (spin, blades) = (self.scene.spin(), self.scene.impeller.blades);
                        (peak_overlap, peak_at) = (x[0], Some(PeakAt::new(&c, x[1], spin, blades)));
                    }
                }
                kinetic_energy = t.kinetic_energy;
                contacts = (t.contacts, t.max_overlap, t.mean_overlap);
            }
        }
        // (on ranks other than 0: their part is in rank 0's sample, the particles too)
        let mut rng = self.rng;
        let Some(p) = self.output_particles()? else {
            return Ok(None);
        };
        if self.ranks.is_none() {
            kinetic_energy = p.kinetic_energy();
        }
        // the samples' centres are drawn by particle id, whatever the particles' order in
        // memory (one process sorts them by cell, ranks gather them by id)
        let mut index = Vec::new();
        p.index_of_ids(&mut index);
        let pos: Vec<V3> = index.iter().map(|&k| p.pos[k]).collect();
        let mass: Vec<f64> = index.iter().map(|&k| p.mass[k]).collect();
        let additive: Vec<bool> = index.iter().map(|&k| p.kind[k] == ADDITIVE).collect();
        let sector = self.scene.sector();
        let m = mixing_index(
            (&pos, sector.as_ref()),
            &mass,
            &additive,
            self.scene.mixing.samples,
            self.scene.mixing.sample_particles,
            &mut rng,
        );
        drop(p);
        self.rng = rng;
        let impeller_torque =
            (steps > 0).then(|| torque_sum / steps as f64 * f64::from(self.scene.copies()));
        Ok(Some(Record {
            t: self.sim.system.time(),
            rsd: m.rsd,
            rsd_random: m.rsd_random,
            kinetic_energy,
            contacts: contacts.0,
            max_overlap: contacts.1,
            mean_overlap: contacts.2,
            peak_overlap,
            peak_at,
            impeller_torque,
        }))
    }

    /// Keeps the contact `c`, now, as the interval's largest overlap if it is larger.
    fn note_peak(&mut self, c: &PeakContact) {
        if c.overlap > self.peak_overlap {
            self.peak_overlap = c.overlap;
            let (t, blades) = (self.sim.system.time(), self.scene.impeller.blades);
            self.peak_at = Some(PeakAt::new(c, t, self.scene.spin(), blades));
        }
    }
}
