//! One module per subcommand: each turns its parsed arguments into library calls and prints.

mod agglomerates;
mod bench;
mod bridge;
mod dem_willett;
pub mod fit;
mod mix;
pub mod models;
mod pareto;
mod run;
mod rupture;
mod tabulate;
pub mod validate;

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
