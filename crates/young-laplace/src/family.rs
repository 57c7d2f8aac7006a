//! The constant-volume family of bridges: the curve V(H*, β_i) = V in the unknowns, traced by
//! pseudo-arclength continuation with S as the monitored output. Its fold (the maximum of S)
//! is the rupture distance S_B; the part from S = 0 to the fold is the stable branch.

use crate::continuation::{first_success, Continuation, Family, FamilyPoint, Path, Stop};
use crate::error::SolveError;
use crate::geometry::{check_volume, Geometry};
use crate::newton::Newton;
use crate::shooting::{EndCondition, ShootingProblem, Shot};
use crate::state::{solve_touching, Branch, BridgeState, StateResidual, Tolerances};

/// The family as seen by the continuation: c = (mismatch, (V(u) − V)/V) on u = (h, b, σ),
/// with the mismatch of one end condition.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ConstantVolume {
    pub problem: ShootingProblem,
    pub v: f64,
}

impl Family for ConstantVolume {
    type Data = Shot;
    fn eval(&self, u: [f64; 3]) -> Result<FamilyPoint<Shot>, SolveError> {
        let shot = self.problem.shoot(u, false)?;
        let vs = self.problem.scales.vol;
        Ok(FamilyPoint {
            u,
            c: [shot.mismatch, (shot.v - self.v) / vs],
            dc: [shot.jac[0], shot.jac[1].map(|d| d / vs)],
            data: shot,
        })
    }
}

/// A liquid bridge of fixed volume on a geometry, ready to be solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bridge {
    /// Geometry (dimensionless radii, contact angles).
    pub geom: Geometry,
    /// Volume V = v / r_ij³.
    pub volume: f64,
    /// Tolerances.
    pub tol: Tolerances,
}

/// The traced stable branch of a family, from S = 0 to its fold at S_B.
#[derive(Debug, Clone)]
pub struct FamilyTrace {
    bridge: Bridge,
    /// The formulations of the family, the preferred end condition first.
    forms: Vec<ConstantVolume>,
    /// S_B from the direct fold solve (the check of the traced fold).
    direct_s: f64,
    path: Path<Shot>,
}

/// How far apart (in units of the corrector tolerance, on S/V^⅓) the traced and the directly
/// solved fold may lie: both satisfy c = 0 to the corrector tolerance and locate the fold's S
/// to second order in their fold-test tolerances, so they agree to a few corrector
/// tolerances.
const FOLD_AGREEMENT: f64 = 10.0;

impl Bridge {
    /// A bridge of volume `volume` on `geom`.
    ///
    /// # Errors
    /// [`SolveError::InvalidInput`] for a volume outside [1e-12, 10].
    pub fn new(geom: Geometry, volume: f64, tol: Tolerances) -> Result<Self, SolveError> {
        Ok(Self {
            geom,
            volume: check_volume(volume)?,
            tol,
        })
    }

    /// Traces the constant-volume family from touching (S = 0) to its fold. Both end
    /// conditions formulate the same curve; the one regular for θ_j
    /// ([`EndCondition::for_theta`]) is tried first and the other takes over wherever the
    /// first one's corrector fails (near cylinder-like ends for the gap condition, near
    /// tangential contact for the angle one), point by point.
    ///
    /// # Errors
    /// The [`SolveError`] of the preferred end condition when both fail.
    pub fn family(&self) -> Result<FamilyTrace, SolveError> {
        let first = EndCondition::for_theta(self.geom.theta_j);
        self.trace(&[first, first.other()]).map_err(|e| match e {
            SolveError::InvalidInput { .. } => e,
            _ => SolveError::BothEndConditions(Box::new(e)),
        })
    }

    /// Traces the family with one end condition only (for comparisons and tests).
    ///
    /// # Errors
    /// Any [`SolveError`] of the start-up or the continuation.
    pub fn family_with(&self, end: EndCondition) -> Result<FamilyTrace, SolveError> {
        self.trace(&[end])
    }

