//! Command-line definition (the "low" arguments, as typed) and their parsing into library
//! values: this is the only place where degrees become radians.

use crate::cmd::agglomerates::AgglomeratesArgs;
use crate::cmd::bench::BenchArgs;
use crate::cmd::bridge::BridgeArgs;
use crate::cmd::fit::FitArgs;
use crate::cmd::mix::MixArgs;
use crate::cmd::mix::RsdArgs;
use crate::cmd::models::ModelsArgs;
use crate::cmd::run::RunArgs;
use crate::cmd::rupture::RuptureArgs;
use crate::cmd::tabulate::TabulateArgs;
use crate::cmd::validate::ValidateArgs;
use anyhow::{bail, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use young_laplace::{Geometry, Short, Tolerances};

/// meniscus — liquid bridges between particles: Young–Laplace solutions, closed-form fits,
/// and wet DEM mixing.
///
/// Inputs are dimensionless by the harmonic radius r_ij = 2 r_i r_j / (r_i + r_j) (the
/// paper's Eq. 7; r_ij = 2 r_i for a wall): radii may be given in any length unit, volume and
/// separation in the same unit (volume in unit³), and results are reported dimensionless by
/// r_ij (F* = F / (γ r_ij)). Angles are in degrees.
#[derive(Parser, Debug)]
#[command(name = "meniscus", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// The main job on a built-in default: the paper's case (r_i = 2 r_j, θ_i = 0) solved,
    /// tabulated and plotted (F* against S, like the paper's Fig. 5), its regressions fitted
    /// (the paper's and better forms, with Fig. 5 and 6), the closed-form models compared
    /// with it, the Willett et al. (2000) validation (the paper's Fig. 7), and the first
    /// fraction of a second of wet mixing of a quick scene with those fits.
    #[command(allow_negative_numbers = true)]
    Run(RunArgs),
    /// One bridge state at a given separation: force, curvature, filling angles, neck.
    #[command(allow_negative_numbers = true)]
    Bridge(BridgeArgs),
    /// The rupture state of a constant-volume family: S_B, TF_i and the force there.
    #[command(allow_negative_numbers = true)]
    Rupture(RuptureArgs),
    /// A table of states over (Ψ, θ_i, θ_j, V, S/S_B), in parallel, as CSV.
    #[command(allow_negative_numbers = true)]
    Tabulate(TabulateArgs),
    /// Regression of the paper's Eqs. 15–17 on solver tables: tabulates (or reads a table),
    /// fits F*, S_B and TF_i, and writes a fits file with the coefficients, their 95 %
    /// intervals, the domain, the error figures and how it was made.
    #[command(allow_negative_numbers = true)]
    Fit(FitArgs),
    /// Benchmarks that print speed against error.
    #[command(allow_negative_numbers = true)]
    Bench(BenchArgs),
    /// Closed-form bridge models: list them, evaluate one at a point, compare them with the
    /// Young–Laplace solution.
    #[command(allow_negative_numbers = true)]
    Models(ModelsArgs),
    /// Validation against published experiments.
    #[command(allow_negative_numbers = true)]
    Validate(ValidateArgs),
    /// DEM mixing run of a scene (data/scenes/*.toml): fills and settles the vessel (cached),
    /// turns the impeller, samples the mixing index, writes CSV, PNG, VTK and checkpoints.
    /// Under `mpirun -np N` (a build with `--features mpi`) a scene, dry or wet, runs on N
    /// ranks, each a wedge about the axis; resume it on the same N.
    Mix(MixArgs),
    /// RSD against mixing time of several mixing runs in one plot (like the paper's Fig. 2).
    Rsd(RsdArgs),
    /// Agglomerates of mixing runs at their last checkpoint (read only: the runs' files
    /// are not touched): the particles joined by bridges, the heteroagglomerates of filler
    /// and additive (the paper's §4), and whether they gather just behind the blades.
    Agglomerates(AgglomeratesArgs),
}

