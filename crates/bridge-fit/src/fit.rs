//! The fitting engine: argmin's Gauss–Newton with a backtracking (Armijo) line search, a
//! convergence check of its own, and the goodness-of-fit figures.

use crate::data::{FitError, Point, Target};
use crate::problem::{FitProblem, ResidualKind};
use argmin::core::{Executor, State};
use argmin::solver::gaussnewton::GaussNewtonLS;
use argmin::solver::linesearch::condition::ArmijoCondition;
use argmin::solver::linesearch::BacktrackingLineSearch;
use bridge_models::paper::Regression;
use nalgebra::{DMatrix, DVector};

/// Goodness of a fit, over the points it was fitted to.
#[derive(Debug, Clone, PartialEq)]
pub struct Stats {
    /// Number of points.
    pub points: usize,
    /// Root-mean-square residual (relative or absolute, as fitted).
    pub rmse: f64,
    /// Largest |residual|.
    pub max_error: f64,
    /// Coefficient of determination of the values, 1 − SSE/SST.
    pub r2: f64,
    /// Half-widths of the 95 % confidence intervals of the coefficients, from the Jacobian at
    /// the optimum: t(0.975, n − p) · √(s² (JᵀJ)⁻¹)_kk with s² = SSR/(n − p).
    pub ci95: Vec<f64>,
    /// Gauss–Newton iterations taken.
    pub iterations: u64,
    /// Why the optimiser stopped (argmin's termination status: converged, the iteration
    /// limit, or its own exit), and the optimality |Jᵀr|/(|J| |r|) it was accepted at (0 for
    /// an exact fit).
    pub termination: String,
    /// See `termination`.
    pub optimality: f64,
}

/// A fitted form with its figures.
#[derive(Debug, Clone)]
pub struct Fit<R> {
    /// The form at the optimum.
    pub form: R,
    /// Its goodness of fit.
    pub stats: Stats,
}

/// Student's t quantile at 0.975 for `dof` degrees of freedom: the Cornish–Fisher expansion
/// about the normal quantile (within 3e-3 of the exact value from 5 degrees of freedom on, 1e-4 from 30).
fn t975(dof: f64) -> f64 {
    let z: f64 = 1.959_963_984_540_054;
    let (z3, z5) = (z.powi(3), z.powi(5));
    z + (z3 + z) / (4.0 * dof)
        + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * dof * dof)
        + (3.0 * z.powi(7) + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * dof.powi(3))
}

/// Refuses a Jacobian whose columns are dependent (condition number above 1e10), naming the
/// coefficient with the largest share of the null direction.
fn check_rank<R: Regression>(target: Target, form: &R, j: &DMatrix<f64>) -> Result<(), FitError> {
    let svd = j.clone().svd(false, true);
    let (max, (k_min, min)) = (
        svd.singular_values.max(),
        svd.singular_values
            .iter()
            .copied()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a form has coefficients"),
    );
    if min.is_finite() && min > 1e-10 * max {
        return Ok(());
    }
    let v_t = svd.v_t.expect("asked for V");
    let row = v_t.row(k_min);
    let k = (0..row.len())
        .max_by(|&a, &b| row[a].abs().total_cmp(&row[b].abs()))
        .expect("a form has coefficients");
    Err(FitError::Singular {
        target: target.name(),
        name: form.names()[k].clone(),
    })
}

