//! The liquid's life cycle (paper §3.4): a bridge forms at contact from the films (Eqs.
//! 18–19), pulls with its model's force from S = 0, ruptures at its model's S_B and returns
//! its liquid by TF_i; liquid is conserved to round-off; bridges survive neighbour rebuilds.

use bridge_models::{BridgeModel, Contact, FittedBridge};
use dem::engine::liquid::{cap_share, Events, Liquid, Model, WallWetting, Wetting};
use dem::{Adhesion, Interaction, Laws, Particles, System, Touching, Wall, WallEntry, V3};
use std::sync::Arc;

mod common;
use common::{film, wetting, GAMMA, GLASS, R_ADDITIVE, R_FILLER};

/// Glass particles of `kinds` kinds and glass walls, with restitution `e` and friction `mu`
/// (no rolling friction) for every pair.
fn glass(kinds: usize, e: f64, mu: f64) -> Laws {
    let x = Interaction {
        restitution: e,
        friction: mu,
        rolling_friction: 0.0,
    };
    Laws::hertz_mindlin(&vec![GLASS; kinds], &[GLASS], |_, _| x, |_, _| x)
}

/// A step's touching pairs as the pair loop reports them, in one chunk.
fn touching(pairs: &[(u32, u32)]) -> Touching<'_> {
    Touching::pairs(vec![pairs])
}

fn pair(gap: f64) -> Particles {
    let mut p = Particles::default();
    p.push(0, R_FILLER, GLASS.density, V3::zeros());
    p.push(
        1,
        R_ADDITIVE,
        GLASS.density,
        V3::new(R_FILLER + R_ADDITIVE + gap, 0.0, 0.0),
    );
    p
}

/// The model contact of the pair at surface gap `s` [m] (filler = the model's i).
fn contact(v: f64, s: f64) -> (Contact, f64) {
    Contact::from_physical(
        R_FILLER,
        Some(R_ADDITIVE),
        0.0,
        60f64.to_radians(),
        v,
        s.max(0.0),
    )
}

#[test]
fn a_bridge_lives_from_contact_to_its_rupture_distance() {
    let mut liquid = Liquid::new(vec![film(), 0.0], wetting());
    let total0 = liquid.total();
    let model = FittedBridge::paper_published();
    // touching (a slight overlap): the bridge forms from the filler's cap alone
    let mut p = pair(-1e-7);
    let ev = liquid.apply(&mut p, &touching(&[(0, 1)]), &mut Adhesion::none());
    assert_eq!(ev.formed, 1);
    let v = liquid.bridge(0, 1).unwrap().volume;
    let want_v = film() * cap_share(R_FILLER, R_ADDITIVE);
    assert!((v - want_v).abs() <= 1e-15 * want_v, "V {v} vs {want_v}");
    // the force at S = 0 is the model's contact value, attractive along the line of centres
    // (to 1e-14: the DEM's prepared law in SI units carries ln(γ r_ij) ≈ −10 in its exponent,
    // ~10 roundings of 1e-16·10 there)
    let (c, r_ij) = contact(v, 0.0);
    let f0 = model.force(&c).unwrap() * GAMMA * r_ij;
    assert!((p.force[0].x - f0).abs() <= 1e-14 * f0 && p.force[0].x > 0.0);
    assert!((p.force[1].x + f0).abs() <= 1e-14 * f0);
    // one bridge: its mean and largest force are its force
    let sums = liquid.sums(&p);
    let (mean, max) = (sums.mean_force(), sums.force_max);
    assert!(
        (mean - f0).abs() <= 1e-14 * f0 && mean == max,
        "{mean} {max} vs {f0}"
    );
    // pulled apart in steps of 1e-4 S_B: ruptures at the first gap past S_B r_ij
    let s_b = model.rupture(&c).unwrap() * r_ij;
    let tf = model.transfer(&c).unwrap();
    let ds = 1e-4 * s_b;
    let mut s = 0.0;
    loop {
        s += ds;
        let mut q = pair(s);
        let ev = liquid.apply(&mut q, &touching(&[]), &mut Adhesion::none());
        assert!(
            (liquid.total() - total0).abs() <= 1e-12 * total0,
            "liquid drifts"
        );
        if ev.ruptured == 1 {
            break;
        }
        assert!(q.force[0].x > 0.0, "no force at s = {s} < s_B = {s_b}");
        assert!(s < 2.0 * s_b, "no rupture by s = {s}");
    }
    assert!(s > s_b && s - ds <= s_b, "ruptured at {s}, s_B = {s_b}");
    assert!(liquid.bridges().is_empty());
    // the filler (the model's i) takes back TF_i of the bridge, the additive the rest
    let back = liquid.film[0] - (film() - want_v);
    assert!((back - tf * v).abs() <= 1e-12 * v, "{back} vs {}", tf * v);
    assert!((liquid.film[1] - (1.0 - tf) * v).abs() <= 1e-12 * v);
    assert!((liquid.total() - total0).abs() <= 1e-15 * total0);
}