    fn trace(&self, ends: &[EndCondition]) -> Result<FamilyTrace, SolveError> {
        let forms: Vec<ConstantVolume> = ends
            .iter()
            .map(|&end| ConstantVolume {
                problem: ShootingProblem::new(self.geom, self.volume, self.tol.rtol, end),
                v: self.volume,
            })
            .collect();
        let newton = self.tol.newton();
        let (start, _) = first_success(forms.len(), 0, |k| {
            let fam = &forms[k];
            solve_touching(&fam.problem, self.volume, &newton).and_then(|u| fam.eval(u))
        })?;
        let cont = continuation(&self.tol);
        let path = cont.trace(&forms, start, Stop::FirstFold)?;
        let (fold, k) = path.fold.as_ref().expect("traced with Stop::FirstFold");
        let scale = forms[0].problem.scales.s;
        // the fold again, by Newton on the extended system from the last point before it (a
        // branch point is no fold: D ≠ 0 there, and it is checked by its bisection instead)
        let direct_s = if path.branch_point {
            fold.q() * scale
        } else {
            cont.solve_fold(&forms, 0, path.points[*k].u)?.q() * scale
        };
        let traced_s = fold.q() * scale;
        if (traced_s - direct_s).abs() > FOLD_AGREEMENT * self.tol.newton * scale {
            return Err(SolveError::FoldMismatch {
                traced: traced_s,
                direct: direct_s,
            });
        }
        Ok(FamilyTrace {
            bridge: *self,
            forms,
            direct_s,
            path,
        })
    }
}

/// The tracer for a family solved to the corrector tolerance `newton.tol`. The fold test
/// D is driven 100× below it: F* and H* at the fold err linearly in the fold's position
/// (S only quadratically), so D ≈ 1e-9 alone leaves them ~5e-9 off.
fn continuation(tol: &Tolerances) -> Continuation {
    let newton = tol.newton();
    Continuation {
        fold_tol: 0.01 * newton.tol,
        step_max: tol.max_step,
        step0: tol.max_step.min(0.2),
        // a corrector that needs more than a few iterations is cheaper to retry from a
        // shorter step than to rescue
        newton: Newton {
            max_iter: 7,
            max_halvings: 4,
            ..newton
        },
        ..Continuation::default()
    }
}

fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [0, 1, 2].map(|k| a[k] + t * (b[k] - a[k]))
}

impl FamilyTrace {
    /// The bridge this family belongs to.
    pub fn bridge(&self) -> &Bridge {
        &self.bridge
    }

    /// The shooting problem behind the family (its preferred end condition).
    pub fn problem(&self) -> &ShootingProblem {
        &self.forms[0].problem
    }

    /// Shoots the scaled unknowns `u` of a point on the family with the first end condition
    /// that closes it: the shot must meet particle j where the family says (mismatch within
    /// 100× the corrector tolerance), which a shot of the other condition can miss (its event
    /// can fire at another crossing).
    ///
    /// # Errors
    /// The preferred end condition's error when none closes the shot.
    pub fn shoot(&self, u: [f64; 3], with_neck: bool) -> Result<Shot, SolveError> {
        self.closing(u, with_neck).map(|(shot, _)| shot)
    }

    /// The shot of `u` and the index of the first form whose end condition closes it.
    fn closing(&self, u: [f64; 3], with_neck: bool) -> Result<(Shot, usize), SolveError> {
        let tol = 100.0 * self.bridge.tol.newton;
        first_success(self.forms.len(), 0, |k| {
            let shot = self.forms[k].problem.shoot(u, with_neck)?;
            if shot.mismatch.abs() <= tol {
                Ok(shot)
            } else {
                Err(SolveError::NotConverged {
                    what: "shot at a point of the family",
                    iters: 0,
                    residual: shot.mismatch.abs(),
                    tol,
                })
            }
        })
    }

    /// The meridian profile of a state of this family: `n` ≥ 2 points (x, y, ψ) even in arc
    /// length from the contact line on i to the one on j (lengths by r_ij, ψ in radians; see
    /// [`ShootingProblem::profile`]), shot with the end condition that closes the state (the
    /// preferred one's event can fire at another crossing of sphere j, and its profile would
    /// stop there).
    ///
    /// # Errors
    /// As [`FamilyTrace::shoot`].
    pub fn profile(&self, st: &BridgeState, n: usize) -> Result<Vec<[f64; 3]>, SolveError> {
        let u = self.problem().scales.scale(st.h_star, st.beta_i, st.s);
        let (_, k) = self.closing(u, false)?;
        self.forms[k].problem.profile(u, n)
    }

    fn fold(&self) -> &(FamilyPoint<Shot>, usize) {
        self.path
            .fold
            .as_ref()
            .expect("traced with Stop::FirstFold")
    }

    /// The fold: scaled unknowns and the shot there.
    pub(crate) fn fold_point(&self) -> &FamilyPoint<Shot> {
        &self.fold().0
    }

    /// Rupture distance S_B: the largest S of the family (its fold).
    pub fn s_rupture(&self) -> f64 {
        self.fold().0.data.s
    }