/// The solver's tolerance, shared by every command that solves bridges.
#[derive(Args, Debug, Clone, Copy)]
pub struct SolverTolerance {
    /// Solver tolerance: the integrator's relative tolerance is 1/1000 of it, Newton's 1/100.
    /// At the default, over 1,000 random cases (Ψ 1–10 and walls, θ 0–75°, V 1e-5–0.3)
    /// against a solve at 1e-13, F* and H* came out within 5e-10, S_B within 5e-11 (relative)
    /// and TF_i within 1e-10 (absolute) (`cargo run --release -p young-laplace --example
    /// sweep`; `meniscus bench solver` for other tolerances). Range [1e-12, 1e-3].
    #[arg(
        id = "tolerance",
        long = "tolerance",
        value_name = "REL",
        default_value_t = 1e-8
    )]
    pub value: f64,
}

impl SolverTolerance {
    /// The default, 1e-8.
    pub const DEFAULT: Self = Self { value: 1e-8 };

    /// The solver's tolerances, checked against [1e-12, 1e-3].
    pub fn tolerances(self) -> Result<Tolerances> {
        let t = self.value;
        if !(1e-12..=1e-3).contains(&t) {
            bail!("--tolerance = {t} is outside the valid range [1e-12, 1e-3]");
        }
        Ok(Tolerances::for_accuracy(t))
    }
}

/// Radii of the paper's filler–additive pair by default (r_i = 2 r_j), shared by the commands
/// that grid or fit one pair.
#[derive(Args, Debug, Clone)]
pub struct PairRadii {
    /// Radii r_i,r_j in any one length unit (or r_i,wall); the default is the paper's
    /// filler–additive pair, r_i = 2 r_j.
    #[arg(
        id = "radii",
        long = "radii",
        allow_hyphen_values = true,
        value_name = "R_I,R_J|R_I,wall",
        default_value = "1.5,0.75"
    )]
    pub value: String,
}

impl PairRadii {
    /// The paper's pair.
    pub fn paper() -> Self {
        Self {
            value: "1.5,0.75".into(),
        }
    }
}

/// Particles, angles and tolerances shared by the solver commands.
#[derive(Args, Debug, Clone)]
pub struct PairArgs {
    /// Radii r_i,r_j in any one length unit, or r_i,wall for a sphere against a flat wall.
    #[arg(long, allow_hyphen_values = true, value_name = "R_I,R_J|R_I,wall")]
    pub radii: String,
    /// Contact angles θ_i,θ_j [deg], each in [0, 90).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "DEG,DEG",
        default_value = "0,0"
    )]
    pub theta: String,
    #[command(flatten)]
    pub tolerance: SolverTolerance,
    /// Surface tension γ [N/m]; with it the dimensional force F = F* γ r_ij is reported too.
    #[arg(long, value_name = "N/m")]
    pub gamma: Option<f64>,
    /// Length unit of radii, volume and separation, for the dimensional force with --gamma.
    #[arg(long, value_enum, default_value_t = LengthUnit::M)]
    pub unit: LengthUnit,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// A length unit.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum LengthUnit {
    /// metre
    M,
    /// millimetre
    Mm,
    /// micrometre
    Um,
    /// nanometre
    Nm,
}