/// The transfer's direction does not depend on the pair's order: at rupture the model's
/// particle i (the larger; at equal radii the one of the lower id) takes back exactly TF_i·V
/// and j the rest (1e-15 relative: two additions). With the smaller particle first in memory
/// and in id, and with equal radii of different contact angles whose ids run against their
/// memory order; both films loaded, so both give to the bridge.
#[test]
fn rupture_returns_tf_i_to_the_models_particle_i_in_any_order() {
    let model = FittedBridge::paper_published();
    let cases = [
        // (radius, kind) of the particles pushed first and second, ids reversed
        ([(R_ADDITIVE, 1u8), (R_FILLER, 0u8)], false),
        ([(R_FILLER, 1), (R_FILLER, 0)], true),
    ];
    for ([(ra, ka), (rb, kb)], reversed) in cases {
        let mut p = Particles::default();
        p.push(ka, ra, GLASS.density, V3::zeros());
        p.push(kb, rb, GLASS.density, V3::zeros());
        if reversed {
            p.permute(&[1, 0]);
        }
        let at = |p: &mut Particles, gap: f64| {
            p.pos[0] = V3::zeros();
            p.pos[1] = V3::new(p.radius[0] + p.radius[1] + gap, 0.0, 0.0);
        };
        at(&mut p, -1e-7);
        // the model's i by the rule, found here from radii and ids alone
        let i = if p.radius[0] != p.radius[1] {
            usize::from(p.radius[1] > p.radius[0])
        } else {
            usize::from(p.id[1] < p.id[0])
        };
        let j = 1 - i;
        let films = vec![film(), 0.5 * film()];
        let mut liquid = Liquid::new(films.clone(), wetting());
        let ev = liquid.apply(&mut p, &touching(&[(0, 1)]), &mut Adhesion::none());
        assert_eq!(ev.formed, 1);
        let (id_i, id_j) = (p.id[i] as usize, p.id[j] as usize);
        let v = liquid.bridge(0, 1).unwrap().volume;
        let after_formation = liquid.film.clone();
        let w = wetting();
        let (c, r_ij) = Contact::from_physical(
            p.radius[i],
            Some(p.radius[j]),
            w.angle[p.kind[i] as usize],
            w.angle[p.kind[j] as usize],
            v,
            0.0,
        );
        let tf = model.transfer(&c).unwrap();
        assert!(
            (tf - 0.5).abs() > 0.05,
            "TF_i {tf}: the direction would not show"
        );
        at(&mut p, 1.01 * model.rupture(&c).unwrap() * r_ij);
        let ev = liquid.apply(&mut p, &touching(&[]), &mut Adhesion::none());
        assert_eq!(ev.ruptured, 1);
        let gain = |id: usize| liquid.film[id] - after_formation[id];
        assert!(
            (gain(id_i) - tf * v).abs() <= 1e-15 * v,
            "i gains {} of {v}, TF_i·V = {}",
            gain(id_i),
            tf * v
        );
        assert!((gain(id_j) - (1.0 - tf) * v).abs() <= 1e-15 * v);
    }
}

