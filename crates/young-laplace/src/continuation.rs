//! Pseudo-arclength continuation of a curve in three unknowns, with fold detection and
//! location.
//!
//! A [`Family`] is the curve c(u) = 0 with c = (c₁, c₂) and u = (u₀, u₁, q): the last unknown
//! q is the monitored parameter (the separation, for bridges). The unit tangent is the
//! normalised cross product t = ∇c₁ × ∇c₂. Each step predicts along t and corrects with the
//! damped [`Newton`] on the extended system
//!
//! ```text
//!   c(u) = 0,    t · (u − u_pred) = 0
//! ```
//!
//! The test function is dq/dτ = t₂ (∝ det ∂c/∂(u₀, u₁)). A sign change between two points
//! brackets a fold (a maximum of q along the curve); the fold, c(u) = 0 and D(u) = t₂(u) = 0,
//! is then located by the Illinois method on D along the bracketing chord.

use crate::error::SolveError;
use crate::newton::{Newton, Residual};

/// One evaluated point of a family.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyPoint<D> {
    /// The (scaled) unknowns; the last one is the monitored parameter q.
    pub u: [f64; 3],
    /// Constraint values c(u) (zero on the family).
    pub c: [f64; 2],
    /// ∂c/∂u, row k = ∇c_k.
    pub dc: [[f64; 3]; 2],
    /// What the evaluation produced besides.
    pub data: D,
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl<D> FamilyPoint<D> {
    /// Monitored parameter q = u₂.
    pub fn q(&self) -> f64 {
        self.u[2]
    }

    /// Unit tangent ∇c₁ × ∇c₂ / |…|, oriented to have a positive dot product with `orient`.
    pub fn tangent(&self, orient: [f64; 3]) -> [f64; 3] {
        let t = cross(self.dc[0], self.dc[1]);
        let n = dot(t, t).sqrt();
        let s = if dot(t, orient) < 0.0 {
            -1.0 / n
        } else {
            1.0 / n
        };
        t.map(|v| v * s)
    }

    /// The fold test function: the q-component of the unit tangent oriented along `orient`.
    /// Oriented, it means the same in every formulation of a curve (the raw cross product of
    /// two formulations can point opposite ways).
    pub fn fold_test(&self, orient: [f64; 3]) -> f64 {
        self.tangent(orient)[2]
    }
}

