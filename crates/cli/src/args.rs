//! Command-line definition (the "low" arguments, as typed) and their parsing into library
//! values: this is the only place where degrees become radians.

use anyhow::{bail, Context, Result};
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
    Mix(MixArgs),
    /// RSD against mixing time of several mixing runs in one plot (like the paper's Fig. 2).
    Rsd(RsdArgs),
    /// Agglomerates of mixing runs at their last checkpoint (read only: the runs' files
    /// are not touched): the particles joined by bridges, the heteroagglomerates of filler
    /// and additive (the paper's §4), and whether they gather just behind the blades.
    Agglomerates(AgglomeratesArgs),
}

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

#[derive(Args, Debug)]
pub struct RsdArgs {
    /// Run folders of `meniscus mix` (each with its mixing.csv); the folder name labels the
    /// curve.
    #[arg(required = true, value_name = "DIR")]
    pub runs: Vec<PathBuf>,
    /// The PNG to write (SVG beside it); with wet runs also NAME-liquid.png, the additive's
    /// share of the liquid [%] against t.
    #[arg(long, value_name = "FILE", default_value = "rsd.png")]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct MixArgs {
    /// The scene file (TOML; see data/scenes/). A run keeps a copy in its folder
    /// (scene.toml), so `--resume DIR` needs none; given with `--resume`, it must be the run's
    /// own scene.
    #[arg(long, value_name = "FILE", required_unless_present = "resume")]
    pub scene: Option<PathBuf>,
    /// Output folder: mixing.csv (t_s, RSD, RSD_r, kinetic_energy_J, contacts,
    /// max_overlap_rel and mean_overlap_rel at the sample, peak_overlap_rel over the steps
    /// since the last sample; overlaps relative to the smaller radius; then when and where
    /// that peak was: peak_t_s, peak_z_mm above the floor, peak_r_mm from the axis,
    /// peak_blade_angle_deg ahead of the blade behind it in the sense of rotation,
    /// peak_smaller_radius_mm of the pair), rsd.png, vtk/,
    /// checkpoint.bin; wet scenes add liquid.csv (the shares of the liquid on each species'
    /// films and in bridges, bridges and wall bridges, total_liquid_m3, mean_bridge_force_N,
    /// max_bridge_force_N, and each species' share with its bridges split by their transfer
    /// ratios; a row at each sample and one after the first step),
    /// liquid.png and bridges.png. The settled bed is cached beside it in settled/.
    #[arg(long, value_name = "DIR", required_unless_present = "resume")]
    pub out: Option<PathBuf>,
    /// Continue the run in this folder from its last checkpoint.
    #[arg(long, value_name = "DIR", conflicts_with = "out")]
    pub resume: Option<PathBuf>,
    /// Stop after this much simulated mixing time [s] in this invocation (the run resumes
    /// from its checkpoint later); default: to the scene's end.
    #[arg(long, value_name = "S")]
    pub for_s: Option<f64>,
    /// Worker threads (0: all cores), at most 256.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = threads)]
    pub threads: usize,
    /// Run even where a pair's bridge model does not cover the bridges the scene can form
    /// (contact angles, size ratio, volumes from Eqs. 18–19 and the loading): each such pair
    /// is named with the model's range and the scene's volumes, as a warning instead of an
    /// error. At the end the volumes the run's bridges formed with are reported either way.
    #[arg(long)]
    pub allow_extrapolation: bool,
}

#[derive(Args, Debug)]
pub struct ModelsArgs {
    #[command(subcommand)]
    pub what: ModelsWhat,
}

#[derive(Subcommand, Debug)]
pub enum ModelsWhat {
    /// Every model: name, reference, validity range.
    List,
    /// One model at one point: F*, S_B and TF_i (null where the model has none).
    Eval(ModelsEvalArgs),
    /// Every applicable model against the Young–Laplace solution over S ∈ [0, S_B], with a
    /// CSV, a plot and per-model error maps.
    #[command(allow_negative_numbers = true)]
    Compare(ModelsCompareArgs),
    /// Speed against error of every model that covers a pair: cost per call (ns, one thread)
    /// and max and RMS error of F* against the solver over a domain, as CSV and a log-log
    /// plot with the Pareto front marked.
    #[command(allow_negative_numbers = true)]
    Pareto(ModelsParetoArgs),
}

