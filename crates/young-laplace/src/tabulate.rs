//! Tables of bridge states over grids of geometry, volume and separation, in parallel.
//!
//! One *family* is a (geometry, V) pair: it is traced once to its fold (S_B, TF_i), then its
//! states at the requested fractions of S_B are read off the stable branch. Families run in
//! parallel on rayon's pool; rows come back in the order of the families and fractions given,
//! whatever the thread count. A family that fails yields rows whose `status` says why; the
//! table goes on.

use crate::family::Bridge;
use crate::geometry::Geometry;
use crate::state::{Branch, Tolerances};
use crate::SolveError;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Receives progress of a long tabulation; the default methods do nothing.
pub trait Observer: Sync {
    /// One family (all its rows) is finished.
    fn family_done(&self) {}
}

/// The observer that ignores everything.
pub struct Silent;
impl Observer for Silent {}

/// One row of a table: a state on the stable branch of one family.
///
/// Column names are those of the CSV; lengths are dimensionless by r_ij, volume by r_ij³,
/// force by γ r_ij (Eq. 7); angles in degrees where the name says `_deg`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Size ratio Ψ = r_i / r_j (0 for a wall).
    pub psi: f64,
    /// R_i = r_i / r_ij.
    #[serde(rename = "R_i")]
    pub r_i: f64,
    /// R_j = r_j / r_ij (empty for a wall).
    #[serde(rename = "R_j")]
    pub r_j: Option<f64>,
    /// θ_i [deg].
    pub theta_i_deg: f64,
    /// θ_j [deg].
    pub theta_j_deg: f64,
    /// V = v / r_ij³.
    #[serde(rename = "V")]
    pub v: f64,
    /// S / S_B asked for.
    pub s_fraction: f64,
    /// S = s / r_ij.
    #[serde(rename = "S")]
    pub s: Option<f64>,
    /// Rupture distance S_B of the family.
    #[serde(rename = "S_B")]
    pub s_rupture: Option<f64>,
    /// F* = F / (γ r_ij) (Eq. 14b at the contact line on i).
    #[serde(rename = "F_star")]
    pub f_star: Option<f64>,
    /// F* at the neck (Eq. 14a).
    #[serde(rename = "F_star_neck")]
    pub f_star_neck: Option<f64>,
    /// H* (Eq. 6).
    #[serde(rename = "H_star")]
    pub h_star: Option<f64>,
    /// β_i [deg].
    pub beta_i_deg: Option<f64>,
    /// β_j [deg] (empty for a wall).
    pub beta_j_deg: Option<f64>,
    /// Neck radius Y_min.
    pub y_neck: Option<f64>,
    /// Neck position X.
    pub x_neck: Option<f64>,
    /// The family's transfer ratio TF_i at rupture.
    #[serde(rename = "TF_i")]
    pub transfer_ratio_i: Option<f64>,
    /// `ok`, or why this row has no numbers.
    pub status: Status,
}

/// Whether a row was solved; in the CSV, `ok` or the reason it was not.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(from = "String", into = "String")]
pub enum Status {
    /// The row holds a solved state.
    Ok,
    /// The row has no numbers, for the reason given (the solver's error).
    Failed(String),
}

impl Status {
    /// Whether the row was solved.
    pub fn is_ok(&self) -> bool {
        matches!(self, Self::Ok)
    }
}

impl From<String> for Status {
    fn from(s: String) -> Self {
        if s == "ok" {
            Self::Ok
        } else {
            Self::Failed(s)
        }
    }
}

impl From<Status> for String {
    fn from(s: Status) -> Self {
        match s {
            Status::Ok => "ok".into(),
            Status::Failed(why) => why,
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Ok => "ok",
            Self::Failed(why) => why,
        })
    }
}

/// One family of a table: a geometry and a volume.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// Geometry.
    pub geom: Geometry,
    /// Size ratio Ψ = r_i/r_j as the user gave it (0 for a wall).
    pub psi: f64,
    /// Contact angles (θ_i, θ_j) [deg] as the user gave them (the row labels; the geometry
    /// holds them in radians).
    pub theta_deg: (f64, f64),
    /// Volume V.
    pub volume: f64,
}

fn empty_row(case: &Case, fraction: f64, status: Status) -> Row {
    Row {
        psi: case.psi,
        r_i: case.geom.r_i,
        r_j: case.geom.r_j(),
        theta_i_deg: case.theta_deg.0,
        theta_j_deg: case.theta_deg.1,
        v: case.volume,
        s_fraction: fraction,
        s: None,
        s_rupture: None,
        f_star: None,
        f_star_neck: None,
        h_star: None,
        beta_i_deg: None,
        beta_j_deg: None,
        y_neck: None,
        x_neck: None,
        transfer_ratio_i: None,
        status,
    }
}

