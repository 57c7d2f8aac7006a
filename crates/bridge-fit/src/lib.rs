/*!
Regression of liquid-bridge forms on Young–Laplace tables (paper §3.2): weighted nonlinear
least squares with analytic Jacobians, staged linear starts, and the goodness-of-fit figures
that go into a fits file.

Data flow: a solver table ([`young_laplace::tabulate::Row`], in memory or read back from its
CSV by [`data::read_table`]) becomes [`data::Point`]s for one target (F*, S_B or TF_i); a form
implementing [`bridge_models::paper::Regression`] (its evaluation and gradient live in
`bridge-models`, the DEM's only bridge dependency) gets a start from [`start`] (no hand-picked
numbers) and is fitted by [`fit::fit`]: argmin's Gauss–Newton with a backtracking line search
on the problem of [`problem`], with convergence checked here (a stalled Gauss–Newton can
report success), then [`fit::Stats`]: RMSE, max error, R², 95 % confidence intervals, and why
the optimiser stopped. [`report`] scores forms on other points, finds the domain a table
spans and checks a tabulated model between its nodes.

Residuals are relative for F* and S_B (they span decades) and absolute for TF_i.
*/
#![warn(missing_docs)]

pub mod data;
pub mod fit;
pub mod problem;
pub mod report;
pub mod start;

pub use data::{read_table, FitError, Point, Target};
pub use fit::{fit, Fit, Stats};
pub use problem::ResidualKind;