#[derive(Args, Debug)]
pub struct ModelsParetoArgs {
    /// Radii r_i,r_j in any one length unit (or r_i,wall).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "R_I,R_J|R_I,wall",
        default_value = "1.5,0.75"
    )]
    pub radii: String,
    /// Contact angle θ_i [deg].
    #[arg(long, value_name = "DEG", default_value_t = 0.0)]
    pub theta_i: f64,
    /// Range of θ_j [deg] the error is measured over, `A:B`.
    #[arg(long, value_name = "A:B", default_value = "0:60")]
    pub theta_j: String,
    /// Range of V = v/r_ij³ (log-uniform draws), `A:B`.
    #[arg(long, value_name = "A:B", default_value = "1e-3:0.3")]
    pub volumes: String,
    /// Largest S/S_B of the draws (uniform from 0).
    #[arg(long, value_name = "FRACTION", default_value_t = 0.95)]
    pub max_fraction: f64,
    /// Seeded random states solved as the reference (at accuracy 1e-10).
    #[arg(long, value_name = "N", default_value_t = 300)]
    pub points: usize,
    /// Fits files to include besides the built-in models (default: every *.toml in the
    /// repository's fits/, found from any folder).
    #[arg(long, value_name = "FILE.toml", num_args = 1..)]
    pub fits: Option<Vec<PathBuf>>,
    /// Output folder: pareto.csv and pareto.png.
    #[arg(long, value_name = "DIR", default_value = "pareto")]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct ModelsEvalArgs {
    /// A built-in model (see `meniscus models list`) or a fits file (path ending in .toml).
    #[arg(long, value_name = "NAME|FILE.toml")]
    pub model: String,
    #[command(flatten)]
    pub pair: PairArgs,
    /// Liquid volume v [unit³], > 0.
    #[arg(long, value_name = "UNIT^3")]
    pub volume: f64,
    /// Separation s between the particle surfaces [unit], ≥ 0.
    #[arg(long, value_name = "UNIT", default_value_t = 0.0)]
    pub separation: f64,
    /// Outside the model's validity range: fail (exit 2) instead of warning on stderr.
    #[arg(long)]
    pub strict: bool,
}

#[derive(Args, Debug)]
pub struct ModelsCompareArgs {
    #[command(flatten)]
    pub pair: PairArgs,
    /// Liquid volume v [unit³], > 0.
    #[arg(long, value_name = "UNIT^3")]
    pub volume: f64,
    /// Separations compared, evenly spaced over [0, S_B] of the Young–Laplace family.
    #[arg(long, value_name = "N", default_value_t = 41)]
    pub points: usize,
    /// Output folder: compare.csv, compare.png, error_map_<model>.png.
    #[arg(long, value_name = "DIR", default_value = "out/compare")]
    pub out: PathBuf,
    /// Also include models outside their validity range (marked in the table).
    #[arg(long)]
    pub all: bool,
    /// Skip the error maps over (V, S/S_B, θ).
    #[arg(long)]
    pub no_maps: bool,
}

#[derive(Args, Debug)]
pub struct ValidateArgs {
    #[command(subcommand)]
    pub what: ValidateWhat,
}

#[derive(Subcommand, Debug)]
pub enum ValidateWhat {
    /// Willett et al. (2000), the paper's Fig. 7: F(s) in mN from contact to rupture for the
    /// Young–Laplace solver and every model, with the configuration in data/willett2000/.
    Willett(ValidateWillettArgs),
    /// The same experiment through the DEM: two particles joined by the bridge, pulled apart
    /// quasi-statically through the mixer's code path (System + liquid), the bridge force
    /// recorded against separation beside the model it used and the solver.
    #[command(allow_negative_numbers = true)]
    DemWillett(ValidateDemWillettArgs),
}

