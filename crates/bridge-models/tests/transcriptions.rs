//! Each model against an independent value: published regression numbers (Yade's test
//! suite), physical limits and bounds, and the Young–Laplace solver; and the resolution of
//! each transcription doubt.

use bridge_models::fitted::FittedBridge;
use bridge_models::mikami::Mikami;
use bridge_models::willett::{ln_force_full, F1_L3_T2};
use bridge_models::{builtin, by_name, BridgeModel, Contact};
use std::f64::consts::PI;
use std::path::Path;
use young_laplace::{Branch, Bridge, Geometry, Tolerances};

/// Yade's `checkCapillaryModels.py` (θ = 10°, R = 2 r_i r_j/(r_i + r_j)): a correct
/// transcription reproduces its forces to the digits it prints (12).
#[test]
fn yade_regression_values() {
    for (name, r_i, r_j, v, gamma, s, expect) in [
        (
            "willett-full",
            19e-6,
            35e-6,
            2e-19,
            0.027,
            2.48460e-7,
            2.07328148666e-7,
        ),
        (
            "willett-simple",
            19e-6,
            32.5e-6,
            12e-19,
            0.024,
            2.48485e-7,
            6.78192074e-7,
        ),
        (
            "rabinovich",
            19e-6,
            27.5e-6,
            36e-19,
            0.028,
            2.48535e-7,
            1.58617796928e-6,
        ),
    ] {
        let t = 10f64.to_radians();
        let (c, r_ij) = Contact::from_physical(r_i, Some(r_j), t, t, v, s);
        let f = by_name(name).unwrap().force(&c).unwrap() * gamma * r_ij;
        assert!(
            (f / expect - 1.0).abs() < 1e-10,
            "{name}: {f:e} N vs {expect:e} N"
        );
    }
}

fn yl(geom: Geometry, v: f64) -> young_laplace::FamilyTrace {
    Bridge::new(geom, v, Tolerances::default())
        .unwrap()
        .family()
        .unwrap()
}

/// θ_j in radians: Eq. (16) in degrees would be negative from θ_j = 4°; in radians it is
/// within 4 % of the solver's S_B at V = 0.01 for θ_j = 0 and 60° (the fit's own error is
/// ~3 % there), Eq. (15) within 4 % at contact, Eq. (17) within 0.05.
#[test]
fn paper_equations_take_radians() {
    let paper = FittedBridge::paper_published();
    for tj in [0.0f64, 60.0] {
        let t = tj.to_radians();
        let fam = yl(Geometry::spheres(2.0, 1.0, 0.0, t).unwrap(), 0.01);
        let rup = fam.rupture().unwrap();
        let c = Contact {
            r_i: 1.5,
            r_j: Some(0.75),
            theta_i: 0.0,
            theta_j: t,
            v: 0.01,
            s: 0.0,
        };
        let s_b = paper.rupture(&c).unwrap();
        assert!(
            (s_b / rup.s_rupture - 1.0).abs() < 0.04,
            "S_B {s_b} vs {}",
            rup.s_rupture
        );
        let f0 = fam.state(0.0, Branch::Stable).unwrap().f_star;
        assert!((paper.force(&c).unwrap() / f0 - 1.0).abs() < 0.04);
        assert!((paper.transfer(&c).unwrap() - rup.transfer_ratio_i).abs() < 0.05);
        if tj > 0.0 {
            let deg = Contact { theta_j: tj, ..c };
            assert!(paper.rupture(&deg).unwrap() < 0.0, "degrees give S_B < 0");
        }
    }
}

#[test]
fn shipped_fits_file_is_the_printed_paper() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fits/paper-published.toml");
    let file = FittedBridge::from_path(&path).unwrap();
    let built = FittedBridge::paper_published();
    assert_eq!(file.file.form, built.file.form);
    assert_eq!(file.file.domain, built.file.domain);
}

/// Mikami's lg is log₁₀: against the Young–Laplace force of equal spheres over θ = 0, 20°,
/// V = 1e-4..1e-2 and S = 0, 0.3 S_B, the log₁₀ reading has an RMS error of a few per cent,
/// the ln one several times more (the θ² term tells them apart: ln overshoots by 20–40 % at
/// θ = 20°).
#[test]
fn mikami_logarithm_is_base_ten() {
    let (mut e10, mut e_ln, mut n) = (0.0, 0.0, 0.0);
    for t in [0.0f64, 20f64.to_radians()] {
        for v in [1e-4, 1e-3, 1e-2] {
            let fam = yl(Geometry::spheres(1.0, 1.0, t, t).unwrap(), v);
            for frac in [0.0, 0.3] {
                let s = frac * fam.s_rupture();
                let exact = fam.state(s, Branch::Stable).unwrap().f_star;
                let c = Contact {
                    r_i: 1.0,
                    r_j: Some(1.0),
                    theta_i: t,
                    theta_j: t,
                    v,
                    s,
                };
                e10 += (PI * Mikami::reduced_force(&c, f64::log10, None) / exact - 1.0).powi(2);
                e_ln += (PI * Mikami::reduced_force(&c, f64::ln, None) / exact - 1.0).powi(2);
                n += 1.0;
            }
        }
    }
    let (e10, e_ln) = ((e10 / n).sqrt(), (e_ln / n).sqrt());
    assert!(
        e10 < 0.07 && e_ln > 2.0 * e10,
        "RMS: log10 {e10:.3}, ln {e_ln:.3}"
    );
}

