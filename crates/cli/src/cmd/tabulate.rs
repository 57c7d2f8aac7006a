//! `meniscus tabulate`: grids of states to CSV, with a progress bar.

use crate::args::{geometry, list, radii, tolerances, TabulateArgs};
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;
use young_laplace::tabulate::{tabulate, Case, Observer, Row};
use young_laplace::Tolerances;

struct Bar(ProgressBar);
impl Observer for Bar {
    fn family_done(&self) {
        self.0.inc(1);
    }
}

/// The cases of a grid, in the order Ψ, θ_i, θ_j, V.
pub fn cases(a: &TabulateArgs) -> Result<Vec<Case>> {
    let pairs: Vec<(f64, Option<f64>, f64)> = match &a.psi {
        Some(p) => list(p, "--psi")?
            .into_iter()
            .map(|psi| (psi, Some(1.0), psi))
            .collect(),
        None => {
            let (r_i, r_j) = radii(&a.radii)?;
            vec![(r_i, r_j, r_j.map_or(0.0, |r_j| r_i / r_j))]
        }
    };
    let (ti, tj, vs) = (
        list(&a.theta_i, "--theta-i")?,
        list(&a.theta_j, "--theta-j")?,
        list(&a.volumes, "--volumes")?,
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
    let tol = tolerances(a.tolerance)?;
    let fractions = list(&a.s_fractions, "--s-fractions")?;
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
