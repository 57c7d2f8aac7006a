//! `meniscus fit`: solver table → a regression form fitted → a fits file.

use super::print_table;
use super::tabulate::TabulateArgs;
use super::tabulate::{cases, tabulate_with_bar, write_table, FRACTIONS};
use crate::args::{PairRadii, SolverTolerance};
use crate::grammar::values;
use crate::plot::{line_panels, Panel, Series};
use anyhow::{bail, Context, Result};
use bridge_fit::data::{points, split_held_out};
use bridge_fit::report::{domain, score, table_errors};
use bridge_fit::{fit, read_table, start, Point, ResidualKind, Target};
use bridge_models::fitted::{FitsFile, Form, PolyForms, ReferenceEntry, TableSpec};
use bridge_models::paper::{PaperForm, Regression};
use bridge_models::poly::{Link, PolyForm};
use bridge_models::table::TableModel;
use bridge_models::{BridgeModel, Contact, FittedBridge};
use clap::Args;
use std::collections::BTreeMap;
use std::path::Path;
use std::path::PathBuf;
use young_laplace::tabulate::Row;

#[derive(Args, Debug, Clone)]
pub struct FitArgs {
    #[command(flatten)]
    pub radii: PairRadii,
    /// Contact angle θ_i [deg] of particle i (one value: the forms take θ_j only).
    #[arg(long, value_name = "DEG", default_value_t = 0.0)]
    pub theta_i: f64,
    /// Contact angles θ_j [deg] to tabulate, each in [0, 90): a list or a range `A:B:N`
    /// (`A:B`: 13 values).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "0:60:13"
    )]
    pub theta_j: String,
    /// Volumes V = v/r_ij³ to tabulate: a list, `A:B:N`, `A:B:Nlog` or `A:B` (12 log-spaced).
    /// The default covers the
    /// paper's filler–additive bridges: Eqs. 18–19 with Table 1's radii and 5 wt % water on
    /// the filler give V = 0.05 (r_j/(r_i + r_j) in Eq. 18) to 0.23 (r_i/(r_i + r_j)) for a
    /// fresh film and a dry additive, up to 0.25 with a loaded additive, falling as the filler's
    /// film is shared out; 1e-3–0.3 keeps a decade of margin below.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "1e-3:0.3:12log"
    )]
    pub volumes: String,
    /// Separations as fractions of each family's S_B, in [0, 1]: a list or a range (`A:B`: 21
    /// values); default
    /// `0:0.95:20` for the regressions, `0:1:21` for the table (interpolated in √(1 − S/S_B)
    /// up to the rupture distance).
    #[arg(long, allow_hyphen_values = true, value_name = "LIST")]
    pub s_fractions: Option<String>,
    #[command(flatten)]
    pub tolerance: SolverTolerance,
    /// Fit this table (written by `meniscus tabulate` or `meniscus fit`) instead of
    /// tabulating; the geometry options are then ignored.
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
    /// Fit what this wet scene's bridges between its two species need, in place of --radii,
    /// --theta-i, --theta-j and --volumes: its radii (the larger particle is i), the larger
    /// species' angle as θ_i, θ_j from 10° below to 10° above the smaller species' angle (9
    /// values, within [0, 89]), and V from a tenth of the least to 1.5 times the largest
    /// volume Eqs. 18–19 give with its loading (12 log-spaced values; `meniscus mix` reports
    /// the volumes a run really formed with).
    #[arg(
        long,
        value_name = "SCENE.toml",
        conflicts_with_all = ["table", "radii", "theta_i", "theta_j", "volumes"]
    )]
    pub for_scene: Option<PathBuf>,
    /// The model: `paper` (Eqs. 15–17), `poly` (link-polynomials in θ_j, ln V and S/V^⅓, far
    /// more accurate; crates/bridge-models/src/poly.rs) or `table` (the solver table itself,
    /// interpolated: crates/bridge-models/src/table.rs; checked against the solver between
    /// its nodes).
    #[arg(long, value_name = "FORM", default_value = "paper")]
    pub form: String,
    /// The fits file to write (TOML); the table goes beside it as NAME.table.csv.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Also write the paper's Fig. 5 (F* against S at the smallest and largest θ_j, solver
    /// nodes and the fitted curves, several V) and Fig. 6 (S_B and TF_i against V, several θ_j),
    /// each with the published coefficients beside the fit, as PNG and SVG files in this folder.
    #[arg(long, value_name = "DIR")]
    pub figures: Option<PathBuf>,
}

