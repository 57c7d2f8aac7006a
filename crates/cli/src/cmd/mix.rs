//! `meniscus mix`: a DEM mixing run of a scene, with the cost estimate first, a progress bar,
//! the settled bed cached for every run of the scene, checkpoints and `--resume`.

use crate::args::MixArgs;
use crate::plot::{line_plot, Series};
use anyhow::{anyhow, bail, Context, Result};
use dem::mix::{settled_key, MixRun};
use dem::scene::Scene;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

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

/// The settled bed of the scene: from the cache beside the run folder, or filled now.
fn settled(scene: &Scene, out: &Path) -> Result<PathBuf> {
    let cache = out
        .parent()
        .map_or_else(|| PathBuf::from("settled"), |p| p.join("settled"));
    let path = cache.join(format!("{}.ckpt", settled_key(scene)));
    if path.exists() {
        eprintln!("settled bed: {} (cached)", path.display());
        return Ok(path);
    }
    std::fs::create_dir_all(&cache).with_context(|| format!("creating {}", cache.display()))?;
    let n: usize = scene.species.iter().map(|s| s.count).sum();
    let steps = (scene.time.settle_s / scene.dt()).ceil() * scene.species.len() as f64;
    eprintln!(
        "filling: {n} particles, {} settling stages of {} s at dt = {:.3e} s: about {:.2e} \
         particle-steps (the first stage has half the particles)",
        scene.species.len(),
        scene.time.settle_s,
        scene.dt(),
        steps * n as f64 * 0.75
    );
    let pb = bar(1000, "settling");
    let t0 = Instant::now();
    let sys = dem::fill::fill(scene, &mut |f| pb.set_position((1000.0 * f) as u64))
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

fn mix(a: &MixArgs) -> Result<()> {
    let scene = Scene::load(&a.scene).map_err(|e| anyhow!(e))?;
    let mut run = match (&a.out, &a.resume) {
        (_, Some(dir)) => {
            let r = MixRun::resume(scene, dir).map_err(|e| anyhow!(e))?;
            eprintln!("resuming {} at t = {:.4} s", dir.display(), r.system.time);
            r
        }
        (Some(out), None) => {
            let s = settled(&scene, out)?;
            MixRun::start(scene, &s, out).map_err(|e| anyhow!(e))?
        }
        (None, None) => bail!("give --out DIR for a new run or --resume DIR"),
    };
    let dt = run.system.dt;
    let n = run.system.particles.len();
    let t_end = match a.for_s {
        Some(t) => (run.system.time + t).min(run.scene.time.mix_s),
        None => run.scene.time.mix_s,
    };
    let steps = ((t_end - run.system.time) / dt).round().max(0.0) as u64;
    // calibrate the rate on the first 50 steps, then print the estimate
    let first_step = run.system.step;
    let t0 = Instant::now();
    let calib = steps.min(50);
    let mut last = None;
    for _ in 0..calib {
        last = run.step().map_err(|e| anyhow!(e))?.or(last);
    }
    let rate = (calib as f64 * n as f64) / t0.elapsed().as_secs_f64().max(1e-9);
    eprintln!(
        "cost: {n} particles x {steps} steps = {:.2e} particle-steps; at the measured {:.2e} \
         particle-steps/s on {} threads: about {:.0} s of wall time",
        n as f64 * steps as f64,
        rate,
        rayon::current_num_threads(),
        n as f64 * steps as f64 / rate
    );
    let pb = bar(steps, "mixing");
    pb.set_position(calib);
    while run.system.time < t_end - 0.5 * dt {
        if let Some(r) = run.step().map_err(|e| anyhow!(e))? {
            last = Some(r);
        }
        if run.system.step % 100 == 0 {
            pb.set_position(steps.min(run.system.step - first_step));
            if let Some(r) = last {
                pb.set_message(format!("t = {:.3} s, RSD {:.3}", run.system.time, r.rsd));
            }
        }
    }
    pb.finish_and_clear();
    let st = &run.system.stats;
    eprintln!(
        "wall time: rebuilds {:.1} s ({} + {} of mesh candidates alone), pair loop {:.1} s, \
         particle sums + walls {:.1} s, integration {:.1} s",
        st.rebuild_s, st.rebuilds, st.mesh_rebuilds, st.pairs_s, st.particles_s, st.integrate_s
    );
    run.checkpoint().map_err(|e| anyhow!(e))?;
    plot(&run)?;
    eprintln!(
        "t = {:.3} s of {} s{}; wrote {}",
        run.system.time,
        run.scene.time.mix_s,
        if run.done() {
            ""
        } else {
            " (continue with --resume)"
        },
        run.out.display()
    );
    Ok(())
}

fn plot(run: &MixRun) -> Result<()> {
    let path = run.out.join("mixing.csv");
    let mut rd = csv::Reader::from_path(&path)?;
    let mut rsd = Vec::new();
    let mut rsd_r = Vec::new();
    for rec in rd.records() {
        let rec = rec?;
        let t: f64 = rec[0].parse()?;
        rsd.push((t, rec[1].parse()?));
        rsd_r.push((t, rec[2].parse()?));
    }
    if rsd.len() < 2 {
        return Ok(());
    }
    line_plot(
        &run.out.join("rsd.png"),
        &format!("{}: mixing index (Eqs. 3-5)", run.scene.name),
        "t [s]",
        "RSD",
        &[
            Series {
                label: "RSD".into(),
                points: rsd,
                bold: true,
            },
            Series {
                label: "RSD_r (random mixture)".into(),
                points: rsd_r,
                bold: false,
            },
        ],
    )
}
