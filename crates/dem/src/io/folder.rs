//! A run folder: the files a mixing run writes as it goes ([`RunFolder`], its
//! [`RunObserver`]) — `mixing.csv` and, wet, `liquid.csv` (a row at every sample), the VTK
//! frames in `vtk/`, and `checkpoint.bin`, the state it resumes from — and the run read back
//! from them. Its scene's copy and inputs are [`crate::io::bundle`]'s.

use crate::engine::ranks::comm::Comm;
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

/// The state rank `rank` of `ranks` resumes from.
fn rank_checkpoint(rank: u32, ranks: u32) -> String {
    format!("checkpoint.rank{rank}of{ranks}.bin")
}

/// The folder of a mixing run and the files it writes there.
#[derive(Debug, Clone)]
pub struct RunFolder {
    /// The folder.
    pub out: PathBuf,
    /// Whether a sector run's frames hold the whole vessel (the sector and its images,
    /// [`crate::engine::sector::Sector::whole`]) rather than the sector alone.
    pub whole_frames: bool,
    /// On MPI ranks, this rank and the rank count: rank 0 writes the series and frames of
    /// the whole, every rank its own checkpoint (`checkpoint.rankRofN.bin`).
    rank: Option<(u32, u32)>,
}

/// Appends `line` to the file at `path`.
fn append(path: &Path, line: &str) -> crate::Result<()> {
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(io(path))?;
    writeln!(f, "{line}").map_err(io(path))
}

