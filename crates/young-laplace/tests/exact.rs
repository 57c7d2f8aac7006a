//! The solver against solutions derived independently of its integrator: the first integral
//! along a profile, the cylinder and the catenoid (exact Young–Laplace solutions), and the
//! Delaunay profile written as a quadrature of the first integral.

use std::f64::consts::{FRAC_PI_2, PI};
use young_laplace::geometry::{cap_height, cap_volume};
use young_laplace::shooting::{EndCondition, Neck, ShootingProblem};
use young_laplace::state::force_from_first_integral;
use young_laplace::{Branch, Bridge, Geometry, Tolerances};

/// Integrator tolerance of the direct shots below; profile errors are a small multiple of it.
const RTOL: f64 = 1e-11;

fn paper_case() -> Geometry {
    // the paper's case (§3.2): r_i = 2 r_j, θ_i = 0, θ_j = 20°
    Geometry::spheres(1.5, 0.75, 0.0, 20f64.to_radians()).unwrap()
}

/// Eq. (9): 2π(y cos ψ + H* y²) is constant along every solution of Eq. (6); the profile is
/// integrated independently of the state solve, so this checks both.
#[test]
fn first_integral_is_conserved_along_the_profile() {
    for (geom, v, s) in [
        (paper_case(), 0.01, 0.05),
        (
            Geometry::spheres(1.0, 1.0, 70f64.to_radians(), 70f64.to_radians()).unwrap(),
            0.1,
            0.0,
        ),
        (
            Geometry::sphere_wall(1.0, 0.0, 40f64.to_radians()).unwrap(),
            1e-3,
            0.02,
        ),
    ] {
        let fam = Bridge::new(geom, v, Tolerances::default())
            .unwrap()
            .family()
            .unwrap();
        let st = fam.state(s, Branch::Stable).unwrap();
        let pts = fam.profile(&st, 200).unwrap();
        assert_eq!(pts.len(), 200);
        for [_, y, psi] in &pts {
            let f = force_from_first_integral(*y, *psi, st.h_star);
            // default tolerances promise 1e-9 relative in F*
            assert!(
                (f - st.f_star).abs() <= 1e-9 * st.f_star,
                "F* drifts to {f} from {} along the profile",
                st.f_star
            );
        }
        // the profile ends on particle j's contact line
        let [x_end, y_end, _] = pts[pts.len() - 1];
        assert!((x_end - st.x_j).abs() <= 1e-9 && (y_end - st.y_j).abs() <= 1e-9);
    }
}

/// A cylinder y = y0 solves Eq. (6) with H* = −1/(2 y0). Between spheres with
/// β_i + θ_i = β_j + θ_j = π/2 and R_i sin β_i = R_j sin β_j = y0 it is a bridge at every S,
/// of volume π y0² D − cap_i − cap_j and force 2π y0 (1 + H* y0) = π y0.
#[test]
fn cylinder_is_an_exact_bridge() {
    // r = 1 and 3: R_i = 2/3, R_j = 2 in r_ij = 1.5 units
    let (r_i, r_j) = (2.0 / 3.0, 2.0);
    let theta_i = 30f64.to_radians();
    let beta_i = FRAC_PI_2 - theta_i;
    let y0 = r_i * beta_i.sin();
    let beta_j = (y0 / r_j).asin();
    let theta_j = FRAC_PI_2 - beta_j;
    let geom = Geometry::spheres(1.0, 3.0, theta_i, theta_j).unwrap();
    assert!((geom.r_i - r_i).abs() < 1e-15);
    let h = -0.5 / y0;
    let (h_i, h_j) = (cap_height(r_i, beta_i), cap_height(r_j, beta_j));
    for s in [0.0, 0.1, 0.4] {
        let d = h_i + s + h_j;
        let v = PI * y0 * y0 * d - cap_volume(r_i, h_i) - cap_volume(r_j, h_j);
        // the shot at the exact unknowns closes with zero mismatch and the exact volume
        let p = ShootingProblem::new(geom, v, RTOL, EndCondition::Angle);
        let shot = p.shoot(p.scales.scale(h, beta_i, s), false).unwrap();
        assert!(
            shot.mismatch.abs() < 1e-9,
            "angle mismatch {}",
            shot.mismatch
        );
        assert!((shot.v - v).abs() < 1e-9 * v, "V {} vs {v}", shot.v);
        assert!((shot.end.0 - d).abs() < 1e-9 && (shot.end.1 - y0).abs() < 1e-9);
        // and the constant-volume solve finds the cylinder from its own start (S = 0)
        let fam = Bridge::new(geom, v, Tolerances::default())
            .unwrap()
            .family()
            .unwrap();
        let st = fam.state(s, Branch::Stable).unwrap();
        assert!(
            (st.h_star - h).abs() < 1e-8 * h.abs(),
            "H* {} vs {h}",
            st.h_star
        );
        assert!((st.beta_i - beta_i).abs() < 1e-8, "beta_i {}", st.beta_i);
        assert!((st.f_star - PI * y0).abs() < 1e-8 * PI * y0);
    }
}

