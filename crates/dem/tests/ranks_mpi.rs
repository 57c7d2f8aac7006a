//! The system cut over two MPI ranks (`engine::ranks` over `engine::ranks::mpi`) against the
//! same system on one: the tiny test scene as a 120° sector in two 60° wedges (each rank's
//! neighbour is the other one on both sides, once across a wedge face and once, turned by
//! ±α, across a periodic face) and as the whole vessel in two halves (both links the
//! identity, the ghosts near the axis seen across both faces at once and held once).
//!
//! A test without the test harness: `cargo test --features mpi` runs it as a plain program,
//! which starts itself again under `mpirun -np 2` (one thread per rank) and passes when both
//! ranks do. Under `mpirun` (Open MPI's `OMPI_COMM_WORLD_SIZE` or MPICH's `PMI_SIZE` set) it
//! runs the checks: each rank's part checkpointed half-way and resumed continues bit for
//! bit, the checkpoint of two ranks is refused on one, and two ranks for one particle are
//! refused.

use dem::engine::ranks::comm::{Alone, Comm};
use dem::engine::ranks::mpi::Mpi;
use dem::engine::ranks::{RankSystem, Totals};
use dem::mixer::scene::Scene;
use dem::{Particles, V3};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

mod common;
use common::{apart, by_id, tiny_sector, wet_sector, write};

/// Steps compared, and the agreement asked: as `tests/ranks.rs` measured and argued for one
/// rank (round-off parts the runs from the first steps; 600 steps of the sector without
/// wall friction stay within 1e-11 m, 1e-8 of a radius).
const STEPS: usize = 600;
const AGREE_M: f64 = 1e-11;

fn main() -> ExitCode {
    let under_mpirun = ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE"]
        .iter()
        .any(|v| std::env::var_os(v).is_some());
    if !under_mpirun {
        return relaunch();
    }
    let universe = Mpi::initialize().expect("MPI initialised once");
    let comm = || Mpi::new(mpi::topology::Communicator::duplicate(&universe.world()));
    let rank = mpi::topology::Communicator::rank(&universe.world());
    // one folder for both ranks (a run folder is shared), named by the launching process
    let dir = std::env::temp_dir().join(format!(
        "dem-ranks-mpi-{}",
        std::env::var("RANKS_MPI_ID").unwrap_or_else(|_| std::process::id().to_string())
    ));
    let text = tiny_sector().replace("steel_friction = 0.32", "steel_friction = 0.0");
    let sector = Scene::load(&write(&dir, &format!("sector{rank}.toml"), &text)).unwrap();
    let whole_text = text.replace("sector_deg = 120.0", "sector_deg = 360.0");
    let whole = Scene::load(&write(&dir, &format!("whole{rank}.toml"), &whole_text)).unwrap();
    // a failure on one rank leaves the other waiting in a collective: abort them all
    let report = |name: &str, r: Result<String, String>| match r {
        Ok(line) if rank == 0 => println!("{name}: {line}"),
        Ok(_) => {}
        Err(e) => {
            eprintln!("FAILED rank {rank}, {name}: {e}");
            mpi::topology::Communicator::abort(&universe.world(), 1);
        }
    };
    for (name, scene) in [("sector", &sector), ("whole vessel", &whole)] {
        report(name, check(scene, &comm));
    }
    report("mixing run", mixing(&sector, &dir, &comm, rank));
    let wet_scene = Scene::load(&write(&dir, &format!("wet{rank}.toml"), &wet_sector())).unwrap();
    report("a wet mixing run", wet(&wet_scene, &dir, &comm, rank));
    report(
        "a bed of one particle",
        empty_rank(&whole, &comm).map(|_| "refused".into()),
    );
    comm().any(false);
    if rank == 0 {
        std::fs::remove_dir_all(&dir).ok();
    }
    ExitCode::SUCCESS
}

/// This program again under `mpirun -np 2`, one thread per rank.
fn relaunch() -> ExitCode {
    let me = std::env::current_exe().expect("the test's own path");
    let status = Command::new("mpirun")
        .args(["-np", "2", "--oversubscribe"])
        .arg(&me)
        .env("RAYON_NUM_THREADS", "1")
        .env("RANKS_MPI_ID", std::process::id().to_string())
        // Open MPI refuses root without both (CI runs as root)
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .status();
    match status {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(s) => {
            eprintln!("mpirun -np 2 {}: {s}", me.display());
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("cannot start mpirun (install Open MPI: libopenmpi-dev, openmpi-bin): {e}");
            ExitCode::FAILURE
        }
    }
}

