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

use dem::engine::ranks::comm::Alone;
use dem::engine::ranks::mpi::Mpi;
use dem::engine::ranks::{RankSystem, Totals};
use dem::mixer::scene::Scene;
use dem::{Particles, V3};
use std::process::{Command, ExitCode};

mod common;
use common::{apart, by_id, tiny_sector, write};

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
    let dir = std::env::temp_dir().join(format!("dem-ranks-mpi-{}", std::process::id()));
    let text = tiny_sector().replace("steel_friction = 0.32", "steel_friction = 0.0");
    let sector = Scene::load(&write(&dir, "sector.toml", &text)).unwrap();
    let whole_text = text.replace("sector_deg = 120.0", "sector_deg = 360.0");
    let whole = Scene::load(&write(&dir, "whole.toml", &whole_text)).unwrap();
    let mut failed = Vec::new();
    for (name, scene) in [("sector", &sector), ("whole vessel", &whole)] {
        match check(scene, &comm) {
            Ok(line) if rank == 0 => println!("{name}: {line}"),
            Ok(_) => {}
            Err(e) => failed.push(format!("rank {rank}, {name}: {e}")),
        }
    }
    if let Err(e) = empty_rank(&whole, &comm) {
        failed.push(format!("rank {rank}, a bed of one particle: {e}"));
    }
    std::fs::remove_dir_all(&dir).ok();
    for f in &failed {
        eprintln!("FAILED {f}");
    }
    if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// This program again under `mpirun -np 2`, one thread per rank.
fn relaunch() -> ExitCode {
    let me = std::env::current_exe().expect("the test's own path");
    let status = Command::new("mpirun")
        .args(["-np", "2", "--oversubscribe"])
        .arg(&me)
        .env("RAYON_NUM_THREADS", "1")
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