/// A sphere on a plane holds at most F = 4πγR cos θ (the V → 0 limit at contact, which the
/// force only falls from): the printed −0.12 breaks it, −0.012 does not.
#[test]
fn mikami_wall_coefficient_respects_the_ceiling() {
    for v_r in [1e-4, 1e-3, 1e-2] {
        // V_R = v/R³ = 8 V with R = r_ij/2
        let c = Contact {
            r_i: 0.5,
            r_j: None,
            theta_i: 0.0,
            theta_j: 0.0,
            v: v_r / 8.0,
            s: 0.0,
        };
        let good = Mikami::reduced_force(&c, f64::log10, None);
        let bad = Mikami::reduced_force(&c, f64::log10, Some(-0.12));
        assert!(good < 4.0, "V_R {v_r}: {good}");
        assert!(bad > 4.0, "V_R {v_r}: {bad}");
    }
    let wall = Contact {
        r_i: 0.5,
        r_j: None,
        theta_i: 0.0,
        theta_j: 0.0,
        v: 1e-4,
        s: 0.0,
    };
    // in r_ij units the ceiling 4πγR = 2π γ r_ij
    assert!(Mikami.force(&wall).unwrap() < 2.0 * PI);
}

/// Willett's f₁ ln³V*·θ² coefficient is 0.00029076: with 0.0029076 the force at contact
/// exceeds cos θ (its V → 0 limit, from which it only falls) inside the fitted range.
#[test]
fn willett_f1_coefficient() {
    for t in [0.2f64, 0.5, 0.8] {
        for v in [1e-4, 1e-3, 1e-2, 0.1] {
            let good = ln_force_full(t, v, 0.0, F1_L3_T2).exp();
            assert!(good <= t.cos(), "theta {t}, V {v}: {good} > cos theta");
        }
        let wrong = ln_force_full(t, 1e-4, 0.0, 0.0029076).exp();
        assert!(wrong > t.cos(), "theta {t}: {wrong}");
    }
}

/// The toroidal construction: its β_j satisfies the radial closure it was derived from, and
/// at small volume its force approaches the solver's (the circle is exact as V → 0).
#[test]
fn toroidal_closes_and_converges() {
    use bridge_models::toroidal::solve;
    let (ti, tj) = (20f64.to_radians(), 50f64.to_radians());
    let geom = Geometry::spheres(3.0, 1.0, ti, tj).unwrap();
    let mut last = f64::INFINITY;
    for v in [1e-3f64, 1e-5, 1e-7] {
        let s = 0.3 * v.cbrt();
        let c = Contact {
            r_i: geom.r_i,
            r_j: geom.r_j(),
            theta_i: ti,
            theta_j: tj,
            v,
            s,
        };
        let t = solve(&c).unwrap();
        assert!((t.v - v).abs() < 1e-9 * v);
        let (r_i, r_j) = (geom.r_i, geom.r_j().unwrap());
        let closure = r_i * t.beta_i.sin()
            + t.rho * ((t.beta_i + ti).sin() - (t.beta_j + tj).sin())
            - r_j * t.beta_j.sin();
        assert!(closure.abs() < 1e-12, "closure {closure:e}");
        let exact = yl(geom, v).state(s, Branch::Stable).unwrap().f_star;
        let err = (t.f_star / exact - 1.0).abs();
        assert!(err < last, "V {v}: error {err:.4} did not fall");
        last = err;
    }
    // the error falls like the contact radius ~V^¼ (2 % at V = 1e-7)
    assert!(last < 0.03, "toroidal within 3 % at V = 1e-7 ({last})");
}

