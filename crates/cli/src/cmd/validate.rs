//! `meniscus validate willett`: the paper's Fig. 7 — F(s) in mN for the Young–Laplace solver
//! and every closed-form model, for the configuration of Willett et al. (2000).

use super::contact;
use super::dem_willett::ValidateDemWillettArgs;
use super::willett_data::config;
use crate::plot::{line_panels, Panel, Series};
use anyhow::{bail, Context, Result};
use bridge_models::{builtin, BridgeModel, FittedBridge};
use clap::{Args, Subcommand};
use std::path::Path;
use std::path::PathBuf;
use young_laplace::{Branch, Bridge, Tolerances};

#[derive(Args, Debug)]
pub struct ValidateArgs {
    #[command(subcommand)]
    pub what: ValidateWhat,
}

#[derive(Subcommand, Debug)]
pub enum ValidateWhat {
    /// Willett et al. (2000), the paper's Fig. 7: F(s) in mN from contact to rupture for the
    /// Young–Laplace solver and every model, with the configuration in data/willett2000/.
    Willett(ValidateWillettArgs),
    /// The same experiment through the DEM: two particles joined by the bridge, pulled apart
    /// quasi-statically through the mixer's code path (System + liquid), the bridge force
    /// recorded against separation beside the model it used and the solver.
    #[command(allow_negative_numbers = true)]
    DemWillett(ValidateDemWillettArgs),
}

#[derive(Args, Debug)]
pub struct ValidateWillettArgs {
    /// The experiment's configuration (TOML, with its source).
    #[arg(
        long,
        value_name = "FILE",
        default_value = "data/willett2000/config.toml"
    )]
    pub config: PathBuf,
    /// Fits files to include besides the built-in models (every *.toml in the folder).
    #[arg(long, value_name = "DIR", default_value = "fits")]
    pub fits: PathBuf,
    /// Measured forces to report errors against: CSV with columns s_<unit>,F_<unit>
    /// (s in m, mm or um; F in N, mN or uN).
    #[arg(long, value_name = "FILE")]
    pub measured: Option<PathBuf>,
    /// Separations computed, evenly spaced from contact to the solver's rupture distance.
    #[arg(long, value_name = "N", default_value_t = 61)]
    pub points: usize,
    /// Output folder: willett.csv and willett.png.
    #[arg(long, value_name = "DIR", default_value = "out/willett")]
    pub out: PathBuf,
}

pub fn run(a: &ValidateArgs) -> Result<()> {
    match &a.what {
        ValidateWhat::Willett(w) => willett(w),
        ValidateWhat::DemWillett(w) => super::dem_willett::run(w),
    }
}

/// Reads measured (s [mm], F [mN]) from a CSV with columns s_<unit>, F_<unit>.
fn measured(path: &Path) -> Result<Vec<(f64, f64)>> {
    let mut rd = csv::Reader::from_path(path)
        .with_context(|| format!("--measured {}: cannot read", path.display()))?;
    let header: Vec<String> = rd.headers()?.iter().map(|h| h.trim().to_string()).collect();
    let unit = |prefix: &str, units: &[(&str, f64)]| -> Result<(usize, f64)> {
        for (k, h) in header.iter().enumerate() {
            if let Some(u) = h.strip_prefix(prefix) {
                if let Some((_, f)) = units.iter().find(|(n, _)| *n == u) {
                    return Ok((k, *f));
                }
            }
        }
        bail!(
            "--measured {}: needs a column {prefix}<unit> with unit one of {:?}; the header is {:?}",
            path.display(),
            units.iter().map(|u| u.0).collect::<Vec<_>>(),
            header
        )
    };
    let (is, fs) = unit("s_", &[("m", 1e3), ("mm", 1.0), ("um", 1e-3)])?;
    let (i_f, f_f) = unit("F_", &[("N", 1e3), ("mN", 1.0), ("uN", 1e-3)])?;
    let mut out = Vec::new();
    for (line, rec) in rd.records().enumerate() {
        let rec =
            rec.with_context(|| format!("--measured {}: row {}", path.display(), line + 2))?;
        let get = |k: usize, name: &str| -> Result<f64> {
            let v: f64 = rec.get(k).unwrap_or("").trim().parse().with_context(|| {
                format!(
                    "--measured {}: line {}, column {name}: not a number",
                    path.display(),
                    line + 2
                )
            })?;
            if !v.is_finite() || v < 0.0 {
                bail!("--measured {}: line {}, column {name} = {v} is outside the valid range [0, inf)", path.display(), line + 2);
            }
            Ok(v)
        };
        out.push((get(is, &header[is])? * fs, get(i_f, &header[i_f])? * f_f));
    }
    if out.is_empty() {
        bail!("--measured {}: no data rows", path.display());
    }
    Ok(out)
}