#[test]
fn no_bridge_forms_without_liquid() {
    let mut liquid = Liquid::new(vec![0.0, 0.0], wetting());
    let mut p = pair(-1e-7);
    let ev = liquid.apply(&mut p, &touching(&[(0, 1)]), &mut Adhesion::none());
    assert_eq!(ev.formed, 0);
    assert!(liquid.bridges().is_empty() && p.force[0] == V3::zeros());
    // a film whose cap would make a bridge below the least volume (V = 1e-5 r_ij³) keeps
    // its liquid: here the cap is 1e-7 r_ij³
    let r_ij = 2.0 * R_FILLER * R_ADDITIVE / (R_FILLER + R_ADDITIVE);
    let tiny = 1e-7 * r_ij.powi(3) / cap_share(R_FILLER, R_ADDITIVE);
    let mut liquid = Liquid::new(vec![tiny, 0.0], wetting());
    let ev = liquid.apply(&mut p, &touching(&[(0, 1)]), &mut Adhesion::none());
    assert_eq!(ev.formed, 0);
    assert_eq!(liquid.film, [tiny, 0.0]);
}

/// One list holds bridges whose model prepares its force law (the published Eqs. 15–17,
/// filler–additive) and bridges whose model is evaluated each step (Willett et al.'s full
/// form, additive–additive, which has no prepared form): each pulls with its own model's
/// force at S = 0, and a particle in both adds them.
#[test]
fn prepared_and_evaluated_models_share_the_bridge_list() {
    let paper: Model = Arc::new(FittedBridge::paper_published());
    let willett: Model = Arc::from(bridge_models::by_name("willett-full").unwrap());
    let mut w = wetting();
    w.angle = vec![0.0, 0.0];
    w.model = vec![
        vec![paper.clone(), paper.clone()],
        vec![paper.clone(), willett.clone()],
    ];
    // filler, additive touching it, a second additive touching the first (overlaps 1e-7 m)
    let mut p = Particles::default();
    let x1 = R_FILLER + R_ADDITIVE - 1e-7;
    p.push(0, R_FILLER, GLASS.density, V3::zeros());
    p.push(1, R_ADDITIVE, GLASS.density, V3::new(x1, 0.0, 0.0));
    let x2 = x1 + 2.0 * R_ADDITIVE - 1e-7;
    p.push(1, R_ADDITIVE, GLASS.density, V3::new(x2, 0.0, 0.0));
    let mut liquid = Liquid::new(vec![film(), 0.1 * film(), 0.1 * film()], w);
    let ev = liquid.apply(&mut p, &touching(&[(0, 1), (1, 2)]), &mut Adhesion::none());
    assert_eq!(ev.formed, 2);
    let at_contact = |m: &Model, (r_i, r_j): (f64, f64), v: f64| {
        let (c, r_ij) = Contact::from_physical(r_i, Some(r_j), 0.0, 0.0, v, 0.0);
        m.force(&c).unwrap() * GAMMA * r_ij
    };
    let (c12, _) = Contact::from_physical(R_ADDITIVE, Some(R_ADDITIVE), 0.0, 0.0, 0.01, 0.0);
    assert!(
        willett.prepare_force(&c12).is_none(),
        "the test needs a model without a prepared law"
    );
    let f01 = at_contact(
        &paper,
        (R_FILLER, R_ADDITIVE),
        liquid.bridge(0, 1).unwrap().volume,
    );
    let f12 = at_contact(
        &willett,
        (R_ADDITIVE, R_ADDITIVE),
        liquid.bridge(1, 2).unwrap().volume,
    );
    assert!(f01 > 0.0 && f12 > 0.0);
    // prepared: its law in SI units carries ln(γ r_ij) ≈ −10 in the exponent, so ~10
    // roundings of 1e-16·10 there: ~1e-14 relative in F; evaluated: the model's own number
    // times d/|d| along x, two roundings (1e-15)
    assert!(
        (p.force[0].x - f01).abs() <= 1e-14 * f01,
        "{} vs {f01}",
        p.force[0].x
    );
    assert!(
        (p.force[2].x + f12).abs() <= 1e-15 * f12,
        "{} vs {f12}",
        p.force[2].x
    );
    let mid = p.force[1].x - (f12 - f01);
    assert!(mid.abs() <= 1e-14 * (f01 + f12), "particle 1 off by {mid}");
}