/// Steps `run` to its end, or to step `until`, writing to `folder`.
fn run_to(
    run: &mut dem::mixer::run::MixRun,
    folder: &mut dem::io::folder::RunFolder,
    until: Option<u64>,
) -> Result<(), String> {
    while !run.done() && until.is_none_or(|n| run.sim.system.steps() < n) {
        run.step(folder).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// `scene` settled, then as a mixing run on the two ranks twice: straight through into
/// `dir/NAME-a`, and stopped half-way, checkpointed and resumed into `dir/NAME-b`. Returns
/// the settled bed (a system checkpoint) and the two folders; on rank 0, the two folders'
/// `files` are checked to be the same.
fn straight_and_resumed(
    scene: &Scene,
    dir: &Path,
    name: &str,
    files: &[&str],
    comm: &impl Fn() -> Mpi,
    rank: i32,
) -> Result<(Vec<u8>, PathBuf, PathBuf), String> {
    use dem::io::folder::RunFolder;
    use dem::mixer::run::MixRun;
    let err = |e: dem::Error| e.to_string();
    let wet = scene.liquid.is_some();
    let settled = dem::mixer::fill::fill(scene, &mut |_| {}).map_err(err)?;
    let mut bed = Vec::new();
    settled.checkpoint(&mut bed).map_err(|e| e.to_string())?;
    let on = || Some(Box::new(comm()) as Box<dyn Comm + Send>);
    let barrier = || comm().any(false);
    let (a, b) = (dir.join(format!("{name}-a")), dir.join(format!("{name}-b")));
    let mut run = MixRun::start_on(scene.clone(), &mut bed.as_slice(), on()).map_err(err)?;
    let mut folder = RunFolder::create_on(&a, wet, run.rank()).map_err(err)?;
    barrier();
    run_to(&mut run, &mut folder, None)?;
    let half = run.sim.system.steps() / 2;
    let mut run = MixRun::start_on(scene.clone(), &mut bed.as_slice(), on()).map_err(err)?;
    let mut folder = RunFolder::create_on(&b, wet, run.rank()).map_err(err)?;
    barrier();
    run_to(&mut run, &mut folder, Some(half))?;
    dem::mixer::run::RunObserver::checkpoint(&mut folder, &run).map_err(err)?;
    drop(run);
    barrier();
    let (mut run, mut folder) = RunFolder::resume_on(scene.clone(), &b, on()).map_err(err)?;
    run_to(&mut run, &mut folder, None)?;
    barrier();
    if rank == 0 {
        let read =
            |d: &Path, f: &str| std::fs::read_to_string(d.join(f)).map_err(|e| e.to_string());
        for f in files {
            if read(&a, f)? != read(&b, f)? {
                return Err(format!("the resumed two-rank run's {f} differs"));
            }
        }
    }
    Ok((bed, a, b))
}

/// The tiny sector scene as a mixing run (`MixRun` with its `RunFolder`) on two ranks and on
/// one process, from the same settled bed: the first sample (t = 0) is the same, RSD bit for
/// bit (its samples' centres are drawn by particle id) and contacts exactly, the kinetic
/// energy to round-off (1e-12: summed in another order); a two-rank run stopped half-way
/// and resumed from its checkpoints writes the same `mixing.csv` as one that was not; its
/// checkpoints are refused on one process, naming the rank count to use.
fn mixing(scene: &Scene, dir: &Path, comm: &impl Fn() -> Mpi, rank: i32) -> Result<String, String> {
    use dem::io::folder::RunFolder;
    use dem::mixer::run::MixRun;
    let err = |e: dem::Error| e.to_string();
    let (bed, a, _) = straight_and_resumed(scene, dir, "mix", &["mixing.csv"], comm, rank)?;
    if rank != 0 {
        return Ok(String::new());
    }
    let ta = std::fs::read_to_string(a.join("mixing.csv")).map_err(|e| e.to_string())?;
    match RunFolder::open(scene.clone(), &a) {
        Ok(_) => return Err("a two-rank run resumed on one process".into()),
        Err(e) if e.to_string().contains("with mpirun -np 2") => {}
        Err(e) => return Err(format!("the refusal does not say how to resume: {e}")),
    }
    // one process, from the same bed
    let one = dir.join("mix-one");
    let mut run = MixRun::start(scene.clone(), &mut bed.as_slice()).map_err(err)?;
    let mut folder = RunFolder::create(&one, false).map_err(err)?;
    run_to(&mut run, &mut folder, None)?;
    let t1 = std::fs::read_to_string(one.join("mixing.csv")).map_err(|e| e.to_string())?;
    let row = |t: &str| -> Vec<f64> {
        let line = t.lines().nth(1).unwrap_or_default();
        line.split(',')
            .map(|c| c.parse().unwrap_or(f64::NAN))
            .collect()
    };
    let (r1, r2) = (row(&t1), row(&ta));
    let (rsd, ke, contacts) = (1, 3, 4);
    let near = (r1[ke] - r2[ke]).abs() <= 1e-12 * r1[ke].abs();
    if r1[rsd] != r2[rsd] || r1[contacts] != r2[contacts] || !near {
        return Err(format!(
            "the first samples differ: one process {r1:?}, two ranks {r2:?}"
        ));
    }
    Ok(format!(
        "{} samples; at t = 0 RSD {} and {} contacts on both, kinetic energy {:.3e} apart \
         (relative); resumed half-way, the same series",
        ta.lines().count() - 1,
        r1[rsd],
        r1[contacts],
        (r1[ke] - r2[ke]).abs() / r1[ke]
    ))
}

/// The wet sector as a mixing run on two ranks and on one process, from the same settled
/// bed. Every row of the two-rank `liquid.csv` has the liquid conserved to 1e-12 of the
/// loading (its `liquid_balance_rel`: round-off of sums of ~2,000 terms; the run itself
/// stops past 1e-9). After the first step, where the bed's standing contacts form their
/// bridges, the two ranks hold the one process's bridges (the same count: each across the
/// wedge face counted half on each rank) and the same liquid in them, films and bridges, to
/// 1e-12 (each film keeps its film times the product of (1 − share) over its bridges, in
/// whatever order they formed). A two-rank run stopped half-way and resumed writes the same
/// `mixing.csv` and `liquid.csv` as one that was not.
fn wet(scene: &Scene, dir: &Path, comm: &impl Fn() -> Mpi, rank: i32) -> Result<String, String> {
    use dem::io::folder::RunFolder;
    use dem::mixer::run::MixRun;
    let err = |e: dem::Error| e.to_string();
    let files = ["mixing.csv", "liquid.csv"];
    let (bed, a, _) = straight_and_resumed(scene, dir, "wet", &files, comm, rank)?;
    if rank != 0 {
        return Ok(String::new());
    }
    let read = |d: &Path, f: &str| std::fs::read_to_string(d.join(f)).map_err(|e| e.to_string());
    let one = dir.join("wet-one");
    let mut run = MixRun::start(scene.clone(), &mut bed.as_slice()).map_err(err)?;
    let mut folder = RunFolder::create(&one, true).map_err(err)?;
    run_to(&mut run, &mut folder, Some(1))?;
    let rows = |t: String| -> Vec<Vec<f64>> {
        (t.lines().skip(1))
            .map(|l| {
                l.split(',')
                    .map(|c| c.parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect()
    };
    let (ranks, alone) = (
        rows(read(&a, "liquid.csv")?),
        rows(read(&one, "liquid.csv")?),
    );
    let balance = 11;
    let worst = (ranks.iter()).fold(0.0f64, |w, r| w.max(r[balance].abs()));
    if !ranks.iter().all(|r| r[balance].abs() <= 1e-12) {
        return Err(format!("liquid conserved to {worst:e} only"));
    }
    let (r, o) = (&ranks[1], &alone[1]);
    let (bridges, shares) = (4, [1, 2, 3]);
    let near = shares.iter().all(|&k| (r[k] - o[k]).abs() <= 1e-12);
    if r[bridges] != o[bridges] || !near || r[bridges] < 100.0 {
        return Err(format!(
            "after the first step: two ranks {r:?}, one process {o:?}"
        ));
    }
    Ok(format!(
        "{} liquid rows, conserved to {worst:.1e}; after the first step {} bridges holding {:.4} \
         of the liquid as one process; resumed half-way, the same series",
        ranks.len(),
        r[bridges],
        r[3]
    ))
}

/// A bed of one particle on two ranks leaves one rank without any: refused on both, with the
/// rank count and what to do.
fn empty_rank(scene: &Scene, comm: &impl Fn() -> Mpi) -> Result<(), String> {
    let mut one = Particles::default();
    one.push(0, 0.92e-3, 2500.0, V3::new(0.004, 0.001, 0.002));
    let b = scene.builder(one, scene.walls(scene.spin()).unwrap());
    match RankSystem::new(b, comm(), scene.axis_clearance()) {
        Ok(_) => Err("two ranks made for one particle".into()),
        Err(e)
            if e.to_string()
                .contains("a rank owns no particle (2 ranks for 1 particles)") =>
        {
            Ok(())
        }
        Err(e) => Err(format!("the refusal does not say why: {e}")),
    }
}

/// A run on the ranks: the particles gathered on rank 0, the changes of rank, rank 0's owned
/// particles and ghosts at the start, and the whole system's sums at the end (on rank 0).
type Ranked = (Option<Particles>, u64, (usize, usize), Option<Totals>);

/// The settled bed of `scene` from rest, stirred for [`STEPS`] on the two ranks (twice) and,
/// on rank 0, alone: the two-rank runs bit-identical, each particle within [`AGREE_M`] of
/// its twin of the one-rank run, particles changing ranks on the way.
fn check(scene: &Scene, comm: &impl Fn() -> Mpi) -> Result<String, String> {
    let settled = dem::mixer::fill::fill(scene, &mut |_| {}).map_err(|e| e.to_string())?;
    let mut bed = settled.particles().clone();
    for v in bed.vel.iter_mut().chain(bed.omega.iter_mut()) {
        *v = V3::zeros();
    }
    let walls = || scene.walls(scene.spin()).unwrap();
    let clearance = scene.axis_clearance();
    let err = |e: dem::Error| e.to_string();
    // a run of STEPS, checkpointed half-way (the checkpoint returned)
    let ranked = || -> Result<(Ranked, Vec<u8>), String> {
        let b = scene.builder(bed.clone(), walls());
        let mut r = RankSystem::new(b, comm(), clearance).map_err(err)?;
        let counts = r.counts();
        let mut half = Vec::new();
        for k in 0..STEPS {
            if k == STEPS / 2 {
                r.checkpoint(&mut half).map_err(|e| e.to_string())?;
            }
            r.advance().map_err(err)?;
        }
        let migrants = r.migrants();
        let totals = r.totals().map_err(err)?;
        Ok(((r.gather().map_err(err)?, migrants, counts, totals), half))
    };
    let ((first, migrants, (owned, ghosts), totals), half) = ranked()?;
    let ((again, _, _, _), _) = ranked()?;
    let b = scene.builder(bed.clone(), walls());
    let mut resumed = RankSystem::restore(&mut half.as_slice(), b, comm()).map_err(err)?;
    for _ in STEPS / 2..STEPS {
        resumed.advance().map_err(err)?;
    }
    let resumed = resumed.gather().map_err(err)?;
    // the checkpoint of two ranks on one: refused, naming both counts
    let b = scene.builder(bed.clone(), walls());
    let refusal = match RankSystem::restore(&mut half.as_slice(), b, Alone) {
        Ok(_) => return Err("a two-rank checkpoint resumed on one rank".into()),
        Err(e) => e.to_string(),
    };
    if !refusal.contains("resume on 2 ranks") {
        return Err(format!("the refusal does not say how to resume: {refusal}"));
    }
    if migrants == 0 {
        return Err("no particle changed rank".into());
    }
    let (Some(first), Some(again), Some(resumed), Some(totals)) = (first, again, resumed, totals)
    else {
        return Ok(String::new());
    };
    if first != again {
        return Err("two runs on two ranks differ".into());
    }
    if first != resumed {
        return Err("the run resumed from its checkpoint differs".into());
    }
    let mut alone = scene.builder(bed.clone(), walls()).build().unwrap();
    for _ in 0..STEPS {
        alone.advance();
    }
    let worst = apart(scene.sector().as_ref(), &by_id(alone.particles()), &first);
    // the sums over the ranks are the one-rank run's: the same contacts (each counted once),
    // and the energy, overlaps and torque to the round-off that parts the runs (relative
    // 1e-9: the positions agree to 1e-8 of a radius)
    let c = alone.contact_stats();
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    let ke = alone.particles().kinetic_energy();
    if totals.contacts != c.contacts
        || !near(totals.kinetic_energy, ke)
        || !near(totals.mean_overlap, c.mean_overlap)
        || !near(totals.max_overlap, c.max_overlap)
        || !near(totals.impeller_torque, alone.impeller_torque())
    {
        return Err(format!(
            "the ranks' sums {totals:?} differ from the one-rank run's: {} contacts, mean {} \
             max {} overlap, kinetic energy {ke} J, torque {} N m",
            c.contacts,
            c.mean_overlap,
            c.max_overlap,
            alone.impeller_torque()
        ));
    }
    if worst >= AGREE_M {
        return Err(format!(
            "a particle is {worst:.3e} m from its one-rank twin (at most {AGREE_M:.0e})"
        ));
    }
    Ok(format!(
        "{} particles, rank 0 owns {owned} with {ghosts} ghosts; {migrants} changes of rank \
         in {STEPS} steps; worst {worst:.2e} m from the one-rank run, {} contacts as it has; \
         bit-identical twice and after a resume",
        first.len(),
        totals.contacts
    ))
}