/// One fitted target: the form, its figures, the held-out check and the published
/// coefficients' error on the same points.
struct Fitted<R> {
    target: Target,
    kind: ResidualKind,
    form: R,
    stats: bridge_fit::Stats,
    held_out: Option<f64>,
    /// The published Eqs. 15–17's (max, RMS, R²) on the same points, and their coefficients
    /// when the fitted form is theirs.
    published: (f64, f64, f64),
    published_params: Option<Vec<f64>>,
}

fn one<R: Regression + Clone>(
    target: Target,
    rows: &[Row],
    source: &str,
    start: impl Fn(&[Point]) -> R,
) -> Result<Fitted<R>> {
    let kind = match target {
        Target::Transfer => ResidualKind::Absolute,
        _ => ResidualKind::Relative,
    };
    let pts = points(rows, target, source)?;
    let all = fit(target, start(&pts), &pts, kind)?;
    // overfitting: fitted on the grid's even nodes, scored between them
    let (train, test) = split_held_out(&pts);
    let held_out = fit(target, start(&train), &train, kind)
        .ok()
        .filter(|_| !test.is_empty())
        .map(|f| score(&f.form, &test, kind).0);
    let p = PaperForm::PUBLISHED;
    let published_form: Box<dyn Regression> = match target {
        Target::Force => Box::new(p.force_form()),
        Target::Rupture => Box::new(p.rupture_form()),
        Target::Transfer => Box::new(p.transfer_form()),
    };
    let published = score(published_form.as_ref(), &pts, kind);
    let published_params =
        (published_form.names() == all.form.names()).then(|| published_form.params());
    Ok(Fitted {
        target,
        kind,
        form: all.form,
        stats: all.stats,
        held_out,
        published,
        published_params,
    })
}

