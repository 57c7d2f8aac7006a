//! `meniscus validate dem-willett`: the Willett et al. (2000) bridge through the DEM.
//!
//! Two sapphire spheres (E = 345 GPa, ν = 0.29, ρ = 3980 kg/m³; they only touch at the
//! start) are joined by the experiment's bridge and pulled apart at a constant speed, their
//! velocities prescribed each step (the bridge models are static, so the speed does not enter
//! the force). The bridge forms from a film on the larger sphere sized so that Eqs. 18–19 give
//! the experiment's volume, and lives, pulls and ruptures through `System::advance_with` and
//! `dem::engine::liquid`, the mixer's code path. Each sample records the liquid's force on the
//! particles (while they touch, the pull the contact law adds for the bridge: its force at
//! contact), the same model evaluated directly at the sampled separation, and the
//! Young–Laplace solver there.

use super::models::resolve;
use super::willett_data::config;
use crate::args::data_path;
use crate::plot::{line_plot, Series};
use anyhow::{bail, Context, Result};
use bridge_models::Contact;
use clap::Args;
use dem::engine::liquid::{cap_share, Liquid, Model, Wetting};
use dem::{Interaction, Laws, Material, Particles, System, V3};
use std::path::PathBuf;
use std::sync::Arc;
use young_laplace::{Branch, Bridge, Geometry, Tolerances};

#[derive(Args, Debug)]
pub struct ValidateDemWillettArgs {
    /// The experiment's configuration (TOML, with its source).
    #[arg(
        long,
        value_name = "FILE",
        default_value = "data/willett2000/config.toml"
    )]
    pub config: PathBuf,
    /// The bridge model the DEM uses: a built-in name or a fits file.
    #[arg(
        long,
        value_name = "NAME|FILE.toml",
        default_value = "fits/paper-case-best.toml"
    )]
    pub model: String,
    /// Pulling speed of the particles apart [mm/s] (kinematic: the bridge models are static).
    #[arg(long, value_name = "MM/S", default_value_t = 10.0)]
    pub speed_mm_s: f64,
    /// DEM time step [s].
    #[arg(long, value_name = "S", default_value_t = 1e-6)]
    pub dt: f64,
    /// Samples recorded from contact to rupture.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub points: usize,
    /// Output folder: dem-willett.csv (s_mm, F_dem_mN, F_model_mN, F_yl_mN) and dem-willett.png.
    #[arg(long, value_name = "DIR", default_value = "out/dem-willett")]
    pub out: PathBuf,
}

const SAPPHIRE: Material = Material {
    youngs_modulus: 3.45e11,
    poisson_ratio: 0.29,
    density: 3980.0,
};

