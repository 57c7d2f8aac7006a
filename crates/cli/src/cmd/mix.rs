//! `meniscus mix`: a DEM mixing run of a scene, with the cost estimate first, a progress bar,
//! the settled bed cached for every run of the scene, checkpoints and `--resume`.

use crate::args::threads;
use crate::plot::{line_panels, line_plot, Panel, Series};
use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use dem::io::folder::RunFolder;
use dem::mixer::run::{settled_key, MixRun, RunObserver, LIQUID_COLUMNS, RUN_SCENE};
use dem::mixer::scene::Scene;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args, Debug)]
pub struct RsdArgs {
    /// Run folders of `meniscus mix` (each with its mixing.csv); the folder name labels the
    /// curve.
    #[arg(required = true, value_name = "DIR")]
    pub runs: Vec<PathBuf>,
    /// The PNG to write (SVG beside it); with wet runs also NAME-liquid.png, the additive's
    /// share of the liquid [%] against t.
    #[arg(long, value_name = "FILE", default_value = "rsd.png")]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct MixArgs {
    /// The scene file (TOML; see data/scenes/). A run keeps a copy in its folder
    /// (scene.toml), so `--resume DIR` needs none; given with `--resume`, it must be the run's
    /// own scene.
    #[arg(long, value_name = "FILE", required_unless_present = "resume")]
    pub scene: Option<PathBuf>,
    /// Output folder: mixing.csv (t_s, RSD, RSD_r, kinetic_energy_J, contacts,
    /// max_overlap_rel and mean_overlap_rel at the sample, peak_overlap_rel over the steps
    /// since the last sample; overlaps relative to the smaller radius; then when and where
    /// that peak was: peak_t_s, peak_z_mm above the floor, peak_r_mm from the axis,
    /// peak_blade_angle_deg ahead of the blade behind it in the sense of rotation,
    /// peak_smaller_radius_mm of the pair; impeller_torque_N_m, the impeller's mean torque on
    /// the bed since the last sample, of the whole vessel), rsd.png, vtk/,
    /// checkpoint.bin; wet scenes add liquid.csv (the shares of the liquid on each species'
    /// films and in bridges, bridges and wall bridges, total_liquid_m3, mean_bridge_force_N,
    /// max_bridge_force_N, and each species' share with its bridges split by their transfer
    /// ratios; a row at each sample and one after the first step),
    /// liquid.png and bridges.png. The settled bed is cached beside it in settled/.
    #[arg(long, value_name = "DIR", required_unless_present = "resume")]
    pub out: Option<PathBuf>,
    /// Continue the run in this folder from its last checkpoint.
    #[arg(long, value_name = "DIR", conflicts_with = "out")]
    pub resume: Option<PathBuf>,
    /// Stop after this much simulated mixing time [s] in this invocation (the run resumes
    /// from its checkpoint later); default: to the scene's end. A stop at a mixing time that
    /// is a multiple of the scene's sample_every_s ends on that sample.
    #[arg(long, value_name = "S")]
    pub for_s: Option<f64>,
    /// Worker threads (0: all cores), at most 256.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = threads)]
    pub threads: usize,
    /// Run even where a pair's bridge model does not cover the bridges the scene can form
    /// (contact angles, size ratio, volumes from Eqs. 18–19 and the loading): each such pair
    /// is named with the model's range and the scene's volumes, as a warning instead of an
    /// error. At the end the volumes the run's bridges formed with are reported either way.
    #[arg(long)]
    pub allow_extrapolation: bool,
    /// In a sector scene (vessel.sector_deg < 360), write the whole vessel to the VTK frames:
    /// the sector's particles and their images turned by the sector's angle, one copy after
    /// the other (ids k·n + id); default: the sector's particles alone. The geometry frames
    /// always hold the whole impeller and vessel.
    #[arg(long)]
    pub whole_frames: bool,
}

