//! `meniscus bridge`: one state at a given separation.

use super::{opt_deg, print_json, print_table};
use crate::args::{in_unit, separation, volume, BranchArg};
use crate::args::{profile_points, PairArgs};
use anyhow::Result;
use clap::Args;
use serde_json::json;
use young_laplace::{Branch, Bridge};

#[derive(Args, Debug)]
pub struct BridgeArgs {
    #[command(flatten)]
    pub pair: PairArgs,
    /// Liquid volume v [unit³], > 0.
    #[arg(long, value_name = "UNIT^3")]
    pub volume: f64,
    /// Separation s between the particle surfaces [unit], ≥ 0.
    #[arg(long, value_name = "UNIT")]
    pub separation: f64,
    /// Which solution: the stable one (connected to S = 0) or the unstable one beyond the fold.
    #[arg(long, value_enum, default_value_t = BranchArg::Stable)]
    pub branch: BranchArg,
    /// Also output the meridian profile with this many points, evenly spaced in arc length
    /// from the contact line on i to the one on j (both exact): x, y (dimensionless by r_ij)
    /// and the tangent angle psi [deg]. Range [2, 100000].
    #[arg(long, value_name = "N", value_parser = profile_points)]
    pub profile: Option<usize>,
}

pub fn run(a: &BridgeArgs) -> Result<()> {
    let geom = a.pair.geometry()?;
    let v = volume(a.volume, &geom)?;
    let s = separation(a.separation, &geom)?;
    let branch = match a.branch {
        BranchArg::Stable => Branch::Stable,
        BranchArg::Unstable => Branch::Unstable,
    };
    let family = Bridge::new(geom, v, a.pair.tolerance.tolerances()?)?.family()?;
    let s_b = family.s_rupture();
    let st = family.state(s, branch).map_err(|e| in_unit(e, geom.r_ij))?;
    let f_n = a.pair.force_newton(&geom, st.f_star)?;
    let profile = match a.profile {
        Some(n) => Some(family.profile(&st, n)?),
        None => None,
    };
    if a.pair.json {
        let mut o = json!({
            "units": "dimensionless by r_ij (lengths), r_ij^3 (V), gamma*r_ij (F_star); angles in degrees",
            "r_ij": geom.r_ij,
            "S": st.s, "V": st.v, "S_B": s_b,
            "F_star": st.f_star, "F_star_neck": st.f_star_neck, "F_star_j": st.f_star_j,
            "H_star": st.h_star,
            "beta_i_deg": st.beta_i.to_degrees(), "beta_j_deg": opt_deg(st.beta_j),
            "y_i": st.y_i, "x_j": st.x_j, "y_j": st.y_j,
            "y_neck": st.y_neck, "x_neck": st.x_neck, "neck_at": st.neck_at,
            "stable": st.branch == Branch::Stable, "branch": st.branch,
        });
        if let Some(f) = f_n {
            o["F_N"] = f.into();
        }
        if let Some(p) = profile {
            o["profile"] = json!(p
                .iter()
                .map(|[x, y, psi]| json!({"x": x, "y": y, "psi_deg": psi.to_degrees()}))
                .collect::<Vec<_>>());
        }
        return print_json(&o);
    }
    let mut rows = vec![
        ("r_ij [input unit]", format!("{:.6e}", geom.r_ij)),
        ("S", format!("{:.10e}", st.s)),
        ("V", format!("{:.10e}", st.v)),
        ("S_B (rupture)", format!("{s_b:.10e}")),
        ("branch", format!("{:?}", st.branch).to_lowercase()),
        ("F* (contact line i)", format!("{:.10e}", st.f_star)),
        ("F* (neck, Eq. 14a)", format!("{:.10e}", st.f_star_neck)),
        ("F* (contact line j)", format!("{:.10e}", st.f_star_j)),
        ("H*", format!("{:.10e}", st.h_star)),
        ("beta_i [deg]", format!("{:.8}", st.beta_i.to_degrees())),
        (
            "beta_j [deg]",
            st.beta_j
                .map_or("(wall)".into(), |b| format!("{:.8}", b.to_degrees())),
        ),
        (
            "neck x, y",
            format!("{:.8e}, {:.8e} ({:?})", st.x_neck, st.y_neck, st.neck_at),
        ),
        (
            "contact line j x, y",
            format!("{:.8e}, {:.8e}", st.x_j, st.y_j),
        ),
    ];
    if let Some(f) = f_n {
        rows.push(("F [N]", format!("{f:.6e}")));
    }
    print_table(
        "bridge state (dimensionless by r_ij; F* = F/(gamma r_ij))",
        &rows,
    )?;
    if let Some(p) = profile {
        println!("  profile (x, y, psi [deg]):");
        for [x, y, psi] in p {
            println!("    {x:.8e} {y:.8e} {:.6}", psi.to_degrees());
        }
    }
    Ok(())
}
