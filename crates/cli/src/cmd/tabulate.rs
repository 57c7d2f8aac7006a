//! `meniscus tabulate`: grids of states to CSV, with a progress bar.

use crate::args::geometry;
use crate::args::threads;
use crate::args::{PairRadii, SolverTolerance};
use crate::grammar::{radii, values, Spacing};
use anyhow::{bail, Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;
use std::path::PathBuf;
use young_laplace::tabulate::{tabulate, Case, Observer, Row};
use young_laplace::Tolerances;

#[derive(Args, Debug)]
pub struct TabulateArgs {
    #[command(flatten)]
    pub radii: PairRadii,
    /// Size ratios Ψ = r_i/r_j to grid over instead of --radii: a list `1,2,5`, a range
    /// `A:B:N` (`A:B`: 5 values).
    #[arg(long, value_name = "LIST")]
    pub psi: Option<String>,
    /// Contact angles θ_i [deg]: a list or a range `A:B:N` (`A:B`: 13 values, 5° steps over
    /// 0–60°).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "0"
    )]
    pub theta_i: String,
    /// Contact angles θ_j [deg]: a list or a range, as --theta-i.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "0"
    )]
    pub theta_j: String,
    /// Volumes V = v/r_ij³: a list `1e-4,1e-3` or a range `A:B:N` (N evenly spaced),
    /// `A:B:Nlog` (N log-spaced) or `A:B` (12 log-spaced).
    #[arg(long, allow_hyphen_values = true, value_name = "LIST")]
    pub volumes: String,
    /// Separations as fractions of each family's S_B, in [0, 1]: a list or a range (`A:B`: 21
    /// values).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "0,0.25,0.5,0.75,0.9,1"
    )]
    pub s_fractions: String,
    #[command(flatten)]
    pub tolerance: SolverTolerance,
    /// Output CSV; a JSON file beside it (same name, .json) records the columns' units and the run.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Worker threads (0: all cores), at most 256.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = threads)]
    pub threads: usize,
}

struct Bar(ProgressBar);
impl Observer for Bar {
    fn family_done(&self) {
        self.0.inc(1);
    }
}

/// How `A:B` expands for the grid options of `tabulate` and `fit` (their help says so):
/// angles in 13 values (5° steps over 0–60°), volumes in 12 log-spaced, size ratios in 5,
/// fractions of S_B in 21 (0.05 steps over 0–1).
pub const THETA: Spacing = Spacing::lin(13);
/// See [`THETA`].
pub const VOLUMES: Spacing = Spacing::log(12);
/// See [`THETA`].
pub const PSI: Spacing = Spacing::lin(5);
/// See [`THETA`].
pub const FRACTIONS: Spacing = Spacing::lin(21);

/// The cases of a grid, in the order Ψ, θ_i, θ_j, V.
pub fn cases(a: &TabulateArgs) -> Result<Vec<Case>> {
    let pairs: Vec<(f64, Option<f64>, f64)> = match &a.psi {
        Some(p) => values(p, "--psi", PSI)?
            .into_iter()
            .map(|psi| (psi, Some(1.0), psi))
            .collect(),
        None => {
            let (r_i, r_j) = radii(&a.radii.value)?;
            vec![(r_i, r_j, r_j.map_or(0.0, |r_j| r_i / r_j))]
        }
    };
    let (ti, tj, vs) = (
        values(&a.theta_i, "--theta-i", THETA)?,
        values(&a.theta_j, "--theta-j", THETA)?,
        values(&a.volumes, "--volumes", VOLUMES)?,
    );
    let mut out = Vec::new();
    for &(r_i, r_j, psi) in &pairs {
        for &a_i in &ti {
            for &a_j in &tj {
                let geom = geometry(r_i, r_j, a_i, a_j)?;
                for &v in &vs {
                    out.push(Case {
                        geom,
                        psi,
                        theta_deg: (a_i, a_j),
                        volume: v,
                    });
                }
            }
        }
    }
    Ok(out)
}