pub fn run(a: &MixArgs) -> Result<()> {
    if let Some(t) = a.for_s {
        if !(t > 0.0 && t.is_finite()) {
            bail!("--for-s = {t} is outside the valid range (0, inf) s");
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads)
        .build()?;
    pool.install(|| mix(a))
}

fn bar(len: u64, what: &str) -> ProgressBar {
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template(&format!(
            "{what} [{{bar:40}}] {{msg}} (elapsed {{elapsed_precise}}, ETA {{eta_precise}})"
        ))
        .expect("a valid template")
        .progress_chars("=> "),
    );
    pb
}

/// Where the settled bed of the scene is cached: `settled/` beside the run folder.
fn settled_path(scene: &Scene, out: &Path) -> PathBuf {
    let cache = out
        .parent()
        .map_or_else(|| PathBuf::from("settled"), |p| p.join("settled"));
    cache.join(format!("{}.ckpt", settled_key(scene)))
}

/// The settled bed of the scene: from the cache beside the run folder, or filled now.
fn settled(scene: &Scene, out: &Path) -> Result<PathBuf> {
    let path = settled_path(scene, out);
    let cache = path.parent().unwrap_or(Path::new("."));
    if path.exists() {
        eprintln!("settled bed: {} (cached)", path.display());
        return Ok(path);
    }
    std::fs::create_dir_all(cache).with_context(|| format!("creating {}", cache.display()))?;
    let n: usize = (0..scene.species.len())
        .map(|k| scene.simulated_count(k))
        .sum();
    let steps = (scene.time.settle_s / scene.dt()).ceil() * scene.species.len() as f64;
    let part = match scene.copies() {
        1 => String::new(),
        c => format!(" (a sector: 1/{c} of the vessel's)"),
    };
    eprintln!(
        "filling: {n} particles{part}, {} settling stages of {} s at dt = {:.3e} s: about {:.2e} \
         particle-steps (the first stage has half the particles)",
        scene.species.len(),
        scene.time.settle_s,
        scene.dt(),
        steps * n as f64 * 0.75
    );
    let pb = bar(1000, "settling");
    let t0 = Instant::now();
    let sys = dem::mixer::fill::fill(scene, &mut |f| pb.set_position((1000.0 * f) as u64))
        .map_err(|e| anyhow!(e))?;
    pb.finish_and_clear();
    eprintln!("settled in {:.1} s", t0.elapsed().as_secs_f64());
    let tmp = path.with_extension("tmp");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
    sys.checkpoint(&mut f)?;
    drop(f);
    std::fs::rename(&tmp, &path)?;
    Ok(path)
}

/// Whether every pair's bridge model covers the bridges the scene can form
/// ([`Scene::bridge_domains`]): an error naming each pair that it does not, or with
/// `allow` a warning.
fn check_domain(scene: &Scene, allow: bool) -> Result<()> {
    let Some(wetting) = scene.wetting().map_err(|e| anyhow!(e))? else {
        return Ok(());
    };
    let issues = dem::mixer::domain::uncovered(&scene.bridge_domains(), &wetting);
    if issues.is_empty() {
        return Ok(());
    }
    if allow {
        for i in &issues {
            eprintln!("warning: extrapolating: {i}");
        }
        return Ok(());
    }
    bail!(
        "{}: a bridge model does not cover the bridges this scene forms:\n  {}\nfit the \
         scene's own domain (`meniscus fit --for-scene SCENE.toml`), name another model, or \
         run with --allow-extrapolation",
        scene.name,
        issues.join("\n  "),
    )
}

/// The scene kept in a run folder: its file values name the copies beside it
/// ([`dem::io::bundle`]).
pub(super) fn run_scene(dir: &Path) -> Result<Scene> {
    let path = dir.join(RUN_SCENE);
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "{}: no {RUN_SCENE} (the run's copy of its scene) in the run folder",
            dir.display()
        )
    })?;
    Scene::parse(&text, &path, dir).map_err(|e| anyhow!(e))
}