    /// |S_B(traced) − S_B(direct)| / S_B: how far the fold found by the Illinois search along
    /// the traced path and the one solved directly from the extended system lie apart.
    pub fn fold_disagreement(&self) -> f64 {
        let s_b = self.s_rupture();
        (s_b - self.direct_s).abs() / s_b
    }

    /// Points of the stable branch (S increasing), the fold last.
    pub fn stable_points(&self) -> impl Iterator<Item = &FamilyPoint<Shot>> {
        let (f, k) = self.fold();
        self.path.points[..=*k].iter().chain(std::iter::once(f))
    }

    /// The state at separation `s` on `branch`.
    ///
    /// # Errors
    /// [`SolveError::NoBridge`] when `s` exceeds S_B; a corrector error otherwise.
    pub fn state(&self, s: f64, branch: Branch) -> Result<BridgeState, SolveError> {
        let s_b = self.s_rupture();
        crate::geometry::check_separation(s)?;
        if s > s_b {
            return Err(SolveError::NoBridge { s, s_rupture: s_b });
        }
        let (u, shot) = match branch {
            Branch::Stable => self.stable_unknowns(s)?,
            Branch::Unstable => self.unstable_unknowns(s)?,
        };
        // the corrector's last shot carries the neck; only S = 0 is read off the path
        let shot = match shot {
            Some(shot) => shot,
            None => self.shoot(u, true)?,
        };
        Ok(BridgeState::from_shot(&self.bridge.geom, &shot, branch))
    }

    /// The state at scaled separation `q` on the segment [a, b] of a traced path (q between
    /// a.q and b.q). The Illinois method on λ ∈ [0, 1] (its first step is the linear
    /// interpolation) locates q on the family, with points corrected onto the family on the
    /// hyperplane ⊥ (b − a) through a + λ(b − a); Newton at fixed S finishes from there.
    /// Staying on the segment keeps the solution on its branch: a Newton solve at fixed S from
    /// an interpolated guess can jump to the other branch, which lies close by near the fold.
    fn on_segment(
        &self,
        a: &FamilyPoint<Shot>,
        b: &FamilyPoint<Shot>,
        q: f64,
    ) -> Result<([f64; 3], Option<Shot>), SolveError> {
        let newton = self.bridge.tol.newton();
        let chord = [0, 1, 2].map(|k| b.u[k] - a.u[k]);
        let len = chord.iter().map(|c| c * c).sum::<f64>().sqrt();
        let dir = chord.map(|c| c / len);
        let cont = continuation(&self.bridge.tol);
        let mut form = 0;
        let (mut la, mut fa, mut lb, mut fb) = (0.0, a.q() - q, 1.0, b.q() - q);
        let mut u = if fa.abs() < fb.abs() { a.u } else { b.u };
        let tol_q = 1e-6 * (b.q() - a.q()).abs() + self.bridge.tol.newton;
        for _ in 0..60 {
            if fa.abs().min(fb.abs()) <= tol_q {
                break;
            }
            let l = (la * fb - lb * fa) / (fb - fa);
            let (p, _, k) = cont.correct(&self.forms, form, dir, lerp(a.u, b.u, l))?;
            form = k;
            let f = p.q() - q;
            u = p.u;
            if (f > 0.0) == (fb > 0.0) {
                (lb, fb) = (l, f);
                fa *= 0.5;
            } else {
                (la, fa) = (l, f);
                fb *= 0.5;
            }
        }
        // Newton at fixed S, in the formulation that worked last, then the others
        let ((u2, shot), _) = first_success(self.forms.len(), form, |k| {
            let res = StateResidual {
                problem: &self.forms[k].problem,
                sigma: q,
                v: self.bridge.volume,
                with_neck: true,
            };
            let (u2, shot, _) = newton.solve(&res, [u[0], u[1]], "bridge state")?;
            Ok((u2, shot))
        })?;
        Ok(([u2[0], u2[1], q], Some(shot)))
    }

    /// The unknowns of the stable state at `s`, with its shot (neck located) when a
    /// corrector produced one.
    fn stable_unknowns(&self, s: f64) -> Result<([f64; 3], Option<Shot>), SolveError> {
        let q = s / self.problem().scales.s;
        let pts: Vec<&FamilyPoint<Shot>> = self.stable_points().collect();
        if s == 0.0 {
            return Ok((pts[0].u, None));
        }
        let k = pts
            .windows(2)
            .position(|w| w[0].q() <= q && q <= w[1].q())
            .unwrap_or(pts.len() - 2);
        // away from the fold (both ends rising clearly in S), the Hermite guess is far closer
        // to this branch than to the other, and Newton at fixed S is regular: the fast path
        let (a, b) = (pts[k], pts[k + 1]);
        let chord = [0, 1, 2].map(|i| b.u[i] - a.u[i]);
        let (ta, tb) = (a.tangent(chord), b.tangent(chord));
        if ta[2] > 0.2 && tb[2] > 0.2 {
            if let Some((u, shot)) = self.newton_from_hermite(a, b, ta, tb, q) {
                return Ok((u, Some(shot)));
            }
        }
        self.on_segment(a, b, q)
    }