/// H* = 0: the catenoid y = c cosh((x − x0)/c) with c = y cos ψ (Eq. 9 with H* = 0), and
/// volume π∫y² dx = (π c²/2)[x + (c/2) sinh(2(x − x0)/c)] between its ends.
#[test]
fn catenoid_is_the_zero_curvature_profile() {
    let geom = paper_case();
    let beta_i = 25f64.to_radians();
    let (y_i, psi_i) = (geom.r_i * beta_i.sin(), beta_i + geom.theta_i - FRAC_PI_2);
    let c = y_i * psi_i.cos();
    let x0 = -c * psi_i.tan().asinh();
    for end in [EndCondition::Gap, EndCondition::Angle] {
        let p = ShootingProblem::new(geom, 0.02, RTOL, end);
        let pts = p.profile(p.scales.scale(0.0, beta_i, 0.3), 120).unwrap();
        for [x, y, _] in &pts {
            let exact = c * ((x - x0) / c).cosh();
            assert!((y - exact).abs() < 1e-9, "y({x}) = {y}, catenoid {exact}");
        }
        let shot = p.shoot(p.scales.scale(0.0, beta_i, 0.3), false).unwrap();
        let prim = |x: f64| 0.5 * PI * c * c * (x + 0.5 * c * (2.0 * (x - x0) / c).sinh());
        let h_i = cap_height(geom.r_i, beta_i);
        let beta_j = shot.beta_j.unwrap();
        let h_j = cap_height(geom.r_j().unwrap(), beta_j);
        let v = prim(shot.end.0)
            - prim(0.0)
            - cap_volume(geom.r_i, h_i)
            - cap_volume(geom.r_j().unwrap(), h_j);
        assert!((shot.v - v).abs() < 1e-9 * v, "V {} vs {v}", shot.v);
        assert!(
            (force_from_first_integral(shot.end.1, shot.end.2, 0.0) - 2.0 * PI * c).abs()
                < 1e-9 * c
        );
    }
}

/// The Delaunay profile in closed form: with F*/2π = c, Eq. (9) gives cos ψ(y) =
/// (c − H* y²)/y, so the neck radius solves H* y_n² + y_n = c and the neck position is
/// x_n = ∫ cot ψ dy from y_n to y_i (an elliptic integral). With y = y_n + t² and
/// 1 − cos ψ = t² (1 + H*(y + y_n))/y the integrand is regular at the neck, and Gauss–Legendre
/// quadrature evaluates it to round-off. The same for W = π∫y² dx up to the neck.
#[test]
fn neck_matches_the_delaunay_quadrature() {
    let geom = paper_case();
    let fam = Bridge::new(geom, 0.01, Tolerances::default())
        .unwrap()
        .family()
        .unwrap();
    for s in [0.0, 0.05, 0.15] {
        let st = fam.state(s, Branch::Stable).unwrap();
        let (h, y_i) = (st.h_star, st.y_i);
        let psi_i = st.beta_i + geom.theta_i - FRAC_PI_2;
        assert!(psi_i < 0.0 && h > 0.0, "a concave bridge narrowing from i");
        let c = y_i * psi_i.cos() + h * y_i * y_i;
        let y_n = 2.0 * c / (1.0 + (1.0 + 4.0 * h * c).sqrt());
        let t_max = (y_i - y_n).sqrt();
        let (x_n, w_n) = gauss_legendre(0.0, t_max, 40, |t| {
            let y = y_n + t * t;
            let cos = (c - h * y * y) / y;
            // cot ψ dy = cos ψ / sin ψ · 2t dt with sin ψ = t √((1 + H(y + y_n))(1 + cos ψ)/y)
            let dx = 2.0 * cos / ((1.0 + h * (y + y_n)) * (1.0 + cos) / y).sqrt();
            [dx, PI * y * y * dx]
        });
        assert!(
            (st.y_neck - y_n).abs() < 1e-9 * y_n,
            "neck {} vs {y_n}",
            st.y_neck
        );
        assert!(
            (st.x_neck - x_n).abs() < 1e-9,
            "x_neck {} vs {x_n}",
            st.x_neck
        );
        let p = fam.problem();
        let shot = p
            .shoot(p.scales.scale(st.h_star, st.beta_i, st.s), true)
            .unwrap();
        let Some(Neck::Interior { w, .. }) = shot.neck else {
            panic!("interior neck expected, got {:?}", shot.neck)
        };
        assert!((w - w_n).abs() < 1e-9 * w_n, "W(neck) {w} vs {w_n}");
    }
}

/// Composite 10-point Gauss–Legendre rule of a two-component integrand on [a, b].
fn gauss_legendre(a: f64, b: f64, panels: usize, f: impl Fn(f64) -> [f64; 2]) -> (f64, f64) {
    const X: [f64; 5] = [
        0.148_874_338_981_631_2,
        0.433_395_394_129_247_2,
        0.679_409_568_299_024_4,
        0.865_063_366_688_984_5,
        0.973_906_528_517_171_7,
    ];
    const W: [f64; 5] = [
        0.295_524_224_714_752_9,
        0.269_266_719_309_996_4,
        0.219_086_362_515_982_04,
        0.149_451_349_150_580_6,
        0.066_671_344_308_688_14,
    ];
    let h = (b - a) / panels as f64;
    let mut sum = [0.0; 2];
    for k in 0..panels {
        let mid = a + (k as f64 + 0.5) * h;
        for (x, w) in X.iter().zip(W) {
            for t in [mid - 0.5 * h * x, mid + 0.5 * h * x] {
                let v = f(t);
                sum[0] += 0.5 * h * w * v[0];
                sum[1] += 0.5 * h * w * v[1];
            }
        }
    }
    (sum[0], sum[1])
}
