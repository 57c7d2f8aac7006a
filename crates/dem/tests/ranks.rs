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
use common::{apart, by_id, tiny_sector, write};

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
