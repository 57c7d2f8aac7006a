//! Fitting data: the rows of a solver table turned into points of one target.

use bridge_models::paper::Inputs;
use std::path::{Path, PathBuf};
use thiserror::Error;
use young_laplace::tabulate::Row;

/// Why a fit could not be made.
#[derive(Debug, Error)]
pub enum FitError {
    /// The table file could not be read or parsed.
    #[error("{path}: {message}")]
    Table {
        /// The file.
        path: PathBuf,
        /// What is wrong (the CSV reader's message names the line and the field).
        message: String,
    },
    /// A value of the table is not a finite number where one is needed.
    #[error("{what}: row {row} has {column} = {value}, not a finite number")]
    NotFinite {
        /// The table (file name or "the table").
        what: String,
        /// Row number (1 = the first data row).
        row: usize,
        /// Column.
        column: &'static str,
        /// The value found.
        value: f64,
    },
    /// Fewer points than the form has coefficients.
    #[error("{target}: {points} solved points for {params} coefficients; the fit needs more points than coefficients")]
    TooFewPoints {
        /// What is fitted.
        target: &'static str,
        /// Usable points.
        points: usize,
        /// Coefficients of the form.
        params: usize,
    },
    /// The normal equations are singular: the data do not determine a coefficient.
    #[error("{target}: the data do not determine coefficient {name} (singular normal equations: it trades off with the others; widen the domain in theta_j or V)")]
    Singular {
        /// What is fitted.
        target: &'static str,
        /// The coefficient with the largest share of the null direction.
        name: String,
    },
    /// The optimiser stopped without reaching a stationary point.
    #[error("{target}: the fit did not converge ({why})")]
    NotConverged {
        /// What is fitted.
        target: &'static str,
        /// Why.
        why: String,
    },
}

/// What a fit reproduces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// F* at (θ_j, V, S): one point per solved row.
    Force,
    /// S_B at (θ_j, V): one point per family.
    Rupture,
    /// TF_i at (θ_j, V): one point per family.
    Transfer,
}

impl Target {
    /// The quantity's name, as in the table.
    pub fn name(self) -> &'static str {
        match self {
            Self::Force => "F_star",
            Self::Rupture => "S_B",
            Self::Transfer => "TF_i",
        }
    }
}

/// One data point: where (θ_j [rad], V, S) and the solver's value there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Inputs of the form.
    pub x: Inputs,
    /// The solver's value.
    pub y: f64,
}

/// Reads a table written by `meniscus tabulate` (or `meniscus fit`).
///
/// # Errors
/// [`FitError::Table`] naming the file, and the line and field where the CSV is malformed
/// or a column is missing.
pub fn read_table(path: &Path) -> Result<Vec<Row>, FitError> {
    let err = |message: String| FitError::Table {
        path: path.into(),
        message,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| err(e.to_string()))?;
    reader
        .deserialize()
        .map(|r| r.map_err(|e: csv::Error| err(e.to_string())))
        .collect()
}

/// The points of `target` in `rows` (only solved rows; each family once for S_B and TF_i,
/// families being consecutive rows of one (θ_j, V)). `what` names the table in errors.
///
/// # Errors
/// [`FitError::NotFinite`] for a solved row whose needed value is NaN or infinite.
pub fn points(rows: &[Row], target: Target, what: &str) -> Result<Vec<Point>, FitError> {
    let mut out: Vec<Point> = Vec::new();
    for (k, r) in rows.iter().enumerate() {
        if !r.status.is_ok() {
            continue;
        }
        let finite = |column: &'static str, v: Option<f64>| match v {
            Some(v) if v.is_finite() => Ok(v),
            v => Err(FitError::NotFinite {
                what: what.into(),
                row: k + 1,
                column,
                value: v.unwrap_or(f64::NAN),
            }),
        };
        let theta_j = finite("theta_j_deg", Some(r.theta_j_deg))?.to_radians();
        let v = finite("V", Some(r.v))?;
        let (s, y) = match target {
            Target::Force => (finite("S", r.s)?, finite("F_star", r.f_star)?),
            Target::Rupture => (0.0, finite("S_B", r.s_rupture)?),
            Target::Transfer => (0.0, finite("TF_i", r.transfer_ratio_i)?),
        };
        let p = Point {
            x: Inputs { theta_j, v, s },
            y,
        };
        let same_family = |q: &Point| q.x.theta_j == theta_j && q.x.v == v;
        if target == Target::Force || !out.last().is_some_and(same_family) {
            out.push(p);
        }
    }
    Ok(out)
}

/// Splits points into a training part and a held-out part between its grid nodes: with the
/// distinct θ_j and V of the points sorted, a point is held out when the index of its θ_j or
/// of its V is odd (so the held-out states lie between the training nodes in both).
pub fn split_held_out(points: &[Point]) -> (Vec<Point>, Vec<Point>) {
    let index = |vals: &[f64], x: f64| vals.iter().position(|v| *v == x).unwrap_or(0);
    let mut thetas: Vec<f64> = points.iter().map(|p| p.x.theta_j).collect();
    let mut volumes: Vec<f64> = points.iter().map(|p| p.x.v).collect();
    for v in [&mut thetas, &mut volumes] {
        v.sort_by(f64::total_cmp);
        v.dedup();
    }
    points
        .iter()
        .partition(|p| index(&thetas, p.x.theta_j) % 2 == 0 && index(&volumes, p.x.v) % 2 == 0)
}
