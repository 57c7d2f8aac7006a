//! `meniscus fit`: solver table → the paper's Eqs. 15–17 refitted → a fits file.

use super::print_table;
use super::tabulate::{cases, tabulate_with_bar, write_table};
use crate::args::{list, tolerances, FitArgs, TabulateArgs};
use anyhow::{bail, Context, Result};
use bridge_fit::data::points;
use bridge_fit::{fit, read_table, start, Fit, Point, ResidualKind, Target};
use bridge_models::fitted::{Domain, FitsFile, Form, ReferenceEntry};
use bridge_models::paper::{PaperForm, Regression};
use std::collections::BTreeMap;
use young_laplace::tabulate::Row;

/// Max |error| of `form` over `points` (relative or absolute).
fn max_error<R: Regression>(form: &R, points: &[Point], kind: ResidualKind) -> f64 {
    points
        .iter()
        .map(|p| {
            let e = form.eval(&p.x) - p.y;
            match kind {
                ResidualKind::Relative => (e / p.y).abs(),
                ResidualKind::Absolute => e.abs(),
            }
        })
        .fold(0.0, f64::max)
}

/// The domain the rows span.
fn domain(rows: &[Row]) -> Result<Domain> {
    let ok: Vec<&Row> = rows.iter().filter(|r| r.status.is_ok()).collect();
    let range = |f: &dyn Fn(&Row) -> f64| {
        ok.iter()
            .map(|r| f(r))
            .fold([f64::INFINITY, f64::NEG_INFINITY], |m, v| {
                [m[0].min(v), m[1].max(v)]
            })
    };
    let wall = ok.iter().any(|r| r.r_j.is_none());
    let ratio = range(&|r: &Row| r.r_j.map_or(1.0, |r_j| r.r_i.max(r_j) / r.r_i.min(r_j)));
    let theta_i = range(&|r: &Row| r.theta_i_deg);
    if theta_i[0] != theta_i[1] || ratio[1] - ratio[0] > 1e-9 {
        bail!(
            "the table holds more than one geometry (size ratio {ratio:?}, theta_i {theta_i:?} deg); \
             the paper's forms take theta_j and V only: fit one pair at a time"
        );
    }
    Ok(Domain {
        size_ratio: ratio,
        theta_i_deg: theta_i,
        theta_j_deg: range(&|r: &Row| r.theta_j_deg),
        volume: range(&|r: &Row| r.v),
        wall,
    })
}

struct Fitted<R> {
    what: &'static str,
    fit: Fit<R>,
    published: f64,
    kind: ResidualKind,
}

fn one<R: Regression + Clone>(
    target: Target,
    rows: &[Row],
    source: &str,
    kind: ResidualKind,
    start: impl Fn(&[Point]) -> R,
    published: R,
) -> Result<Fitted<R>> {
    let pts = points(rows, target, source)?;
    let fit = fit(target, start(&pts), &pts, kind)?;
    Ok(Fitted {
        what: target.name(),
        published: max_error(&published, &pts, kind),
        fit,
        kind,
    })
}

