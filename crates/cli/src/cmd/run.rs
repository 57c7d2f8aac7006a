//! `meniscus run`: the main job on its built-in default — the paper's case (Ψ = 2, θ_i = 0)
//! solved over S ∈ [0, S_B] for several volumes and θ_j = 0°, 60°, tabulated (CSV) and
//! plotted as F* against S (the paper's Fig. 5); the paper's regressions refitted and better
//! forms fitted on a solver table (`out/fits/`, with Fig. 5 and 6 redrawn from them); the
//! closed-form models against the solver;
//! the Willett validation; and the first `--mix-s` seconds of wet mixing of the quick 108 rpm
//! scene with the additive at 60°, its filler–additive bridges from the fits made above.

use super::fit::FitArgs;
use super::mix::MixArgs;
use super::models::ModelsCompareArgs;
use super::tabulate::{tabulate_with_bar, write_table};
use super::validate::ValidateWillettArgs;
use crate::args::{LengthUnit, PairArgs};
use crate::args::{PairRadii, SolverTolerance};
use crate::plot::{line_plot, Series};
use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use young_laplace::tabulate::Case;
use young_laplace::{Geometry, Tolerances};

#[derive(Args, Debug)]
pub struct RunArgs {
    /// Output folder for tables and plots.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Simulated seconds of wet mixing of data/scenes/quick-wet-108rpm-theta60.toml [s], with
    /// the filler–additive bridges from the fits this run makes (DIR/fits/), after the bed is
    /// filled and settled once (1–2 minutes on two cores, cached in DIR/mix/settled/);
    /// the run continues with `meniscus mix --resume DIR/mix/quick-wet-108rpm-theta60`.
    /// 0 skips it.
    #[arg(long, value_name = "S", default_value_t = 0.25)]
    pub mix_s: f64,
}

/// Volumes of the default run (V = v/r_ij³), spanning the paper's Fig. 5/6 range.
const VOLUMES: [f64; 4] = [1e-4, 1e-3, 1e-2, 5e-2];
/// Contact angles θ_j of the paper's Fig. 5a/b [deg].
const THETA_J_DEG: [f64; 2] = [0.0, 60.0];

