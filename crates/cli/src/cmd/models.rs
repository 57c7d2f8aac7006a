//! `meniscus models list | eval | compare`: the closed-form models, at a point and against
//! the Young–Laplace solution.

use super::pareto::ModelsParetoArgs;
use super::{contact, print_json, print_table};
use crate::args::PairArgs;
use crate::plot::{heat_maps, line_panels, line_plot, HeatPanel, Panel, Series};
use anyhow::{anyhow, bail, Context, Result};
use bridge_models::{builtin, BridgeModel, Contact};
use clap::{Args, Subcommand};
use rayon::prelude::*;
use serde_json::json;
use std::path::Path;
use std::path::PathBuf;
use young_laplace::{Branch, Bridge, Geometry, Short, Tolerances};

#[derive(Args, Debug)]
pub struct ModelsArgs {
    #[command(subcommand)]
    pub what: ModelsWhat,
}

#[derive(Subcommand, Debug)]
pub enum ModelsWhat {
    /// Every model: name, reference, validity range.
    List,
    /// One model at one point: F*, S_B and TF_i (null where the model has none).
    Eval(ModelsEvalArgs),
    /// Every applicable model against the Young–Laplace solution over S ∈ [0, S_B], with a
    /// CSV, a plot and per-model error maps.
    #[command(allow_negative_numbers = true)]
    Compare(ModelsCompareArgs),
    /// Speed against error of every model that covers a pair: cost per call (ns, one thread)
    /// and max and RMS error of F* against the solver over a domain, as CSV and a log-log
    /// plot with the Pareto front marked.
    #[command(allow_negative_numbers = true)]
    Pareto(ModelsParetoArgs),
}

#[derive(Args, Debug)]
pub struct ModelsEvalArgs {
    /// A built-in model (see `meniscus models list`) or a fits file (path ending in .toml).
    #[arg(long, value_name = "NAME|FILE.toml")]
    pub model: String,
    #[command(flatten)]
    pub pair: PairArgs,
    /// Liquid volume v [unit³], > 0.
    #[arg(long, value_name = "UNIT^3")]
    pub volume: f64,
    /// Separation s between the particle surfaces [unit], ≥ 0.
    #[arg(long, value_name = "UNIT", default_value_t = 0.0)]
    pub separation: f64,
    /// Outside the model's validity range: fail (exit 2) instead of warning on stderr.
    #[arg(long)]
    pub strict: bool,
}

#[derive(Args, Debug)]
pub struct ModelsCompareArgs {
    #[command(flatten)]
    pub pair: PairArgs,
    /// Liquid volume v [unit³], > 0.
    #[arg(long, value_name = "UNIT^3")]
    pub volume: f64,
    /// Separations compared, evenly spaced over [0, S_B] of the Young–Laplace family.
    #[arg(long, value_name = "N", default_value_t = 41)]
    pub points: usize,
    /// Output folder: compare.csv, compare.png, error_map_<model>.png.
    #[arg(long, value_name = "DIR", default_value = "out/compare")]
    pub out: PathBuf,
    /// Also include models outside their validity range (marked in the table).
    #[arg(long)]
    pub all: bool,
    /// Skip the error maps over (V, S/S_B, θ).
    #[arg(long)]
    pub no_maps: bool,
}

pub fn run(a: &ModelsArgs) -> Result<()> {
    match &a.what {
        ModelsWhat::List => list(),
        ModelsWhat::Eval(e) => eval(e),
        ModelsWhat::Compare(c) => compare(c),
        ModelsWhat::Pareto(p) => super::pareto::run(p),
    }
}

/// A built-in model by name, or a fits file by path ([`bridge_models::resolve`]).
pub fn resolve(name: &str) -> Result<Box<dyn BridgeModel>> {
    bridge_models::resolve(Path::new(""), name).map_err(|e| anyhow!("--model: {e}"))
}

fn list() -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    for m in builtin() {
        let (r, v) = (m.reference(), m.validity());
        writeln!(out, "{}", m.name())?;
        writeln!(out, "  reference: {}, {}", r.authors, r.journal)?;
        writeln!(out, "  equations: {}", r.equations)?;
        let kinds = match (v.spheres, v.wall) {
            (true, true) => "sphere-sphere and sphere-wall",
            (true, false) => "sphere-sphere",
            _ => "sphere-wall",
        };
        writeln!(
            out,
            "  validity:  {kinds}; {} in [{:e}, {:e}]; theta_i in [{}, {}] deg, \
             theta_j in [{}, {}] deg{}; size ratio in [{}, {}] ({})",
            v.volume_scale.symbol(),
            v.volume.0,
            v.volume.1,
            v.theta_i_deg.0,
            v.theta_i_deg.1,
            v.theta_j_deg.0,
            v.theta_j_deg.1,
            if v.equal_angles { " (equal)" } else { "" },
            v.size_ratio.0,
            v.size_ratio.1,
            v.source
        )?;
        let c = Contact {
            r_i: 1.0,
            r_j: Some(1.0),
            theta_i: 0.0,
            theta_j: 0.0,
            v: 1e-3,
            s: 0.0,
        };
        writeln!(
            out,
            "  gives:     F* {}, S_B {}, TF_i {}",
            yes(m.force(&c)),
            yes(m.rupture(&c)),
            yes(m.transfer(&c))
        )?;
    }
    Ok(())
}