#[derive(Args, Debug)]
pub struct ValidateDemWillettArgs {
    /// The experiment's configuration (TOML, with its source).
    #[arg(
        long,
        value_name = "FILE",
        default_value = "data/willett2000/config.toml"
    )]
    pub config: PathBuf,
    /// The bridge model the DEM uses: a built-in name or a fits file.
    #[arg(
        long,
        value_name = "NAME|FILE.toml",
        default_value = "fits/paper-case-best.toml"
    )]
    pub model: String,
    /// Pulling speed of the particles apart [mm/s] (kinematic: the bridge models are static).
    #[arg(long, value_name = "MM/S", default_value_t = 10.0)]
    pub speed_mm_s: f64,
    /// DEM time step [s].
    #[arg(long, value_name = "S", default_value_t = 1e-6)]
    pub dt: f64,
    /// Samples recorded from contact to rupture.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub points: usize,
    /// Output folder: dem-willett.csv (s_mm, F_dem_mN, F_model_mN, F_yl_mN) and dem-willett.png.
    #[arg(long, value_name = "DIR", default_value = "out/dem-willett")]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct ValidateWillettArgs {
    /// The experiment's configuration (TOML, with its source).
    #[arg(
        long,
        value_name = "FILE",
        default_value = "data/willett2000/config.toml"
    )]
    pub config: PathBuf,
    /// Fits files to include besides the built-in models (every *.toml in the folder).
    #[arg(long, value_name = "DIR", default_value = "fits")]
    pub fits: PathBuf,
    /// Measured forces to report errors against: CSV with columns s_<unit>,F_<unit>
    /// (s in m, mm or um; F in N, mN or uN).
    #[arg(long, value_name = "FILE")]
    pub measured: Option<PathBuf>,
    /// Separations computed, evenly spaced from contact to the solver's rupture distance.
    #[arg(long, value_name = "N", default_value_t = 61)]
    pub points: usize,
    /// Output folder: willett.csv and willett.png.
    #[arg(long, value_name = "DIR", default_value = "out/willett")]
    pub out: PathBuf,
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
    /// Solver tolerance: the integrator's relative tolerance is 1/1000 of it, Newton's 1/100.
    /// At the default, over 1,000 random cases (Ψ 1–10 and walls, θ 0–75°, V 1e-5–0.3)
    /// against a solve at 1e-13, F* and H* came out within 5e-10, S_B within 5e-11 (relative)
    /// and TF_i within 1e-10 (absolute) (`cargo run --release -p young-laplace --example
    /// sweep`; `meniscus bench solver` for other tolerances). Range [1e-12, 1e-3].
    #[arg(long, value_name = "REL", default_value_t = 1e-8)]
    pub tolerance: f64,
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

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum BranchArg {
    Stable,
    Unstable,
}

#[derive(Args, Debug)]
pub struct RuptureArgs {
    #[command(flatten)]
    pub pair: PairArgs,
    /// Liquid volume v [unit³], > 0.
    #[arg(long, value_name = "UNIT^3")]
    pub volume: f64,
}

#[derive(Args, Debug)]
pub struct TabulateArgs {
    /// Radii r_i,r_j in any one length unit (or r_i,wall); ignored with --psi.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "R_I,R_J|R_I,wall",
        default_value = "1.5,0.75"
    )]
    pub radii: String,
    /// Size ratios Ψ = r_i/r_j to grid over instead of --radii (list or range, see --volumes).
    #[arg(long, value_name = "LIST")]
    pub psi: Option<String>,
    /// Contact angles θ_i [deg] (list or range).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "0"
    )]
    pub theta_i: String,
    /// Contact angles θ_j [deg] (list or range).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "0"
    )]
    pub theta_j: String,
    /// Volumes V = v/r_ij³: a list `1e-4,1e-3` or a range `A:B:N` (N evenly spaced) or
    /// `A:B:Nlog` (N log-spaced).
    #[arg(long, allow_hyphen_values = true, value_name = "LIST")]
    pub volumes: String,
    /// Separations as fractions of each family's S_B, in [0, 1] (list or range).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "0,0.25,0.5,0.75,0.9,1"
    )]
    pub s_fractions: String,
    /// Solver tolerance (as for `bridge`).
    #[arg(long, value_name = "REL", default_value_t = 1e-8)]
    pub tolerance: f64,
    /// Output CSV; a JSON file beside it (same name, .json) records the columns' units and the run.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Worker threads (0: all cores), at most 256.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = threads)]
    pub threads: usize,
}