    /// Newton at fixed S from the cubic Hermite interpolant of the segment [a, b] (unit
    /// tangents `ta`, `tb` oriented along it) at the point where it reaches q; `None` when
    /// Newton fails or lands farther from the guess than a tenth of the segment (another
    /// branch).
    fn newton_from_hermite(
        &self,
        a: &FamilyPoint<Shot>,
        b: &FamilyPoint<Shot>,
        ta: [f64; 3],
        tb: [f64; 3],
        q: f64,
    ) -> Option<([f64; 3], Shot)> {
        let chord = [0, 1, 2].map(|i| b.u[i] - a.u[i]);
        let len = chord.iter().map(|c| c * c).sum::<f64>().sqrt();
        let hermite = |l: f64, i: usize| {
            let (l2, l3) = (l * l, l * l * l);
            let (h00, h10, h01, h11) = (
                2.0 * l3 - 3.0 * l2 + 1.0,
                l3 - 2.0 * l2 + l,
                -2.0 * l3 + 3.0 * l2,
                l3 - l2,
            );
            let dh = (
                6.0 * l2 - 6.0 * l,
                3.0 * l2 - 4.0 * l + 1.0,
                -6.0 * l2 + 6.0 * l,
                3.0 * l2 - 2.0 * l,
            );
            (
                h00 * a.u[i] + h10 * len * ta[i] + h01 * b.u[i] + h11 * len * tb[i],
                dh.0 * a.u[i] + dh.1 * len * ta[i] + dh.2 * b.u[i] + dh.3 * len * tb[i],
            )
        };
        let mut l = (q - a.q()) / (b.q() - a.q());
        for _ in 0..8 {
            let (qi, dqi) = hermite(l, 2);
            l = (l - (qi - q) / dqi).clamp(0.0, 1.0);
        }
        let guess = [hermite(l, 0).0, hermite(l, 1).0];
        let res = StateResidual {
            problem: &self.forms[0].problem,
            sigma: q,
            v: self.bridge.volume,
            with_neck: true,
        };
        let (u, shot, _) = self
            .bridge
            .tol
            .newton()
            .solve(&res, guess, "bridge state")
            .ok()?;
        let moved = ((u[0] - guess[0]).powi(2) + (u[1] - guess[1]).powi(2)).sqrt();
        (moved <= 0.1 * len).then_some(([u[0], u[1], q], shot))
    }

    /// Whether the stable branch ends at a symmetry-breaking bifurcation (an exactly
    /// symmetric bridge: equal spheres, equal contact angles, at large angles) rather than at
    /// a fold. The bridge loses stability there: past it the symmetric branch is unstable and
    /// the asymmetric branches that meet it run back to smaller S, so its S is the rupture
    /// distance, located to [`BRANCH_POINT_BRACKET`](crate::continuation) in the scaled
    /// unknowns. The smallest asymmetry unfolds it into a fold just before it.
    pub fn ends_at_branch_point(&self) -> bool {
        self.path.branch_point
    }

    fn unstable_unknowns(&self, s: f64) -> Result<([f64; 3], Option<Shot>), SolveError> {
        if self.path.branch_point {
            return Err(SolveError::Continuation(
                "this family ends at a symmetry-breaking bifurcation (an exactly symmetric \
                 bridge), not a fold; its unstable branch is not traced"
                    .into(),
            ));
        }
        let q = s / self.problem().scales.s;
        let (f, k) = self.fold();
        let path = continuation(&self.bridge.tol).trace(
            &self.forms,
            self.path.points[*k].clone(),
            Stop::BelowAfterFold(q),
        )?;
        let skip = path.fold.as_ref().map_or(0, |x| x.1 + 1);
        let after: Vec<&FamilyPoint<Shot>> = std::iter::once(f)
            .chain(path.points.iter().skip(skip))
            .collect();
        let k = after
            .windows(2)
            .position(|w| w[0].q() >= q && q >= w[1].q())
            .ok_or_else(|| {
                SolveError::Continuation("the unstable branch does not reach S".into())
            })?;
        self.on_segment(after[k], after[k + 1], q)
    }
}