/// Records a fitted target's figures in the fits file's `errors` and the printed summary.
fn record<R: Regression>(
    f: &Fitted<R>,
    key: &str,
    errors: &mut BTreeMap<String, f64>,
    summary: &mut Vec<(&'static str, String)>,
    stops: &mut Vec<String>,
) {
    let unit = match f.kind {
        ResidualKind::Relative => "rel",
        ResidualKind::Absolute => "abs",
    };
    let s = &f.stats;
    errors.insert(format!("{key}_max_{unit}"), s.max_error);
    errors.insert(format!("{key}_rmse_{unit}"), s.rmse);
    errors.insert(format!("{key}_r2"), s.r2);
    errors.insert(format!("{key}_published_max_{unit}"), f.published.0);
    errors.insert(format!("{key}_published_rmse_{unit}"), f.published.1);
    errors.insert(format!("{key}_published_r2"), f.published.2);
    if let Some(h) = f.held_out {
        errors.insert(format!("{key}_held_out_max_{unit}"), h);
    }
    let names = f.form.names();
    errors.insert(format!("{key}_coefficients"), names.len() as f64);
    errors.insert(format!("{key}_iterations"), s.iterations as f64);
    errors.insert(format!("{key}_optimality"), s.optimality);
    stops.push(format!(
        "{key}: {} after {} iterations (optimality |J^T r|/(|J| |r|) = {:.1e})",
        s.termination, s.iterations, s.optimality
    ));
    summary.push((
        f.target.name(),
        format!(
            "{} coefficients, {} points: max {:.3e} ({unit}), rmse {:.3e}, R2 {:.6}, held out {}; \
             published Eq. coefficients: max {:.3e}, rmse {:.3e}, R2 {:.6}; stopped: {} after {} \
             iterations",
            names.len(),
            s.points,
            s.max_error,
            s.rmse,
            s.r2,
            f.held_out.map_or("-".into(), |h| format!("{h:.3e}")),
            f.published.0,
            f.published.1,
            f.published.2,
            s.termination,
            s.iterations
        ),
    ));
    for (k, ((name, v), ci)) in names.iter().zip(f.form.params()).zip(&s.ci95).enumerate() {
        errors.insert(format!("ci95_{key}_{name}"), *ci);
        if names.len() <= 12 {
            let beside = f
                .published_params
                .as_ref()
                .map_or(String::new(), |p| format!("   (published {})", p[k]));
            summary.push(("", format!("{name} = {v:.6} ± {ci:.2e}{beside}")));
        }
    }
}

/// `--s-fractions`, or the form's default.
fn fractions_arg(a: &FitArgs) -> String {
    a.s_fractions.clone().unwrap_or_else(|| {
        if a.form == "table" {
            "0:1:21"
        } else {
            "0:0.95:20"
        }
        .to_string()
    })
}

/// The table to fit: read, or tabulated from the geometry options.
fn table(a: &FitArgs) -> Result<(Vec<Row>, String)> {
    if let Some(path) = &a.table {
        return Ok((read_table(path)?, path.display().to_string()));
    }
    let grid = TabulateArgs {
        radii: a.radii.clone(),
        psi: None,
        theta_i: a.theta_i.to_string(),
        theta_j: a.theta_j.clone(),
        volumes: a.volumes.clone(),
        s_fractions: fractions_arg(a),
        tolerance: a.tolerance,
        out: a.out.with_extension("table.csv"),
        threads: 0,
    };
    let fractions = values(&fractions_arg(a), "--s-fractions", FRACTIONS)?;
    if let Some(f) = fractions.iter().find(|f| !(0.0..=1.0).contains(*f)) {
        bail!("--s-fractions: {f} is outside the valid range [0, 1] (fractions of S_B)");
    }
    let cases = cases(&grid)?;
    let rows = tabulate_with_bar(&cases, &fractions, a.tolerance.tolerances()?);
    Ok((rows, "the solver table".to_string()))
}

/// The arguments with the geometry of `--for-scene`'s cross pair in place of the user's.
fn for_scene(a: &FitArgs, path: &Path) -> Result<FitArgs> {
    let scene = dem::mixer::scene::Scene::load(path).map_err(anyhow::Error::msg)?;
    let cross: Vec<_> = scene
        .bridge_domains()
        .into_iter()
        .filter(|d| d.kinds.1.is_some_and(|b| b != d.kinds.0))
        .collect();
    let [d] = cross.as_slice() else {
        bail!(
            "--for-scene {}: fits one pair of species, and the scene has {} wet pairs of \
             different species (a wet scene with two species, one of them loaded, has one)",
            path.display(),
            cross.len()
        );
    };
    let (c, r) = (&d.largest, d.r_ij);
    let (r_i, r_j) = (c.r_i * r, c.r_j.expect("a pair of species") * r);
    // the scene's angle in degrees, without the radian round trip's last bits
    let t = (c.theta_j.to_degrees() * 1e9).round() / 1e9;
    let (lo, hi) = ((t - 10.0).max(0.0), (t + 10.0).min(89.0));
    let mut b = a.clone();
    b.radii.value = format!("{},{}", r_i * 1e3, r_j * 1e3);
    b.theta_i = (c.theta_i.to_degrees() * 1e9).round() / 1e9;
    b.theta_j = format!("{lo}:{hi}:9");
    b.volumes = format!("{:.4e}:{:.4e}:12log", d.smallest.v / 10.0, 1.5 * c.v);
    eprintln!(
        "{}: {} bridges: radii {} mm, theta_i {} deg, theta_j {}, V {} (Eqs. 18-19 with the \
         scene's loading give V = {:.3e} to {:.3e})",
        path.display(),
        d.pair,
        b.radii.value,
        b.theta_i,
        b.theta_j,
        b.volumes,
        d.smallest.v,
        c.v
    );
    Ok(b)
}

pub fn run(a: &FitArgs) -> Result<()> {
    let derived;
    let a = match &a.for_scene {
        Some(path) => {
            derived = for_scene(a, path)?;
            &derived
        }
        None => a,
    };
    if !matches!(a.form.as_str(), "paper" | "poly" | "table") {
        bail!(
            "--form {}: the forms available are: paper (Eqs. 15-17), poly (link-polynomials), \
             table (the solver table, interpolated)",
            a.form
        );
    }
    let tol = a.tolerance.tolerances()?;
    let (rows, source) = table(a)?;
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
    let domain = domain(&rows).map_err(anyhow::Error::msg)?;
    let (mut errors, mut summary, mut stops) = (BTreeMap::new(), Vec::new(), Vec::new());
    let table_path = if a.form == "table" {
        a.out.with_extension("table.csv")
    } else {
        a.table
            .clone()
            .unwrap_or_else(|| a.out.with_extension("table.csv"))
    };
    let form = if a.form == "table" {
        if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        write_table(&table_path, &rows, tol)?;
        let model = TableModel::from_csv(&table_path).map_err(anyhow::Error::msg)?;
        let e = table_errors(&model, &rows, tol).map_err(anyhow::Error::msg)?;
        for (key, v) in [
            ("force_mid_nodes_max_rel", e[0]),
            ("s_b_mid_nodes_max_rel", e[1]),
            ("tf_mid_nodes_max_abs", e[2]),
        ] {
            errors.insert(key.to_string(), v);
        }
        summary.push((
            "table",
            format!(
                "{} rows; against the solver halfway between its nodes: F* {:.2e}, S_B {:.2e} (relative), TF_i {:.2e} (absolute)",
                rows.len(), e[0], e[1], e[2]
            ),
        ));
        Form::Table(TableSpec {
            file: table_path
                .file_name()
                .map_or("table.csv".into(), |f| f.to_string_lossy().to_string()),
        })
    } else if a.form == "paper" {
        let force = one(Target::Force, &rows, &source, start::paper_force)?;
        let rupture = one(Target::Rupture, &rows, &source, start::paper_rupture)?;
        let transfer = one(Target::Transfer, &rows, &source, start::paper_transfer)?;
        record(&force, "force", &mut errors, &mut summary, &mut stops);
        record(&rupture, "s_b", &mut errors, &mut summary, &mut stops);
        record(&transfer, "tf", &mut errors, &mut summary, &mut stops);
        Form::Paper(PaperForm::from_forms(
            &force.form,
            &rupture.form,
            &transfer.form,
        ))
    } else {
        let sigma_max = rows
            .iter()
            .filter_map(|r| Some(r.s? / r.v.cbrt()))
            .fold(0.0, f64::max);
        let template = |link, sigma, max, total| {
            PolyForm::new(link, domain.theta_j_deg, domain.volume, sigma, max, total)
        };
        let (tf, tr, tt) = (
            template(
                Link::Log,
                Some([0.0, sigma_max]),
                POLY_FORCE.0,
                POLY_FORCE.1,
            ),
            template(Link::Log, None, POLY_RUPTURE.0, POLY_RUPTURE.1),
            template(Link::Logit, None, POLY_TRANSFER.0, POLY_TRANSFER.1),
        );
        let force = one(Target::Force, &rows, &source, |p| start::poly(&tf, p))?;
        let rupture = one(Target::Rupture, &rows, &source, |p| start::poly(&tr, p))?;
        let transfer = one(Target::Transfer, &rows, &source, |p| start::poly(&tt, p))?;
        record(&force, "force", &mut errors, &mut summary, &mut stops);
        record(&rupture, "s_b", &mut errors, &mut summary, &mut stops);
        record(&transfer, "tf", &mut errors, &mut summary, &mut stops);
        Form::Poly(PolyForms {
            force: force.form,
            rupture: rupture.form,
            transfer: transfer.form,
        })
    };
    let name = a
        .out
        .file_stem()
        .map_or("fit".into(), |s| s.to_string_lossy().to_string());
    let table_path = a
        .table
        .clone()
        .unwrap_or_else(|| a.out.with_extension("table.csv"));
    let file = FitsFile {
        name,
        reference: ReferenceEntry {
            authors: "meniscus fit, on the Young-Laplace solver's table".into(),
            journal: "form: the paper's Eqs. 15-17 (../shared/paper/000_adcfbff31c9af6de.txt) or crates/bridge-models/src/poly.rs".into(),
            equations: match a.form.as_str() {
                "paper" => "Eqs. 15 (F*), 16 (S_B), 17 (TF_i) refitted; theta_j in radians".into(),
                _ => "link-polynomials in (theta_j, ln V, S/V^(1/3)): log link for F* and S_B, logit for TF_i".into(),
            },
        },
        provenance: BTreeMap::from([
            ("tool".into(), format!("meniscus {}", env!("CARGO_PKG_VERSION"))),
            ("command".into(), std::env::args().collect::<Vec<_>>().join(" ")),
            ("table".into(), table_path.display().to_string()),
            ("solver_tolerance".into(), format!("{} (ode rtol {:e}, newton {:e})", a.tolerance.value, tol.rtol, tol.newton)),
            ("termination".into(), if stops.is_empty() { "no regression: the table itself".into() } else { stops.join("; ") }),
            ("fit".into(), "weighted least squares (relative residuals for F* and S_B, absolute for TF_i), argmin Gauss-Newton with Armijo backtracking from staged linear starts; errors over the fitted points; *_held_out_*: fitted on the grid's even theta_j and V nodes, scored on the rest; ci95_*: 95 % half-widths".into()),
        ]),
        domain,
        errors,
        form,
    };
    let text = toml::to_string(&file).context("serialising the fits file")?;
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    if a.table.is_none() && a.form != "table" {
        write_table(&table_path, &rows, tol)?;
    }
    // written whole or not at all: a temporary beside it, then renamed
    let tmp = a.out.with_extension("toml.partial");
    std::fs::write(&tmp, format!("# written by meniscus fit\n{text}"))
        .with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, &a.out).with_context(|| format!("writing {}", a.out.display()))?;
    if let Some(dir) = &a.figures {
        let model = FittedBridge::from_path(&a.out)?;
        figures(dir, &rows, &model)?;
        summary.push((
            "figures",
            format!("{}/fig5_*.png, fig6*.png", dir.display()),
        ));
    }
    print_table(
        &format!(
            "fit of the {} forms ({source}) -> {}",
            a.form,
            a.out.display()
        ),
        &summary,
    )
}