#[derive(Args, Debug, Clone)]
pub struct FitArgs {
    /// Radii r_i,r_j in any one length unit (or r_i,wall); the default is the paper's
    /// filler–additive pair, r_i = 2 r_j.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "R_I,R_J|R_I,wall",
        default_value = "1.5,0.75"
    )]
    pub radii: String,
    /// Contact angle θ_i [deg] of particle i (one value: the forms take θ_j only).
    #[arg(long, value_name = "DEG", default_value_t = 0.0)]
    pub theta_i: f64,
    /// Contact angles θ_j [deg] to tabulate (list or range `A:B:N`), each in [0, 90).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "0:60:13"
    )]
    pub theta_j: String,
    /// Volumes V = v/r_ij³ to tabulate (list, `A:B:N` or `A:B:Nlog`). The default covers the
    /// paper's filler–additive bridges: Eqs. 18–19 with Table 1's radii and 5 wt % water on
    /// the filler give V = 0.05 (r_j/(r_i + r_j) in Eq. 18) to 0.23 (r_i/(r_i + r_j)) for a
    /// fresh film and a dry additive, up to 0.25 with a loaded additive, falling as the filler's
    /// film is shared out; 1e-3–0.3 keeps a decade of margin below.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LIST",
        default_value = "1e-3:0.3:12log"
    )]
    pub volumes: String,
    /// Separations as fractions of each family's S_B (list or range), in [0, 1]; default
    /// `0:0.95:20` for the regressions, `0:1:21` for the table (interpolated in √(1 − S/S_B)
    /// up to the rupture distance).
    #[arg(long, allow_hyphen_values = true, value_name = "LIST")]
    pub s_fractions: Option<String>,
    /// Solver tolerance (as for `bridge`).
    #[arg(long, value_name = "REL", default_value_t = 1e-8)]
    pub tolerance: f64,
    /// Fit this table (written by `meniscus tabulate` or `meniscus fit`) instead of
    /// tabulating; the geometry options are then ignored.
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
    /// Fit what this wet scene's bridges between its two species need, in place of --radii,
    /// --theta-i, --theta-j and --volumes: its radii (the larger particle is i), the larger
    /// species' angle as θ_i, θ_j from 10° below to 10° above the smaller species' angle (9
    /// values, within [0, 89]), and V from a tenth of the least to 1.5 times the largest
    /// volume Eqs. 18–19 give with its loading (12 log-spaced values; `meniscus mix` reports
    /// the volumes a run really formed with).
    #[arg(
        long,
        value_name = "SCENE.toml",
        conflicts_with_all = ["table", "radii", "theta_i", "theta_j", "volumes"]
    )]
    pub for_scene: Option<PathBuf>,
    /// The model: `paper` (Eqs. 15–17), `poly` (link-polynomials in θ_j, ln V and S/V^⅓, far
    /// more accurate; crates/bridge-models/src/poly.rs) or `table` (the solver table itself,
    /// interpolated: crates/bridge-models/src/table.rs; checked against the solver between
    /// its nodes).
    #[arg(long, value_name = "FORM", default_value = "paper")]
    pub form: String,
    /// The fits file to write (TOML); the table goes beside it as NAME.table.csv.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Also write the paper's Fig. 5 (F* against S at the smallest and largest θ_j, solver
    /// nodes and the fitted curves, several V) and Fig. 6 (S_B and TF_i against V, several θ_j),
    /// each with the published coefficients beside the fit, as PNG and SVG files in this folder.
    #[arg(long, value_name = "DIR")]
    pub figures: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct RunArgs {
    /// Output folder for tables and plots.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Simulated seconds of wet mixing of data/scenes/quick-wet-108rpm-theta60.toml [s], with
    /// the filler–additive bridges from the fits this run makes (DIR/fits/), after the bed is
    /// filled and settled once (3.5–5.5 minutes on two cores, cached in DIR/mix/settled/);
    /// the run continues with `meniscus mix --resume DIR/mix/quick-wet-108rpm-theta60`.
    /// 0 skips it.
    #[arg(long, value_name = "S", default_value_t = 0.25)]
    pub mix_s: f64,
}

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchWhat,
}