/// The rows of one family, in the order of `fractions`.
pub fn family_rows(case: &Case, fractions: &[f64], tol: Tolerances) -> Vec<Row> {
    let traced = Bridge::new(case.geom, case.volume, tol)
        .and_then(|b| b.family())
        .and_then(|f| f.rupture().map(|r| (f, r)));
    let (fam, rup) = match traced {
        Ok(x) => x,
        Err(e) => {
            return fractions
                .iter()
                .map(|&f| empty_row(case, f, Status::Failed(e.to_string())))
                .collect()
        }
    };
    fractions
        .iter()
        .map(|&frac| {
            let state = if !(0.0..=1.0).contains(&frac) {
                Err(SolveError::InvalidInput {
                    name: "S fraction",
                    value: frac,
                    range: "[0, 1] (of S_B)",
                })
            } else if frac == 1.0 {
                Ok(rup.state.clone())
            } else {
                fam.state(frac * rup.s_rupture, Branch::Stable)
            };
            match state {
                Ok(st) => Row {
                    s: Some(st.s),
                    s_rupture: Some(rup.s_rupture),
                    f_star: Some(st.f_star),
                    f_star_neck: Some(st.f_star_neck),
                    h_star: Some(st.h_star),
                    beta_i_deg: Some(st.beta_i.to_degrees()),
                    beta_j_deg: st.beta_j.map(f64::to_degrees),
                    y_neck: Some(st.y_neck),
                    x_neck: Some(st.x_neck),
                    transfer_ratio_i: Some(rup.transfer_ratio_i),
                    ..empty_row(case, frac, Status::Ok)
                },
                Err(e) => empty_row(case, frac, Status::Failed(e.to_string())),
            }
        })
        .collect()
}

/// Tabulates every case at every fraction of its S_B, in parallel (rayon), rows in the order
/// of `cases` then `fractions`.
pub fn tabulate(
    cases: &[Case],
    fractions: &[f64],
    tol: Tolerances,
    observer: &dyn Observer,
) -> Vec<Row> {
    cases
        .par_iter()
        .map(|c| {
            let rows = family_rows(c, fractions, tol);
            observer.family_done();
            rows
        })
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_keep_their_order_and_report_failures() {
        let g = Geometry::spheres(1.5, 0.75, 0.0, 0.0).unwrap();
        let cases = [
            Case {
                geom: g,
                psi: 2.0,
                theta_deg: (0.0, 0.0),
                volume: 1e-3,
            },
            Case {
                geom: g,
                psi: 2.0,
                theta_deg: (0.0, 0.0),
                volume: 1e-2,
            },
        ];
        let rows = tabulate(&cases, &[0.0, 0.5, 1.5], Tolerances::default(), &Silent);
        assert_eq!(rows.len(), 6);
        assert_eq!(
            rows.iter().map(|r| r.v).collect::<Vec<_>>(),
            vec![1e-3, 1e-3, 1e-3, 1e-2, 1e-2, 1e-2]
        );
        // a fraction beyond S_B is refused by name, the rest is computed
        assert!(rows[2].status.to_string().contains("S fraction") && rows[2].f_star.is_none());
        assert_eq!(rows[1].status, Status::Ok);
        // S = fraction × S_B (the state is solved at that separation, to the corrector's
        // tolerance 1e-9 on the gap mismatch (S_shot − S)/V^⅓)
        let r = &rows[1];
        assert!((r.s.unwrap() - 0.5 * r.s_rupture.unwrap()).abs() < 1e-9 * 1e-3f64.cbrt());
    }

    /// Bit-identical rows on 1 and 2 threads: each family is solved by one thread and rows are
    /// collected in input order, so nothing depends on the schedule.
    #[test]
    fn rows_do_not_depend_on_the_thread_count() {
        let cases: Vec<Case> = [0.0, 20.0, 40.0f64]
            .iter()
            .flat_map(|&tj| {
                let geom = Geometry::spheres(2.0, 1.0, 0.0, tj.to_radians()).unwrap();
                [1e-3, 1e-2].map(|volume| Case {
                    geom,
                    psi: 2.0,
                    theta_deg: (0.0, tj),
                    volume,
                })
            })
            .collect();
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| tabulate(&cases, &[0.0, 0.3, 0.9], Tolerances::default(), &Silent))
        };
        assert_eq!(run(1), run(2));
    }
}
