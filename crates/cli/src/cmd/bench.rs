//! `meniscus bench solver`: speed against error, with the paper's procedure as the baseline
//! measured in the same run, and the 10,000-state table.

use anyhow::Result;
use clap::{Args, Subcommand};
use std::path::PathBuf;
use std::time::Instant;
use young_laplace::paper_method::PaperMethod;
use young_laplace::tabulate::{tabulate, Case, Silent};
use young_laplace::{Branch, Bridge, Geometry, Tolerances};

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchWhat,
}

#[derive(Subcommand, Debug)]
pub enum BenchWhat {
    /// Time per state and per S_B against the errors in F*, S_B, TF_i, for a spread of
    /// tolerances, with the paper's own procedure as the baseline.
    Solver(BenchSolverArgs),
    /// Nanoseconds per force (and rupture) call of every closed-form model.
    Models(BenchModelsArgs),
    /// The stirred-bed benchmark shared with LIGGGHTS (../shared/peers/liggghts): 20,000
    /// beads, the vessel and blade, dt = 1e-6 s; particle-steps per second on 1 and 2 threads.
    #[command(allow_negative_numbers = true)]
    Dem(BenchDemArgs),
    /// The benchmark bed (or a mixer scene's settled bed) cut into wedges over MPI ranks:
    /// run as `mpirun -np N meniscus bench ranks` from a build with `--features mpi`;
    /// particle-steps per second, and each rank's particles, ghosts and time in the halo.
    Ranks(super::bench_ranks::BenchRanksArgs),
}

#[derive(Args, Debug)]
pub struct BenchDemArgs {
    /// Folder with bed20k.csv and blade.stl.
    #[arg(long, value_name = "DIR", default_value = "../shared/peers/liggghts")]
    pub scene: PathBuf,
    /// Warm-up steps (untimed).
    #[arg(long, value_name = "N", default_value_t = 2000)]
    pub warmup: u64,
    /// Timed steps.
    #[arg(long, value_name = "N", default_value_t = 10000)]
    pub steps: u64,
    /// Also run the wet variant (LIGGGHTS's `common_wet.liggghts`: a film of 0.5 % of each
    /// bead's volume, γ = 0.072 N/m, θ = 0.35 rad) from the same bed, and print the cost of a
    /// wet step against a dry one measured in the same run: the two beds' timed steps
    /// alternate in 10 rounds, so that a drift in the machine's speed reaches both alike;
    /// with the liquid pass's time per step [µs] by phase (re-sort, formation, forces, sums,
    /// rupture, walls), and the wet step against a dry step of the same state: over 200 more
    /// steps of a copy of the wet bed, every 10 of them after as many dry steps of a fresh copy
    /// of it without its liquid (cohesion holds more contacts than the dry bed has; this ratio
    /// leaves them out: with the defaults the copies ended with 0.26 % fewer contacts).
    #[arg(long)]
    pub wet: bool,
    /// The wet variant's bridge model: a built-in name (`meniscus models list`), FORCE+RUPTURE
    /// (one model's force with another's rupture distance), or a fits file (*.toml). The
    /// default is LIGGGHTS's own pairing: Soulié et al.'s force, Lian et al.'s rupture.
    #[arg(long, value_name = "MODEL", default_value = "soulie+lian")]
    pub model: String,
    /// With --wet: the wet variant's film on every bead, as a share of its volume [%]
    /// (LIGGGHTS's: 0.5); 0 runs the wet code path with no liquid, which forms no bridge and should cost
    /// what a dry step does.
    #[arg(long, value_name = "PERCENT", default_value_t = dem::mixer::benchmark::WET_FILM_PERCENT,
          value_parser = film_percent)]
    pub film: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Instead of timing: one run on one thread (warm-up and timed steps in a row, dry, or
    /// wet with --wet) printing, every N steps like LIGGGHTS's thermo output, a CSV row of
    /// step, translational kinetic energy `ke_J` (Σ ½mv², LIGGGHTS's `ke`), rotational
    /// `rke_J` (Σ ½Iω², LIGGGHTS's `erotate/sphere`), and particle–particle contacts.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub thermo: Option<u64>,
}