/// Limits every force model must meet: at contact and V → 0 (inside its range), F* → 2π cos θ
/// for equal spheres (π(cos θ_i + cos θ_j) in r_ij units), within the models' own accuracy
/// (10 %), and the force falls with S.
#[test]
fn forces_reach_the_small_volume_limit_and_fall_with_separation() {
    let t = 20f64.to_radians();
    let mut checked = 0;
    for m in builtin() {
        let c = Contact {
            r_i: 1.0,
            r_j: Some(1.0),
            theta_i: t,
            theta_j: t,
            v: 1e-4,
            s: 0.0,
        };
        if m.check(&c).is_err() {
            continue;
        }
        let Some(f0) = m.force(&c) else { continue };
        assert!(
            (f0 / (2.0 * PI * t.cos()) - 1.0).abs() < 0.1,
            "{}: F*(0) = {f0}",
            m.name()
        );
        let s_b = m.rupture(&c).unwrap_or(0.05);
        let f1 = m.force(&c.at(0.5 * s_b)).unwrap();
        assert!(f1 < f0, "{}: F* does not fall with S", m.name());
        checked += 1;
    }
    // equal spheres at 20°, V = 1e-4 are inside every one-angle sphere model's range
    assert!(checked >= 7, "only {checked} models checked");
}

#[test]
fn outside_the_validity_range_is_named() {
    let c = Contact {
        r_i: 1.0,
        r_j: Some(1.0),
        theta_i: 0.0,
        theta_j: 0.0,
        v: 0.5,
        s: 0.0,
    };
    let e = Mikami.check(&c).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("mikami") && msg.contains("v/R^3") && msg.contains("= 0.5 "),
        "{msg}"
    );
    let unequal = Contact {
        theta_j: 0.3,
        v: 1e-3,
        ..c
    };
    assert!(Mikami
        .check(&unequal)
        .unwrap_err()
        .to_string()
        .contains("theta"));
}

/// Each range is checked in the scale its source states it in. Mikami et al. give V_R = v/R³
/// in [1e-5, 0.1] with R the sphere's radius: R = r_ij for equal spheres, r_ij/2 on a wall
/// (Contact::from_physical), so the wall's range ends at V = v/r_ij³ = 0.1/8 and starts at
/// 1e-5/8. Soulié et al. scale by the larger radius R₂ = 1.5 r_ij at Ψ = 2. The margins
/// 1 ± 1e-9 step off each end by more than rounding (1e-16) and less than any real volume.
#[test]
fn validity_ranges_are_checked_in_each_sources_scale() {
    let (inside, outside) = (1.0 - 1e-9, 1.0 + 1e-9);
    let ok = |m: &dyn BridgeModel, c: &Contact| m.check(c).is_ok();
    let spheres = Contact {
        r_i: 1.0,
        r_j: Some(1.0),
        theta_i: 0.0,
        theta_j: 0.0,
        v: 0.1,
        s: 0.0,
    };
    let wall = Contact {
        r_i: 0.5,
        r_j: None,
        ..spheres
    };
    for (c, hi, lo) in [(spheres, 0.1, 1e-5), (wall, 0.1 / 8.0, 1e-5 / 8.0)] {
        assert!(
            ok(
                &Mikami,
                &Contact {
                    v: hi * inside,
                    ..c
                }
            ),
            "{c:?}"
        );
        assert!(
            !ok(
                &Mikami,
                &Contact {
                    v: hi * outside,
                    ..c
                }
            ),
            "{c:?}"
        );
        assert!(
            ok(
                &Mikami,
                &Contact {
                    v: lo * outside,
                    ..c
                }
            ),
            "{c:?}"
        );
        assert!(
            !ok(
                &Mikami,
                &Contact {
                    v: lo * inside,
                    ..c
                }
            ),
            "{c:?}"
        );
    }
    // the case: half a 5 wt % film of a 0.92 mm filler on the wall, 0.2039 mm³, is
    // V_R = 0.2039/0.92³ = 0.262, outside (it read V = 0.0327 and passed before)
    let (filler, _) = Contact::from_physical(0.92, None, 0.0, 0.0, 0.2039, 0.01);
    let e = Mikami.check(&filler).unwrap_err();
    assert!(
        (e.value / (0.2039 / 0.92f64.powi(3)) - 1.0).abs() < 1e-12,
        "{e}"
    );
    assert!(e.to_string().contains("sphere's radius"), "{e}");
    // Soulié at r_i = 2 r_j: R₂ = r_i = 1.5 r_ij, V₂ = V/3.375
    let soulie = by_name("soulie").unwrap();
    let pair = Contact {
        r_i: 1.5,
        r_j: Some(0.75),
        ..spheres
    };
    let v2 = |v: f64| Contact {
        v: v * 3.375,
        ..pair
    };
    assert!(ok(soulie.as_ref(), &v2(0.1 * inside)));
    assert!(!ok(soulie.as_ref(), &v2(0.1 * outside)));
    // a sphere–wall fits file covers walls only, a sphere–sphere one spheres only
    let published = FittedBridge::paper_published();
    let mut wall_fit = published.file.clone();
    wall_fit.domain.wall = true;
    wall_fit.domain.size_ratio = [1.0, 1.0];
    let wall_fit = FittedBridge::from_file(wall_fit, "test");
    let in_domain = Contact { v: 0.01, ..wall };
    assert!(ok(&wall_fit, &in_domain));
    assert!(!ok(&wall_fit, &Contact { v: 0.01, ..spheres }));
    assert!(!ok(&published, &in_domain));
}