fn yes(x: Option<f64>) -> &'static str {
    if x.is_some() {
        "yes"
    } else {
        "no"
    }
}

fn eval(a: &ModelsEvalArgs) -> Result<()> {
    let model = resolve(&a.model)?;
    let geom = a.pair.geometry()?;
    let v = crate::args::volume(a.volume, &geom)?;
    let s = crate::args::separation(a.separation, &geom)?;
    let c = contact(&geom, v, s);
    let warning = match model.check(&c) {
        Ok(()) => None,
        Err(e) if a.strict => bail!("{e}"),
        Err(e) => {
            eprintln!("meniscus: warning: {e}");
            Some(e.to_string())
        }
    };
    let (s_b, tf) = (model.rupture(&c), model.transfer(&c));
    // past the model's own rupture distance there is no bridge
    let ruptured = s_b.filter(|&b| s > b);
    if let (Some(b), true) = (ruptured, a.strict) {
        bail!(
            "model {}: S = {} is past its rupture distance S_B = {}: no bridge",
            model.name(),
            Short(s),
            Short(b)
        );
    }
    let f = model.bridge_force(&c);
    if f.is_none() {
        bail!(
            "model {} gives no F* at V = {}, S = {}: its construction has no solution there (see \
             its reference in `meniscus models list`)",
            model.name(),
            Short(v),
            Short(s)
        );
    }
    let note = ruptured.map(|b| {
        format!(
            "S = {} is past the model's rupture distance S_B = {}: no bridge, F* = 0",
            Short(s),
            Short(b)
        )
    });
    if let Some(n) = &note {
        eprintln!("meniscus: note: {n}");
    }
    let f_n = match f {
        Some(f) => a.pair.force_newton(&geom, f)?,
        None => None,
    };
    if a.pair.json {
        return print_json(&json!({
            "model": model.name(),
            "units": "dimensionless by r_ij (S_B), gamma*r_ij (F_star)",
            "r_ij": geom.r_ij, "V": v, "S": s,
            "F_star": f, "S_B": s_b, "TF_i": tf, "F_N": f_n,
            "in_validity_range": warning.is_none(), "warning": warning,
            "ruptured": ruptured.is_some(), "note": note,
        }));
    }
    let show = |x: Option<f64>, what: &str| {
        x.map_or(format!("(none: the model has no {what})"), |x| {
            format!("{x:.8e}")
        })
    };
    let mut rows = vec![
        ("model", model.name().to_string()),
        ("V, S", format!("{v:.6e}, {s:.6e}")),
        ("F*", show(f, "force here")),
        ("S_B", show(s_b, "rupture distance")),
        ("TF_i", show(tf, "transfer ratio")),
    ];
    if let Some(n) = note {
        rows.push(("note", n));
    }
    if let Some(f) = f_n {
        rows.push(("F [N]", format!("{f:.6e}")));
    }
    rows.push((
        "validity",
        warning.unwrap_or_else(|| "inside the model's range".into()),
    ));
    print_table("closed-form model (dimensionless by r_ij)", &rows)
}

/// The geometry in a figure's title: Ψ and the contact angles.
fn geometry_label(g: &Geometry) -> String {
    let (ti, tj) = (g.theta_i.to_degrees(), g.theta_j.to_degrees());
    match g.r_j() {
        Some(r_j) => format!(
            "Ψ = r_i/r_j = {:.3}, θ_i = {ti:.0}°, θ_j = {tj:.0}°",
            g.r_i / r_j
        ),
        None => format!("sphere–wall, θ_i = {ti:.0}°, θ_wall = {tj:.0}°"),
    }
}

/// One model in `compare`: name, (max, RMS) relative error of F*, S_B, TF_i, and the
/// validity warning at the contact if any.
type ComparedModel = (String, (f64, f64), Option<f64>, Option<f64>, Option<String>);