#[derive(Args, Debug)]
pub struct BenchModelsArgs {
    /// Calls per model and timing.
    #[arg(long, value_name = "N", default_value_t = 1_000_000)]
    pub calls: usize,
}

#[derive(Args, Debug)]
pub struct BenchSolverArgs {
    /// Repetitions of each timing (the median is reported).
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub repeat: usize,
    /// Skip the paper's (slow) baseline procedure.
    #[arg(long)]
    pub no_baseline: bool,
}

/// A film share [%] in [0, 50].
fn film_percent(s: &str) -> std::result::Result<f64, String> {
    let x: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if (0.0..=50.0).contains(&x) {
        Ok(x)
    } else {
        Err(format!("{x} is outside the valid range [0, 50] %"))
    }
}

pub fn run(a: &BenchArgs) -> Result<()> {
    match &a.what {
        BenchWhat::Solver(s) => solver(s),
        BenchWhat::Models(m) => models(m),
        BenchWhat::Dem(d) => dem_bench(d),
        BenchWhat::Ranks(r) => super::bench_ranks::run(r),
    }
}

/// Rounds of timed steps in which the dry and the wet bed alternate.
const ROUNDS: u64 = 10;

/// A bed of the benchmark being timed: its simulation (with its liquid, wet) and the wall
/// time of its timed steps so far [s] (the liquid's part is in its phases,
/// [`dem::Simulation::liquid_s`]).
struct Bed {
    sim: dem::Simulation,
    el: f64,
}

impl Bed {
    /// A bed of `system` and `liquid`, no time spent.
    fn new(system: dem::System, liquid: Option<dem::engine::liquid::Liquid>) -> Self {
        Self {
            sim: dem::Simulation::new(system, liquid),
            el: 0.0,
        }
    }

    /// `n` steps, timed.
    fn run(&mut self, n: u64) {
        let t0 = Instant::now();
        for _ in 0..n {
            self.sim.step();
        }
        self.el += t0.elapsed().as_secs_f64();
    }

    /// Starts the clocks again: the bed's time, its system's phases and its liquid's.
    fn restart_clocks(&mut self) {
        self.el = 0.0;
        self.sim.system.stats = dem::Stats::default();
        if let Some(l) = &mut self.sim.liquid {
            l.stats = dem::engine::liquid::LiquidStats::default();
        }
    }
}

/// One timed run of the stirred bed.
struct DemRun {
    /// Particle-steps per second of the timed steps.
    rate: f64,
    /// Heap bytes per particle.
    bytes: f64,
    /// Wall time of the liquid's pass over the timed steps [s] (0 dry).
    liquid_s: f64,
    /// Living bridges at the end (0 dry).
    bridges: usize,
    /// The liquid pass's wall time by phase over the timed steps (zeros dry).
    liquid_stats: dem::engine::liquid::LiquidStats,
    /// Wet: the same state stepped dry.
    same_state: Option<SameState>,
    system: dem::System,
}

/// Steps of [`same_state`].
const SAME_STATE_STEPS: u64 = 200;
/// Steps of each dry copy in [`same_state`].
const STEPS_PER_COPY: u64 = 10;

/// The phases of a step from the times `st` summed over steps, `per` [µs per s of the sum]
/// (1e6 over the steps).
fn step_phases(st: &dem::Stats, per: f64) -> String {
    format!(
        "rebuilds {:.0} us, pair loop {:.0} us, particle sums + walls {:.0} us, integration \
         {:.0} us",
        st.rebuild_s * per,
        st.pairs_s * per,
        st.particles_s * per,
        st.integrate_s * per,
    )
}

/// A wet step against a dry step of the same state (see [`same_state`]).
struct SameState {
    /// Particle-steps per second, wet.
    wet_rate: f64,
    /// Particle-steps per second of the same states stepped dry.
    dry_rate: f64,
    /// The dry steps' phase times, summed.
    stats: dem::Stats,
    /// The wet steps' phase times, and their liquid pass's wall time by phase, summed.
    wet_stats: dem::Stats,
    liquid: dem::engine::liquid::LiquidStats,
    /// Contacts of the wet bed and of its dry copy after each copy's steps, summed.
    contacts: [usize; 2],
}