/// Runs `attempt` on the formulations 0..n in turn from `first` (wrapping around) and returns
/// the first success with its index.
///
/// # Errors
/// The error of the first attempt when all fail (a [`SolveError::Continuation`] for n = 0).
pub(crate) fn first_success<T>(
    n: usize,
    first: usize,
    mut attempt: impl FnMut(usize) -> Result<T, SolveError>,
) -> Result<(T, usize), SolveError> {
    let mut first_err = None;
    for k in (0..n).map(|i| (first + i) % n) {
        match attempt(k) {
            Ok(x) => return Ok((x, k)),
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    Err(first_err.unwrap_or_else(|| SolveError::Continuation("no formulation given".into())))
}

/// Whether the chord from `a` to `b` fits a smooth arc with unit tangents `ta` at a and `tb`
/// at b that turns by `turn` [rad]. On a smooth arc the chord makes an angle of about `turn`/2
/// with each end tangent (to second order in the step, whatever the curve's torsion), so the
/// two angles add up to the turn; points on two different solution curves have no such
/// relation. The margins (25 % of the turn and 0.02 rad) admit curvature that changes along the
/// step; a refused step is retried shorter, where the relation tightens.
fn arc_fits(a: [f64; 3], b: [f64; 3], ta: [f64; 3], tb: [f64; 3], turn: f64) -> bool {
    let chord = [0, 1, 2].map(|k| b[k] - a[k]);
    let len = dot(chord, chord).sqrt();
    let dir = chord.map(|c| c / len);
    let angle = |t: [f64; 3]| dot(dir, t).clamp(-1.0, 1.0).acos();
    let (a_a, a_b) = (angle(ta), angle(tb));
    a_a + a_b <= 1.25 * turn + 0.02 && a_a.max(a_b) <= 0.8 * turn + 0.02
}

/// Whether the raw tangent ∇c₁ × ∇c₂ of `p` points along the direction of travel `t`.
///
/// On one regular solution curve the raw tangent never vanishes, so this sign is the same at
/// every point (for one formulation). A step that passes a near-crossing of two solution
/// curves (an imperfect bifurcation, where the family turns sharply at its fold and another
/// curve continues straight on) and lands on the other curve flips it: for c ≈ xy − ε the raw
/// tangent (x, −y) points along travel on one side and against it on the other. Nearly all
/// branch jumps of the tracer were of this kind (see `examples/sweep.rs`).
fn orientation_sign<D>(p: &FamilyPoint<D>, t: [f64; 3]) -> bool {
    dot(cross(p.dc[0], p.dc[1]), t) > 0.0
}

/// A one-parameter family: two constraints on three unknowns.
pub trait Family {
    /// Data carried with each point.
    type Data: Clone;
    /// Evaluates c and ∂c/∂u at `u`.
    ///
    /// # Errors
    /// Any [`SolveError`] when `u` defines no valid state.
    fn eval(&self, u: [f64; 3]) -> Result<FamilyPoint<Self::Data>, SolveError>;
}

/// When tracing ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// At the first fold of q (located to tolerance).
    FirstFold,
    /// Past the first fold, once q falls below the value (the other branch).
    BelowAfterFold(f64),
}

/// Step control of the continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Continuation {
    /// First step length in the scaled unknowns.
    pub step0: f64,
    /// Smallest step before giving up.
    pub step_min: f64,
    /// Largest step.
    pub step_max: f64,
    /// Point limit.
    pub max_points: usize,
    /// Smallest cosine between consecutive tangents (larger turns are refused and retried shorter).
    pub min_cos_turn: f64,
    /// Turn of the tangent per step [rad] the step control aims at (the step is scaled by
    /// turn_target / turn, within ½–2×).
    pub turn_target: f64,
    /// Guard against branch jumps: the corrector may move the prediction by at most
    /// h·(|t_new − t_old| + max_correction); a step along a curve of curvature κ moves it by
    /// about ½h·|t_new − t_old| ≈ ½κh², a jump to a nearby branch by far more.
    pub max_correction: f64,
    /// Tolerance on the fold test function D (the q-component of the unit tangent).
    pub fold_tol: f64,
    /// Longest chord that brackets a fold before it is located (a longer step that brackets
    /// one is retaken at this length).
    pub fold_step: f64,
    /// Corrector.
    pub newton: Newton,
}

impl Default for Continuation {
    fn default() -> Self {
        Self {
            step0: 0.2,
            step_min: 1e-7,
            step_max: 0.4,
            max_points: 400,
            min_cos_turn: 0.95,
            turn_target: 0.2,
            max_correction: 0.02,
            fold_tol: 1e-9,
            fold_step: 0.05,
            newton: Newton {
                max_iter: 12,
                ..Newton::default()
            },
        }
    }
}

/// A traced family: points in order, the fold when one was met.
#[derive(Debug, Clone)]
pub struct Path<D> {
    /// Points in continuation order, the start first.
    pub points: Vec<FamilyPoint<D>>,
    /// The located fold and the index of the last point before it.
    pub fold: Option<(FamilyPoint<D>, usize)>,
    /// Whether that "fold" is a branch point instead: a simple bifurcation on the path (a
    /// symmetry-breaking one, for exactly symmetric bridges) where the orientation of the
    /// curve flips; tracing with [`Stop::FirstFold`] ends there.
    pub branch_point: bool,
}

/// The corrector system: c(u) = 0 and t·(u − pred) = 0 for a fixed direction t.
struct FixedTangent<'a, F: Family> {
    family: &'a F,
    t: [f64; 3],
    pred: [f64; 3],
}

