//! `meniscus rupture`: the rupture state of a family.

use super::{opt_deg, print_json, print_table};
use crate::args::volume;
use crate::args::PairArgs;
use anyhow::Result;
use clap::Args;
use serde_json::json;
use young_laplace::Bridge;

#[derive(Args, Debug)]
pub struct RuptureArgs {
    #[command(flatten)]
    pub pair: PairArgs,
    /// Liquid volume v [unit³], > 0.
    #[arg(long, value_name = "UNIT^3")]
    pub volume: f64,
}

pub fn run(a: &RuptureArgs) -> Result<()> {
    let geom = a.pair.geometry()?;
    let v = volume(a.volume, &geom)?;
    let r = Bridge::new(geom, v, a.pair.tolerance.tolerances()?)?
        .family()?
        .rupture()?;
    let st = &r.state;
    let f_n = a.pair.force_newton(&geom, st.f_star)?;
    if a.pair.json {
        let mut o = json!({
            "units": "dimensionless by r_ij (lengths), r_ij^3 (V), gamma*r_ij (F_star); angles in degrees",
            "r_ij": geom.r_ij, "V": v,
            "S_B": r.s_rupture, "s_B": r.s_rupture * geom.r_ij, "TF_i": r.transfer_ratio_i,
            "F_star": st.f_star, "F_star_neck": st.f_star_neck, "H_star": st.h_star,
            "beta_i_deg": st.beta_i.to_degrees(), "beta_j_deg": opt_deg(st.beta_j),
            "y_neck": st.y_neck, "x_neck": st.x_neck, "neck_at": st.neck_at,
        });
        if let Some(f) = f_n {
            o["F_N"] = f.into();
        }
        return print_json(&o);
    }
    let mut rows = vec![
        ("r_ij [input unit]", format!("{:.6e}", geom.r_ij)),
        ("V", format!("{v:.10e}")),
        ("S_B", format!("{:.12e}", r.s_rupture)),
        (
            "s_B [input unit]",
            format!("{:.12e}", r.s_rupture * geom.r_ij),
        ),
        ("TF_i = V_i/V", format!("{:.12}", r.transfer_ratio_i)),
        ("F* at S_B", format!("{:.10e}", st.f_star)),
        ("H* at S_B", format!("{:.10e}", st.h_star)),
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
    ];
    if let Some(f) = f_n {
        rows.push(("F at S_B [N]", format!("{f:.6e}")));
    }
    print_table("rupture (dimensionless by r_ij)", &rows)
}