/// A bridge stays its pair's through a re-sort of the particles: the pair touching again
/// (fresh) forms no second bridge, a pair without one forms one, and once a bridge has
/// ruptured its pair can form a new one. Four fillers in a row, each touching the next
/// (overlaps 1e-7 m); re-sorted in reverse after the first step.
#[test]
fn bridges_keep_their_pairs_through_re_sorts() {
    let mut p = Particles::default();
    let x = |k: usize| k as f64 * (2.0 * R_FILLER - 1e-7);
    for k in 0..4 {
        p.push(0, R_FILLER, GLASS.density, V3::new(x(k), 0.0, 0.0));
    }
    let mut liquid = Liquid::new(vec![film(); 4], wetting());
    let total0 = liquid.total();
    let ev = liquid.apply(&mut p, &touching(&[(0, 1), (2, 3)]), &mut Adhesion::none());
    assert_eq!(ev.formed, 2);
    // new index k holds id 3 − k
    p.permute(&[3, 2, 1, 0]);
    let step = |liquid: &mut Liquid, p: &mut Particles, pairs: &[(u32, u32)], re_sorted| {
        let mut t = touching(pairs);
        t.reordered = re_sorted;
        liquid.apply(p, &t, &mut Adhesion::none())
    };
    // ids (3, 2), (2, 1), (1, 0): only (1, 2) has no bridge
    let ev = step(&mut liquid, &mut p, &[(0, 1), (1, 2), (2, 3)], true);
    assert_eq!((ev.formed, ev.ruptured), (1, 0));
    assert_eq!(liquid.bridges().len(), 3);
    assert!(liquid.bridge(1, 2).is_some() && liquid.bridge(0, 1).is_some());
    // id 0 (index 3) far away: its bridge ruptures; back in contact, it forms a new one
    p.pos[3] = V3::new(100.0 * R_FILLER, 0.0, 0.0);
    let ev = step(&mut liquid, &mut p, &[(0, 1), (1, 2)], false);
    assert_eq!((ev.formed, ev.ruptured), (0, 1));
    assert!(liquid.bridge(0, 1).is_none());
    p.pos[3] = V3::new(x(0), 0.0, 0.0);
    let ev = step(&mut liquid, &mut p, &[(2, 3)], false);
    assert_eq!((ev.formed, ev.ruptured), (1, 0));
    assert!(liquid.bridge(0, 1).is_some());
    // conserved to round-off: a few additions of volumes ~1e-10 m³
    assert!((liquid.total() - total0).abs() <= 1e-15 * total0);
}