impl<F: Family> Residual<3> for FixedTangent<'_, F> {
    type Data = FamilyPoint<F::Data>;
    fn eval(&self, u: [f64; 3]) -> Result<([f64; 3], [[f64; 3]; 3], Self::Data), SolveError> {
        let p = self.family.eval(u)?;
        let arc = dot(
            self.t,
            [
                u[0] - self.pred[0],
                u[1] - self.pred[1],
                u[2] - self.pred[2],
            ],
        );
        Ok(([p.c[0], p.c[1], arc], [p.dc[0], p.dc[1], self.t], p))
    }
}

/// The extended system of a fold (Moore–Spence style, with the determinant for the null
/// vector): c(u) = 0 and D(u) = 0, where D is the q-component of the unnormalised-then-scaled
/// tangent ∇c₁ × ∇c₂ / |∇c₁ × ∇c₂|, i.e. det ∂c/∂(u₀, u₁) over |∇c₁ × ∇c₂|. The rows of c are
/// exact; ∇D, which needs second derivatives, comes from forward differences of the exact D
/// with step [`FOLD_FD_STEP`].
struct FoldSystem<'a, F: Family> {
    family: &'a F,
}

/// Bracket (in arc length of the scaled unknowns) to which a branch point is bisected: the
/// corrector is singular at the point itself, so its position, and the S there, are known to
/// about this much.
const BRANCH_POINT_BRACKET: f64 = 1e-8;

/// Forward-difference step for ∇D in the scaled unknowns (O(1) near a fold): the truncation
/// error ~1e-6·|D''| and the integrator's noise ~1e-10/1e-6 = 1e-4 relative leave Newton
/// converging at a rate ≤ 1e-4 per iteration, which is quadratic to the tolerances used.
const FOLD_FD_STEP: f64 = 1e-6;

fn raw_fold_test<D>(p: &FamilyPoint<D>) -> f64 {
    let t = cross(p.dc[0], p.dc[1]);
    t[2] / dot(t, t).sqrt()
}

impl<F: Family> Residual<3> for FoldSystem<'_, F> {
    type Data = FamilyPoint<F::Data>;
    fn eval(&self, u: [f64; 3]) -> Result<([f64; 3], [[f64; 3]; 3], Self::Data), SolveError> {
        let p = self.family.eval(u)?;
        let d = raw_fold_test(&p);
        let mut grad = [0.0; 3];
        for (k, g) in grad.iter_mut().enumerate() {
            let mut uk = u;
            uk[k] += FOLD_FD_STEP;
            *g = (raw_fold_test(&self.family.eval(uk)?) - d) / FOLD_FD_STEP;
        }
        Ok(([p.c[0], p.c[1], d], [p.dc[0], p.dc[1], grad], p))
    }
}

impl Continuation {
    /// Locates the fold directly: Newton on the extended system c(u) = 0, D(u) = 0 (see
    /// [`FoldSystem`]) from `start`, a point near the fold (the last traced point before it),
    /// with the formulations tried in turn from `forms[first]`. Independent of the Illinois
    /// search along the chord ([`Continuation::trace`]), so the two check each other.
    ///
    /// # Errors
    /// The first formulation's corrector error when none converges.
    pub(crate) fn solve_fold<F: Family>(
        &self,
        forms: &[F],
        first: usize,
        start: [f64; 3],
    ) -> Result<FamilyPoint<F::Data>, SolveError> {
        let (p, _) = first_success(forms.len(), first, |k| {
            let system = FoldSystem { family: &forms[k] };
            let (_, p, _) = self.newton.solve(&system, start, "direct fold solve")?;
            Ok(p)
        })?;
        Ok(p)
    }