pub fn willett(a: &ValidateWillettArgs) -> Result<()> {
    // every input is checked before anything is computed or written
    let cfg = config(&a.config)?;
    let fits_dir = crate::args::data_path(&a.fits, "--fits")?;
    if !fits_dir.is_dir() {
        bail!("--fits {}: not a folder", fits_dir.display());
    }
    let data = a.measured.as_deref().map(measured).transpose()?;
    let p = &cfg.particles;
    let geom = crate::args::geometry(p.r_i_mm, Some(p.r_j_mm), p.theta_i_deg, p.theta_j_deg)?;
    let r_ij = geom.r_ij; // mm
    let v_mm3 = cfg.liquid.volume_nl * 1e-3;
    let gamma = cfg.liquid.gamma_mn_per_m; // mN/m
    let v = v_mm3 / r_ij.powi(3);
    // F [mN] = F* γ r_ij with γ in mN/m and r_ij in m
    let to_mn = |f_star: f64| f_star * gamma * r_ij * 1e-3;
    let fam = Bridge::new(geom, v, Tolerances::default())?.family()?;
    let rup = fam.rupture()?;
    let n = a.points.max(2);
    let ss: Vec<f64> = (0..n)
        .map(|k| rup.s_rupture * k as f64 / (n - 1) as f64)
        .collect();
    let yl: Vec<f64> = ss
        .iter()
        .enumerate()
        .map(|(k, &s)| {
            if k + 1 == n {
                Ok(rup.state.f_star)
            } else {
                fam.state(s, Branch::Stable).map(|st| st.f_star)
            }
        })
        .collect::<Result<_, _>>()?;
    let mut models: Vec<Box<dyn BridgeModel>> = builtin();
    {
        let mut files: Vec<_> = std::fs::read_dir(&fits_dir)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        for f in files {
            let m = FittedBridge::from_path(&f)?;
            // the shipped copy of the paper's printed coefficients is built in already
            if m.file.form != FittedBridge::paper_published().file.form {
                models.push(Box::new(m));
            }
        }
    }
    let c = contact(&geom, v, 0.0);
    let models: Vec<Box<dyn BridgeModel>> = models
        .into_iter()
        .filter(|m| m.force(&c).is_some())
        .collect();
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let csv_path = a.out.join("willett.csv");
    let mut w = csv::Writer::from_path(&csv_path)
        .with_context(|| format!("writing {}", csv_path.display()))?;
    let mut header = vec!["s_mm".to_string(), "F_yl_mN".to_string()];
    header.extend(models.iter().map(|m| format!("F_{}_mN", m.name())));
    w.write_record(&header)?;
    // past a model's own rupture distance it has no bridge: F = 0
    let model_f = |m: &dyn BridgeModel, s: f64| m.bridge_force(&c.at(s)).map(to_mn);
    for (k, &s) in ss.iter().enumerate() {
        let mut row = vec![(s * r_ij).to_string(), to_mn(yl[k]).to_string()];
        for m in &models {
            row.push(model_f(m.as_ref(), s).map_or(String::new(), |f| f.to_string()));
        }
        w.write_record(&row)?;
    }
    w.flush()?;
    println!(
        "{} (quoted in {}): r = {} mm and {} mm, v = {} nl of {}, gamma = {} mN/m, \
         theta = {}/{} deg (r_ij = {r_ij:.4} mm, V = {v:.4e})",
        cfg.source.reference,
        cfg.source.quoted_in,
        p.r_i_mm,
        p.r_j_mm,
        cfg.liquid.volume_nl,
        cfg.liquid.name,
        gamma,
        p.theta_i_deg,
        p.theta_j_deg
    );
    println!(
        "Young-Laplace: F(0) = {:.4} mN, s_B = {:.4} mm",
        to_mn(yl[0]),
        rup.s_rupture * r_ij
    );
    println!(
        "{:<16} {:>10} {:>10} {:>10} {:>10}  validity",
        "model", "F(0) [mN]", "max dev", "RMS dev", "s_B [mm]"
    );
    let reference = Series {
        label: "Young-Laplace".into(),
        points: ss
            .iter()
            .zip(&yl)
            .map(|(s, f)| (s * r_ij, to_mn(*f)))
            .collect(),
        bold: true,
        ..Default::default()
    };
    let mut series = Vec::new();
    for (k, m) in models.iter().enumerate() {
        let devs: Vec<f64> = ss
            .iter()
            .zip(&yl)
            .filter_map(|(&s, &f)| model_f(m.as_ref(), s).map(|x| (x / to_mn(f) - 1.0).abs()))
            .collect();
        let max = devs.iter().copied().fold(0.0, f64::max);
        let rms = (devs.iter().map(|d| d * d).sum::<f64>() / devs.len().max(1) as f64).sqrt();
        println!(
            "{:<16} {:>10.4} {:>10.3e} {:>10.3e} {:>10}  {}",
            m.name(),
            model_f(m.as_ref(), 0.0).unwrap_or(f64::NAN),
            max,
            rms,
            m.rupture(&c)
                .map_or("-".into(), |b| format!("{:.4}", b * r_ij)),
            m.check(&c).err().map_or("ok".into(), |e| e.to_string())
        );
        series.push(Series {
            label: m.name().to_string(),
            points: ss
                .iter()
                .filter_map(|&s| model_f(m.as_ref(), s).map(|f| (s * r_ij, f)))
                .collect(),
            // outside its validity range: dashed
            dashed: m.check(&c).is_err(),
            colour: Some(1 + k % 5),
            ..Default::default()
        });
    }
    if let (Some(path), Some(data)) = (&a.measured, &data) {
        println!(
            "\nagainst the measured file {} ({} points):",
            path.display(),
            data.len()
        );
        println!(
            "{:<16} {:>10} {:>10} {:>8}",
            "model", "max dev", "RMS dev", "points"
        );
        let report = |name: &str, f: &dyn Fn(f64) -> Option<f64>| {
            let devs: Vec<f64> = data
                .iter()
                .filter_map(|&(s, fm)| f(s / r_ij).map(|x| ((x - fm) / fm).abs()))
                .filter(|d| d.is_finite())
                .collect();
            let max = devs.iter().copied().fold(0.0, f64::max);
            let rms = (devs.iter().map(|d| d * d).sum::<f64>() / devs.len().max(1) as f64).sqrt();
            println!("{name:<16} {max:>10.3e} {rms:>10.3e} {:>8}", devs.len());
        };
        // past the rupture distance there is no bridge: F = 0 (a measured force there is a
        // 100 % deviation, not a point left out)
        report("young-laplace", &|s| {
            if s > rup.s_rupture {
                Some(0.0)
            } else {
                fam.state(s, Branch::Stable).ok().map(|st| to_mn(st.f_star))
            }
        });
        for m in &models {
            report(m.name(), &|s| model_f(m.as_ref(), s));
        }
    }
    // panels of at most six curves: the solver (and the measured points) with five models
    let measured = data.as_ref().map(|d| Series {
        label: "measured".into(),
        points: d.clone(),
        bold: true,
        colour: Some(5),
        ..Default::default()
    });
    let groups: Vec<Vec<Series>> = series
        .chunks(5)
        .map(|chunk| {
            let mut g = vec![reference.clone()];
            g.extend(measured.clone());
            g.extend(chunk.iter().cloned());
            g
        })
        .collect();
    let panels: Vec<Panel> = groups
        .iter()
        .enumerate()
        .map(|(k, g)| Panel {
            title: format!(
                "Willett et al. (2000), models {}–{} (dashed: outside validity)",
                5 * k + 1,
                5 * k + g.len() - 1 - usize::from(measured.is_some())
            ),
            series: g,
        })
        .collect();
    let png = a.out.join("willett.png");
    line_panels(&png, "s [mm]", "F [mN]", &panels)?;
    eprintln!("wrote {} and {}", csv_path.display(), png.display());
    Ok(())
}