fn mix(a: &MixArgs) -> Result<()> {
    // under mpirun: every rank steps its wedge, rank 0 fills the bed and writes the series
    let ranks = super::ranks::Ranks::start()?;
    let comm = || ranks.as_ref().map(|r| r.comm());
    let first = ranks.as_ref().is_none_or(|r| r.first());
    let say = |line: String| {
        if first {
            eprintln!("{line}");
        }
    };
    let (mut run, mut folder) = match (&a.out, &a.resume) {
        (_, Some(dir)) => {
            let scene = match &a.scene {
                Some(p) => Scene::load(p).map_err(|e| anyhow!(e))?,
                None => run_scene(dir).context("--resume (or give --scene)")?,
            };
            check_domain(&scene, a.allow_extrapolation)?;
            let (r, folder) = RunFolder::resume_on(scene, dir, comm()).map_err(|e| anyhow!(e))?;
            say(format!(
                "resuming {} at t = {:.4} s",
                dir.display(),
                r.sim.system.time()
            ));
            (r, folder)
        }
        (Some(out), None) => {
            let path = a
                .scene
                .as_ref()
                .ok_or_else(|| anyhow!("a new run needs --scene FILE"))?;
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("{}: cannot read the scene", path.display()))?;
            let dir = path.parent().unwrap_or(Path::new(""));
            let scene = Scene::parse(&text, path, dir).map_err(|e| anyhow!(e))?;
            check_domain(&scene, a.allow_extrapolation)?;
            let s = if first {
                settled(&scene, out)?
            } else {
                settled_path(&scene, out)
            };
            if let Some(r) = &ranks {
                // the others read the bed once rank 0 has it
                r.barrier();
            }
            let mut bed = std::io::BufReader::new(
                std::fs::File::open(&s).with_context(|| format!("reading {}", s.display()))?,
            );
            let run = MixRun::start_on(scene, &mut bed, comm()).map_err(|e| anyhow!(e))?;
            let wet = run.sim.liquid.is_some();
            let folder = RunFolder::create_on(out, wet, run.rank()).map_err(|e| anyhow!(e))?;
            if first {
                dem::io::bundle::keep_scene(&text, path, out, RUN_SCENE).map_err(|e| anyhow!(e))?;
            }
            (run, folder)
        }
        (None, None) => bail!("give --out DIR for a new run or --resume DIR"),
    };
    folder.whole_frames = a.whole_frames;
    let dt = run.sim.system.dt();
    let n = (run.ranks.as_ref()).map_or(run.sim.system.particles().len(), |h| h.total() as usize);
    let on = match run.rank() {
        Some((_, size)) => format!("{size} ranks x {} threads", rayon::current_num_threads()),
        None => format!("{} threads", rayon::current_num_threads()),
    };
    let t_end = match a.for_s {
        Some(t) => (run.sim.system.time() + t).min(run.scene.time.mix_s),
        None => run.scene.time.mix_s,
    };
    let steps = ((t_end - run.sim.system.time()) / dt).round().max(0.0) as u64;
    // calibrate the rate on the first steps (2 s of wall time, or 2000 steps: enough for a
    // few neighbour rebuilds), then print the estimate
    let first_step = run.sim.system.steps();
    let t0 = Instant::now();
    let mut calib = 0;
    let mut last = None;
    while calib < steps.min(2000) && (calib < 50 || t0.elapsed().as_secs_f64() < 2.0) {
        last = run.step(&mut folder).map_err(|e| anyhow!(e))?.or(last);
        calib += 1;
    }
    let rate = (calib as f64 * n as f64) / t0.elapsed().as_secs_f64().max(1e-9);
    say(format!(
        "cost: {n} particles x {steps} steps = {:.2e} particle-steps; at the {:.2e} \
         particle-steps/s measured over the first {calib} steps on {on}: about {:.0} s of \
         wall time",
        n as f64 * steps as f64,
        rate,
        n as f64 * steps as f64 / rate
    ));
    let pb = if first {
        bar(steps, "mixing")
    } else {
        ProgressBar::hidden()
    };
    pb.set_position(calib);
    while run.sim.system.time() < t_end - 0.5 * dt {
        if let Some(r) = run.step(&mut folder).map_err(|e| anyhow!(e))? {
            last = Some(r);
        }
        if run.sim.system.steps() % 100 == 0 {
            pb.set_position(steps.min(run.sim.system.steps() - first_step));
            if let Some(r) = last {
                pb.set_message(format!(
                    "t = {:.3} s, RSD {:.3}",
                    run.sim.system.time(),
                    r.rsd
                ));
            }
        }
    }
    pb.finish_and_clear();
    // the outputs due at the step this segment stopped at (a sample at --for-s 0.3 of 0.1 s
    // samples), which the next step would otherwise take
    run.outputs_due(&mut folder).map_err(|e| anyhow!(e))?;
    let st = &run.sim.system.stats;
    say(format!(
        "wall time{}: rebuilds {:.1} s ({} + {} of mesh candidates alone), pair loop {:.1} s, \
         particle sums + walls {:.1} s, integration {:.1} s",
        if run.ranks.is_some() { " (rank 0)" } else { "" },
        st.rebuild_s,
        st.rebuilds,
        st.mesh_rebuilds,
        st.pairs_s,
        st.particles_s,
        st.integrate_s
    ));
    folder.checkpoint(&run).map_err(|e| anyhow!(e))?;
    // (on ranks, every rank takes part in the liquid's sums; rank 0 reports and plots them)
    let liquid = run.liquid_now().map_err(|e| anyhow!(e))?;
    if !first {
        return Ok(());
    }
    if let Some(now) = &liquid {
        liquid_report(&run, now);
    }
    plot(&run, &folder.out, liquid.as_ref())?;
    eprintln!(
        "t = {:.3} s of {} s{}; wrote {}",
        run.sim.system.time(),
        run.scene.time.mix_s,
        if run.done() {
            ""
        } else {
            " (continue with --resume)"
        },
        folder.out.display()
    );
    Ok(())
}