/// A bridged pair in a [`System`]: while the particles touch, the contact law pulls with the
/// bridge's force at contact (the liquid's own F at S = 0, set once in the contact's history)
/// and the liquid leaves the bridge alone; once they part, the liquid evaluates it again and
/// it ruptures past S_B. Against the same pair stepped with every bridge evaluated by the
/// liquid ([`Adhesion::none`]): the same motion to round-off, the same rupture step, and the
/// pull is the model's contact value. (Two code paths of this code compared with each other;
/// the independent reference is the model's own force, checked every step.)
#[test]
fn touching_bridges_pull_through_the_contact_law() {
    let laws = glass(2, 0.5, 0.5);
    let mut p = pair(-1e-7);
    p.vel[1] = V3::new(0.0, 0.02, 0.0); // a little shear, so the spring loads
    let dt = 1e-7;
    let system = || {
        System::builder(p.clone(), laws.clone())
            .time_step(dt)
            .skin(0.05 * R_ADDITIVE)
            .gravity(V3::zeros())
            .build()
            .unwrap()
    };
    let (mut handed, mut kept) = (system(), system());
    let (mut lh, mut lk) = (
        Liquid::new(vec![film(), 0.0], wetting()),
        Liquid::new(vec![film(), 0.0], wetting()),
    );
    let total0 = lh.total();
    let step = |sys: &mut System, l: &mut Liquid, own: bool| {
        let mut ev = Events::default();
        sys.advance_with(|p, t, adhesion| {
            ev = if own {
                l.apply(p, t, &mut Adhesion::none())
            } else {
                l.apply(p, t, adhesion)
            }
        });
        ev
    };
    let by_id = |sys: &System, id: u32| {
        let q = sys.particles();
        let k = q.id.iter().position(|&i| i == id).unwrap();
        (q.pos[k], q.force[k])
    };
    let model = FittedBridge::paper_published();
    // the pair holds together (the pull against Hertz's repulsion) for 3,000 steps
    let mut steps = 0u64;
    let (mut pulled, mut worst) = (0, 0.0f64);
    for k in 0..3000 {
        step(&mut handed, &mut lh, false);
        step(&mut kept, &mut lk, true);
        steps += 1;
        let (xa, fa) = by_id(&handed, 0);
        let (xb, fb) = by_id(&kept, 0);
        worst = worst.max((fa - fb).norm() / fb.norm());
        assert!(
            (xa - xb).norm() <= 1e-15 * R_FILLER,
            "step {k}: {xa} vs {xb}"
        );
        if let Some(pull) = lh.contact_pull(0) {
            pulled += 1;
            let v = lh.bridges()[0].volume;
            let (c, r_ij) = contact(v, 0.0);
            let f0 = model.force(&c).unwrap() * GAMMA * r_ij;
            // the prepared law's exp against the model's own evaluation (see above)
            assert!((pull - f0).abs() <= 1e-14 * f0, "{pull} vs {f0}");
        }
        assert!(lk.contact_pull(0).is_none());
    }
    // handed over in the step it formed (which evaluated it itself), and kept there
    assert_eq!(pulled, 3000);
    // forces of 1e-4 N, sums of the same terms in another order: measured 1.2e-12 at most,
    // round-off that the contact's stiffness amplifies (1e-15 r of travel gives 1e-12 N/N)
    assert!(worst <= 1e-10, "forces differ by {worst:e} relative");
    // then pulled apart: the bridge goes back to the liquid, ruptures at the same step
    for sys in [&mut handed, &mut kept] {
        for k in 0..2 {
            let sign = if sys.particles().id[k] == 0 {
                -1.0
            } else {
                1.0
            };
            sys.set_velocity(k, V3::new(0.25 * sign, 0.0, 0.0), V3::zeros());
        }
    }
    loop {
        let (eh, ek) = (
            step(&mut handed, &mut lh, false),
            step(&mut kept, &mut lk, true),
        );
        steps += 1;
        assert_eq!(eh.ruptured, ek.ruptured, "step {steps}");
        let (xa, xb) = (by_id(&handed, 1).0, by_id(&kept, 1).0);
        assert!(
            (xa - xb).norm() <= 1e-12 * R_FILLER,
            "step {steps}: {xa} vs {xb}"
        );
        if let Some(b) = lh.bridges().first() {
            let s = (xa - by_id(&handed, 0).0).norm() - R_FILLER - R_ADDITIVE;
            assert_eq!(lh.contact_pull(0).is_some(), s <= 0.0, "s = {s}");
            assert!(s <= b.rupture_at);
        }
        if eh.ruptured == 1 {
            break;
        }
        assert!(steps < 1_000_000, "no rupture");
    }
    for l in [&lh, &lk] {
        assert!(l.bridges().is_empty());
        assert!((l.total() - total0).abs() <= 1e-15 * total0);
    }
    // the transfer ratio read at either rupture (the same step, positions 1e-12 r apart)
    for (a, b) in lh.film.iter().zip(&lk.film) {
        assert!((a - b).abs() <= 1e-12 * total0, "{a} vs {b}");
    }
}

