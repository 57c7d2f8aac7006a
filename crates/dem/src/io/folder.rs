//! A run folder: the files a mixing run writes as it goes ([`RunFolder`], its
//! [`RunObserver`]) — `mixing.csv` and, wet, `liquid.csv` (a row at every sample), the VTK
//! frames in `vtk/`, and `checkpoint.bin`, the state it resumes from — and the run read back
//! from them. Its scene's copy and inputs are [`crate::io::bundle`]'s.

use crate::error::io;
use crate::io::vtk;
use crate::mixer::run::{MixRun, Record, RunObserver, CSV_HEADER, LIQUID_COLUMNS, LIQUID_HEADER};
use crate::mixer::scene::Scene;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The time series of a run folder.
const MIXING: &str = "mixing.csv";
/// The liquid's series of a wet run's folder.
const LIQUID: &str = "liquid.csv";
/// The state a run resumes from.
const CHECKPOINT: &str = "checkpoint.bin";

/// The folder of a mixing run and the files it writes there.
#[derive(Debug, Clone)]
pub struct RunFolder {
    /// The folder.
    pub out: PathBuf,
    /// Whether a sector run's frames hold the whole vessel (the sector and its images,
    /// [`crate::engine::sector::Sector::whole`]) rather than the sector alone.
    pub whole_frames: bool,
}

/// Appends `line` to the file at `path`.
fn append(path: &Path, line: &str) -> crate::Result<()> {
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(io(path))?;
    writeln!(f, "{line}").map_err(io(path))
}

/// Keeps the header and the rows of a time series (first column t_s) before `t_cut`.
fn truncate_series(series: &Path, t_cut: f64) -> crate::Result<()> {
    let text = std::fs::read_to_string(series).map_err(io(series))?;
    let kept: Vec<&str> = text
        .lines()
        .enumerate()
        .filter(|(k, l)| {
            *k == 0
                || l.split(',')
                    .next()
                    .and_then(|t| t.parse::<f64>().ok())
                    .is_some_and(|t| t < t_cut)
        })
        .map(|(_, l)| l)
        .collect();
    std::fs::write(series, kept.join("\n") + "\n").map_err(io(series))
}

impl RunFolder {
    /// The folder `out` of a new run (created, with the headers of its time series; `wet`
    /// adds `liquid.csv`'s).
    ///
    /// # Errors
    /// When the folder or its files cannot be written.
    pub fn create(out: &Path, wet: bool) -> crate::Result<Self> {
        std::fs::create_dir_all(out).map_err(io(out))?;
        let series = out.join(MIXING);
        std::fs::write(&series, format!("{CSV_HEADER}\n")).map_err(io(&series))?;
        if wet {
            let path = out.join(LIQUID);
            std::fs::write(&path, format!("{LIQUID_HEADER}\n")).map_err(io(&path))?;
        }
        Ok(Self {
            out: out.into(),
            whole_frames: false,
        })
    }

    /// The run checkpointed in `out` (its `checkpoint.bin`), read only: the run's files are
    /// left as they are (to look at, or to continue with [`RunFolder::resume`]).
    ///
    /// # Errors
    /// When there is no usable checkpoint, it is damaged, or it belongs to another scene; the
    /// message names the file and both hashes.
    pub fn open(scene: Scene, out: &Path) -> crate::Result<MixRun> {
        let path = out.join(CHECKPOINT);
        let bytes = std::fs::read(&path).map_err(io(&path))?;
        MixRun::from_checkpoint(scene, &bytes, &path)
    }

    /// Continues the run checkpointed in `out`, with its time series cut back to the
    /// checkpoint's time (the samples after it are taken again).
    ///
    /// # Errors
    /// As [`RunFolder::open`], or when a series cannot be rewritten.
    pub fn resume(scene: Scene, out: &Path) -> crate::Result<(MixRun, Self)> {
        let run = Self::open(scene, out)?;
        // drop samples taken after the checkpoint (the one at its step came before it)
        let t_cut = run.sim.system.time() + 0.5 * run.sim.system.dt();
        truncate_series(&out.join(MIXING), t_cut)?;
        if run.sim.liquid.is_some() {
            truncate_series(&out.join(LIQUID), t_cut)?;
        }
        Ok((
            run,
            Self {
                out: out.into(),
                whole_frames: false,
            },
        ))
    }

    /// Appends the liquid's state `row` to `liquid.csv`.
    fn liquid_row(&self, row: &[f64; LIQUID_COLUMNS]) -> crate::Result<()> {
        let cells: Vec<String> = row.iter().map(f64::to_string).collect();
        append(&self.out.join(LIQUID), &cells.join(","))
    }
}

impl RunObserver for RunFolder {
    fn sample(
        &mut self,
        _: &MixRun,
        record: &Record,
        liquid: Option<&[f64; LIQUID_COLUMNS]>,
    ) -> crate::Result<()> {
        append(&self.out.join(MIXING), &record.csv())?;
        liquid.map_or(Ok(()), |row| self.liquid_row(row))
    }

    fn first_step(&mut self, _: &MixRun, liquid: &[f64; LIQUID_COLUMNS]) -> crate::Result<()> {
        self.liquid_row(liquid)
    }

    /// `vtk/particles_STEP.vtk` (wet: with each particle's liquid, `liquid_m3` and
    /// `liquid_wt_percent`) and `vtk/geometry_STEP.vtk` (the whole impeller and vessel). A
    /// sector run writes the sector's particles, or with [`RunFolder::whole_frames`] the
    /// whole vessel's, copies in order.
    fn frame(&mut self, run: &MixRun) -> crate::Result<()> {
        let dir = self.out.join("vtk");
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let (system, frame) = (&run.sim.system, run.sim.system.steps());
        let pp = dir.join(format!("particles_{frame:010}.vtk"));
        let mut f = std::io::BufWriter::new(std::fs::File::create(&pp).map_err(io(&pp))?);
        let sector = system.sector().filter(|_| self.whole_frames);
        let copies = sector.map_or(1, |s| s.copies() as usize);
        let whole = sector.map(|s| s.whole(system.particles()));
        let p = whole.as_ref().unwrap_or(system.particles());
        vtk::write_particles(p, system.time(), &mut f).map_err(io(&pp))?;
        if let Some((held, wt)) = run.liquid_per_particle() {
            vtk::write_scalar("liquid_m3", &held.repeat(copies), &mut f).map_err(io(&pp))?;
            vtk::write_scalar("liquid_wt_percent", &wt.repeat(copies), &mut f).map_err(io(&pp))?;
        }
        let gp = dir.join(format!("geometry_{frame:010}.vtk"));
        let mut g = std::io::BufWriter::new(std::fs::File::create(&gp).map_err(io(&gp))?);
        vtk::write_geometry(system, 48, &mut g).map_err(io(&gp))
    }

    /// Atomically: a temporary file renamed over the old checkpoint.
    fn checkpoint(&mut self, run: &MixRun) -> crate::Result<()> {
        let tmp = self.out.join("checkpoint.bin.tmp");
        std::fs::write(&tmp, run.checkpoint_bytes()).map_err(io(&tmp))?;
        let path = self.out.join(CHECKPOINT);
        std::fs::rename(&tmp, &path).map_err(io(&path))
    }
}