pub fn run(a: &ValidateDemWillettArgs) -> Result<()> {
    if !(a.speed_mm_s > 0.0 && a.speed_mm_s.is_finite()) {
        bail!(
            "--speed-mm-s = {} is outside the valid range (0, inf) mm/s",
            a.speed_mm_s
        );
    }
    if !(a.dt > 0.0 && a.dt <= 1e-4) {
        bail!("--dt = {} is outside the valid range (0, 1e-4] s", a.dt);
    }
    if !(2..=100_000).contains(&a.points) {
        bail!(
            "--points = {} is outside the valid range [2, 100000]",
            a.points
        );
    }
    let cfg = config(&a.config)?;
    let model_name = if a.model.ends_with(".toml") {
        data_path(std::path::Path::new(&a.model), "--model")?
            .display()
            .to_string()
    } else {
        a.model.clone()
    };
    let model: Model = Arc::from(resolve(&model_name)?);
    let p = &cfg.particles;
    let (r_i, r_j) = (p.r_i_mm * 1e-3, p.r_j_mm * 1e-3);
    let (t_i, t_j) = (p.theta_i_deg.to_radians(), p.theta_j_deg.to_radians());
    let v = cfg.liquid.volume_nl * 1e-12; // m³
    let gamma = cfg.liquid.gamma_mn_per_m * 1e-3; // N/m
                                                  // the solver, in the configuration's mm
    let geom = Geometry::spheres(p.r_i_mm, p.r_j_mm, t_i, t_j)?;
    let r_ij_mm = geom.r_ij;
    let fam = Bridge::new(
        geom,
        cfg.liquid.volume_nl * 1e-3 / r_ij_mm.powi(3),
        Tolerances::default(),
    )?
    .family()?;
    let s_b_yl = fam.s_rupture() * r_ij_mm;
    let contact = |s: f64| Contact::from_physical(r_i, Some(r_j), t_i, t_j, v, s.max(0.0));
    let (c0, r_ij) = contact(0.0);
    let s_b_model = model.rupture(&c0).map(|b| b * r_ij);
    if let Err(e) = model.check(&c0) {
        eprintln!("meniscus: warning: {e}");
    }
    // the DEM: two particles just touching, a film that gives the bridge volume v
    let mut parts = Particles::default();
    parts.push(0, r_i, SAPPHIRE.density, V3::zeros());
    // overlapping by 10 steps of travel, so that the first steps find them touching
    let overlap = 10.0 * a.speed_mm_s * 1e-3 * a.dt;
    parts.push(
        1,
        r_j,
        SAPPHIRE.density,
        V3::new(r_i + r_j - overlap, 0.0, 0.0),
    );
    let none = Interaction {
        restitution: 0.5,
        friction: 0.0,
        rolling_friction: 0.0,
    };
    let laws = Laws::hertz_mindlin(&[SAPPHIRE, SAPPHIRE], &[SAPPHIRE], |_, _| none, |_, _| none);
    let mut sys = System::builder(parts, laws)
        .time_step(a.dt)
        .skin(0.05 * r_j)
        .gravity(V3::zeros())
        .build()
        .map_err(anyhow::Error::msg)?;
    let wetting = Wetting {
        gamma,
        angle: vec![t_i, t_j],
        model: vec![
            vec![model.clone(), model.clone()],
            vec![model.clone(), model.clone()],
        ],
        wall: None,
        min_volume: dem::engine::liquid::MIN_BRIDGE_VOLUME,
    };
    let mut liquid = Liquid::new(vec![v / cap_share(r_i, r_j), 0.0], wetting);
    let u = a.speed_mm_s * 1e-3;
    let s_end = 1.05 * s_b_model.unwrap_or(s_b_yl * 1e-3).max(s_b_yl * 1e-3);
    let steps = (s_end / (u * a.dt)).ceil() as u64;
    let every = (steps / a.points as u64).max(1);
    let mut rows: Vec<[f64; 4]> = Vec::new();
    let mut ruptured_at = None;
    for k in 0..steps {
        for q in 0..2 {
            let sign = if sys.particles().id[q] == 0 {
                -0.5
            } else {
                0.5
            };
            sys.set_velocity(q, V3::new(sign * u, 0.0, 0.0), V3::zeros());
        }
        let mut f_dem = 0.0;
        let mut ruptured = false;
        sys.advance_with(|p, touching, adhesion| {
            let a0 = usize::from(p.id[0] != 0);
            let before = p.force[a0].x;
            // while the pair touches, the contact law pulls with the bridge's force at
            // contact (set in an earlier step, still set after this one)
            let pulled = liquid.contact_pull(0);
            ruptured = liquid.apply(p, touching, adhesion).ruptured > 0;
            let pull = pulled.filter(|_| liquid.contact_pull(0).is_some());
            // on particle a0 (of id 0, the lower), towards the other: +x
            f_dem = p.force[a0].x - before + pull.unwrap_or(0.0);
        });
        let q = sys.particles();
        let s = (q.pos[0] - q.pos[1]).norm() - r_i - r_j;
        if ruptured && ruptured_at.is_none() {
            ruptured_at = Some(s);
        }
        if k % every == 0 || ruptured {
            let (c, _) = contact(s);
            let f_model = model.bridge_force(&c).unwrap_or(f64::NAN) * gamma * r_ij;
            let s_mm = s.max(0.0) * 1e3;
            let f_yl = if s_mm <= s_b_yl {
                fam.state(s_mm / r_ij_mm, Branch::Stable)
                    .map_or(f64::NAN, |st| st.f_star * gamma * r_ij)
            } else {
                0.0
            };
            rows.push([s_mm, f_dem * 1e3, f_model * 1e3, f_yl * 1e3]);
        }
        if ruptured_at.is_some() && s > s_end {
            break;
        }
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let csv_path = a.out.join("dem-willett.csv");
    let mut w = csv::Writer::from_path(&csv_path)?;
    w.write_record(["s_mm", "F_dem_mN", "F_model_mN", "F_yl_mN"])?;
    for r in &rows {
        w.write_record(r.map(|x| x.to_string()))?;
    }
    w.flush()?;
    // over the separations where both the model's and the solver's bridge live
    let dev = |k: usize| {
        rows.iter()
            .filter(|r| r[2] > 0.0 && r[3] > 0.0 && r[k].is_finite())
            .map(|r| (r[k] / r[3] - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let dem_vs_model = rows
        .iter()
        .filter(|r| r[2] > 0.0)
        .map(|r| (r[1] / r[2] - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "DEM against Willett et al. (2000): r = {} mm and {} mm, {} nl, gamma = {} mN/m, model {}",
        p.r_i_mm,
        p.r_j_mm,
        cfg.liquid.volume_nl,
        cfg.liquid.gamma_mn_per_m,
        model.name()
    );
    println!(
        "  {} samples; max |F_dem/F_model - 1| = {dem_vs_model:.2e}; max |F_dem/F_yl - 1| = {:.2e} \
         (F_model/F_yl: {:.2e}) where both bridges live",
        rows.len(),
        dev(1),
        dev(2)
    );
    println!(
        "  rupture: the DEM at s = {} mm, the model's s_B = {} mm, the solver's s_B = {s_b_yl:.4} mm",
        ruptured_at.map_or("(none)".into(), |s| format!("{:.4}", s * 1e3)),
        s_b_model.map_or("(none)".into(), |s| format!("{:.4}", s * 1e3)),
    );
    let col = |k: usize| {
        rows.iter()
            .map(|r| (r[0], r[k]))
            .filter(|p| p.1.is_finite())
            .collect()
    };
    let png = a.out.join("dem-willett.png");
    line_plot(
        &png,
        &format!(
            "DEM bridge force against separation (Willett et al. 2000; model {})",
            model.name()
        ),
        "s [mm]",
        "F [mN]",
        &[
            Series {
                label: "Young–Laplace".into(),
                points: col(3),
                bold: true,
                colour: Some(0),
                ..Default::default()
            },
            Series {
                label: "model, evaluated directly".into(),
                points: col(2),
                dashed: true,
                colour: Some(1),
                ..Default::default()
            },
            Series {
                label: "DEM (System + liquid)".into(),
                points: col(1),
                colour: Some(4),
                ..Default::default()
            },
        ],
    )?;
    eprintln!("wrote {} and {}", csv_path.display(), png.display());
    Ok(())
}