/// A wet step against a dry step of the same state, over [`SAME_STATE_STEPS`] steps of a copy
/// of the wet bed `w` (with its liquid): before every [`STEPS_PER_COPY`] of them, a copy of
/// its system without the liquid (and without the bridges' pulls in its contacts,
/// [`dem::System::dry_up`]) takes as many dry steps. The wet bed holds more contacts
/// than the dry one (cohesion), and without it they spring apart (1500 steps of such a copy
/// lost a third of them), hence a fresh copy every few steps; the first step after a copy
/// starts from caches the copy has flushed.
fn same_state(w: &Bed) -> SameState {
    let mut wet = Bed::new(w.sim.system.clone(), w.sim.liquid.clone());
    wet.restart_clocks();
    let (mut dry_el, mut stats, mut contacts) = (0.0, dem::Stats::default(), [0, 0]);
    for _ in 0..SAME_STATE_STEPS / STEPS_PER_COPY {
        let mut dry = Bed::new(wet.sim.system.clone(), None);
        dry.restart_clocks();
        dry.sim.system.dry_up();
        dry.run(STEPS_PER_COPY);
        wet.run(STEPS_PER_COPY);
        dry_el += dry.el;
        stats += dry.sim.system.stats;
        contacts[0] += wet.sim.system.contact_stats().contacts;
        contacts[1] += dry.sim.system.contact_stats().contacts;
    }
    let n = (w.sim.system.particles().len() as u64 * SAME_STATE_STEPS) as f64;
    SameState {
        wet_rate: n / wet.el,
        dry_rate: n / dry_el,
        stats,
        wet_stats: wet.sim.system.stats,
        liquid: wet.sim.liquid.map(|l| l.stats).unwrap_or_default(),
        contacts,
    }
}

/// The dry run and the wet run (with `--wet`) on one thread count.
struct DemPoint {
    threads: usize,
    dry: DemRun,
    wet: Option<DemRun>,
}