/// (RSD, RSD_r) against t [s] from a run's mixing.csv.
type Curves = (Vec<(f64, f64)>, Vec<(f64, f64)>);

fn read_rsd(dir: &Path) -> Result<Curves> {
    let [t, rsd, rsd_r] = read_columns(&dir.join("mixing.csv"), ["t_s", "RSD", "RSD_r"])?;
    let zip = |v: &[f64]| t.iter().copied().zip(v.iter().copied()).collect::<Vec<_>>();
    Ok((zip(&rsd), zip(&rsd_r)))
}

/// The columns `names` of a CSV file with a header, as numbers; errors name the file, the
/// row and the column.
fn read_columns<const N: usize>(path: &Path, names: [&str; N]) -> Result<[Vec<f64>; N]> {
    let mut rd =
        csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    let h = rd.headers()?.clone();
    let mut at = [0; N];
    for (k, name) in names.iter().enumerate() {
        at[k] = h
            .iter()
            .position(|c| c == *name)
            .ok_or_else(|| anyhow!("{}: no column {name}", path.display()))?;
    }
    let mut out: [Vec<f64>; N] = std::array::from_fn(|_| Vec::new());
    for (k, rec) in rd.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: row {}", path.display(), k + 2))?;
        for (j, (o, &c)) in out.iter_mut().zip(&at).enumerate() {
            let text = rec.get(c).unwrap_or("");
            let v = text.parse::<f64>().ok().with_context(|| {
                let at = format!("{}: row {}, column {}", path.display(), k + 2, names[j]);
                format!("{at}: '{text}' is not a number")
            })?;
            o.push(v);
        }
    }
    Ok(out)
}