/// Keeps the header and the rows of a time series (first column t_s) before `t_cut`; a
/// series whose header is not `header` (another version's columns) is refused, untouched.
fn truncate_series(series: &Path, t_cut: f64, header: &str) -> crate::Result<()> {
    let text = std::fs::read_to_string(series).map_err(io(series))?;
    let first = text.lines().next().unwrap_or_default();
    if first != header {
        return Err(format!(
            "{}: its columns ({first}) are not this version's ({header}): the run cannot go on \
             with its series; add the missing columns, or start a new run",
            series.display()
        )
        .into());
    }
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
        Self::create_on(out, wet, None)
    }

    /// As [`RunFolder::create`], for rank `rank` = (rank, rank count) of a run on MPI ranks:
    /// rank 0 creates the folder and the headers, the others write their checkpoints there.
    ///
    /// # Errors
    /// As [`RunFolder::create`].
    pub fn create_on(out: &Path, wet: bool, rank: Option<(u32, u32)>) -> crate::Result<Self> {
        let folder = Self {
            out: out.into(),
            whole_frames: false,
            rank,
        };
        if !folder.writes_series() {
            return Ok(folder);
        }
        std::fs::create_dir_all(out).map_err(io(out))?;
        let series = out.join(MIXING);
        std::fs::write(&series, format!("{CSV_HEADER}\n")).map_err(io(&series))?;
        if wet {
            let path = out.join(LIQUID);
            std::fs::write(&path, format!("{LIQUID_HEADER}\n")).map_err(io(&path))?;
        }
        Ok(folder)
    }

    /// Whether this process writes the run's series and frames (rank 0, or one process).
    fn writes_series(&self) -> bool {
        self.rank.is_none_or(|r| r.0 == 0)
    }

    /// The checkpoint this process writes and resumes from.
    fn checkpoint_path(&self) -> PathBuf {
        self.out.join(match self.rank {
            None => CHECKPOINT.to_string(),
            Some((r, n)) => rank_checkpoint(r, n),
        })
    }

    /// The run checkpointed in `out` (its `checkpoint.bin`), read only: the run's files are
    /// left as they are (to look at, or to continue with [`RunFolder::resume`]).
    ///
    /// # Errors
    /// When there is no usable checkpoint, it is damaged, or it belongs to another scene; the
    /// message names the file and both hashes.
    pub fn open(scene: Scene, out: &Path) -> crate::Result<MixRun> {
        Self::open_on(scene, out, None)
    }

    /// As [`RunFolder::open`], on the MPI ranks of `comm` when it has more than one (each
    /// rank reads its own checkpoint; a run checkpointed on another rank count is refused,
    /// naming the count it was written on).
    ///
    /// # Errors
    /// As [`RunFolder::open`].
    pub fn open_on(
        scene: Scene,
        out: &Path,
        comm: Option<Box<dyn Comm + Send>>,
    ) -> crate::Result<MixRun> {
        let rank = comm
            .as_ref()
            .filter(|c| c.size() > 1)
            .map(|c| (c.rank(), c.size()));
        let folder = Self {
            out: out.into(),
            whole_frames: false,
            rank,
        };
        let path = folder.checkpoint_path();
        if !path.exists() {
            let written = Self::checkpointed_on(out);
            let now = rank.map_or(1, |r| r.1);
            if let Some(n) = written.filter(|&n| n != now) {
                return Err(format!(
                    "{}: the run was checkpointed on {n} process(es) ({}), not {now}: resume \
                     it {}",
                    out.display(),
                    if n == 1 {
                        CHECKPOINT.to_string()
                    } else {
                        rank_checkpoint(0, n).replace("rank0", "rank*")
                    },
                    if n == 1 {
                        "without mpirun (or with mpirun -np 1)".to_string()
                    } else {
                        format!("with mpirun -np {n}")
                    }
                )
                .into());
            }
        }
        let bytes = std::fs::read(&path).map_err(io(&path))?;
        MixRun::from_checkpoint_on(scene, &bytes, &path, comm)
    }

    /// The process count the checkpoints in `out` were written on (`None`: none there).
    fn checkpointed_on(out: &Path) -> Option<u32> {
        if out.join(CHECKPOINT).exists() {
            return Some(1);
        }
        let names = std::fs::read_dir(out).ok()?;
        names.filter_map(|e| e.ok()).find_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let n = name
                .strip_prefix("checkpoint.rank0of")?
                .strip_suffix(".bin")?;
            n.parse().ok()
        })
    }

    /// Continues the run checkpointed in `out`, with its time series cut back to the
    /// checkpoint's time (the samples after it are taken again).
    ///
    /// # Errors
    /// As [`RunFolder::open`], or when a series cannot be rewritten.
    pub fn resume(scene: Scene, out: &Path) -> crate::Result<(MixRun, Self)> {
        Self::resume_on(scene, out, None)
    }

    /// As [`RunFolder::resume`], on the MPI ranks of `comm` when it has more than one
    /// ([`RunFolder::open_on`]; rank 0 cuts the series back).
    ///
    /// # Errors
    /// As [`RunFolder::resume`].
    pub fn resume_on(
        scene: Scene,
        out: &Path,
        comm: Option<Box<dyn Comm + Send>>,
    ) -> crate::Result<(MixRun, Self)> {
        let run = Self::open_on(scene, out, comm)?;
        let folder = Self {
            out: out.into(),
            whole_frames: false,
            rank: run.rank(),
        };
        if folder.writes_series() {
            // drop samples taken after the checkpoint (the one at its step came before it)
            let t_cut = run.sim.system.time() + 0.5 * run.sim.system.dt();
            truncate_series(&out.join(MIXING), t_cut, CSV_HEADER)?;
            if run.sim.liquid.is_some() {
                truncate_series(&out.join(LIQUID), t_cut, LIQUID_HEADER)?;
            }
        }
        Ok((run, folder))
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
        if !self.writes_series() {
            return Ok(());
        }
        append(&self.out.join(MIXING), &record.csv())?;
        liquid.map_or(Ok(()), |row| self.liquid_row(row))
    }

    fn first_step(&mut self, _: &MixRun, liquid: &[f64; LIQUID_COLUMNS]) -> crate::Result<()> {
        if !self.writes_series() {
            return Ok(());
        }
        self.liquid_row(liquid)
    }

    /// `vtk/particles_STEP.vtk` (wet: with each particle's liquid, `liquid_m3` and
    /// `liquid_wt_percent`) and `vtk/geometry_STEP.vtk` (the whole impeller and vessel). A
    /// sector run writes the sector's particles, or with [`RunFolder::whole_frames`] the
    /// whole vessel's, copies in order.
    fn frame(&mut self, run: &MixRun) -> crate::Result<()> {
        // on ranks, every rank takes part in gathering the particles and their liquid; rank
        // 0 writes them
        let liquid = run.liquid_per_particle()?;
        let Some(particles) = run.output_particles()? else {
            return Ok(());
        };
        let dir = self.out.join("vtk");
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let (system, frame) = (&run.sim.system, run.sim.system.steps());
        let pp = dir.join(format!("particles_{frame:010}.vtk"));
        let mut f = std::io::BufWriter::new(std::fs::File::create(&pp).map_err(io(&pp))?);
        let sector = run.scene.sector().filter(|_| self.whole_frames);
        let copies = sector.map_or(1, |s| s.copies() as usize);
        let whole = sector.map(|s| s.whole(&particles));
        let p = whole.as_ref().unwrap_or(&particles);
        vtk::write_particles(p, system.time(), &mut f).map_err(io(&pp))?;
        if let Some((held, wt)) = liquid {
            vtk::write_scalar("liquid_m3", &held.repeat(copies), &mut f).map_err(io(&pp))?;
            vtk::write_scalar("liquid_wt_percent", &wt.repeat(copies), &mut f).map_err(io(&pp))?;
        }
        let gp = dir.join(format!("geometry_{frame:010}.vtk"));
        let mut g = std::io::BufWriter::new(std::fs::File::create(&gp).map_err(io(&gp))?);
        vtk::write_geometry(system, 48, &mut g).map_err(io(&gp))
    }

    /// Atomically: a temporary file renamed over the old checkpoint.
    fn checkpoint(&mut self, run: &MixRun) -> crate::Result<()> {
        let path = self.checkpoint_path();
        let tmp = path.with_extension("bin.tmp");
        std::fs::write(&tmp, run.checkpoint_bytes()).map_err(io(&tmp))?;
        std::fs::rename(&tmp, &path).map_err(io(&path))
    }
}

#[cfg(test)]
mod tests {
    use super::truncate_series;

    /// A series keeps its header and its rows before the cut; one with other columns (an
    /// older version's) is refused, naming both headers, and left as it was.
    #[test]
    fn a_series_is_cut_and_another_versions_refused() {
        let dir = std::env::temp_dir().join(format!("dem-series-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("s.csv");
        std::fs::write(&p, "t_s,a\n0,1\n0.5,2\n1,3\n").unwrap();
        truncate_series(&p, 0.75, "t_s,a").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "t_s,a\n0,1\n0.5,2\n");
        let e = truncate_series(&p, 0.25, "t_s,a,b")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("(t_s,a) are not this version's (t_s,a,b)"),
            "{e}"
        );
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "t_s,a\n0,1\n0.5,2\n");
        std::fs::remove_dir_all(&dir).ok();
    }
}