/// The LIGGGHTS stirred-bed scene on 1 and 2 threads: warm-up, then timed steps; dry, and
/// with `--wet` its wet variant from the same bed in the same run, the timed steps of the two
/// alternating in [`ROUNDS`] rounds (the wet/dry ratio is measured side by side).
fn dem_bench(a: &BenchDemArgs) -> Result<()> {
    let scene = crate::args::data_path(&a.scene, "--scene")?;
    if let Some(every) = a.thermo {
        return thermo(a, &scene, every);
    }
    let model = if a.wet {
        Some(
            dem::engine::liquid::load_model(&std::env::current_dir()?, &a.model)
                .map_err(|e| anyhow::anyhow!("--model{e}"))?,
        )
    } else {
        None
    };
    // dry and wet on one thread count, their timed steps interleaved in rounds (this
    // machine's speed drifts by tens of per cent within minutes; the ratio should not)
    let measure = |threads: usize| -> Result<(DemRun, Option<DemRun>)> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        pool.install(|| {
            let mut beds = Vec::new();
            for wet in [false, true]
                .into_iter()
                .take(1 + usize::from(model.is_some()))
            {
                let s = dem::mixer::benchmark::stirred_bed(
                    &scene.join("bed20k.csv"),
                    &scene.join("blade.stl"),
                )
                .map_err(anyhow::Error::msg)?;
                let liquid = match (&model, wet) {
                    (Some(m), true) => Some(dem::mixer::benchmark::wet_liquid(
                        s.particles(),
                        m.clone(),
                        a.film,
                    )),
                    _ => None,
                };
                beds.push(Bed::new(s, liquid));
            }
            for bed in &mut beds {
                bed.run(a.warmup);
                bed.restart_clocks();
            }
            let rounds = ROUNDS.min(a.steps).max(1);
            for r in 0..rounds {
                let n = a.steps * (r + 1) / rounds - a.steps * r / rounds;
                for bed in &mut beds {
                    bed.run(n);
                }
            }
            let mut same_state = beds.get(1).map(same_state);
            let mut done = beds.into_iter().map(|b| {
                let n = b.sim.system.particles().len() as f64;
                let liquid = b.sim.liquid.as_ref();
                DemRun {
                    rate: n * a.steps as f64 / b.el,
                    bytes: b.sim.system.memory_bytes() as f64 / n,
                    liquid_s: b.sim.liquid_s(),
                    bridges: liquid.map_or(0, |l| l.bridges().len()),
                    liquid_stats: liquid.map_or_else(Default::default, |l| l.stats),
                    same_state: liquid.and_then(|_| same_state.take()),
                    system: b.sim.system,
                }
            });
            let dry = done.next().expect("the dry bed");
            Ok((dry, done.next()))
        })
    };
    let per = 1e6 / a.steps.max(1) as f64;
    let mut runs: Vec<DemPoint> = Vec::new();
    for threads in [1usize, 2] {
        let (dry, wet) = measure(threads)?;
        if !a.json {
            let sys = &dry.system;
            let c = sys.contact_stats();
            println!(
                "{threads} thread(s), dry: {:.3e} particle-steps/s ({} particles, {} steps, {} \
                 rebuilds, {} contacts, overlap max {:.2e} r, mean {:.2e} r)",
                dry.rate,
                sys.particles().len(),
                a.steps,
                sys.stats.rebuilds,
                c.contacts,
                c.max_overlap,
                c.mean_overlap,
            );
            let st = &sys.stats;
            println!("  per step: {}", step_phases(st, per));
            if let Some(w) = &wet {
                println!(
                    "{threads} thread(s), wet ({}, film {} % of each bead's volume): {:.3e} \
                     particle-steps/s, a wet step costs {:.2}x a dry one; liquid pass {:.0} us \
                     per step, {} bridges at the end",
                    a.model,
                    a.film,
                    w.rate,
                    dry.rate / w.rate,
                    w.liquid_s * per,
                    w.bridges,
                );
                let (st, c) = (&w.system.stats, w.system.contact_stats());
                println!(
                    "  per step: {}; {} contacts (cohesion holds more than the dry bed's), overlap \
                     max {:.2e} r",
                    step_phases(st, per),
                    c.contacts,
                    c.max_overlap,
                );
                let phases: Vec<String> = (w.liquid_stats.phases().iter())
                    .map(|(name, s)| format!("{name} {:.0} us", s * per))
                    .collect();
                println!("  liquid pass per step: {}", phases.join(", "));
                // the wet step without its liquid pass: the same contacts, dry
                let n = sys.particles().len() as f64;
                let rest = n / w.rate - w.liquid_s / a.steps.max(1) as f64;
                println!(
                    "  the liquid pass costs {:.2}x the rest of the wet step; the rest, with the \
                     wet bed's contacts, {:.2}x a dry step",
                    w.liquid_s / a.steps.max(1) as f64 / rest,
                    rest * dry.rate / n,
                );
                if let Some(same) = &w.same_state {
                    println!(
                        "  the same state stepped dry ({SAME_STATE_STEPS} steps of a copy of the \
                         wet bed, every {STEPS_PER_COPY} after as many dry steps of a fresh copy \
                         of it without liquid): wet {:.3e}, dry {:.3e} particle-steps/s; a wet step \
                         costs {:.2}x a dry step of the same state",
                        same.wet_rate,
                        same.dry_rate,
                        same.dry_rate / same.wet_rate,
                    );
                    let per = 1e6 / SAME_STATE_STEPS as f64;
                    println!(
                        "  dry per step: {}; the dry copies end with {:.4}x the wet bed's contacts",
                        step_phases(&same.stats, per),
                        same.contacts[1] as f64 / same.contacts[0] as f64,
                    );
                    let phases: Vec<String> = (same.liquid.phases().iter())
                        .map(|(name, s)| format!("{name} {:.0} us", s * per))
                        .collect();
                    println!(
                        "  wet per step: {}; liquid pass: {}",
                        step_phases(&same.wet_stats, per),
                        phases.join(", ")
                    );
                }
            }
        }
        runs.push(DemPoint { threads, dry, wet });
    }
    let bytes = runs[0].dry.bytes;
    if a.json {
        let rates = |f: &dyn Fn(&DemPoint) -> Option<f64>| {
            serde_json::Value::Object(
                runs.iter()
                    .filter_map(|r| Some((r.threads.to_string(), serde_json::json!(f(r)?))))
                    .collect(),
            )
        };
        return super::print_json(&serde_json::json!({
            "particle_steps_per_s": rates(&|r| Some(r.dry.rate)),
            "wet_particle_steps_per_s": rates(&|r| r.wet.as_ref().map(|w| w.rate)),
            "same_state_wet_particle_steps_per_s":
                rates(&|r| r.wet.as_ref().and_then(|w| w.same_state.as_ref().map(|s| s.wet_rate))),
            "same_state_dry_particle_steps_per_s":
                rates(&|r| r.wet.as_ref().and_then(|w| w.same_state.as_ref().map(|s| s.dry_rate))),
            "wet_model": a.wet.then_some(&a.model),
            "bytes_per_particle": bytes,
            "vector_instructions": vector_instructions(),
        }));
    }
    println!(
        "parallel efficiency on 2 threads: {:.0} % dry{}; {bytes:.0} bytes per particle; \
         built with {} vector instructions",
        50.0 * runs[1].dry.rate / runs[0].dry.rate,
        match (&runs[0].wet, &runs[1].wet) {
            (Some(w1), Some(w2)) => format!(", {:.0} % wet", 50.0 * w2.rate / w1.rate),
            _ => String::new(),
        },
        vector_instructions()
    );
    Ok(())
}