pub fn run(a: &RunArgs) -> Result<()> {
    if !(a.mix_s >= 0.0 && a.mix_s.is_finite()) {
        anyhow::bail!(
            "--mix-s = {} is outside the valid range [0, inf) s",
            a.mix_s
        );
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let tol = Tolerances::default();
    let fractions: Vec<f64> = (0..=40).map(|k| k as f64 / 40.0).collect();
    let mut cases = Vec::new();
    for tj in THETA_J_DEG {
        let geom = Geometry::spheres(2.0, 1.0, 0.0, tj.to_radians())?;
        cases.extend(VOLUMES.iter().map(|&v| Case {
            geom,
            psi: 2.0,
            theta_deg: (0.0, tj),
            volume: v,
        }));
    }
    eprintln!(
        "solving {} constant-volume families of the paper's case (r_i = 2 r_j, theta_i = 0)",
        cases.len()
    );
    let rows = tabulate_with_bar(&cases, &fractions, tol);
    let table = a.out.join("paper_case.csv");
    write_table(&table, &rows, tol)?;
    println!(
        "{:>9} {:>9} {:>14} {:>12} {:>12}",
        "theta_j", "V", "S_B", "F*(S=0)", "TF_i"
    );
    for (c, chunk) in cases.iter().zip(rows.chunks(fractions.len())) {
        let first = &chunk[0];
        println!(
            "{:>9.1} {:>9.1e} {:>14} {:>12} {:>12}",
            c.geom.theta_j.to_degrees(),
            c.volume,
            first
                .s_rupture
                .map_or(first.status.to_string(), |s| format!("{s:.8}")),
            first.f_star.map_or("-".into(), |f| format!("{f:.6}")),
            first
                .transfer_ratio_i
                .map_or("-".into(), |t| format!("{t:.6}")),
        );
    }
    for tj in THETA_J_DEG {
        let series: Vec<Series> = cases
            .iter()
            .zip(rows.chunks(fractions.len()))
            .filter(|(c, _)| (c.geom.theta_j.to_degrees() - tj).abs() < 1e-9)
            .map(|(c, chunk)| Series {
                label: format!("V = {:.0e}", c.volume),
                points: chunk
                    .iter()
                    .filter_map(|r| Some((r.s?, r.f_star?)))
                    .collect(),
                ..Default::default()
            })
            .collect();
        let png = a.out.join(format!("fig5_force_theta_j_{tj:.0}.png"));
        line_plot(
            &png,
            &format!("Young–Laplace F*(S), Ψ = 2, θ_i = 0°, θ_j = {tj:.0}°"),
            "S = s / r_ij",
            "F* = F / (γ r_ij)",
            &series,
        )?;
        eprintln!("wrote {}", png.display());
    }
    eprintln!("wrote {}", table.display());
    // solver -> fits: the paper's forms refitted and the link-polynomials, on one table of
    // the paper's case, with the paper's Fig. 5 and 6 redrawn from them
    let fits = a.out.join("fits");
    for (form, name, table) in [
        ("poly", "paper-case-best.toml", None),
        (
            "paper",
            "paper-refit.toml",
            Some(fits.join("paper-case-best.table.csv")),
        ),
    ] {
        println!();
        super::fit::run(&FitArgs {
            radii: PairRadii::paper(),
            theta_i: 0.0,
            theta_j: "0:60:13".into(),
            volumes: "1e-3:0.3:12log".into(),
            s_fractions: None,
            tolerance: SolverTolerance::DEFAULT,
            table,
            for_scene: None,
            form: form.into(),
            out: fits.join(name),
            figures: Some(fits.join(format!("figures-{form}"))),
        })?;
    }
    // the closed-form models against the solver at the paper's case, θ_j = 20°, V = 0.01
    println!();
    super::models::compare(&ModelsCompareArgs {
        pair: PairArgs {
            radii: "1.5,0.75".into(),
            theta: "0,20".into(),
            tolerance: SolverTolerance::DEFAULT,
            gamma: None,
            unit: LengthUnit::M,
            json: false,
        },
        volume: 0.01,
        points: 41,
        out: a.out.join("models"),
        all: false,
        no_maps: false,
    })?;
    // Willett et al. (2000), the paper's Fig. 7, when run from the repository
    let config = crate::args::data_path(
        std::path::Path::new("data/willett2000/config.toml"),
        "--config",
    );
    if let Ok(config) = config {
        println!();
        super::validate::willett(&ValidateWillettArgs {
            config,
            fits: "fits".into(),
            measured: None,
            points: 61,
            out: a.out.join("willett"),
        })?;
    } else {
        eprintln!("skipping the Willett validation: data/willett2000/config.toml not found here");
    }
    // the wet mixer on the quick 108 rpm scene (additive at 60°), its filler–additive
    // bridges from the fits just made: the chain solver -> fits -> wet mixing
    let scene = std::path::Path::new("data/scenes/quick-wet-108rpm-theta60.toml");
    if a.mix_s > 0.0 {
        match crate::args::data_path(scene, "--scene") {
            Ok(scene) => {
                println!();
                let mix_dir = a.out.join("mix");
                std::fs::create_dir_all(&mix_dir)
                    .with_context(|| format!("creating {}", mix_dir.display()))?;
                let fits_file = std::fs::canonicalize(fits.join("paper-case-best.toml"))?;
                let text = std::fs::read_to_string(&scene)?;
                // the fits just made for the filler-additive bridges; the scene's other
                // files (its wall fits) where the scene names them
                let scene_dir = scene.parent().unwrap_or(std::path::Path::new(""));
                let chained = dem::io::bundle::map_inputs(&text, &scene, |key, value| {
                    let path = match key {
                        "cross_model" => fits_file.clone(),
                        _ => std::fs::canonicalize(scene_dir.join(value)).map_err(|e| {
                            dem::Error::Invalid(format!("{}: {e}", scene_dir.join(value).display()))
                        })?,
                    };
                    Ok(path.display().to_string())
                })
                .map_err(|e| anyhow::anyhow!(e))?;
                let local = mix_dir.join("quick-wet-108rpm-theta60.toml");
                std::fs::write(&local, chained)
                    .with_context(|| format!("writing {}", local.display()))?;
                eprintln!(
                    "wet mixing with the fits of this run: {} (filler-additive bridges)",
                    fits_file.display()
                );
                super::mix::run(&MixArgs {
                    scene: Some(local),
                    out: Some(mix_dir.join("quick-wet-108rpm-theta60")),
                    resume: None,
                    for_s: Some(a.mix_s),
                    threads: 0,
                    // as in the paper, Mikami et al.'s fit serves the additive's own bridges at
                    // 60°, beyond its 40° regression range: said as a warning
                    allow_extrapolation: true,
                    whole_frames: false,
                })?;
            }
            Err(_) => eprintln!(
                "skipping the wet mixing: {} not found here",
                scene.display()
            ),
        }
    }
    Ok(())
}