    /// Corrects a prediction onto the family along the hyperplane ⊥ `t`.
    ///
    /// `forms` are equivalent formulations of one curve (the same zero set, each regular
    /// where another may be singular); they are tried in turn from `forms[first]`. Returns
    /// the point, the corrector's iterations and the index of the formulation that converged.
    ///
    /// # Errors
    /// The first formulation's error when none converges.
    pub(crate) fn correct<F: Family>(
        &self,
        forms: &[F],
        first: usize,
        t: [f64; 3],
        pred: [f64; 3],
    ) -> Result<(FamilyPoint<F::Data>, usize, usize), SolveError> {
        let ((p, iters), k) = first_success(forms.len(), first, |k| {
            let system = FixedTangent {
                family: &forms[k],
                t,
                pred,
            };
            let (_, p, c) = self.newton.solve(&system, pred, "continuation corrector")?;
            Ok((p, c.iters))
        })?;
        Ok((p, iters, k))
    }

    /// Traces the curve of `forms` (equivalent formulations, see [`Continuation::correct`];
    /// the one that converged last is tried first) from `start` (a point on it) in the
    /// direction of increasing q.
    ///
    /// # Errors
    /// [`SolveError::Continuation`] when the step falls below `step_min` or the point limit
    /// is reached before the stop condition.
    pub fn trace<F: Family>(
        &self,
        forms: &[F],
        start: FamilyPoint<F::Data>,
        stop: Stop,
    ) -> Result<Path<F::Data>, SolveError> {
        let mut t = start.tangent([0.0, 0.0, 1.0]);
        let mut h = self.step0;
        let mut points = vec![start];
        let mut fold: Option<(FamilyPoint<F::Data>, usize)> = None;
        let mut form = 0;
        // per formulation, the sign of (∇c₁ × ∇c₂)·(direction of travel) on this curve
        let mut orientation: Vec<Option<bool>> = vec![None; forms.len()];
        while points.len() < self.max_points {
            let last = points.last().expect("path starts with one point");
            let pred = [0, 1, 2].map(|k| last.u[k] + h * t[k]);
            // Err carries the factor to shorten the step by
            let trial = match self.correct(forms, form, t, pred) {
                Err(e) => Err((e, 0.4)),
                Ok((p, iters, k)) => {
                    let tn = p.tangent(t);
                    let moved = [0, 1, 2].map(|k| p.u[k] - pred[k]);
                    let turn = [0, 1, 2].map(|k| tn[k] - t[k]);
                    let angle = dot(tn, t).clamp(-1.0, 1.0).acos();
                    let sign = orientation_sign(&p, tn);
                    if orientation[k].is_some_and(|s| s != sign) {
                        if fold.is_none() && matches!(stop, Stop::FirstFold) {
                            if let Some(bp) =
                                self.locate_branch_point(forms, &orientation, last, t, h, p)
                            {
                                let k = points.len() - 1;
                                return Ok(Path {
                                    points,
                                    fold: Some((bp, k)),
                                    branch_point: true,
                                });
                            }
                        }
                        Err((
                            SolveError::Continuation(
                                "the step crossed to another solution curve (orientation flipped)"
                                    .into(),
                            ),
                            0.4,
                        ))
                    } else if dot(tn, t) < self.min_cos_turn {
                        Err((
                            SolveError::Continuation("tangent turned too far".into()),
                            (0.8 * self.turn_target / angle).clamp(0.1, 0.5),
                        ))
                    } else if !arc_fits(last.u, p.u, t, tn, angle) {
                        Err((
                            SolveError::Continuation(
                                "the step's chord does not fit its end tangents".into(),
                            ),
                            0.4,
                        ))
                    } else if dot(moved, moved).sqrt()
                        > h * (dot(turn, turn).sqrt() + self.max_correction)
                    {
                        // the corrector reached another branch
                        Err((
                            SolveError::Continuation(
                                "corrector moved too far from the prediction".into(),
                            ),
                            0.4,
                        ))
                    } else {
                        Ok((p, tn, iters, k, angle))
                    }
                }
            };
            match trial {
                Ok((_, tn, _, _, _))
                    if fold.is_none() && t[2] > 0.0 && tn[2] <= 0.0 && h > self.fold_step =>
                {
                    // a fold is bracketed: bracket it again with a short chord, along which
                    // the corrector stays close to the curve even where it turns sharply
                    h = self.fold_step;
                }
                Ok((p, tn, iters, k_form, angle)) => {
                    form = k_form;
                    orientation[form] = Some(orientation_sign(&p, tn));
                    let rising_before = t[2] > 0.0;
                    let k = points.len() - 1;
                    points.push(p);
                    if fold.is_none() && rising_before && tn[2] <= 0.0 {
                        let f = self.locate_fold(forms, form, &points[k], &points[k + 1])?;
                        fold = Some((f, k));
                        if matches!(stop, Stop::FirstFold) {
                            return Ok(Path {
                                points,
                                fold,
                                branch_point: false,
                            });
                        }
                    }
                    t = tn;
                    if let (Stop::BelowAfterFold(q), Some(_)) = (stop, &fold) {
                        if points.last().expect("just pushed").q() < q {
                            return Ok(Path {
                                points,
                                fold,
                                branch_point: false,
                            });
                        }
                    }
                    // the next step turns the tangent by about turn_target
                    let mut factor = (self.turn_target / angle.max(1e-12)).clamp(0.5, 2.0);
                    if iters >= 5 {
                        factor = factor.min(0.7);
                    }
                    h = (h * factor).min(self.step_max);
                }
                Err((e, factor)) => {
                    h *= factor;
                    if h < self.step_min {
                        return Err(SolveError::Continuation(format!(
                            "step fell below {:.1e} after {} points (q = {:.6e}): {e}",
                            self.step_min,
                            points.len(),
                            last.q()
                        )));
                    }
                }
            }
        }
        Err(SolveError::Continuation(format!(
            "no fold within {} points",
            self.max_points
        )))
    }