/// Each printed formula evaluated by hand at one point (θ = 20°; the expected values were
/// computed from the formulas as printed in each module's docs, outside this code, in Python's
/// double precision): a transcription slip in a coefficient or an exponent moves them far
/// beyond the 1e-12 allowed for rounding.
#[test]
fn printed_formulas_evaluated_by_hand() {
    let t = 20f64.to_radians();
    let equal = |v: f64, s: f64| Contact {
        r_i: 1.0,
        r_j: Some(1.0),
        theta_i: t,
        theta_j: t,
        v,
        s,
    };
    let wall = Contact {
        r_i: 0.5,
        r_j: None,
        ..equal(1e-3, 0.0)
    };
    let pair = Contact {
        r_i: 1.5,
        r_j: Some(0.75),
        ..equal(0.01, 0.02)
    };
    let by = |n: &str| by_name(n).unwrap();
    for (what, got, want) in [
        // (1 + θ/2) V^⅓
        (
            "lian S_B",
            by("lian").rupture(&equal(1e-3, 0.0)),
            0.11745329251994333,
        ),
        // (0.62 θ + 0.99) V_R^0.34, R = r_ij
        (
            "mikami S_B, spheres",
            Mikami.rupture(&equal(1e-3, 0.0)),
            0.11521229456430158,
        ),
        // R (0.22 θ + 0.95) V_R^0.32 with R = r_ij/2, V_R = 8V
        (
            "mikami S_B, wall",
            Mikami.rupture(&wall),
            0.10950711271665203,
        ),
        // π√(R₁R₂)(c + exp(a S/R₂ + b)), V₂ = V/R₂³
        ("soulie F*", by("soulie").force(&pair), 4.274140749355236),
        (
            "weigert F*",
            by("weigert").force(&equal(1e-3, 0.02)),
            3.0622435999243383,
        ),
        (
            "rabinovich F*",
            by("rabinovich").force(&equal(1e-3, 0.02)),
            2.543752695262576,
        ),
        (
            "lambert F*",
            by("lambert").force(&equal(1e-3, 0.02)),
            2.2366293223304106,
        ),
        (
            "lian-seville F*",
            by("lian-seville").force(&equal(1e-3, 0.02)),
            2.3977135021291773,
        ),
        (
            "lian-seville S_c",
            by("lian-seville").rupture(&equal(1e-3, 0.0)),
            0.11862782544514275,
        ),
    ] {
        let got = got.unwrap();
        assert!(
            (got / want - 1.0).abs() < 1e-12,
            "{what}: {got} against {want}"
        );
    }
}

#[test]
fn malformed_fits_files_name_file_line_and_field() {
    let good = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fits/paper-published.toml"),
    )
    .unwrap();
    let p = Path::new("fits/broken.toml");
    // a wrong type: the line of the key and its name
    let text = good.replace("s_b_exp = 0.32", "s_b_exp = \"0.32\"");
    let line = text.lines().position(|l| l.starts_with("s_b_exp")).unwrap() + 1;
    let msg = FittedBridge::from_toml(&text, p).unwrap_err().to_string();
    assert!(
        msg.contains("fits/broken.toml") && msg.contains(&format!("line {line}")),
        "{msg}"
    );
    assert!(msg.contains("s_b_exp"), "{msg}");
    // a missing key
    let text = good.replace("tf_d = [0.076, -0.186, 0.3]\n", "");
    let msg = FittedBridge::from_toml(&text, p).unwrap_err().to_string();
    assert!(msg.contains("tf_d"), "{msg}");
    // an unknown key
    let text = good.replace("wall = false", "wall = false\nwalls = true");
    let msg = FittedBridge::from_toml(&text, p).unwrap_err().to_string();
    assert!(msg.contains("walls"), "{msg}");
    // a value outside its range
    let text = good.replace("volume = [1e-4, 0.1]", "volume = [-1e-4, 0.1]");
    let msg = FittedBridge::from_toml(&text, p).unwrap_err().to_string();
    assert!(msg.contains("domain.volume"), "{msg}");
    // a missing file
    let msg = FittedBridge::from_path(Path::new("fits/none.toml"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("fits/none.toml"), "{msg}");
}
