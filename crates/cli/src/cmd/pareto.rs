//! `meniscus models pareto`: cost per call against error, for every model of a pair.

use super::contact;
use crate::args::geometry;
use crate::args::PairRadii;
use crate::grammar::{bounds, radii};
use crate::plot::{log_scatter, Labelled};
use anyhow::{bail, Context, Result};
use bridge_models::{builtin, BridgeModel, FittedBridge};
use clap::Args;
use rayon::prelude::*;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;
use young_laplace::{Branch, Bridge, Geometry, Tolerances};

#[derive(Args, Debug)]
pub struct ModelsParetoArgs {
    #[command(flatten)]
    pub radii: PairRadii,
    /// Contact angle θ_i [deg].
    #[arg(long, value_name = "DEG", default_value_t = 0.0)]
    pub theta_i: f64,
    /// Range of θ_j [deg] the error is measured over: `A:B` (or any list or range: its least
    /// and largest values).
    #[arg(long, value_name = "A:B", default_value = "0:60")]
    pub theta_j: String,
    /// Range of V = v/r_ij³ (log-uniform draws): `A:B`, as --theta-j.
    #[arg(long, value_name = "A:B", default_value = "1e-3:0.3")]
    pub volumes: String,
    /// Largest S/S_B of the draws (uniform from 0).
    #[arg(long, value_name = "FRACTION", default_value_t = 0.95)]
    pub max_fraction: f64,
    /// Seeded random states solved as the reference (at accuracy 1e-10).
    #[arg(long, value_name = "N", default_value_t = 300)]
    pub points: usize,
    /// Fits files to include besides the built-in models (default: every *.toml in the
    /// repository's fits/, found from any folder).
    #[arg(long, value_name = "FILE.toml", num_args = 1..)]
    pub fits: Option<Vec<PathBuf>>,
    /// Output folder: pareto.csv and pareto.png.
    #[arg(long, value_name = "DIR", default_value = "pareto")]
    pub out: PathBuf,
}

/// A reference state: θ_j [rad], V, S and the solver's F*.
#[derive(Clone, Copy)]
struct State {
    theta_j: f64,
    v: f64,
    s: f64,
    f_star: f64,
}

/// One row of the result.
struct Entry {
    model: String,
    cost_ns: f64,
    max_err: f64,
    rms_err: f64,
    outside: f64,
}