/// The table's distinct values of one column, ascending.
fn axis(rows: &[&Row], f: impl Fn(&Row) -> f64) -> Vec<f64> {
    let mut v: Vec<f64> = rows.iter().map(|r| f(r)).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// `n` values spread over `v` (its ends included).
fn picks(v: &[f64], n: usize) -> Vec<f64> {
    let mut out: Vec<f64> = (0..n)
        .map(|k| v[k * (v.len() - 1) / (n - 1).max(1)])
        .collect();
    out.dedup();
    out
}

/// The three curves of one case, in the case's colour: the solver's nodes (bold), the fit
/// (thin) and the published coefficients (dashed), each labelled with `case`.
fn trio(
    case: &str,
    colour: usize,
    nodes: Vec<(f64, f64)>,
    fit: &str,
    ours: Vec<(f64, f64)>,
    published: Vec<(f64, f64)>,
) -> [Series; 3] {
    [
        Series {
            label: format!("solver, {case}"),
            points: nodes,
            bold: true,
            colour: Some(colour),
            ..Default::default()
        },
        Series {
            label: format!("{fit}, {case}"),
            points: ours,
            colour: Some(colour),
            ..Default::default()
        },
        Series {
            label: format!("published, {case}"),
            points: published,
            dashed: true,
            colour: Some(colour),
            ..Default::default()
        },
    ]
}

/// A quantity of Fig. 6: its file, name, axis label, and how to read it off a row and a model.
struct Quantity {
    file: &'static str,
    what: &'static str,
    y_label: &'static str,
    of_row: fn(&Row) -> Option<f64>,
    of_model: fn(&dyn BridgeModel, &Contact) -> Option<f64>,
}

/// The paper's Fig. 5 and Fig. 6 from a table and a fitted model, with the published
/// coefficients beside it.
fn figures(dir: &std::path::Path, rows: &[Row], model: &FittedBridge) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let published = FittedBridge::paper_published();
    let ok: Vec<&Row> = rows.iter().filter(|r| r.status.is_ok()).collect();
    let (thetas, volumes) = (axis(&ok, |r| r.theta_j_deg), axis(&ok, |r| r.v));
    let r0 = ok[0];
    let c = |tj: f64, v: f64, s: f64| Contact {
        r_i: r0.r_i,
        r_j: r0.r_j,
        theta_i: r0.theta_i_deg.to_radians(),
        theta_j: tj.to_radians(),
        v,
        s,
    };
    let name = model.name().to_string();
    let geometry = format!("Ψ = r_i/r_j = {:.3}, θ_i = {}°", r0.psi, r0.theta_i_deg);
    // two panels of at most six curves: the solver with the fit, the solver with the
    // published coefficients (dashed)
    let panels = |title: &str, cases: Vec<[Series; 3]>| -> [(String, Vec<Series>); 2] {
        let (mut ours, mut theirs) = (Vec::new(), Vec::new());
        for [solver, fit, published] in cases {
            ours.extend([solver.clone(), fit]);
            theirs.extend([solver, published]);
        }
        [
            (format!("{title}: {name}"), ours),
            (format!("{title}: published coefficients"), theirs),
        ]
    };
    let write = |file: &str, x_label: &str, y_label: &str, p: [(String, Vec<Series>); 2]| {
        line_panels(
            &dir.join(file),
            x_label,
            y_label,
            &p.iter()
                .map(|(title, series)| Panel {
                    title: title.clone(),
                    series,
                })
                .collect::<Vec<_>>(),
        )
    };
    // Fig. 5: F* against S at the smallest and largest theta_j, three volumes
    for &tj in &[thetas[0], thetas[thetas.len() - 1]] {
        let mut cases = Vec::new();
        for (k, &v) in picks(&volumes, 3).iter().enumerate() {
            let nodes: Vec<(f64, f64)> = ok
                .iter()
                .filter(|r| r.theta_j_deg == tj && r.v == v)
                .filter_map(|r| Some((r.s?, r.f_star?)))
                .collect();
            let s_max = nodes.iter().fold(0.0f64, |m, p| m.max(p.0));
            let curve = |m: &dyn BridgeModel| -> Vec<(f64, f64)> {
                (0..=60)
                    .filter_map(|k| {
                        let s = s_max * k as f64 / 60.0;
                        Some((s, m.force(&c(tj, v, s))?))
                    })
                    .collect()
            };
            let label = format!("V = {v:.0e}");
            cases.push(trio(
                &label,
                k,
                nodes,
                &name,
                curve(model),
                curve(&published),
            ));
        }
        write(
            &format!("fig5_theta_j_{tj}.png"),
            "S = s / r_ij",
            "F* = F / (γ r_ij)",
            panels(&format!("Fig. 5, θ_j = {tj}°, {geometry}"), cases),
        )?;
    }
    // Fig. 6: S_B and TF_i against V, three theta_j
    let quantities = [
        Quantity {
            file: "fig6a_rupture.png",
            what: "rupture distance",
            y_label: "S_B = s_B / r_ij",
            of_row: |r| r.s_rupture,
            of_model: |m, c| m.rupture(c),
        },
        Quantity {
            file: "fig6b_transfer.png",
            what: "transfer ratio",
            y_label: "TF_i = V_i / V",
            of_row: |r| r.transfer_ratio_i,
            of_model: |m, c| m.transfer(c),
        },
    ];
    let (lv0, lv1) = (volumes[0].log10(), volumes[volumes.len() - 1].log10());
    for Quantity {
        file,
        what,
        y_label,
        of_row,
        of_model,
    } in quantities
    {
        let mut cases = Vec::new();
        for (k, &tj) in picks(&thetas, 3).iter().enumerate() {
            let nodes: Vec<(f64, f64)> = ok
                .iter()
                .filter(|r| r.theta_j_deg == tj && r.s_fraction == 0.0)
                .filter_map(|r| Some((r.v.log10(), of_row(r)?)))
                .collect();
            let curve = |m: &dyn BridgeModel| -> Vec<(f64, f64)> {
                (0..=60)
                    .filter_map(|k| {
                        let lv = lv0 + (lv1 - lv0) * k as f64 / 60.0;
                        Some((lv, of_model(m, &c(tj, 10f64.powf(lv), 0.0))?))
                    })
                    .collect()
            };
            let label = format!("θ_j = {tj}°");
            cases.push(trio(
                &label,
                k,
                nodes,
                &name,
                curve(model),
                curve(&published),
            ));
        }
        write(
            file,
            "log10 V (V = v / r_ij³)",
            y_label,
            panels(&format!("Fig. 6, {what}, {geometry}"), cases),
        )?;
    }
    Ok(())
}

/// Exponent caps (θ, ln V, σ) and total degree of the link-polynomials. Chosen on the
/// paper's case (Ψ = 2, θ_i = 0, θ_j 0–60°, V 1e-3–0.3, S ≤ 0.95 S_B) by the held-out error
/// (fitted on every other θ_j and V node, scored between them): force (3, 3, 5) of total
/// degree 5, 48 coefficients, 1.1 % held out (degree 4 in σ: 1.3 %; caps 2: 2.9 %);
/// rupture (3, 3) of degree 3, 10 coefficients, 0.27 %; transfer (5, 5) of degree 5, 21
/// coefficients, 0.34 % (degree 4: 0.5 %).
const POLY_FORCE: ([u8; 3], u8) = ([3, 3, 5], 5);
const POLY_RUPTURE: ([u8; 3], u8) = ([3, 3, 0], 3);
const POLY_TRANSFER: ([u8; 3], u8) = ([5, 5, 0], 5);
