//! `meniscus agglomerates`: the agglomerates of mixing runs at their last checkpoint
//! (`dem::mixer::agglomerate`; a dry run gives the baseline), as CSV rows or JSON.

use anyhow::{anyhow, Result};
use clap::Args;
use dem::io::folder::RunFolder;
use dem::mixer::agglomerate::Bonding;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct AgglomeratesArgs {
    /// Run folders of `meniscus mix` (each with its checkpoint.bin and scene.toml); a dry
    /// run has no bridges and gives the baseline of the shares.
    #[arg(required = true, value_name = "DIR")]
    pub runs: Vec<PathBuf>,
    /// Print a JSON array, one object per run, instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// The columns of one region's bonding.
fn columns(b: Option<&Bonding>) -> [Option<f64>; 3] {
    [
        b.map(|b| b.additive as f64),
        b.and_then(|b| b.bonded_share),
        b.and_then(|b| b.cross_per_additive),
    ]
}

pub fn run(a: &AgglomeratesArgs) -> Result<()> {
    let mut rows = Vec::new();
    for dir in &a.runs {
        let scene = super::mix::run_scene(dir)?;
        let run = RunFolder::open(scene, dir).map_err(|e| anyhow!(e))?;
        // a dry run: no bridges (the baseline of the shares)
        let bridges = run.sim.liquid.as_ref().map_or(&[][..], |l| l.bridges());
        let t = run.sim.system.time();
        let blades = run.scene.blades(t);
        let p = run.sim.system.particles();
        let g = dem::mixer::agglomerate::agglomerates(p, bridges, blades.as_ref());
        let mut row: Vec<(String, Option<f64>)> = vec![
            ("t_s".into(), Some(t)),
            ("particles".into(), Some(p.len() as f64)),
            ("components".into(), Some(g.components as f64)),
            ("largest_component".into(), Some(g.largest as f64)),
        ];
        let regions = [
            ("bed", Some(&g.bed)),
            ("layer", g.layer.as_ref().map(|l| &l[0])),
            ("behind", g.layer.as_ref().map(|l| &l[1])),
        ];
        for (region, b) in regions {
            let names = ["additive", "bonded_share", "cross_per_additive"];
            for (name, x) in names.iter().zip(columns(b)) {
                row.push((format!("{region}_{name}"), x));
            }
        }
        let shares = g.additive_share.unwrap_or([None, None]);
        row.push(("layer_additive_share".into(), shares[0]));
        row.push(("gap_additive_share".into(), shares[1]));
        rows.push((dir.display().to_string(), row));
    }
    if a.json {
        let v: Vec<serde_json::Value> = (rows.iter())
            .map(|(run, row)| {
                let mut o = serde_json::Map::new();
                o.insert("run".into(), run.clone().into());
                for (k, x) in row {
                    o.insert(k.clone(), serde_json::json!(x));
                }
                serde_json::Value::Object(o)
            })
            .collect();
        return super::print_json(&serde_json::Value::Array(v));
    }
    let header: Vec<&str> = rows[0].1.iter().map(|(k, _)| k.as_str()).collect();
    println!("run,{}", header.join(","));
    for (run, row) in &rows {
        let cells: Vec<String> = (row.iter())
            .map(|(_, x)| match x {
                None => String::new(),
                Some(x) if x.fract() == 0.0 && x.abs() < 1e15 => format!("{x:.0}"),
                Some(x) => format!("{x:.6}"),
            })
            .collect();
        println!("{run},{}", cells.join(","));
    }
    eprintln!(
        "bonded: additive particles with a bridge to a filler particle; layer: below the \
         blades' top; behind: the layer's first third of the sector a blade has just swept; \
         gap: the layer's beads reaching past the blades' tip; additive_share: by number"
    );
    Ok(())
}