/// Writes rows as CSV and, beside it, a JSON file with the units of every column.
pub fn write_table(path: &Path, rows: &[Row], tol: Tolerances) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    for r in rows {
        w.serialize(r)?;
    }
    w.flush()?;
    let meta = serde_json::json!({
        "table": path.file_name().map(|f| f.to_string_lossy().to_string()),
        "normalisation": "lengths by r_ij = 2 r_i r_j/(r_i + r_j) (Eq. 7; 2 r_i for a wall), volume by r_ij^3, force by gamma*r_ij",
        "columns": {
            "psi": "size ratio r_i/r_j [-] (0: wall)", "R_i": "r_i/r_ij", "R_j": "r_j/r_ij (empty: wall)",
            "theta_i_deg": "contact angle on i [deg]", "theta_j_deg": "contact angle on j [deg]",
            "V": "v/r_ij^3", "s_fraction": "S/S_B asked for", "S": "s/r_ij", "S_B": "rupture distance s_B/r_ij",
            "F_star": "F/(gamma r_ij), Eq. 14b at the contact line on i", "F_star_neck": "F/(gamma r_ij), Eq. 14a",
            "H_star": "mean curvature, Eq. 6 (>0: liquid below ambient pressure)",
            "beta_i_deg": "half filling angle on i [deg]", "beta_j_deg": "half filling angle on j [deg]",
            "y_neck": "neck radius / r_ij", "x_neck": "neck position / r_ij (x = 0 at the contact line on i)",
            "TF_i": "share of the liquid staying on i at rupture [-]", "status": "ok, or why the row is empty"
        },
        "tolerances": { "ode_rtol": tol.rtol, "newton": tol.newton },
        "generator": format!("meniscus {}", env!("CARGO_PKG_VERSION")),
    });
    let meta_path = path.with_extension("json");
    std::fs::write(&meta_path, serde_json::to_string_pretty(&meta)?)
        .with_context(|| format!("writing {}", meta_path.display()))?;
    Ok(())
}

/// Tabulates with a progress bar on stderr.
pub fn tabulate_with_bar(cases: &[Case], fractions: &[f64], tol: Tolerances) -> Vec<Row> {
    let bar = ProgressBar::new(cases.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} families, ETA {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message("tabulating");
    let rows = tabulate(cases, fractions, tol, &Bar(bar.clone()));
    bar.finish_and_clear();
    rows
}

pub fn run(a: &TabulateArgs) -> Result<()> {
    let tol = a.tolerance.tolerances()?;
    let fractions = values(&a.s_fractions, "--s-fractions", FRACTIONS)?;
    if let Some(f) = fractions.iter().find(|f| !(0.0..=1.0).contains(*f)) {
        bail!("--s-fractions: {f} is outside the valid range [0, 1] (fractions of S_B)");
    }
    let cases = cases(a)?;
    if a.threads > 0 {
        rayon::ThreadPoolBuilder::new()
            .num_threads(a.threads)
            .build_global()
            .ok();
    }
    let t = std::time::Instant::now();
    let rows = tabulate_with_bar(&cases, &fractions, tol);
    let secs = t.elapsed().as_secs_f64();
    let failed = rows.iter().filter(|r| !r.status.is_ok()).count();
    if failed == rows.len() {
        let why = rows.first().map_or(String::new(), |r| r.status.to_string());
        bail!(
            "no row of the table could be solved (the first says: {why}); nothing written to {}",
            a.out.display()
        );
    }
    write_table(&a.out, &rows, tol)?;
    eprintln!(
        "{} rows ({} families) in {secs:.2} s on {} threads → {}; {failed} rows without a solution (see `status`)",
        rows.len(),
        cases.len(),
        rayon::current_num_threads(),
        a.out.display()
    );
    Ok(())
}