/// Two particles flying apart in a [`System`] whose Verlet skin (0.05 r) is far below the
/// rupture distance: the bridge outlives every neighbour rebuild until s passes S_B r_ij.
#[test]
fn bridges_outlive_neighbour_rebuilds_until_they_rupture() {
    let laws = glass(2, 0.9, 0.0);
    let mut p = pair(-1e-7);
    p.vel[0] = V3::new(-0.5, 0.0, 0.0);
    p.vel[1] = V3::new(0.5, 0.0, 0.0);
    let dt = 1e-7;
    let mut sys = System::builder(p, laws)
        .time_step(dt)
        .skin(0.05 * R_ADDITIVE)
        .gravity(V3::zeros())
        .build()
        .unwrap();
    let mut liquid = Liquid::new(vec![film(), 0.0], wetting());
    let total0 = liquid.total();
    let model = FittedBridge::paper_published();
    let (mut formed, mut last_alive, mut volume) = (0, 0.0f64, 0.0);
    for _ in 0..200_000 {
        let ev = liquid.advance(&mut sys);
        let Events {
            formed: f,
            ruptured,
            ..
        } = ev;
        formed += f;
        let q = sys.particles();
        let (a, b) = if q.id[0] == 0 { (0, 1) } else { (1, 0) };
        let s = (q.pos[b] - q.pos[a]).norm() - R_FILLER - R_ADDITIVE;
        let s_b = |v: f64| {
            let (c, r_ij) = contact(v, 0.0);
            model.rupture(&c).unwrap() * r_ij
        };
        if let Some(v) = liquid.bridge(0, 1).map(|b| b.volume) {
            (last_alive, volume) = (s, v);
            assert!(s <= s_b(v), "alive at {s} past s_B = {}", s_b(v));
        }
        if ruptured == 1 {
            assert!(
                s > s_b(volume),
                "ruptured at {s} before s_B = {}",
                s_b(volume)
            );
            // the skin is 0.05 r_j: the bridge lived through many rebuilds' worth of travel
            assert!(
                last_alive > 5.0 * 0.05 * R_ADDITIVE,
                "lived to {last_alive} only"
            );
            break;
        }
    }
    assert_eq!(formed, 1);
    assert!(liquid.bridges().is_empty(), "the bridge never ruptured");
    assert!(sys.stats.rebuilds >= 2, "{} rebuilds", sys.stats.rebuilds);
    assert!((liquid.total() - total0).abs() <= 1e-15 * total0);
}