/// Relative errors of `model` against the solver's (S, F*) points: (max, RMS). Past the
/// model's own rupture distance its force is 0 (no bridge), an error of 1 where the solver
/// still has one.
fn errors(model: &dyn BridgeModel, c: &Contact, yl: &[(f64, f64)]) -> Option<(f64, f64)> {
    let e: Vec<f64> = yl
        .iter()
        .filter_map(|&(s, f)| model.bridge_force(&c.at(s)).map(|m| (m / f - 1.0).abs()))
        .collect();
    if e.is_empty() {
        return None;
    }
    let max = e.iter().copied().fold(0.0, f64::max);
    let rms = (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt();
    Some((max, rms))
}

pub fn compare(a: &ModelsCompareArgs) -> Result<()> {
    let geom = a.pair.geometry()?;
    let tol = a.pair.tolerance.tolerances()?;
    let v = crate::args::volume(a.volume, &geom)?;
    if a.points < 2 {
        bail!(
            "--points = {} is outside the valid range [2, inf)",
            a.points
        );
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let fam = Bridge::new(geom, v, tol)?.family()?;
    let rup = fam.rupture()?;
    let yl: Vec<(f64, f64)> = (0..a.points)
        .map(|k| {
            let s = rup.s_rupture * k as f64 / (a.points - 1) as f64;
            let f = if k + 1 == a.points {
                rup.state.f_star
            } else {
                fam.state(s, Branch::Stable)?.f_star
            };
            Ok((s, f))
        })
        .collect::<Result<_, young_laplace::SolveError>>()?;
    let c = contact(&geom, v, 0.0);
    let models: Vec<Box<dyn BridgeModel>> = builtin()
        .into_iter()
        .filter(|m| m.force(&c).is_some() && (a.all || m.check(&c).is_ok()))
        .collect();
    // table (or JSON)
    let rows: Vec<ComparedModel> = models
        .iter()
        .map(|m| {
            (
                m.name().to_string(),
                errors(m.as_ref(), &c, &yl).unwrap_or((f64::NAN, f64::NAN)),
                m.rupture(&c),
                m.transfer(&c),
                m.check(&c).err().map(|e| e.to_string()),
            )
        })
        .collect();
    if a.pair.json {
        print_json(&json!({
            "units": "dimensionless by r_ij (S, S_B), gamma*r_ij (F_star); errors relative, over S in [0, S_B] of the solver, a model's F* = 0 past its own S_B",
            "V": v, "S_B": rup.s_rupture, "TF_i": rup.transfer_ratio_i,
            "models": rows.iter().map(|(name, (max, rms), s_b, tf, warning)| json!({
                "model": name, "max_rel_err": max, "rms_rel_err": rms, "S_B": s_b, "TF_i": tf,
                "in_validity_range": warning.is_none(), "warning": warning,
            })).collect::<Vec<_>>(),
        }))?;
    } else {
        println!(
            "models against Young-Laplace: V = {v:.4e}, S_B = {:.6e}, TF_i = {:.4} (F* relative \
             errors over S in [0, S_B]; past a model's own S_B its F* is 0)",
            rup.s_rupture, rup.transfer_ratio_i
        );
        println!(
            "{:<16} {:>10} {:>10} {:>12} {:>8}  validity",
            "model", "max err", "RMS err", "S_B", "TF_i"
        );
        for (name, (max, rms), s_b, tf, warning) in &rows {
            println!(
                "{:<16} {:>10.3e} {:>10.3e} {:>12} {:>8}  {}",
                name,
                max,
                rms,
                s_b.map_or("-".into(), |x| format!("{x:.5e}")),
                tf.map_or("-".into(), |x| format!("{x:.4}")),
                warning.as_deref().unwrap_or("ok")
            );
        }
    }
    // CSV and plot
    let csv_path = a.out.join("compare.csv");
    let mut w = csv::Writer::from_path(&csv_path)
        .with_context(|| format!("writing {}", csv_path.display()))?;
    let mut header = vec!["S".to_string(), "F_star_yl".to_string()];
    header.extend(models.iter().map(|m| format!("F_star_{}", m.name())));
    w.write_record(&header)?;
    for &(s, f) in &yl {
        let mut row = vec![s.to_string(), f.to_string()];
        for m in &models {
            row.push(
                m.bridge_force(&c.at(s))
                    .map_or(String::new(), |x| x.to_string()),
            );
        }
        w.write_record(&row)?;
    }
    w.flush()?;
    let reference = Series {
        label: "Young-Laplace".into(),
        points: yl.clone(),
        bold: true,
        ..Default::default()
    };
    let curves: Vec<Series> = models
        .iter()
        .enumerate()
        .map(|(k, m)| Series {
            label: m.name().to_string(),
            points: yl
                .iter()
                .filter_map(|&(s, _)| m.bridge_force(&c.at(s)).map(|f| (s, f)))
                .collect(),
            dashed: m.check(&c).is_err(),
            colour: Some(1 + k % 5),
            ..Default::default()
        })
        .collect();
    // at most five models and the solver a panel
    let groups: Vec<Vec<Series>> = curves
        .chunks(5)
        .map(|chunk| {
            std::iter::once(reference.clone())
                .chain(chunk.iter().cloned())
                .collect()
        })
        .collect();
    let title = format!(
        "F* against S, V = {v:.3e}, {} (dashed: outside validity)",
        geometry_label(&geom)
    );
    let panels: Vec<Panel> = groups
        .iter()
        .map(|g| Panel {
            title: title.clone(),
            series: g,
        })
        .collect();
    let png = a.out.join("compare.png");
    if panels.is_empty() {
        line_plot(
            &png,
            &title,
            "S = s / r_ij",
            "F* = F / (γ r_ij)",
            &[reference],
        )?;
    } else {
        line_panels(&png, "S = s / r_ij", "F* = F / (γ r_ij)", &panels)?;
    }
    eprintln!("wrote {} and {}", csv_path.display(), png.display());
    if !a.no_maps {
        error_maps(&geom, &models, tol, &a.out)?;
    }
    Ok(())
}

/// Per model: |F*_model/F*_YL − 1| over V (log, 1e-5..0.1) × S/S_B (0..0.9) at θ = 0, 20°,
/// 40° — on both particles when the compared contact has equal angles, else on j with θ_i
/// kept — one PNG with a panel per θ.
fn error_maps(
    geom: &Geometry,
    models: &[Box<dyn BridgeModel>],
    tol: Tolerances,
    out: &Path,
) -> Result<()> {
    let thetas = [0.0f64, 20.0, 40.0];
    let equal = geom.theta_i == geom.theta_j;
    let volumes: Vec<f64> = (0..12)
        .map(|k| 1e-5 * 10f64.powf(k as f64 * 4.0 / 11.0))
        .collect();
    let fractions: Vec<f64> = (0..10).map(|k| 0.1 * k as f64).collect();
    // the solver's F* on the grid, families in parallel
    let grid: Vec<(usize, usize, Option<Vec<f64>>)> = thetas
        .iter()
        .enumerate()
        .flat_map(|(it, _)| (0..volumes.len()).map(move |iv| (it, iv)))
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|(it, iv)| {
            let t = thetas[it].to_radians();
            let g = Geometry {
                theta_i: if equal { t } else { geom.theta_i },
                theta_j: t,
                ..*geom
            };
            let fam = Bridge::new(g, volumes[iv], tol).and_then(|b| b.family());
            let row = fam.ok().and_then(|fam| {
                let s_b = fam.s_rupture();
                fractions
                    .iter()
                    .map(|f| {
                        fam.state(f * s_b, Branch::Stable)
                            .map(|st| (st.s, st.f_star))
                    })
                    .collect::<Result<Vec<_>, _>>()
                    .ok()
                    .map(|v| v.into_iter().flat_map(|(s, f)| [s, f]).collect())
            });
            (it, iv, row)
        })
        .collect();
    for m in models {
        let panels: Vec<HeatPanel> = thetas
            .iter()
            .enumerate()
            .map(|(it, &theta)| {
                let t = theta.to_radians();
                let mut values = vec![f64::NAN; volumes.len() * fractions.len()];
                for (_, iv, row) in grid.iter().filter(|g| g.0 == it) {
                    let Some(row) = row else { continue };
                    for k in 0..fractions.len() {
                        let (s, f) = (row[2 * k], row[2 * k + 1]);
                        let c = Contact {
                            r_i: geom.r_i,
                            r_j: geom.r_j(),
                            theta_i: if equal { t } else { geom.theta_i },
                            theta_j: t,
                            v: volumes[*iv],
                            s,
                        };
                        if let Some(x) = m.bridge_force(&c) {
                            values[k * volumes.len() + iv] = (x / f - 1.0).abs();
                        }
                    }
                }
                HeatPanel {
                    title: if equal {
                        format!("θ_i = θ_j = {theta}°")
                    } else {
                        format!("θ_j = {theta}°")
                    },
                    xs: volumes.clone(),
                    ys: fractions.clone(),
                    values,
                }
            })
            .collect();
        let path = out.join(format!("error_map_{}.png", m.name()));
        heat_maps(
            &path,
            &format!("{}: |F*/F*_YL - 1| (grey: no value)", m.name()),
            "V = v / r_ij^3 (log)",
            "S / S_B",
            &panels,
        )?;
    }
    eprintln!("wrote error maps to {}", out.display());
    Ok(())
}