/// Seeded uniform numbers (SplitMix64) in [0, 1).
fn uniform(k: u64) -> f64 {
    let mut z = k
        .wrapping_add(0x9e37_79b9_7f4a_7c15)
        .wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

fn errors(model: &dyn BridgeModel, geom: &Geometry, states: &[State]) -> Option<(f64, f64, f64)> {
    let (mut max, mut sum, mut outside) = (0.0f64, 0.0, 0usize);
    for st in states {
        let c = contact(
            &Geometry {
                theta_j: st.theta_j,
                ..*geom
            },
            st.v,
            st.s,
        );
        outside += usize::from(model.check(&c).is_err());
        let e = (model.force(&c)? / st.f_star - 1.0).abs();
        max = max.max(e);
        sum += e * e;
    }
    let n = states.len() as f64;
    Some((max, (sum / n).sqrt(), outside as f64 / n))
}

/// Median over 5 rounds of the time per force evaluation [ns], each round over every state
/// (repeated to at least 2 ms).
fn cost(model: &dyn BridgeModel, geom: &Geometry, states: &[State]) -> f64 {
    let contacts: Vec<_> = states
        .iter()
        .map(|st| {
            contact(
                &Geometry {
                    theta_j: st.theta_j,
                    ..*geom
                },
                st.v,
                st.s,
            )
        })
        .collect();
    let mut rounds: Vec<f64> = (0..5)
        .map(|_| {
            let (mut n, t) = (0usize, Instant::now());
            while t.elapsed().as_secs_f64() < 2e-3 {
                for c in &contacts {
                    black_box(model.force(black_box(c)));
                }
                n += contacts.len();
            }
            t.elapsed().as_secs_f64() * 1e9 / n as f64
        })
        .collect();
    rounds.sort_by(f64::total_cmp);
    rounds[2]
}

pub fn run(a: &ModelsParetoArgs) -> Result<()> {
    let (r_i, r_j) = radii(&a.radii.value)?;
    let (t0, t1) = bounds(&a.theta_j, "--theta-j")?;
    let (v0, v1) = bounds(&a.volumes, "--volumes")?;
    if !(a.max_fraction > 0.0 && a.max_fraction <= 1.0) {
        bail!(
            "--max-fraction = {} is outside the valid range (0, 1]",
            a.max_fraction
        );
    }
    if a.points == 0 || a.points > 100_000 {
        bail!(
            "--points = {} is outside the valid range [1, 100000]",
            a.points
        );
    }
    let base = geometry(r_i, r_j, a.theta_i, t0)?;
    let fits: Vec<std::path::PathBuf> = match &a.fits {
        Some(f) => f.clone(),
        None => crate::args::data_path(std::path::Path::new("fits"), "--fits")
            .and_then(|dir| Ok(std::fs::read_dir(dir)?))
            .map(|d| {
                let mut v: Vec<_> = d
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|e| e == "toml"))
                    .collect();
                v.sort();
                v
            })
            .unwrap_or_default(),
    };
    let mut models: Vec<Box<dyn BridgeModel>> = builtin();
    for f in &fits {
        models.push(Box::new(FittedBridge::from_path(f)?));
    }
    // the reference states, solved at accuracy 1e-10
    let draw = |k: usize| {
        let k = 3 * k as u64;
        let tj = (t0 + (t1 - t0) * uniform(k)).to_radians();
        let v = v0 * (v1 / v0).powf(uniform(k + 1));
        (tj, v, a.max_fraction * uniform(k + 2))
    };
    let reference = Tolerances::for_accuracy(1e-10);
    let states: Vec<State> = (0..a.points)
        .into_par_iter()
        .filter_map(|k| {
            let (tj, v, frac) = draw(k);
            let g = Geometry {
                theta_j: tj,
                ..base
            };
            let fam = Bridge::new(g, v, reference).ok()?.family().ok()?;
            let s = frac * fam.s_rupture();
            let st = fam.state(s, Branch::Stable).ok()?;
            Some(State {
                theta_j: tj,
                v,
                s,
                f_star: st.f_star,
            })
        })
        .collect();
    if states.len() < a.points / 2 {
        bail!(
            "only {} of {} reference states could be solved",
            states.len(),
            a.points
        );
    }
    eprintln!(
        "pareto: {} reference states; timing {} models (one thread)",
        states.len(),
        models.len()
    );
    let mut entries: Vec<Entry> = Vec::new();
    for m in &models {
        let Some((max_err, rms_err, outside)) = errors(m.as_ref(), &base, &states) else {
            continue;
        };
        entries.push(Entry {
            model: m.name().to_string(),
            cost_ns: cost(m.as_ref(), &base, &states),
            max_err,
            rms_err,
            outside,
        });
    }
    // the solver itself: family trace + state per call, at two accuracies
    for eps in [1e-4, 1e-8] {
        let tol = Tolerances::for_accuracy(eps);
        let sample = &states[..states.len().min(40)];
        let t = Instant::now();
        let solved: Vec<Option<f64>> = sample
            .iter()
            .map(|st| {
                let g = Geometry {
                    theta_j: st.theta_j,
                    ..base
                };
                let fam = Bridge::new(g, st.v, tol).ok()?.family().ok()?;
                Some(fam.state(st.s, Branch::Stable).ok()?.f_star)
            })
            .collect();
        let cost_ns = t.elapsed().as_secs_f64() * 1e9 / sample.len() as f64;
        let errs: Vec<f64> = solved
            .iter()
            .zip(sample)
            .filter_map(|(f, st)| Some((f.as_ref()? / st.f_star - 1.0).abs()))
            .collect();
        let n = errs.len().max(1) as f64;
        entries.push(Entry {
            model: format!("solver {eps:.0e}"),
            cost_ns,
            max_err: errs.iter().fold(0.0, |m: f64, e| m.max(*e)),
            rms_err: (errs.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
            outside: 0.0,
        });
    }
    let pareto: Vec<bool> = entries
        .iter()
        .map(|e| {
            !entries.iter().any(|o| {
                o.cost_ns <= e.cost_ns
                    && o.max_err <= e.max_err
                    && (o.cost_ns < e.cost_ns || o.max_err < e.max_err)
            })
        })
        .collect();
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let csv_path = a.out.join("pareto.csv");
    let mut w = csv::Writer::from_path(&csv_path)?;
    w.write_record([
        "model",
        "cost_ns_per_call",
        "max_rel_err_F_star",
        "rms_rel_err_F_star",
        "share_outside_validity",
        "pareto",
    ])?;
    println!(
        "{:<28} {:>14} {:>12} {:>12} {:>9} pareto",
        "model", "cost [ns]", "max err", "rms err", "outside"
    );
    for (e, p) in entries.iter().zip(&pareto) {
        w.write_record([
            e.model.clone(),
            format!("{}", e.cost_ns),
            format!("{}", e.max_err),
            format!("{}", e.rms_err),
            format!("{}", e.outside),
            p.to_string(),
        ])?;
        println!(
            "{:<28} {:>14.1} {:>12.3e} {:>12.3e} {:>8.0}% {}",
            e.model,
            e.cost_ns,
            e.max_err,
            e.rms_err,
            100.0 * e.outside,
            if *p { "*" } else { "" }
        );
    }
    w.flush()?;
    let pts: Vec<Labelled> = entries
        .iter()
        .zip(&pareto)
        .map(|(e, p)| Labelled {
            label: e.model.clone(),
            x: e.cost_ns,
            y: e.max_err,
            marked: *p,
        })
        .collect();
    let png = a.out.join("pareto.png");
    let geom_label = match r_j {
        Some(r_j) => format!("Ψ = r_i/r_j = {:.3}", r_i / r_j),
        None => "sphere-wall".to_string(),
    };
    log_scatter(
        &png,
        &format!(
            "Speed against error: {geom_label}, θ_i = {}°, θ_j {t0}–{t1}°, V {v0:e}–{v1:e}, S ≤ {} S_B",
            a.theta_i, a.max_fraction
        ),
        "cost per call [ns] (one thread)",
        "max relative error of F* against the solver",
        &pts,
    )?;
    eprintln!("wrote {} and {}", csv_path.display(), png.display());
    Ok(())
}