pub fn run(a: &FitArgs) -> Result<()> {
    if a.form != "paper" {
        bail!(
            "--form {}: the forms available are: paper (Eqs. 15-17)",
            a.form
        );
    }
    let tol = tolerances(a.tolerance)?;
    let (rows, source) = match &a.table {
        Some(path) => (read_table(path)?, path.display().to_string()),
        None => {
            let grid = TabulateArgs {
                radii: a.radii.clone(),
                psi: None,
                theta_i: a.theta_i.to_string(),
                theta_j: a.theta_j.clone(),
                volumes: a.volumes.clone(),
                s_fractions: a.s_fractions.clone(),
                tolerance: a.tolerance,
                out: a.out.with_extension("table.csv"),
                threads: 0,
            };
            let fractions = list(&a.s_fractions, "--s-fractions")?;
            if let Some(f) = fractions.iter().find(|f| !(0.0..=1.0).contains(*f)) {
                bail!("--s-fractions: {f} is outside the valid range [0, 1] (fractions of S_B)");
            }
            let rows = tabulate_with_bar(&cases(&grid)?, &fractions, tol);
            (rows, "the solver table".to_string())
        }
    };
    let solved = rows.iter().filter(|r| r.status.is_ok()).count();
    if solved == 0 {
        bail!("{source}: no row is solved; nothing to fit");
    }
    if solved < rows.len() {
        eprintln!(
            "{source}: {} of {} rows have no solution (see their status); fitting the rest",
            rows.len() - solved,
            rows.len()
        );
    }
    let domain = domain(&rows)?;
    let p = PaperForm::PUBLISHED;
    let force = one(
        Target::Force,
        &rows,
        &source,
        ResidualKind::Relative,
        start::paper_force,
        p.force_form(),
    )?;
    let rupture = one(
        Target::Rupture,
        &rows,
        &source,
        ResidualKind::Relative,
        start::paper_rupture,
        p.rupture_form(),
    )?;
    let transfer = one(
        Target::Transfer,
        &rows,
        &source,
        ResidualKind::Absolute,
        start::paper_transfer,
        p.transfer_form(),
    )?;
    let mut errors = BTreeMap::new();
    let mut summary = Vec::new();
    macro_rules! record {
        ($f:expr, $key:literal) => {{
            let f = &$f;
            let unit = match f.kind {
                ResidualKind::Relative => "rel",
                ResidualKind::Absolute => "abs",
            };
            errors.insert(format!("{}_max_{unit}", $key), f.fit.stats.max_error);
            errors.insert(format!("{}_rmse_{unit}", $key), f.fit.stats.rmse);
            errors.insert(format!("{}_r2", $key), f.fit.stats.r2);
            errors.insert(format!("{}_published_max_{unit}", $key), f.published);
            for (name, ci) in f.fit.form.names().iter().zip(&f.fit.stats.ci95) {
                errors.insert(format!("ci95_{name}"), *ci);
            }
            summary.push((
                f.what,
                format!(
                    "max {:.3e} ({unit}), rmse {:.3e}, R2 {:.6}, {} points, {} iterations; published coefficients: max {:.3e}",
                    f.fit.stats.max_error,
                    f.fit.stats.rmse,
                    f.fit.stats.r2,
                    f.fit.stats.points,
                    f.fit.stats.iterations,
                    f.published
                ),
            ));
            for ((name, v), ci) in f.fit.form.names().iter().zip(f.fit.form.params()).zip(&f.fit.stats.ci95) {
                summary.push(("", format!("{name} = {v:.6} ± {ci:.2e}")));
            }
        }};
    }
    record!(force, "force");
    record!(rupture, "s_b");
    record!(transfer, "tf");
    let name = a
        .out
        .file_stem()
        .map_or("fit".into(), |s| s.to_string_lossy().to_string());
    let file = FitsFile {
        name: name.clone(),
        reference: ReferenceEntry {
            authors: "the paper (DEM simulations: mixing of dry and wet granular material with different contact angles)".into(),
            journal: "../shared/paper/000_adcfbff31c9af6de.txt".into(),
            equations: "Eqs. 15 (F*), 16 (S_B), 17 (TF_i) refitted by meniscus fit; theta_j in radians".into(),
        },
        provenance: BTreeMap::from([
            ("tool".into(), format!("meniscus {}", env!("CARGO_PKG_VERSION"))),
            ("command".into(), std::env::args().collect::<Vec<_>>().join(" ")),
            ("table".into(), match &a.table {
                Some(p) => p.display().to_string(),
                None => a.out.with_extension("table.csv").display().to_string(),
            }),
            ("solver_tolerance".into(), format!("{} (ode rtol {}, newton {})", a.tolerance, tol.rtol, tol.newton)),
            ("fit".into(), "weighted least squares (relative residuals for F* and S_B, absolute for TF_i), argmin Gauss-Newton with Armijo backtracking from staged linear starts; errors over the fitted points; ci95_* are 95 % half-widths".into()),
        ]),
        domain,
        errors,
        form: Form::Paper(PaperForm::from_forms(&force.fit.form, &rupture.fit.form, &transfer.fit.form)),
    };
    let text = toml::to_string(&file).context("serialising the fits file")?;
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    if a.table.is_none() {
        write_table(&a.out.with_extension("table.csv"), &rows, tol)?;
    }
    // written whole or not at all: a temporary beside it, then renamed
    let tmp = a.out.with_extension("toml.partial");
    std::fs::write(
        &tmp,
        format!("# written by meniscus fit; form: crates/bridge-models/src/paper.rs\n{text}"),
    )
    .with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, &a.out).with_context(|| format!("writing {}", a.out.display()))?;
    print_table(
        &format!("fit of the paper's forms ({source}) -> {}", a.out.display()),
        &summary,
    )
}
