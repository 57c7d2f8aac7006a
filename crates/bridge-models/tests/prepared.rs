//! A prepared force (the model's force at fixed radii, angles and volume as a function of S
//! alone) is the model's force, to rounding, wherever a bridge lives (S up to the model's
//! S_B). F* = offset + exp(P): the exponent P is the same sum taken in another order, so it
//! differs by ~10 roundings of its terms, and exp turns that absolute error in P into a
//! relative one in F*; |P| ≈ |ln F*| sets the terms' size, so the tolerance is
//! 1e-13·(1 + |ln F*|) relative (they agree to ~1e-15 at F* ≈ 1).

use bridge_models::{builtin, BridgeModel, Contact, FittedBridge};

fn check(m: &dyn BridgeModel) -> usize {
    let mut prepared = 0;
    for (r_j, t_i, t_j) in [
        (Some(1.0), 0.0, 0.0),
        (Some(0.5), 0.0, 1.0),
        (Some(0.25), 0.6, 0.3),
        (None, 0.35, 0.35),
    ] {
        for v in [1e-3, 1e-2, 0.1] {
            let (c0, _) = Contact::from_physical(1.0, r_j, t_i, t_j, v, 0.0);
            let Some(p) = m.prepare_force(&c0) else {
                continue;
            };
            prepared += 1;
            let s_b = m.rupture(&c0).unwrap_or(0.3);
            for s in [0.0, 1e-3, 0.02, 0.1, 0.3].map(|s| s * s_b / 0.3) {
                let c = Contact { s, ..c0 };
                let want = m.force(&c).unwrap();
                let got = p.eval(s);
                let tol = 1e-13 * (1.0 + want.abs().ln().abs());
                assert!(
                    (got - want).abs() <= tol * want.abs(),
                    "{}: {got} vs {want} at {c:?}",
                    m.name()
                );
                // in SI units (r_ij = 0.6 mm, γ r_ij = 0.073 N/m · 0.6 mm): the force [N] at
                // the separation [m]; ln(γ r_ij) ≈ −10 joins the exponent, hence its size
                let (r_ij, g) = (6e-4, 0.073 * 6e-4);
                let si = p.in_units(r_ij, g).eval(s * r_ij);
                let tol = 1e-13 * (1.0 + (want * g).abs().ln().abs());
                assert!(
                    (si - want * g).abs() <= tol * (want * g).abs(),
                    "{} in units: {si} vs {} at {c:?}",
                    m.name(),
                    want * g
                );
            }
        }
    }
    prepared
}

#[test]
fn prepared_forces_equal_their_models() {
    let mut names = Vec::new();
    for m in builtin() {
        if check(m.as_ref()) > 0 {
            names.push(m.name().to_string());
        }
    }
    for want in ["paper", "mikami", "soulie"] {
        assert!(
            names.iter().any(|n| n.starts_with(want)),
            "{want} does not prepare: {names:?}"
        );
    }
    let best =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fits/paper-case-best.toml");
    let best = FittedBridge::from_path(&best).unwrap();
    assert!(
        check(&best) > 0,
        "the best fit (a link polynomial) does not prepare"
    );
    let combined = bridge_models::by_name("soulie+lian").unwrap();
    assert!(check(combined.as_ref()) > 0);
}