/// The widest vector instructions this binary was built to use (`.cargo/config.toml`
/// builds for the building CPU; `RUSTFLAGS=""` gives the portable baseline), which the
/// contact law's four-lane groups run on: a rate is comparable only between builds alike.
fn vector_instructions() -> &'static str {
    if cfg!(target_feature = "avx512f") {
        "AVX-512"
    } else if cfg!(target_feature = "avx2") {
        "AVX2"
    } else if cfg!(target_feature = "sse2") {
        "SSE2"
    } else if cfg!(target_feature = "neon") {
        "NEON"
    } else {
        "scalar"
    }
}

/// The stirred bed's energies every `every` steps, on one thread, as CSV on stdout.
fn thermo(a: &BenchDemArgs, scene: &std::path::Path, every: u64) -> Result<()> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    pool.install(|| {
        let s =
            dem::mixer::benchmark::stirred_bed(&scene.join("bed20k.csv"), &scene.join("blade.stl"))
                .map_err(anyhow::Error::msg)?;
        let liquid = if a.wet {
            let m = dem::engine::liquid::load_model(&std::env::current_dir()?, &a.model)
                .map_err(|e| anyhow::anyhow!("--model{e}"))?;
            Some(dem::mixer::benchmark::wet_liquid(s.particles(), m, a.film))
        } else {
            None
        };
        let mut sim = dem::Simulation::new(s, liquid);
        println!("step,ke_J,rke_J,contacts");
        let end = a.warmup + a.steps;
        for step in 0..=end {
            if step % every == 0 || step == end {
                let p = sim.system.particles();
                println!(
                    "{step},{:.6e},{:.6e},{}",
                    p.translational_energy(),
                    p.rotational_energy(),
                    sim.system.contact_stats().contacts
                );
            }
            if step < end {
                sim.step();
            }
        }
        Ok(())
    })
}