/// The liquid at the end of a run, from its row `now` (the ranks' sums on ranks), with the
/// wall time of the liquid's phases and the volumes its bridges formed with (rank 0's, on
/// ranks).
fn liquid_report(run: &MixRun, now: &[f64; LIQUID_COLUMNS]) {
    let Some(l) = &run.sim.liquid else {
        return;
    };
    let rank0 = if run.ranks.is_some() { " (rank 0)" } else { "" };
    eprintln!(
        "liquid: {:.1} s of wall time{rank0}; {} bridges now; the additive holds {:.2} % of \
         the liquid on its films, {:.2} % with its bridges split by their transfer ratios; \
         conserved to {:.1e} relative",
        run.sim.liquid_s(),
        now[4],
        100.0 * now[2],
        100.0 * now[10],
        now[11],
    );
    let phases: Vec<String> = (l.stats.phases().iter())
        .map(|(name, s)| format!("{name} {s:.1} s"))
        .collect();
    eprintln!("  of which{rank0} {}", phases.join(", "));
    for line in dem::mixer::domain::formed(&run.scene.bridge_domains(), l) {
        match line {
            Ok(s) => eprintln!("  {s}{rank0}"),
            Err(s) => eprintln!("  warning: extrapolated{rank0}: {s}"),
        }
    }
}

fn plot(run: &MixRun, out: &Path, liquid: Option<&[f64; LIQUID_COLUMNS]>) -> Result<()> {
    let (rsd, rsd_r) = read_rsd(out)?;
    if rsd.len() < 2 {
        return Ok(());
    }
    line_plot(
        &out.join("rsd.png"),
        &format!("{}: mixing index (Eqs. 3-5)", run.scene.name),
        "t [s]",
        "RSD",
        &[
            Series {
                label: "RSD".into(),
                points: rsd,
                bold: true,
                ..Default::default()
            },
            Series {
                label: "RSD_r (random mixture)".into(),
                points: rsd_r,
                bold: false,
                ..Default::default()
            },
        ],
    )?;
    liquid_plot(run, out, liquid)
}

/// The liquid's distribution over time (paper Fig. 11a): shares of the total liquid on the
/// filler's and the additive's films, in bridges, and each species' with its bridges split
/// by their transfer ratios, from `liquid.csv` (wet runs).
fn liquid_plot(run: &MixRun, out: &Path, now: Option<&[f64; LIQUID_COLUMNS]>) -> Result<()> {
    let path = out.join("liquid.csv");
    if !path.exists() {
        return Ok(());
    }
    let names = dem::mixer::run::LIQUID_HEADER
        .split(',')
        .collect::<Vec<_>>();
    let names: [&str; LIQUID_COLUMNS] = names
        .try_into()
        .map_err(|_| anyhow!("liquid.csv: {} columns", LIQUID_COLUMNS))?;
    let mut columns = read_columns(&path, names)?;
    // the curves end at the run's last time, also where that is not a sample's
    if let Some(&now) = now {
        if columns[0]
            .last()
            .is_some_and(|&t| now[0] > t + 0.5 * run.sim.system.dt())
        {
            columns.iter_mut().zip(now).for_each(|(c, v)| c.push(v));
        }
    }
    if columns[0].len() < 2 {
        return Ok(());
    }
    let col = |k: usize| {
        columns[0]
            .iter()
            .copied()
            .zip(columns[k].iter().copied())
            .collect::<Vec<_>>()
    };
    line_plot(
        &out.join("liquid.png"),
        &format!(
            "{}: where the liquid is (share of the total)",
            run.scene.name
        ),
        "t [s]",
        "share of the liquid",
        &[
            Series {
                label: "filler films".into(),
                points: col(1),
                colour: Some(4),
                ..Default::default()
            },
            Series {
                label: "additive films".into(),
                points: col(2),
                bold: true,
                colour: Some(5),
                ..Default::default()
            },
            Series {
                label: "bridges".into(),
                points: col(3),
                dashed: true,
                colour: Some(3),
                ..Default::default()
            },
            Series {
                label: "filler with bridges by TF".into(),
                points: col(9),
                dashed: true,
                colour: Some(4),
                ..Default::default()
            },
            Series {
                label: "additive with bridges by TF".into(),
                points: col(10),
                bold: true,
                dashed: true,
                colour: Some(5),
            },
        ],
    )?;
    // the bridges: how many, and how hard they pull
    let counts = [
        Series {
            label: "particle-particle".into(),
            points: col(4),
            colour: Some(0),
            ..Default::default()
        },
        Series {
            label: "particle-wall".into(),
            points: col(5),
            dashed: true,
            colour: Some(1),
            ..Default::default()
        },
    ];
    let forces = [
        Series {
            label: "mean".into(),
            points: col(7).into_iter().map(|(t, f)| (t, 1e3 * f)).collect(),
            colour: Some(0),
            ..Default::default()
        },
        Series {
            label: "largest".into(),
            points: col(8).into_iter().map(|(t, f)| (t, 1e3 * f)).collect(),
            dashed: true,
            colour: Some(2),
            ..Default::default()
        },
    ];
    line_panels(
        &out.join("bridges.png"),
        "t [s]",
        "bridges; force [mN]",
        &[
            Panel {
                title: format!("{}: living bridges", run.scene.name),
                series: &counts,
            },
            Panel {
                title: "particle-particle bridge force [mN]".into(),
                series: &forces,
            },
        ],
    )
}