/// Fits `start`'s form to `points` by weighted least squares on `kind` residuals.
///
/// Convergence is checked on the result, not taken from the optimiser: the residual vector
/// must be orthogonal to the Jacobian's columns, ‖Jᵀr‖ ≤ 1e-6 ‖J‖ ‖r‖ (the optimality
/// condition of least squares, scale-free), unless the fit is exact (‖r‖ ≤ 1e-12 √n).
///
/// # Errors
/// [`FitError::TooFewPoints`], [`FitError::Singular`] (at the start or the optimum) or
/// [`FitError::NotConverged`].
pub fn fit<R: Regression + Clone>(
    target: Target,
    start: R,
    points: &[Point],
    kind: ResidualKind,
) -> Result<Fit<R>, FitError> {
    let n_p = start.names().len();
    if points.len() <= n_p {
        return Err(FitError::TooFewPoints {
            target: target.name(),
            points: points.len(),
            params: n_p,
        });
    }
    let problem = FitProblem::new(start.clone(), points, kind);
    let z0 = problem.start();
    check_rank(target, &start, &problem.jacobian_at(&z0))?;
    let not_converged = |why: String| FitError::NotConverged {
        target: target.name(),
        why,
    };
    let line_search = BacktrackingLineSearch::new(
        ArmijoCondition::new(1e-4).map_err(|e| not_converged(e.to_string()))?,
    );
    let solver = GaussNewtonLS::new(line_search)
        .with_tolerance(1e-14)
        .map_err(|e| not_converged(e.to_string()))?;
    let result = Executor::new(problem.clone(), solver)
        .configure(|s| s.param(z0).max_iters(200))
        .run()
        .map_err(|e| not_converged(e.to_string()))?;
    let iterations = result.state.get_iter();
    let termination = result.state.get_termination_status().to_string();
    let z = result
        .state
        .get_best_param()
        .or(result.state.get_param())
        .cloned()
        .ok_or_else(|| not_converged("no parameters returned".into()))?;
    let r = problem.residuals(&z);
    let j = problem.jacobian_at(&z);
    let n = points.len() as f64;
    let exact = r.norm() <= 1e-12 * n.sqrt();
    let optimality = (j.transpose() * &r).norm() / (j.norm() * r.norm());
    // a NaN optimality (no residual, no Jacobian) counts as not converged
    if !exact && optimality.partial_cmp(&1e-6) != Some(std::cmp::Ordering::Less) {
        return Err(not_converged(format!(
            "after {iterations} iterations the residuals are not orthogonal to the Jacobian: \
             |J^T r| / (|J| |r|) = {optimality:.1e} > 1e-6"
        )));
    }
    check_rank(target, &start, &j)?;
    let form = problem.form_at(&z);
    let mut stats = stats(&problem, &form, &r, &j, iterations);
    stats.termination = termination;
    stats.optimality = if exact { 0.0 } else { optimality };
    Ok(Fit { form, stats })
}

fn stats<R: Regression + Clone>(
    problem: &FitProblem<'_, R>,
    form: &R,
    r: &DVector<f64>,
    j: &DMatrix<f64>,
    iterations: u64,
) -> Stats {
    let points = problem.points;
    let n = points.len();
    let n_p = problem.scale.len();
    let mean = points.iter().map(|p| p.y).sum::<f64>() / n as f64;
    let sse: f64 = points.iter().map(|p| (form.eval(&p.x) - p.y).powi(2)).sum();
    let sst: f64 = points.iter().map(|p| (p.y - mean).powi(2)).sum();
    let dof = (n - n_p) as f64;
    let s2 = r.norm_squared() / dof;
    let cov = (j.transpose() * j)
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(n_p, n_p, f64::NAN));
    let t = t975(dof);
    let ci95 = (0..n_p)
        .map(|k| t * (s2 * cov[(k, k)]).sqrt() * problem.scale[k])
        .collect();
    Stats {
        points: n,
        rmse: (r.norm_squared() / n as f64).sqrt(),
        max_error: r.amax(),
        r2: 1.0 - sse / sst,
        ci95,
        iterations,
        termination: String::new(),
        optimality: f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::t975;

    /// Tabulated t quantiles (0.975): 2.5706 (5), 2.2281 (10), 2.0423 (30), 1.9840 (100).
    #[test]
    fn t_quantiles_match_the_tables() {
        for (dof, t) in [
            (5.0, 2.5706),
            (10.0, 2.2281),
            (30.0, 2.0423),
            (100.0, 1.9840),
        ] {
            let tol = if dof < 30.0 { 3e-3 } else { 1e-4 };
            assert!((t975(dof) - t).abs() < tol, "{dof}: {} vs {t}", t975(dof));
        }
    }
}