/// A wetted particle leaving the floor: a wall bridge forms at contact with half of its film
/// (Eq. 18 as R_j → ∞), pulls it towards the wall with the wall model's force from S = 0
/// (r_ij = 2r), ruptures at the first gap past S_B·2r, and gives all of its liquid back: the
/// wall stays dry (§3.4). While the particle touches the floor the bridge pulls through the
/// floor's contact law (handed over in the step it forms, taken back when the particle
/// leaves): the same motion, to round-off, as a twin whose liquid evaluates the bridge itself
/// every step ([`Adhesion::none`]), and the same rupture step. (The twin is this code's other
/// path; the independent references are the model's force at each gap, the rupture at S_B and
/// the liquid's exact return.)
#[test]
fn wall_bridges_return_all_their_liquid() {
    let laws = glass(1, 0.9, 0.0);
    let mut p = Particles::default();
    p.push(
        0,
        R_FILLER,
        GLASS.density,
        V3::new(0.0, 0.0, R_FILLER - 1e-7),
    );
    p.vel[0] = V3::new(0.0, 0.0, 0.5);
    let floor = WallEntry {
        wall: Wall::Plane { z: 0.0, up: true },
        material: 0,
    };
    let system = || {
        System::builder(p.clone(), laws.clone())
            .walls(vec![floor.clone()])
            .time_step(1e-7)
            .skin(0.05 * R_FILLER)
            .gravity(V3::zeros())
            .build()
            .unwrap()
    };
    let mikami: Model = Arc::from(bridge_models::by_name("mikami").unwrap());
    let theta = 20f64.to_radians();
    let wetting = Wetting {
        gamma: GAMMA,
        angle: vec![theta],
        model: vec![vec![mikami.clone()]],
        wall: Some(WallWetting {
            angle: vec![theta],
            model: vec![mikami.clone()],
        }),
        min_volume: dem::engine::liquid::MIN_BRIDGE_VOLUME,
    };
    let (mut handed, mut kept) = (system(), system());
    let (mut lh, mut lk) = (
        Liquid::new(vec![film()], wetting.clone()),
        Liquid::new(vec![film()], wetting),
    );
    let wall_contact = |v: f64, s: f64| Contact::from_physical(R_FILLER, None, theta, theta, v, s);
    // one step; the liquid's own force on the particle along z
    let step = |liquid: &mut Liquid, sys: &mut System, own: bool| {
        let (mut ev, mut f) = (Events::default(), 0.0);
        sys.advance_with(|p, t, adhesion| {
            let before = p.force[0].z;
            ev = if own {
                liquid.apply(p, t, &mut Adhesion::none())
            } else {
                liquid.apply(p, t, adhesion)
            };
            f = p.force[0].z - before;
        });
        (ev, f)
    };
    // the first step touches the floor: the bridge forms and pulls with its contact value
    // (evaluated by the liquid in that step, then handed over)
    let (ev, f) = step(&mut lh, &mut handed, false);
    step(&mut lk, &mut kept, true);
    assert_eq!((ev.formed, ev.wall_formed), (0, 1));
    let v = lh.wall_bridges()[0].volume;
    assert_eq!(v, 0.5 * film(), "half of the film");
    assert_eq!(lh.film[0], film() - v);
    assert!(lh.wall_bridges()[0].pulled && !lk.wall_bridges()[0].pulled);
    let (c, r_ij) = wall_contact(v, 0.0);
    assert_eq!(r_ij, 2.0 * R_FILLER);
    // (to 1e-14, as for particle pairs: the wall bridge's prepared law in SI units carries
    // ln(γ r_ij) ≈ −10 in its exponent, ~10 roundings of 1e-16·10 there)
    let f0 = mikami.force(&c).unwrap() * GAMMA * r_ij;
    assert!((f + f0).abs() <= 1e-14 * f0, "{f} vs -{f0}");
    let s_b = mikami.rupture(&c).unwrap() * r_ij;
    let (mut s_before, mut pulled_steps) = (0.0, 0);
    for _ in 0..1_000_000 {
        let (ev, f) = step(&mut lh, &mut handed, false);
        let (evk, fk) = step(&mut lk, &mut kept, true);
        let (xh, xk) = (handed.particles().pos[0], kept.particles().pos[0]);
        // the pull joins the contact's sum instead of the liquid's: the same force to
        // round-off (1e-16 of 1e-4 N against 0.1 N of Hertz), so positions within 1e-15 r
        assert!((xh - xk).norm() <= 1e-15 * R_FILLER, "{xh} vs {xk}");
        assert_eq!(ev, evk);
        let s = xh.z - R_FILLER;
        if ev.wall_ruptured == 1 {
            assert!(s > s_b && s_before <= s_b, "ruptured at {s}, s_B = {s_b}");
            assert!(f == 0.0 && lh.wall_bridges().is_empty());
            // all of it back: f − f/2 + f/2 is exact in binary floating point
            assert_eq!(lh.film[0], film());
            assert!(pulled_steps > 0, "never pulled through the contact law");
            return;
        }
        let want = mikami.force(&wall_contact(v, s.max(0.0)).0).unwrap() * GAMMA * r_ij;
        if lh.wall_bridges()[0].pulled {
            // touching: the floor's contact law pulls, the liquid adds nothing
            assert!(s < 0.0 && f == 0.0, "pulled at s = {s}, liquid's force {f}");
            pulled_steps += 1;
        } else {
            assert!(
                (f + want).abs() <= 1e-14 * want,
                "{f} vs -{want} at s = {s}"
            );
        }
        assert!(
            (fk + want).abs() <= 1e-14 * want,
            "{fk} vs -{want} at s = {s}"
        );
        s_before = s;
    }
    panic!("the wall bridge never ruptured");
}
