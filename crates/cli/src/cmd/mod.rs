//! One module per subcommand: each turns its parsed arguments into library calls and prints.

pub mod agglomerates;
pub mod bench;
pub mod bench_ranks;
pub mod bridge;
pub mod dem_willett;
pub mod fit;
pub mod mix;
pub mod models;
pub mod pareto;
pub mod ranks;
pub mod run;
pub mod rupture;
pub mod tabulate;
pub mod validate;
pub mod willett_data;

use crate::args::{Cli, Command};
use anyhow::Result;

/// Runs the chosen subcommand.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run(a) => run::run(&a),
        Command::Bridge(a) => bridge::run(&a),
        Command::Rupture(a) => rupture::run(&a),
        Command::Tabulate(a) => tabulate::run(&a),
        Command::Fit(a) => fit::run(&a),
        Command::Bench(a) => bench::run(&a),
        Command::Models(a) => models::run(&a),
        Command::Validate(a) => validate::run(&a),
        Command::Mix(a) => mix::run(&a),
        Command::Rsd(a) => mix::compare(&a),
        Command::Agglomerates(a) => agglomerates::run(&a),
    }
}

/// Prints a JSON value on stdout (one line, then a newline).
pub fn print_json(v: &serde_json::Value) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, v)?;
    writeln!(out)?;
    Ok(())
}

/// Prints `name  value` lines, aligned.
pub fn print_table(title: &str, rows: &[(&str, String)]) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{title}")?;
    let w = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    for (k, v) in rows {
        writeln!(out, "  {k:<w$}  {v}")?;
    }
    Ok(())
}

fn opt_deg(x: Option<f64>) -> serde_json::Value {
    x.map_or(serde_json::Value::Null, |b| b.to_degrees().into())
}

/// The contact of a solver geometry at volume `v` and separation `s` (both by r_ij).
pub fn contact(g: &young_laplace::Geometry, v: f64, s: f64) -> bridge_models::Contact {
    bridge_models::Contact {
        r_i: g.r_i,
        r_j: g.r_j(),
        theta_i: g.theta_i,
        theta_j: g.theta_j,
        v,
        s,
    }
}