#[derive(Subcommand, Debug)]
pub enum BenchWhat {
    /// Time per state and per S_B against the errors in F*, S_B, TF_i, for a spread of
    /// tolerances, with the paper's own procedure as the baseline.
    Solver(BenchSolverArgs),
    /// Nanoseconds per force (and rupture) call of every closed-form model.
    Models(BenchModelsArgs),
    /// The stirred-bed benchmark shared with LIGGGHTS (../shared/peers/liggghts): 20,000
    /// beads, the vessel and blade, dt = 1e-6 s; particle-steps per second on 1 and 2 threads.
    #[command(allow_negative_numbers = true)]
    Dem(BenchDemArgs),
}

#[derive(Args, Debug)]
pub struct BenchDemArgs {
    /// Folder with bed20k.csv and blade.stl.
    #[arg(long, value_name = "DIR", default_value = "../shared/peers/liggghts")]
    pub scene: PathBuf,
    /// Warm-up steps (untimed).
    #[arg(long, value_name = "N", default_value_t = 2000)]
    pub warmup: u64,
    /// Timed steps.
    #[arg(long, value_name = "N", default_value_t = 10000)]
    pub steps: u64,
    /// Also run the wet variant (LIGGGHTS's `common_wet.liggghts`: a film of 0.5 % of each
    /// bead's volume, γ = 0.072 N/m, θ = 0.35 rad) from the same bed, and print the cost of a
    /// wet step against a dry one measured in the same run: the two beds' timed steps
    /// alternate in 10 rounds, so that a drift in the machine's speed reaches both alike;
    /// with the liquid pass's time per step [µs] by phase (re-sort, formation, forces, sums,
    /// rupture, walls), and the wet step against a dry step of the same state: over 200 more
    /// steps of a copy of the wet bed, every 10 of them after as many dry steps of a fresh copy
    /// of it without its liquid (cohesion holds more contacts than the dry bed has; this ratio
    /// leaves them out: with the defaults the copies ended with 0.26 % fewer contacts).
    #[arg(long)]
    pub wet: bool,
    /// The wet variant's bridge model: a built-in name (`meniscus models list`), FORCE+RUPTURE
    /// (one model's force with another's rupture distance), or a fits file (*.toml). The
    /// default is LIGGGHTS's own pairing: Soulié et al.'s force, Lian et al.'s rupture.
    #[arg(long, value_name = "MODEL", default_value = "soulie+lian")]
    pub model: String,
    /// With --wet: the wet variant's film on every bead, as a share of its volume [%]
    /// (LIGGGHTS's: 0.5); 0 runs the wet code path with no liquid, which forms no bridge and should cost
    /// what a dry step does.
    #[arg(long, value_name = "PERCENT", default_value_t = dem::mixer::benchmark::WET_FILM_PERCENT,
          value_parser = film_percent)]
    pub film: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Instead of timing: one run on one thread (warm-up and timed steps in a row, dry, or
    /// wet with --wet) printing, every N steps like LIGGGHTS's thermo output, a CSV row of
    /// step, translational kinetic energy `ke_J` (Σ ½mv², LIGGGHTS's `ke`), rotational
    /// `rke_J` (Σ ½Iω², LIGGGHTS's `erotate/sphere`), and particle–particle contacts.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub thermo: Option<u64>,
}

#[derive(Args, Debug)]
pub struct BenchModelsArgs {
    /// Calls per model and timing.
    #[arg(long, value_name = "N", default_value_t = 1_000_000)]
    pub calls: usize,
}

#[derive(Args, Debug)]
pub struct BenchSolverArgs {
    /// Repetitions of each timing (the median is reported).
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub repeat: usize,
    /// Skip the paper's (slow) baseline procedure.
    #[arg(long)]
    pub no_baseline: bool,
}

/// A film share [%] in [0, 50].
fn film_percent(s: &str) -> std::result::Result<f64, String> {
    let x: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if (0.0..=50.0).contains(&x) {
        Ok(x)
    } else {
        Err(format!("{x} is outside the valid range [0, 50] %"))
    }
}

