//! `meniscus bench ranks`: the benchmark bed (or a mixer scene's settled bed) cut into
//! wedges over MPI ranks (`mpirun -np N meniscus bench ranks`): particle-steps per second of
//! the whole, and each rank's particles, ghosts and time in the halo.

use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct BenchRanksArgs {
    /// Folder with the benchmark's bed20k.csv and blade.stl (as `meniscus bench dem`).
    #[arg(long, value_name = "DIR", default_value = "../shared/peers/liggghts")]
    pub scene: PathBuf,
    /// Instead of the benchmark bed: a mixer scene (*.toml), with its settled bed (--bed).
    #[arg(long, value_name = "FILE", requires = "bed")]
    pub mix_scene: Option<PathBuf>,
    /// The settled bed of --mix-scene: a system checkpoint at mixing time 0, as
    /// `meniscus mix` caches it (`settled/bed-*.ckpt` beside its run folders).
    #[arg(long, value_name = "FILE", requires = "mix_scene")]
    pub bed: Option<PathBuf>,
    /// Warm-up steps (untimed).
    #[arg(long, value_name = "N", default_value_t = 2000)]
    pub warmup: u64,
    /// Timed steps.
    #[arg(long, value_name = "N", default_value_t = 10000)]
    pub steps: u64,
}

#[cfg(not(feature = "mpi"))]
pub fn run(_: &BenchRanksArgs) -> Result<()> {
    anyhow::bail!(
        "this meniscus was built without MPI: build it with `cargo build --release -p meniscus \
         --features mpi` (Open MPI and libclang installed: see the README) and run it as \
         `mpirun -np N meniscus bench ranks`"
    )
}

#[cfg(feature = "mpi")]
pub fn run(a: &BenchRanksArgs) -> Result<()> {
    use dem::engine::ranks::{mpi::Mpi, RankSystem};
    use std::time::Instant;
    let universe = Mpi::initialize().map_err(anyhow::Error::msg)?;
    let comm = Mpi::new(mpi::topology::Communicator::duplicate(&universe.world()));
    let (builder, clearance, what) = match (&a.mix_scene, &a.bed) {
        (Some(scene), Some(bed)) => {
            let scene = dem::mixer::scene::Scene::load(scene).map_err(anyhow::Error::msg)?;
            let mut file = std::io::BufReader::new(
                std::fs::File::open(bed)
                    .map_err(|e| anyhow::anyhow!("--bed {}: {e}", bed.display()))?,
            );
            let walls = || scene.walls(scene.spin()).map_err(anyhow::Error::msg);
            let settled = dem::System::restore(&mut file, walls()?, scene.laws(), scene.sector())
                .map_err(|e| anyhow::anyhow!("--bed {}: {e}", bed.display()))?;
            let b = scene.builder(settled.into_particles(), walls()?);
            (b, scene.axis_clearance(), scene.name.clone())
        }
        _ => {
            let dir = crate::args::data_path(&a.scene, "--scene")?;
            let b = dem::mixer::benchmark::stirred_bed_builder(
                &dir.join("bed20k.csv"),
                &dir.join("blade.stl"),
            )
            .map_err(anyhow::Error::msg)?;
            (b, 0.0, "the benchmark bed".to_string())
        }
    };
    if dem::engine::ranks::comm::Comm::size(&comm) == 1 {
        // one rank is the engine as one process runs it (a sector's faces as implicit images)
        return alone(builder, a, &what);
    }
    let mut r = RankSystem::new(builder, comm, clearance).map_err(anyhow::Error::msg)?;
    let total = r.total();
    for _ in 0..a.warmup {
        r.advance().map_err(anyhow::Error::msg)?;
    }
    r.restart_clock();
    let t0 = Instant::now();
    for _ in 0..a.steps {
        r.advance().map_err(anyhow::Error::msg)?;
    }
    let el = t0.elapsed().as_secs_f64();
    let migrants = r.migrants();
    let totals = r.totals().map_err(anyhow::Error::msg)?;
    if let (Some(reports), Some(t)) = (r.reports().map_err(anyhow::Error::msg)?, totals) {
        let ranks = reports.len();
        println!(
            "{what}: {total} particles on {ranks} rank(s) x {} thread(s): {:.3e} \
             particle-steps/s ({} timed steps in {el:.2} s, {} rebuilds on rank 0, {migrants} \
             changes of rank since the start)",
            rayon::current_num_threads(),
            total as f64 * a.steps as f64 / el,
            a.steps,
            r.system.stats.rebuilds,
        );
        println!(
            "  at the end: kinetic energy {:.6e} J, {} contacts (overlap max {:.3e}, mean \
             {:.3e} of the smaller radius)",
            t.kinetic_energy, t.contacts, t.max_overlap, t.mean_overlap
        );
        for (k, rep) in reports.iter().enumerate() {
            println!(
                "  rank {k}: {} particles, {} ghosts ({:.1} % of its particles), halo {:.1} % \
                 of the time (exchanges, waiting, regroups), its own steps {:.1} %",
                rep.owned,
                rep.ghosts,
                100.0 * rep.ghosts as f64 / rep.owned as f64,
                100.0 * rep.halo_s / el,
                100.0 * rep.compute_s / el,
            );
        }
    }
    Ok(())
}

/// One process, `builder`'s system as `meniscus mix` runs it without ranks: the baseline.
#[cfg(feature = "mpi")]
fn alone(builder: dem::Builder, a: &BenchRanksArgs, what: &str) -> Result<()> {
    use std::time::Instant;
    let mut s = builder.build().map_err(anyhow::Error::msg)?;
    for _ in 0..a.warmup {
        s.advance();
    }
    s.stats = Default::default();
    let t0 = Instant::now();
    for _ in 0..a.steps {
        s.advance();
    }
    let el = t0.elapsed().as_secs_f64();
    let n = s.particles().len();
    let c = s.contact_stats();
    println!(
        "{what}: {n} particles on 1 process x {} thread(s) (no ranks): {:.3e} particle-steps/s \
         ({} timed steps in {el:.2} s, {} rebuilds)",
        rayon::current_num_threads(),
        n as f64 * a.steps as f64 / el,
        a.steps,
        s.stats.rebuilds,
    );
    println!(
        "  at the end: kinetic energy {:.6e} J, {} contacts (overlap max {:.3e}, mean {:.3e} of \
         the smaller radius)",
        s.particles().kinetic_energy(),
        c.contacts,
        c.max_overlap,
        c.mean_overlap
    );
    Ok(())
}
