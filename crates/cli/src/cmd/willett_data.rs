//! The configuration of the Willett et al. (2000) experiment (`data/willett2000/config.toml`):
//! the particles, the liquid and the source, read by `validate willett` and
//! `validate dem-willett`.

use anyhow::{Context, Result};
use serde::Deserialize;
use std::path::Path;

/// The Willett et al. (2000) configuration (`data/willett2000/config.toml`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    pub source: Source,
    pub particles: Particles,
    pub liquid: Liquid,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Source {
    pub reference: String,
    pub quoted_in: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Particles {
    pub r_i_mm: f64,
    pub r_j_mm: f64,
    pub theta_i_deg: f64,
    pub theta_j_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Liquid {
    pub name: String,
    pub volume_nl: f64,
    #[serde(rename = "gamma_mN_per_m")]
    pub gamma_mn_per_m: f64,
}

/// Reads the configuration (found as [`crate::args::data_path`] finds data).
pub fn config(path: &Path) -> Result<Config> {
    let path = crate::args::data_path(path, "--config")?;
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("--config {}: cannot read", path.display()))?;
    toml::from_str(&text)
        .map_err(|e| anyhow::anyhow!("{}: {}", path.display(), e.to_string().trim_end()))
}