    /// Tells a branch point on the path from a jump to another curve, after the trial point
    /// `flipped`, a step `h` along `t` from `last`, came out with the orientation flipped.
    /// Bisects the step on λ ∈ [0, h], each point corrected on the hyperplane ⊥ t through
    /// last + λt, keeping the sign of [`orientation_sign`] at both ends of the bracket, down
    /// to a bracket of [`BRANCH_POINT_BRACKET`]. On one curve through a simple branch point
    /// the two ends close in on the same point (their distance shrinks with the bracket);
    /// across a near-crossing of two curves they stay the curves' distance apart. `None` for
    /// the latter (or when a corrector fails): the step is then refused as a jump.
    fn locate_branch_point<F: Family>(
        &self,
        forms: &[F],
        orientation: &[Option<bool>],
        last: &FamilyPoint<F::Data>,
        t: [f64; 3],
        h: f64,
        flipped: FamilyPoint<F::Data>,
    ) -> Option<FamilyPoint<F::Data>> {
        let (mut lo, mut hi) = (0.0, h);
        let (mut p_lo, mut p_hi) = (last.clone(), flipped);
        let mut form = 0;
        while hi - lo > BRANCH_POINT_BRACKET {
            let mid = 0.5 * (lo + hi);
            let pred = [0, 1, 2].map(|k| last.u[k] + mid * t[k]);
            let (p, _, k) = self.correct(forms, form, t, pred).ok()?;
            form = k;
            let same = orientation[k]? == orientation_sign(&p, p.tangent(t));
            if same {
                (lo, p_lo) = (mid, p);
            } else {
                (hi, p_hi) = (mid, p);
            }
        }
        let gap = [0, 1, 2].map(|k| p_hi.u[k] - p_lo.u[k]);
        (dot(gap, gap).sqrt() <= 100.0 * (hi - lo)).then_some(p_lo)
    }