/// ns per call of every model's force and rupture distance, over contacts that vary in S
/// (so nothing is hoisted), with an empty loop of the same shape as the baseline.
fn models(a: &BenchModelsArgs) -> Result<()> {
    use bridge_models::{builtin, Contact};
    use std::hint::black_box;
    let n = a.calls.max(1);
    let base = Contact {
        r_i: 1.0,
        r_j: Some(1.0),
        theta_i: 0.2,
        theta_j: 0.2,
        v: 1e-3,
        s: 0.0,
    };
    let contacts: Vec<Contact> = (0..1024).map(|k| base.at(1e-4 * k as f64)).collect();
    let t = Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        acc += black_box(contacts[k & 1023]).s;
    }
    black_box(acc);
    let empty = t.elapsed().as_secs_f64() / n as f64;
    println!(
        "bench models: {n} calls each, one thread; ns per call (loop overhead {:.2} ns subtracted)",
        empty * 1e9
    );
    println!(
        "{:<16} {:>12} {:>12}",
        "model", "force [ns]", "rupture [ns]"
    );
    let models = builtin();
    let bar = indicatif::ProgressBar::new(models.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("timing [{bar:30}] {pos}/{len} models, ETA {eta}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    for m in models {
        let time_of = |f: &dyn Fn(&Contact) -> Option<f64>| {
            let t = Instant::now();
            let mut acc = 0.0;
            for k in 0..n {
                acc += f(black_box(&contacts[k & 1023])).unwrap_or(0.0);
            }
            black_box(acc);
            (t.elapsed().as_secs_f64() / n as f64 - empty).max(0.0) * 1e9
        };
        let cell = |has: bool, f: &dyn Fn(&Contact) -> Option<f64>| {
            if has {
                format!("{:.1}", time_of(f))
            } else {
                "-".to_string()
            }
        };
        let tf = cell(m.force(&base).is_some(), &|c| m.force(c));
        let tr = cell(m.rupture(&base).is_some(), &|c| m.rupture(c));
        bar.suspend(|| println!("{:<16} {:>12} {:>12}", m.name(), tf, tr));
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(())
}

/// Median wall time [s] of `repeat` runs of `f` (one run when a run takes over a second).
fn time<T>(repeat: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let t = Instant::now();
    let mut out = f();
    let first = t.elapsed().as_secs_f64();
    if first > 1.0 {
        return (first, out);
    }
    let mut times = vec![first];
    for _ in 1..repeat.max(1) {
        let t = Instant::now();
        out = f();
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], out)
}

/// Errors of one method against the reference: F* at S = ½S_B (relative), S_B (relative),
/// TF_i (absolute).
#[derive(Clone, Copy)]
struct Errors {
    f: f64,
    s_b: f64,
    tf: f64,
}