/// Parses one number, naming the option in errors.
/// `--threads`: 0 (all cores) to 256; more threads than that only cost memory and time.
fn threads(s: &str) -> std::result::Result<usize, String> {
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
fn profile_points(s: &str) -> std::result::Result<usize, String> {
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

pub fn number(s: &str, what: &str) -> Result<f64> {
    let v: f64 = s
        .trim()
        .parse()
        .with_context(|| format!("{what}: '{s}' is not a number"))?;
    if !v.is_finite() {
        bail!("{what}: '{s}' is not a finite number");
    }
    Ok(v)
}

/// A list `a,b,c`, a range `A:B:N` (evenly spaced) or `A:B:Nlog` (log-spaced).
pub fn list(s: &str, what: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = s.split(':').collect();
    match parts.as_slice() {
        [a, b, n] => {
            let (a, b) = (number(a, what)?, number(b, what)?);
            let (n, log) = match n.strip_suffix("log") {
                Some(k) => (k, true),
                None => (n.strip_suffix("lin").unwrap_or(n), false),
            };
            let n: usize =
                n.parse().ok().filter(|&n| n >= 2).with_context(|| {
                    format!("{what}: range count in '{s}' must be an integer ≥ 2")
                })?;
            if log && !(a > 0.0 && b > 0.0) {
                bail!("{what}: a log range needs positive ends, got '{s}'");
            }
            Ok((0..n)
                .map(|k| {
                    let t = k as f64 / (n - 1) as f64;
                    if log {
                        (a.ln() + t * (b.ln() - a.ln())).exp()
                    } else {
                        a + t * (b - a)
                    }
                })
                .collect())
        }
        [_] => s.split(',').map(|x| number(x, what)).collect(),
        _ => bail!("{what}: '{s}' is neither a list a,b,c nor a range A:B:N[log]"),
    }
}

/// Radii `r_i,r_j` or `r_i,wall`: (r_i, Some(r_j)) or (r_i, None).
pub fn radii(s: &str) -> Result<(f64, Option<f64>)> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [a, b] = parts.as_slice() else {
        bail!("--radii: '{s}' must be two values r_i,r_j (or r_i,wall)");
    };
    let r_i = number(a, "--radii r_i")?;
    let r_j = if b.eq_ignore_ascii_case("wall") {
        None
    } else {
        Some(number(b, "--radii r_j")?)
    };
    Ok((r_i, r_j))
}

/// Two angles `θ_i,θ_j` in degrees → radians.
pub fn angles(s: &str) -> Result<(f64, f64)> {
    let v =
        list(s, "--theta").context("--theta takes two angles in the valid range [0, 90) deg")?;
    let [a, b] = v.as_slice() else {
        bail!("--theta: '{s}' must be two angles θ_i,θ_j in degrees");
    };
    Ok((*a, *b))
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

/// Tolerances from the --tolerance parameter, checked.
pub fn tolerances(tolerance: f64) -> Result<Tolerances> {
    if !(1e-12..=1e-3).contains(&tolerance) {
        bail!("--tolerance = {tolerance} is outside the valid range [1e-12, 1e-3]");
    }
    Ok(Tolerances::for_accuracy(tolerance))
}

impl PairArgs {
    /// The geometry these arguments describe.
    pub fn geometry(&self) -> Result<Geometry> {
        let (r_i, r_j) = radii(&self.radii)?;
        let (ti, tj) = angles(&self.theta)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_lists() {
        assert_eq!(list("1,2,3", "x").unwrap(), vec![1.0, 2.0, 3.0]);
        let r = list("1e-4:1e-2:3log", "x").unwrap();
        assert!((r[1] - 1e-3).abs() < 1e-15);
        assert_eq!(list("0:1:5", "x").unwrap(), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert!(list("0:1:1", "x").is_err());
        assert!(list("a,b", "x")
            .unwrap_err()
            .to_string()
            .contains("'a' is not a number"));
    }

    #[test]
    fn radii_parse_wall_and_reject_junk() {
        assert_eq!(radii("1.5,0.75").unwrap(), (1.5, Some(0.75)));
        assert_eq!(radii("1,wall").unwrap(), (1.0, None));
        assert!(radii("1").is_err());
        assert!(radii("1,2,3").is_err());
    }
}