/// `meniscus rsd`: the RSD of several runs in one plot, with the first run's RSD_r.
pub fn compare(a: &RsdArgs) -> Result<()> {
    let mut series = Vec::new();
    let mut random = None;
    for dir in &a.runs {
        let (rsd, rsd_r) = read_rsd(dir)?;
        let name = dir
            .file_name()
            .map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into());
        series.push(Series {
            label: name,
            points: rsd,
            bold: true,
            ..Default::default()
        });
        random.get_or_insert(rsd_r);
    }
    if let Some(points) = random {
        series.push(Series {
            label: "RSD_r (random mixture)".into(),
            points,
            dashed: true,
            ..Default::default()
        });
    }
    line_plot(&a.out, "mixing index (Eqs. 3-5)", "t [s]", "RSD", &series)?;
    eprintln!("wrote {}", a.out.display());
    // wet runs: the additive's share of the liquid beside (Fig. 11a), each in its colour of
    // the RSD plot
    let mut shares = Vec::new();
    for (k, (dir, s)) in a.runs.iter().zip(&series).enumerate() {
        if let Some(points) = additive_share(dir)? {
            shares.push(Series {
                label: s.label.clone(),
                points,
                bold: true,
                colour: Some(k),
                ..Default::default()
            });
        }
    }
    if !shares.is_empty() {
        let stem = a
            .out
            .file_stem()
            .map_or("rsd".into(), |s| s.to_string_lossy());
        let path = a.out.with_file_name(format!("{stem}-liquid.png"));
        line_plot(
            &path,
            "liquid on the additive's films (share of the total, Fig. 11a)",
            "t [s]",
            "share of the liquid [%]",
            &shares,
        )?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The additive's share of the liquid [%] against t [s] from a wet run's liquid.csv; `None`
/// for a dry run (no liquid.csv).
fn additive_share(dir: &Path) -> Result<Option<Vec<(f64, f64)>>> {
    let path = dir.join("liquid.csv");
    if !path.exists() {
        return Ok(None);
    }
    let [t, share] = read_columns(&path, ["t_s", "liquid_share_additive"])?;
    Ok(Some(
        t.into_iter()
            .zip(share)
            .map(|(t, s)| (t, 100.0 * s))
            .collect(),
    ))
}