impl Errors {
    fn worst(&self) -> f64 {
        self.f.max(self.s_b).max(self.tf)
    }
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn solver(a: &BenchSolverArgs) -> Result<()> {
    // the paper's case (§3.2): r_i = 2 r_j, θ_i = 0, θ_j = 20°, V = 0.01
    let geom = Geometry::spheres(2.0, 1.0, 0.0, 20f64.to_radians())?;
    let v = 0.01;
    let reference = Bridge::new(geom, v, Tolerances::for_accuracy(1e-12))?.family()?;
    let ref_rup = reference.rupture()?;
    let s_half = 0.5 * ref_rup.s_rupture;
    let ref_f = reference.state(s_half, Branch::Stable)?.f_star;
    println!(
        "bench solver: the paper's case (r_i = 2 r_j, theta_i = 0, theta_j = 20 deg, V = 0.01); \
         one thread; median of {} runs",
        a.repeat
    );
    println!(
        "reference (accuracy 1e-12): S_B = {:.12}, TF_i = {:.12}, F*(S_B/2) = {:.12}",
        ref_rup.s_rupture, ref_rup.transfer_ratio_i, ref_f
    );
    println!("errors: F* at S = S_B/2 and S_B relative, TF_i absolute; one state = a solve at");
    println!("S = S_B/2 on a traced family (ours) or from the state at 0.98 S_B/2 (paper's);");
    println!("one S_B = from nothing to the rupture state (ours: trace + fold + TF_i).\n");
    println!(
        "{:<26} {:>12} {:>12} {:>10} {:>10} {:>10}",
        "this solver, accuracy", "state [us]", "S_B [us]", "err F*", "err S_B", "err TF_i"
    );
    let mut ours = Vec::new();
    for eps in [1e-3, 1e-4, 1e-6, 1e-8, 1e-9, 1e-10] {
        let bridge = Bridge::new(geom, v, Tolerances::for_accuracy(eps))?;
        let (t_sb, rup) = time(a.repeat, || bridge.family().and_then(|f| f.rupture()));
        let rup = rup?;
        let fam = bridge.family()?;
        let (t_state, st) = time(a.repeat, || fam.state(s_half, Branch::Stable));
        let e = Errors {
            f: rel(st?.f_star, ref_f),
            s_b: rel(rup.s_rupture, ref_rup.s_rupture),
            tf: (rup.transfer_ratio_i - ref_rup.transfer_ratio_i).abs(),
        };
        println!(
            "{:<26} {:>12.1} {:>12.1} {:>10.2e} {:>10.2e} {:>10.2e}",
            format!("{eps:.0e}"),
            t_state * 1e6,
            t_sb * 1e6,
            e.f,
            e.s_b,
            e.tf
        );
        ours.push((eps, t_state, t_sb, e));
    }
    if let Some((_, t_state, t_sb, e)) = ours.iter().find(|o| o.0 == 1e-9) {
        println!(
            "  targets at 1e-9: <= 20 us per state (measured {:.1} us), <= 200 us per S_B \
             (measured {:.1} us); worst error there {:.1e}",
            t_state * 1e6,
            t_sb * 1e6,
            e.worst()
        );
    }
    if !a.no_baseline {
        println!(
            "\n{:<26} {:>12} {:>12} {:>10} {:>10} {:>10} {:>10}",
            "paper's procedure, dX",
            "state [us]",
            "S_B [us]",
            "err F*",
            "err S_B",
            "err TF_i",
            "speed-up"
        );
        for dx in [2e-3, 5e-4, 1.25e-4] {
            let pm = PaperMethod::new(dx);
            let (t_sb, rup) = time(a.repeat, || pm.rupture(&geom, v));
            let (rup, _) = rup?;
            let start = pm.touching(&geom, v)?;
            let near = pm
                .state_from(&geom, v, 0.98 * s_half, &start)
                .ok_or_else(|| anyhow::anyhow!("paper's procedure: no state at 0.98 S_B/2"))?;
            let (t_state, st) = time(a.repeat, || pm.state_from(&geom, v, s_half, &near));
            let st = st.ok_or_else(|| anyhow::anyhow!("paper's procedure: no state at S_B/2"))?;
            let e = Errors {
                f: rel(st.f_star, ref_f),
                s_b: rel(rup.s, ref_rup.s_rupture),
                tf: (rup.transfer_ratio_i - ref_rup.transfer_ratio_i).abs(),
            };
            // speed-up at equal error: our cheapest setting at least as accurate in F*, S_B
            // and TF_i, against this one, per S_B
            let speedup = ours
                .iter()
                .filter(|o| o.3.worst() <= e.worst())
                .map(|o| t_sb / o.2)
                .fold(f64::NAN, f64::max);
            println!(
                "{:<26} {:>12.1} {:>12.1} {:>10.2e} {:>10.2e} {:>10.2e} {:>9.0}x",
                format!("{dx:.2e}"),
                t_state * 1e6,
                t_sb * 1e6,
                e.f,
                e.s_b,
                e.tf,
                speedup
            );
        }
        println!(
            "  (speed-up: the paper's time per S_B over this solver's at its cheapest accuracy with \
             a worst error no larger)"
        );
    }
    table(a)
}

/// The 10,000-state table: 250 families (Ψ × θ_j × V) × 40 fractions of S_B, on all threads.
fn table(a: &BenchSolverArgs) -> Result<()> {
    let mut cases = Vec::new();
    for psi in [1.0, 2.0, 3.0, 5.0, 10.0] {
        for tj in [0.0, 10.0, 20.0, 40.0, 60.0] {
            let geom = Geometry::spheres(psi, 1.0, 0.0, f64::to_radians(tj))?;
            for k in 0..10 {
                let volume = 1e-4 * 10f64.powf(k as f64 * 3.0 / 9.0);
                cases.push(Case {
                    geom,
                    psi,
                    theta_deg: (0.0, tj),
                    volume,
                });
            }
        }
    }
    let fractions: Vec<f64> = (0..40).map(|k| k as f64 / 39.0).collect();
    let tol = Tolerances::default();
    let (t, rows) = time(a.repeat.min(3), || {
        tabulate(&cases, &fractions, tol, &Silent)
    });
    let ok = rows.iter().filter(|r| r.status.is_ok()).count();
    println!(
        "\ntable: {} states ({} families x {} fractions, Psi 1-10, theta_j 0-60 deg, V 1e-4..0.1), \
         accuracy 1e-8, {} threads: {:.3} s ({:.0} states/s; {} solved); target < 1 s on 2 threads",
        rows.len(),
        cases.len(),
        fractions.len(),
        rayon::current_num_threads(),
        t,
        rows.len() as f64 / t,
        ok
    );
    Ok(())
}