    /// Locates the fold between two points whose test functions D differ in sign: the
    /// Illinois method on D(λ) along the chord, each point corrected onto the family on the
    /// hyperplane ⊥ (b − a) through a + λ(b − a). D comes exact from each point's Jacobian, so
    /// one corrector per iteration; it stops at |D| ≤ `fold_tol` or when the bracket shrinks to
    /// 1e-12, which puts q within ~κ(fold_tol/D′)² of its maximum.
    fn locate_fold<F: Family>(
        &self,
        forms: &[F],
        mut form: usize,
        a: &FamilyPoint<F::Data>,
        b: &FamilyPoint<F::Data>,
    ) -> Result<FamilyPoint<F::Data>, SolveError> {
        let chord = [0, 1, 2].map(|k| b.u[k] - a.u[k]);
        let len = dot(chord, chord).sqrt();
        let dir = chord.map(|v| v / len);
        let (mut la, mut fa, mut lb, mut fb) = (0.0, a.fold_test(dir), 1.0, b.fold_test(dir));
        let mut best: Option<FamilyPoint<F::Data>> = None;
        // Illinois: halve the retained end's value only when it is retained twice running
        let mut last_replaced_b: Option<bool> = None;
        for _ in 0..80 {
            let l = if (fb - fa).abs() > 0.0 {
                (la * fb - lb * fa) / (fb - fa)
            } else {
                0.5 * (la + lb)
            };
            let pred = [0, 1, 2].map(|k| a.u[k] + l * chord[k]);
            let (p, _, k) = self.correct(forms, form, dir, pred)?;
            form = k;
            let f = p.fold_test(dir);
            let done = f.abs() <= self.fold_tol || (lb - la).abs() * len <= 1e-12;
            let replace_b = (f > 0.0) == (fb > 0.0);
            if replace_b {
                (lb, fb) = (l, f);
                if last_replaced_b == Some(true) {
                    fa *= 0.5;
                }
            } else {
                (la, fa) = (l, f);
                if last_replaced_b == Some(false) {
                    fb *= 0.5;
                }
            }
            last_replaced_b = Some(replace_b);
            best = Some(p);
            if done {
                break;
            }
        }
        best.ok_or_else(|| SolveError::Continuation("fold location made no point".into()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit circle in the plane u₀ = u₁: c = (u₀ − u₁, u₀² + u₁² + q² − 1), folds where
    /// q = 1 (u₀ = u₁ = 0).
    struct Circle;
    impl Family for Circle {
        type Data = ();
        fn eval(&self, u: [f64; 3]) -> Result<FamilyPoint<()>, SolveError> {
            Ok(FamilyPoint {
                u,
                c: [u[0] - u[1], u[0] * u[0] + u[1] * u[1] + u[2] * u[2] - 1.0],
                dc: [[1.0, -1.0, 0.0], [2.0 * u[0], 2.0 * u[1], 2.0 * u[2]]],
                data: (),
            })
        }
    }

    fn start() -> FamilyPoint<()> {
        let a = 0.5f64.sqrt();
        Circle.eval([a, a, 0.0]).unwrap()
    }

    #[test]
    fn circle_fold_is_its_top() {
        let path = Continuation::default()
            .trace(&[Circle], start(), Stop::FirstFold)
            .unwrap();
        let (f, _) = path.fold.unwrap();
        assert!(f.u[0].abs() < 1e-9, "{:?}", f.u);
        // q is quadratic at the fold: q error ~ (position error)²
        assert!((f.q() - 1.0).abs() < 1e-12);
        // every traced point lies on the circle (corrector tolerance)
        assert!(path.points.iter().all(|p| p.c[1].abs() < 1e-10));
    }

    #[test]
    fn other_branch_is_traced_past_the_fold() {
        let path = Continuation::default()
            .trace(&[Circle], start(), Stop::BelowAfterFold(0.5))
            .unwrap();
        let last = path.points.last().unwrap();
        assert!(last.q() < 0.5 && last.u[0] < 0.0);
    }
}
