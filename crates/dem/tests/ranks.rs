//! A system cut into wedges over ranks (`engine::ranks`), on one rank: a sector whose
//! periodic faces are a halo of explicit ghosts (the rank is its own neighbour, turned by
//! ±α) steps like the sector whose faces are implicit images (`engine::sector`), the ghosts'
//! contact histories carried over at every rebuild as the owner's.

use dem::engine::ranks::comm::Alone;
use dem::engine::ranks::RankSystem;
use dem::mixer::scene::Scene;
use dem::{Particles, V3};
use std::f64::consts::TAU;

mod common;
use common::{apart, by_id, tiny_sector, wet_sector, write};

/// Steps compared: see the test.
const STEPS: usize = 600;

/// The settled tiny sector stirred for 600 steps from rest, on one rank with its faces as
/// ghosts and as the plain sector with implicit images: the two sum each particle's forces
/// in different orders, and the images are turned copies in one and turned on the fly in
/// the other, so they part at round-off from the first steps (5e-20 m at step 5). The bed
/// amplifies that, and a contact law's discontinuities turn it into a jump: with wall
/// friction, a bead on the shaft parted by 8.5e-13 m in one step (step 69) and the two runs
/// by 4e-6 m after 1000 steps; without it they grew to 1.6e-15 m by step 600 and jumped at
/// step 746, where a bead on a blade edge was given to another of the edge's two triangles
/// (the deeper, decided by round-off). So wall friction is off, as in `tests/sector.rs`,
/// and 600 steps are compared: every particle within 1e-11 m (1e-8 of a radius) of its
/// twin, which a spring lost or turned wrong at a rebuild would break by orders of
/// magnitude (the bead friction is on). The run rebuilds its lists and particles cross the
/// faces (asserted). Resumed from its checkpoint half-way, the ranked run continues bit for
/// bit.
#[test]
fn one_rank_with_ghosts_steps_like_the_sector_with_images() {
    let dir = std::env::temp_dir().join(format!("dem-ranks-one-{}", std::process::id()));
    let text = tiny_sector().replace("steel_friction = 0.32", "steel_friction = 0.0");
    let scene = Scene::load(&write(&dir, "sector.toml", &text)).unwrap();
    let s = scene.sector().unwrap();
    let settled = dem::mixer::fill::fill(&scene, &mut |_| {}).unwrap();
    let mut bed = settled.particles().clone();
    for v in bed.vel.iter_mut().chain(bed.omega.iter_mut()) {
        *v = V3::zeros();
    }
    let walls = || scene.walls(scene.spin()).unwrap();
    let mut plain = scene.builder(bed.clone(), walls()).build().unwrap();
    let clearance = 2.4e-3 + 0.46e-3;
    let mut ranked = RankSystem::new(scene.builder(bed, walls()), Alone, clearance).unwrap();
    let (owned, ghosts) = ranked.counts();
    assert_eq!(owned, 100);
    assert!(ghosts > 0, "no ghosts at the faces");
    // a particle crossed a face where its angle in the sector jumps by more than α/2
    let angles = |p: &Particles| -> Vec<f64> {
        let p = by_id(p);
        p.pos
            .iter()
            .map(|x| x.y.atan2(x.x).rem_euclid(TAU))
            .collect()
    };
    let (mut crossings, mut before) = (0, angles(plain.particles()));
    let mut half = Vec::new();
    for k in 0..STEPS {
        if k == STEPS / 2 {
            ranked.checkpoint(&mut half).unwrap();
        }
        plain.advance();
        ranked.advance().unwrap();
        let now = angles(plain.particles());
        crossings += (before.iter().zip(&now))
            .filter(|(a, b)| (*a - *b).abs() > 0.5 * s.angle())
            .count();
        before = now;
    }
    let gathered = ranked.gather().unwrap().unwrap();
    gathered.check().unwrap();
    // resumed from its checkpoint half-way, the rank's part continues bit for bit
    let b = scene.builder(Particles::default(), walls());
    let mut resumed = RankSystem::restore(&mut half.as_slice(), b, Alone).unwrap();
    for _ in STEPS / 2..STEPS {
        resumed.advance().unwrap();
    }
    assert!(
        resumed.gather().unwrap().unwrap() == gathered,
        "the resumed run differs"
    );
    let worst = apart(Some(&s), &by_id(plain.particles()), &gathered);
    assert!(worst < 1e-11, "a particle is {worst} m from its twin");
    assert!(crossings > 0, "no particle crossed a face");
    assert!(
        ranked.system.stats.rebuilds > 1,
        "{} rebuilds",
        ranked.system.stats.rebuilds
    );
    let moved = (gathered.vel.iter())
        .map(|v| v.norm())
        .fold(0.0f64, f64::max);
    assert!(moved > 0.01, "fastest particle {moved} m/s");
    eprintln!(
        "rebuilds {}, face crossings {crossings}, worst {worst:.2e} m",
        ranked.system.stats.rebuilds
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The bridges of a liquid as pairs of ids in the whole system (a rank holds a bridge
/// through a periodic face twice, once for each of its particles: one pair).
fn bridge_pairs(l: &dem::engine::liquid::Liquid) -> std::collections::BTreeSet<(u32, u32)> {
    let gid = |k: u32| l.ranked().map_or(k, |r| r.gid[k as usize]);
    (l.bridges().iter())
        .map(|b| {
            let (x, y) = (gid(b.key.0), gid(b.key.1));
            (x.min(y), x.max(y))
        })
        .collect()
}

/// The films of a liquid by id in the whole system (a rank's own particles').
fn films(l: &dem::engine::liquid::Liquid) -> Vec<(u32, f64)> {
    let mut f: Vec<(u32, f64)> = match l.ranked() {
        None => (l.film.iter().enumerate())
            .map(|(k, &v)| (k as u32, v))
            .collect(),
        Some(r) => (0..r.owned).map(|k| (r.gid[k], l.film[k])).collect(),
    };
    f.sort_by_key(|x| x.0);
    f
}

/// The wet sector stirred from rest on one rank with its faces as ghosts, against the
/// sector with implicit images on one process. In the first step the settled bed's standing
/// contacts all form their bridges: a particle with several gives each its cap share of what
/// is left of its film, in its rank's pair order on the rank and in the system's on one
/// process, so the single bridges' volumes differ, but what is left of each film is the film
/// times the product of (1 − share) over its bridges, whatever the order: the same to
/// round-off (1e-14 relative: a product of a dozen factors), and so the liquid in bridges.
/// The bridges are the same pairs. Over 400 steps the liquid is conserved to 1e-12 of the
/// loading (each formation and rupture moves one number between two places; the sums have
/// ~2,000 terms of 1.1e-16), and the run resumed half-way from its checkpoint continues bit
/// for bit.
#[test]
fn a_wet_rank_with_ghosts_forms_the_bridges_of_one_process_and_conserves_liquid() {
    use dem::engine::ranks::RankHalo;
    use dem::engine::simulation::Simulation;
    const WET_STEPS: usize = 400;
    let dir = std::env::temp_dir().join(format!("dem-ranks-wet-{}", std::process::id()));
    let scene = Scene::load(&write(&dir, "wet.toml", &wet_sector())).unwrap();
    let settled = dem::mixer::fill::fill(&scene, &mut |_| {}).unwrap();
    let bed = settled.particles().clone();
    let walls = || scene.walls(scene.spin()).unwrap();
    let liquid = scene.liquid(&bed).unwrap().unwrap();
    let reach = liquid.rupture_bound(&bed).unwrap();
    // wet, a bridge reaches beyond contact, and less than a filler's diameter: S_B is under
    // 2 r_ij for any volume the films hold (Lian's (1 + θ/2) V*^⅓ is 0.46 at V* = 0.1)
    assert!(
        reach > 0.0 && reach < 2.0 * 0.92e-3,
        "bridges reach {reach} m"
    );
    let mut plain = Simulation::new(
        scene.builder(bed.clone(), walls()).build().unwrap(),
        Some(liquid),
    );
    let clearance = 2.4e-3 + 0.46e-3;
    let (mut system, mut halo) =
        RankHalo::with_bridges(scene.builder(bed, walls()), Alone, clearance, reach).unwrap();
    let mut wet = scene
        .liquid(system.particles())
        .unwrap()
        .unwrap()
        .on_rank(halo.on_rank());
    let loaded = films(plain.liquid.as_ref().unwrap())
        .iter()
        .map(|f| f.1)
        .sum::<f64>();
    plain.step();
    halo.advance_wet(&mut system, &mut wet).unwrap();
    let lp = plain.liquid.as_ref().unwrap();
    assert!(lp.bridges().len() > 500, "{} bridges", lp.bridges().len());
    assert_eq!(bridge_pairs(lp), bridge_pairs(&wet));
    for (a, b) in films(lp).iter().zip(films(&wet)) {
        assert_eq!(a.0, b.0);
        assert!(
            (a.1 - b.1).abs() <= 1e-14 * a.1.max(1e-30),
            "film {}: {} vs {}",
            a.0,
            a.1,
            b.1
        );
    }
    let mut half = Vec::new();
    for k in 1..WET_STEPS {
        if k == WET_STEPS / 2 {
            halo.checkpoint(&system, &mut half).unwrap();
            wet.checkpoint(&mut half).unwrap();
        }
        plain.step();
        halo.advance_wet(&mut system, &mut wet).unwrap();
    }
    let balance = |l: &dem::engine::liquid::Liquid, p: &Particles| l.sums(p).total() / loaded - 1.0;
    let (bp, br) = (
        balance(plain.liquid.as_ref().unwrap(), plain.system.particles()),
        balance(&wet, system.particles()),
    );
    assert!(
        bp.abs() < 1e-12 && br.abs() < 1e-12,
        "liquid balance {bp:e} / {br:e}"
    );
    let (pairs_p, pairs_r) = (
        bridge_pairs(plain.liquid.as_ref().unwrap()),
        bridge_pairs(&wet),
    );
    let gathered = dem::engine::ranks::RankHalo::gather(&halo, &system)
        .unwrap()
        .unwrap();
    let s = scene.sector().unwrap();
    let worst = apart(Some(&s), &by_id(plain.system.particles()), &gathered);
    eprintln!(
        "bridges {} / {} (common {}), worst {worst:.2e} m, balance {bp:.1e} / {br:.1e}, \
         rebuilds {}",
        pairs_p.len(),
        pairs_r.len(),
        pairs_p.intersection(&pairs_r).count(),
        system.stats.rebuilds
    );
    // resumed half-way, bit for bit
    let b = scene.builder(Particles::default(), walls());
    let mut r = half.as_slice();
    let (mut system2, mut halo2) = RankHalo::restore(&mut r, b, Alone).unwrap();
    let mut wet2 = scene
        .liquid(system2.particles())
        .unwrap()
        .unwrap()
        .on_rank(halo2.on_rank());
    wet2.restore(system2.particles(), &mut r).unwrap();
    for _ in WET_STEPS / 2..WET_STEPS {
        halo2.advance_wet(&mut system2, &mut wet2).unwrap();
    }
    assert!(
        system2.particles() == system.particles(),
        "the resumed run differs"
    );
    assert_eq!(wet2.film, wet.film);
    assert_eq!(wet2.bridges(), wet.bridges());
    std::fs::remove_dir_all(&dir).ok();
}

/// A halo narrower than the bridges reach stops the run at a rebuild, saying why, before a
/// bridge's partner can leave the rank's part: the wet sector with 10 wt % on the filler, on
/// one rank with the dry halo (2 r_max + skin, the skin 0.368 mm). At 5 wt % its farthest
/// bridge ruptured at 0.369 mm, at the skin's edge; twice the liquid reaches farther (S_B
/// grows as V^⅓), and `Liquid::rupture_bound` sets the halo beyond it.
#[test]
fn a_wet_rank_refuses_a_halo_narrower_than_its_bridges() {
    use dem::engine::ranks::RankHalo;
    let dir = std::env::temp_dir().join(format!("dem-ranks-narrow-{}", std::process::id()));
    let text = wet_sector().replace(
        "loading_wt_percent = [5.0, 0.0]",
        "loading_wt_percent = [10.0, 0.0]",
    );
    let scene = Scene::load(&write(&dir, "wet.toml", &text)).unwrap();
    let settled = dem::mixer::fill::fill(&scene, &mut |_| {}).unwrap();
    let bed = settled.particles().clone();
    let b = scene.builder(bed, scene.walls(scene.spin()).unwrap());
    let (mut system, mut halo) = RankHalo::with_bridges(b, Alone, 2.4e-3 + 0.46e-3, 0.0).unwrap();
    let mut wet = scene
        .liquid(system.particles())
        .unwrap()
        .unwrap()
        .on_rank(halo.on_rank());
    assert!(wet.farthest_rupture() == 0.0);
    let mut failure = None;
    for _ in 0..2000 {
        if let Err(e) = halo.advance_wet(&mut system, &mut wet) {
            failure = Some(e.to_string());
            break;
        }
    }
    let why = failure.expect("the run went on with bridges beyond its halo");
    let bound = wet.rupture_bound(system.particles()).unwrap();
    eprintln!("{why}; the rupture bound {bound:.3e} m");
    assert!(
        wet.farthest_rupture() < bound,
        "the bound is not beyond the bridges"
    );
    assert!(
        why.contains("beyond the") && why.contains("the halo"),
        "{why}"
    );
    assert!(system.stats.rebuilds >= 1);
    std::fs::remove_dir_all(&dir).ok();
}