impl LengthUnit {
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::M => 1.0,
            LengthUnit::Mm => 1e-3,
            LengthUnit::Um => 1e-6,
            LengthUnit::Nm => 1e-9,
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum BranchArg {
    Stable,
    Unstable,
}

/// Parses one number, naming the option in errors.
/// `--threads`: 0 (all cores) to 256; more threads than that only cost memory and time.
pub(crate) fn threads(s: &str) -> std::result::Result<usize, String> {
    let n: usize = s
        .parse()
        .map_err(|_| format!("'{s}' is not a whole number"))?;
    if n > 256 {
        return Err(format!(
            "{n} is outside the valid range [0, 256] (0: all cores)"
        ));
    }
    Ok(n)
}

/// `--profile`: 2 to 100,000 points.
pub(crate) fn profile_points(s: &str) -> std::result::Result<usize, String> {
    let n: usize = s
        .parse()
        .map_err(|_| format!("'{s}' is not a whole number"))?;
    if !(2..=100_000).contains(&n) {
        return Err(format!(
            "{n} is outside the valid range [2, 100000] (points)"
        ));
    }
    Ok(n)
}

/// A default data path: as given when it exists (relative to the working directory), else
/// the same path in the workspace this binary was built from; when neither exists, an error
/// that names both and the flag that sets it.
pub fn data_path(path: &std::path::Path, flag: &str) -> Result<PathBuf> {
    if path.exists() {
        return Ok(path.to_path_buf());
    }
    let workspace = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let built = workspace.join(path);
    if built.exists() {
        return Ok(built);
    }
    bail!(
        "{} not found (here or in the workspace {} the binary was built from): give it with {flag}",
        path.display(),
        workspace.display()
    )
}

/// V = v/r_ij³ from `--volume` in the user's length unit; the error names both.
pub fn volume(v: f64, geom: &Geometry) -> Result<f64> {
    let r3 = geom.r_ij.powi(3);
    young_laplace::geometry::check_volume(v / r3).map_err(|_| {
        anyhow::anyhow!(
            "--volume: v = {} (your length unit cubed), i.e. V = v/r_ij^3 = {} with r_ij = {}, is \
             outside the valid range [1e-12, 10] of V",
            Short(v),
            Short(v / r3),
            Short(geom.r_ij)
        )
    })
}

/// S = s/r_ij from `--separation` in the user's length unit; the error names both.
pub fn separation(s: f64, geom: &Geometry) -> Result<f64> {
    young_laplace::geometry::check_separation(s / geom.r_ij).map_err(|_| {
        anyhow::anyhow!(
            "--separation: s = {} (your length unit) is outside the valid range [0, inf)",
            Short(s)
        )
    })
}

/// A solver error in the user's length unit where it names a separation.
pub fn in_unit(e: young_laplace::SolveError, r_ij: f64) -> anyhow::Error {
    match e {
        young_laplace::SolveError::NoBridge { s, s_rupture } => anyhow::anyhow!(
            "no bridge: s = {} exceeds the rupture distance s_B = {} of this volume (in your \
             length unit; by r_ij = {}: S = {}, S_B = {})",
            Short(s * r_ij),
            Short(s_rupture * r_ij),
            Short(r_ij),
            Short(s),
            Short(s_rupture)
        ),
        e => e.into(),
    }
}

/// An angle given in degrees, checked against [0, 90) and converted to radians.
fn radians(name: &str, deg: f64) -> Result<f64> {
    if !(deg.is_finite() && (0.0..90.0).contains(&deg)) {
        bail!("{name} = {deg} deg is outside the valid range [0, 90) deg");
    }
    Ok(deg.to_radians())
}

/// The geometry from radii and contact angles [deg].
pub fn geometry(
    r_i: f64,
    r_j: Option<f64>,
    theta_i_deg: f64,
    theta_j_deg: f64,
) -> Result<Geometry> {
    let theta_i = radians("theta_i", theta_i_deg)?;
    let theta_j = radians("theta_j", theta_j_deg)?;
    Ok(match r_j {
        Some(r_j) => Geometry::spheres(r_i, r_j, theta_i, theta_j)?,
        None => Geometry::sphere_wall(r_i, theta_i, theta_j)?,
    })
}

impl PairArgs {
    /// The geometry these arguments describe.
    pub fn geometry(&self) -> Result<Geometry> {
        let (r_i, r_j) = crate::grammar::radii(&self.radii)?;
        let (ti, tj) = crate::grammar::angles(&self.theta)?;
        geometry(r_i, r_j, ti, tj)
    }

    /// F [N] from F*, when --gamma was given.
    pub fn force_newton(&self, geom: &Geometry, f_star: f64) -> Result<Option<f64>> {
        match self.gamma {
            None => Ok(None),
            Some(g) if g.is_finite() && g > 0.0 => {
                Ok(Some(f_star * g * geom.r_ij * self.unit.metres()))
            }
            Some(g) => bail!("--gamma = {g} is outside the valid range (0, inf) N/m"),
        }
    }
}
