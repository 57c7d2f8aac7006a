//! Periodic sectors (`engine::sector`): the physics through a face is the physics inside the
//! sector, turned. A sector steps like the whole vessel made of its copies; a particle that
//! crosses a face keeps its energy and angular momentum about the axis; a bridge through a
//! face ruptures at its model's S_B and returns its liquid by TF_i; a sector scene is the same
//! on 1 and 2 threads and after a resume.

use bridge_models::{BridgeModel, Contact, FittedBridge};
use dem::engine::liquid::Liquid;
use dem::engine::sector::Sector;
use dem::mixer::scene::Scene;
use dem::{Interaction, Laws, Particles, System, V3};
use std::path::PathBuf;

mod common;
use common::{
    film, on_threads, tiny_sector, wet_sector, wetting, write, GLASS, R_ADDITIVE, R_FILLER,
};

fn glass(e: f64, mu: f64) -> Laws {
    let x = Interaction {
        restitution: e,
        friction: mu,
        rolling_friction: 0.0,
    };
    Laws::hertz_mindlin(&[GLASS, GLASS], &[GLASS], |_, _| x, |_, _| x)
}

fn three() -> Sector {
    Sector::new(3).unwrap()
}

/// The polar angle of `p` [rad], in [0, 2π).
fn angle(p: &V3) -> f64 {
    p.y.atan2(p.x).rem_euclid(std::f64::consts::TAU)
}

/// The centre distance [m] of `a` and the nearest image of `b` (turned by 0, ±α).
fn nearest(s: &Sector, a: &V3, b: &V3) -> f64 {
    [-1, 0, 1]
        .iter()
        .map(|&k| (s.turn_by(b, k) - a).norm())
        .fold(f64::INFINITY, f64::min)
}

/// Kinetic energy [J] and angular momentum about the axis [kg m²/s] of all particles.
fn energy_and_spin(p: &Particles) -> (f64, f64) {
    let (mut e, mut l) = (0.0, 0.0);
    for k in 0..p.len() {
        e += 0.5 * p.mass[k] * p.vel[k].norm_squared()
            + 0.5 * p.inertia[k] * p.omega[k].norm_squared();
        l += p.mass[k] * p.pos[k].cross(&p.vel[k]).z + p.inertia[k] * p.omega[k].z;
    }
    (e, l)
}

/// A lone particle that flies and spins across a face keeps its speed, its spin and its
/// angular momentum about the axis (both conserved exactly by a free flight; the turn back
/// into the sector is a rotation, so they hold to round-off, 1e-14), and ends in the sector.
/// Two frictionless elastic spheres that collide through a face (one of them crossing it
/// while they touch) keep their total kinetic energy to the integrator's error (Hertz at
/// dt = 1 % of the Rayleigh time: 1e-4 measured on the whole-vessel twin of this test, see
/// below) and their angular momentum about the axis to round-off (central forces between a
/// particle and an image turned about the same axis exert no torque about it, and velocity
/// Verlet conserves angular momentum exactly).
#[test]
fn a_particle_crossing_a_face_keeps_its_energy_and_angular_momentum() {
    let s = three();
    let alpha = s.angle();
    // the lone particle: 10 mm from the axis, 2° short of the face θ = α, flying across it
    let mut p = Particles::default();
    let at = |rho: f64, theta: f64, z: f64| V3::new(rho * theta.cos(), rho * theta.sin(), z);
    p.push(0, R_FILLER, GLASS.density, at(0.01, alpha - 0.035, 0.005));
    p.vel[0] = V3::new(-0.3, 0.1, 0.02);
    p.omega[0] = V3::new(30.0, -20.0, 50.0);
    let dt = 1e-6;
    let mut sys = System::builder(p, glass(0.6, 0.5))
        .time_step(dt)
        .skin(0.1 * R_FILLER)
        .gravity(V3::zeros())
        .sector(Some(s))
        .build()
        .unwrap();
    let (e0, l0) = energy_and_spin(sys.particles());
    let mut crossed = false;
    for _ in 0..3000 {
        sys.advance();
        let q = sys.particles();
        crossed |= angle(&q.pos[0]) < 0.5 * alpha;
    }
    let q = sys.particles();
    assert!(crossed, "the particle never crossed the face");
    assert!(
        angle(&q.pos[0]) < alpha,
        "{:?} outside the sector",
        q.pos[0]
    );
    let (e1, l1) = energy_and_spin(q);
    assert!((e1 - e0).abs() <= 1e-14 * e0, "energy {e0} -> {e1}");
    assert!((l1 - l0).abs() <= 1e-12 * l0.abs(), "L_z {l0} -> {l1}");

    // two spheres colliding through the face θ = α, 20 mm out: the filler 0.07 mm short of it, the
    // additive's image beyond the face, approaching along their line of centres, with a
    // common drift across the face
    let collide = |sector: Option<Sector>| {
        let a = at(0.02, alpha - 0.0035, 0.005);
        let n = V3::new(-(alpha).sin(), alpha.cos(), 0.0);
        let b_image = a + n * (R_FILLER + R_ADDITIVE + 2e-5) + V3::new(0.0, 0.0, 2e-4);
        let drift = n * 0.2;
        let mut p = Particles::default();
        p.push(0, R_FILLER, GLASS.density, a);
        p.vel[0] = drift + n * 0.3;
        p.omega[0] = V3::new(0.0, 0.0, 40.0);
        // in the sector the additive is the image turned back; in the whole vessel it stays
        let b = if sector.is_some() {
            s.turn_back(&b_image)
        } else {
            b_image
        };
        p.push(1, R_ADDITIVE, GLASS.density, b);
        let v_b = drift - n * 0.3;
        p.vel[1] = if sector.is_some() {
            s.turn_back(&v_b)
        } else {
            v_b
        };
        let dt = 0.01 * dem::rayleigh_time(R_ADDITIVE, &GLASS);
        let mut sys = System::builder(p, glass(1.0, 0.0))
            .time_step(dt)
            .skin(0.05 * R_ADDITIVE)
            .gravity(V3::zeros())
            .sector(sector)
            .build()
            .unwrap();
        let (e0, l0) = energy_and_spin(sys.particles());
        let mut touched = false;
        for _ in 0..6000 {
            sys.advance();
            let q = sys.particles();
            touched |= nearest(&s, &q.pos[0], &q.pos[1]) < R_FILLER + R_ADDITIVE;
        }
        assert!(touched, "they never touched");
        let q = sys.particles();
        assert!(
            nearest(&s, &q.pos[0], &q.pos[1]) > R_FILLER + R_ADDITIVE,
            "still touching"
        );
        let (e1, l1) = energy_and_spin(q);
        (e0, e1, l0, l1, q.clone())
    };
    let (e0, e1, l0, l1, q) = collide(Some(s));
    assert!((e1 - e0).abs() <= 1e-4 * e0, "energy {e0} -> {e1}");
    assert!((l1 - l0).abs() <= 1e-12 * l0.abs(), "L_z {l0} -> {l1}");
    // the filler crossed the face, and both particles are in the sector
    for k in 0..2 {
        assert!(angle(&q.pos[k]) < alpha, "{:?}", q.pos[k]);
    }
    assert!(angle(&q.pos[q.id.iter().position(|&i| i == 0).unwrap()]) < 0.5 * alpha);
    // the integrator's energy error, on the same collision in the whole vessel
    let (w0, w1, ..) = collide(None);
    assert!((w1 - w0).abs() <= 1e-4 * w0, "whole vessel: {w0} -> {w1}");
    assert!(
        ((e1 - e0) / e0 - (w1 - w0) / w0).abs() < 1e-9,
        "sector {} vs whole {}",
        (e1 - e0) / e0,
        (w1 - w0) / w0
    );
}

/// A wetted filler and a dry additive that touch through the face θ = α and fly apart, with
/// a drift that takes the filler across the face while the bridge lives (the pair turns from
/// an image pair into a direct pair at a rebuild, and its bridge with it): the bridge forms
/// once, from the filler's cap (Eqs. 18–19), lives exactly while the gap to the nearest image
/// is within the model's S_B·r_ij, ruptures at the first step past it, and the filler (the
/// model's i) takes back TF_i of its volume, the additive the rest (1e-12 relative: a few
/// roundings); the liquid is conserved to round-off at every step (1e-15). The wetting is the
/// paper's: filler θ = 0, additive θ = 60°, the published Eqs. 15–17.
#[test]
fn a_bridge_through_a_face_ruptures_at_s_b_and_splits_by_tf_i() {
    let s = three();
    let alpha = s.angle();
    let n = V3::new(-alpha.sin(), alpha.cos(), 0.0);
    let a = V3::new(
        0.01 * (alpha - 0.01).cos(),
        0.01 * (alpha - 0.01).sin(),
        0.004,
    );
    let b_image = a + n * (R_FILLER + R_ADDITIVE - 1e-7);
    let mut p = Particles::default();
    p.push(0, R_FILLER, GLASS.density, a);
    p.push(1, R_ADDITIVE, GLASS.density, s.turn_back(&b_image));
    // apart along n at 0.1 m/s each, both drifting across the face at 0.3 m/s
    let drift = n * 0.3 + V3::new(0.0, 0.0, 0.05);
    p.vel[0] = drift - n * 0.1;
    p.vel[1] = s.turn_back(&(drift + n * 0.1));
    let mut sys = System::builder(p, glass(0.9, 0.0))
        .time_step(2e-7)
        .skin(0.05 * R_ADDITIVE)
        .gravity(V3::zeros())
        .sector(Some(s))
        .build()
        .unwrap();
    let mut liquid = Liquid::new(vec![film(), 0.0], wetting()).in_sector(Some(s));
    let total0 = liquid.total();
    let model = FittedBridge::paper_published();
    let s_b = |v: f64| {
        let (c, r_ij) =
            Contact::from_physical(R_FILLER, Some(R_ADDITIVE), 0.0, 60f64.to_radians(), v, 0.0);
        (
            model.rupture(&c).unwrap() * r_ij,
            model.transfer(&c).unwrap(),
        )
    };
    let (mut formed, mut volume, mut last_alive, mut crossed) = (0, 0.0, 0.0f64, false);
    let mut film_before = 0.0;
    for _ in 0..400_000 {
        let ev = liquid.advance(&mut sys);
        assert!(
            (liquid.total() - total0).abs() <= 1e-15 * total0,
            "liquid drifts"
        );
        formed += ev.formed;
        let q = sys.particles();
        let (ia, ib) = if q.id[0] == 0 { (0, 1) } else { (1, 0) };
        crossed |= liquid.bridge(0, 1).is_some() && angle(&q.pos[ia]) < 0.5 * alpha;
        let gap = nearest(&s, &q.pos[ia], &q.pos[ib]) - R_FILLER - R_ADDITIVE;
        if let Some(b) = liquid.bridge(0, 1) {
            (volume, last_alive) = (b.volume, gap);
            film_before = liquid.film[0];
            assert!(gap <= s_b(volume).0, "alive at {gap} past S_B");
        }
        if ev.ruptured == 1 {
            assert!(gap > s_b(volume).0, "ruptured at {gap} before S_B");
            break;
        }
    }
    assert_eq!(formed, 1);
    assert!(liquid.bridges().is_empty(), "the bridge never ruptured");
    assert!(crossed, "the filler never crossed the face");
    assert!(
        last_alive > 0.5 * s_b(volume).0,
        "lived to {last_alive} only"
    );
    let tf = s_b(volume).1;
    let back = liquid.film[0] - film_before;
    assert!(
        (back - tf * volume).abs() <= 1e-12 * volume,
        "{back} vs TF_i V"
    );
    assert!((liquid.film[1] - (1.0 - tf) * volume).abs() <= 1e-12 * volume);
    assert!((liquid.total() - total0).abs() <= 1e-15 * total0);
}

/// The largest distance [m] between a particle of the sector (`pa`) and any of its copies in
/// the whole vessel (`pb`, ids as [`copies`]), each taken to the nearest image.
fn apart(s: &Sector, pa: &Particles, pb: &Particles) -> f64 {
    let n = pa.len();
    let mut worst = 0.0f64;
    for i in 0..n {
        for k in 0..3 {
            let j = pb
                .id
                .iter()
                .position(|&x| x as usize == k * n + pa.id[i] as usize);
            let j = j.unwrap();
            let d = (0..3)
                .map(|m| (s.turn_by(&pa.pos[i], m) - pb.pos[j]).norm())
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(d);
        }
    }
    worst
}

/// A sector and the whole vessel made of its three copies, both started from rest with fresh
/// contact histories and stirred by the impeller: the whole vessel stays 3-fold symmetric and
/// each sector particle is where its copies are, turned. The two sum their forces in
/// different orders (different pair lists), so they part at the last bit from the first step
/// (2e-18 m); over 1000 steps (1 ms, a fifth of a turn) the bed amplifies that to 3e-13 m as
/// measured: every copy within 1e-11 m (1e-8 of a radius) of its sector particle.
///
/// Without wall friction: with it, the copies of the whole vessel part from one another (not
/// from the sector alone) by 1e-7 of a blade contact's force in the first step and by 8e-5 m
/// in 400 steps; a wall contact's spring is kept per triangle, and a sphere on an edge that
/// two blade triangles share is given to the deeper of the two, which round-off decides.
#[test]
fn a_sector_steps_like_the_whole_vessel_of_its_copies() {
    let dir = std::env::temp_dir().join(format!("dem-sector-whole-{}", std::process::id()));
    let text = tiny_sector().replace("steel_friction = 0.32", "steel_friction = 0.0");
    let sector_scene = Scene::load(&write(&dir, "sector.toml", &text)).unwrap();
    let whole_text = text.replace("sector_deg = 120.0", "sector_deg = 360.0");
    let whole_scene = Scene::load(&write(&dir, "whole.toml", &whole_text)).unwrap();
    let s = sector_scene.sector().unwrap();
    let settled = dem::mixer::fill::fill(&sector_scene, &mut |_| {}).unwrap();
    let mut bed = settled.particles().clone();
    assert_eq!(bed.len(), 100);
    for v in bed.vel.iter_mut().chain(bed.omega.iter_mut()) {
        *v = V3::zeros();
    }
    let whole_bed = s.whole(&bed);
    let mut a = sector_scene
        .builder(bed, sector_scene.walls(sector_scene.spin()).unwrap())
        .build()
        .unwrap();
    let mut b = whole_scene
        .builder(whole_bed, whole_scene.walls(whole_scene.spin()).unwrap())
        .build()
        .unwrap();
    for _ in 0..1000 {
        a.advance();
        b.advance();
    }
    let (pa, pb) = (a.particles(), b.particles());
    let worst = apart(&s, pa, pb);
    assert!(
        worst < 1e-11,
        "a copy is {worst} m from its sector particle"
    );
    // the impeller moved the bed: the agreement is not that of particles at rest
    let moved = (0..pa.len())
        .map(|i| pa.vel[i].norm())
        .fold(0.0f64, f64::max);
    assert!(moved > 0.01, "fastest particle {moved} m/s");
    std::fs::remove_dir_all(&dir).ok();
}

/// A wet sector scene (the tiny scene widened to a 14 mm vessel holding 1,000 + 1,000 beads,
/// a sector of 333 + 333, 5 wt % water on the filler, the paper's fits), run on one thread
/// without a stop and on two threads with a stop and a resume from its checkpoint in the
/// middle: the same particles bit for bit, films and bridges too, and the same mixing.csv and
/// liquid.csv (the code against itself: determinism, not physics). The run holds more than
/// one of the liquid's work chunks of bridges (asserted), and some of them through the faces.
#[test]
fn a_wet_sector_is_the_same_on_one_and_two_threads_and_after_a_resume() {
    use dem::io::folder::RunFolder;
    use dem::mixer::run::MixRun;
    let dir = std::env::temp_dir().join(format!("dem-sector-wet-{}", std::process::id()));
    let text = wet_sector();
    let scene_path = write(&dir, "wet.toml", &text);
    let scene = Scene::load(&scene_path).unwrap();
    let settled = dir.join("wet.ckpt");
    {
        let s = dem::mixer::fill::fill(&scene, &mut |_| {}).unwrap();
        // each species: round(1000 / 3)
        assert_eq!(s.particles().len(), 666);
        s.checkpoint(&mut std::fs::File::create(&settled).unwrap())
            .unwrap();
    }
    let run = |threads: usize, out: PathBuf, split: bool| {
        on_threads(threads, || {
            let scene = Scene::load(&scene_path).unwrap();
            let mut r = MixRun::start(scene, &mut std::fs::File::open(&settled).unwrap()).unwrap();
            let mut folder = RunFolder::create(&out, true).unwrap();
            let (mut most, mut through) = (0, 0);
            let mut watch = |r: &MixRun| {
                let l = r.sim.liquid.as_ref().unwrap();
                most = most.max(l.bridges().len());
                through = through.max(l.turns().iter().filter(|&&t| t != 0).count());
            };
            if split {
                while r.sim.system.time() < 0.5 * r.scene.time.mix_s {
                    r.step(&mut folder).unwrap();
                    watch(&r);
                }
                drop(r);
                (r, folder) = RunFolder::resume(Scene::load(&scene_path).unwrap(), &out).unwrap();
            }
            while !r.done() {
                r.step(&mut folder).unwrap();
                watch(&r);
            }
            (r, most, through)
        })
    };
    let (a, most, through) = run(1, dir.join("a"), false);
    let (b, ..) = run(2, dir.join("b"), true);
    assert!(most > 1024, "{most} bridges at most");
    assert!(through > 0, "no bridge through a face");
    assert_eq!(a.sim.system.particles(), b.sim.system.particles());
    let (la, lb) = (
        a.sim.liquid.as_ref().unwrap(),
        b.sim.liquid.as_ref().unwrap(),
    );
    assert_eq!(la.film, lb.film);
    assert_eq!(la.bridges(), lb.bridges());
    for f in ["mixing.csv", "liquid.csv"] {
        let read = |d: &str| std::fs::read_to_string(dir.join(d).join(f)).unwrap();
        assert_eq!(read("a"), read("b"), "{f}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A sector run's VTK frames with `whole_frames` hold the whole vessel: the sector's particles
/// and their two images, copy k the sector turned by k·120° (positions and velocities to
/// round-off, 1e-12 relative: a rotation, and the frame prints each number in full); without
/// it, the sector alone.
#[test]
fn whole_frames_hold_the_sector_and_its_images() {
    use dem::io::folder::RunFolder;
    use dem::mixer::run::MixRun;
    let dir = std::env::temp_dir().join(format!("dem-sector-frames-{}", std::process::id()));
    let text = tiny_sector().replace("vtk_every_s = 0.0", "vtk_every_s = 0.01");
    let scene_path = write(&dir, "sector.toml", &text);
    let scene = Scene::load(&scene_path).unwrap();
    let settled = dir.join("bed.ckpt");
    dem::mixer::fill::fill(&scene, &mut |_| {})
        .unwrap()
        .checkpoint(&mut std::fs::File::create(&settled).unwrap())
        .unwrap();
    let frames = |whole: bool| {
        let out = dir.join(if whole { "whole" } else { "sector" });
        let scene = Scene::load(&scene_path).unwrap();
        let mut r = MixRun::start(scene, &mut std::fs::File::open(&settled).unwrap()).unwrap();
        let mut folder = RunFolder::create(&out, true).unwrap();
        folder.whole_frames = whole;
        while !r.done() {
            r.step(&mut folder).unwrap();
        }
        let mut names: Vec<PathBuf> = std::fs::read_dir(out.join("vtk"))
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.to_string_lossy().contains("particles_"))
            .collect();
        names.sort();
        (r, std::fs::read_to_string(names.last().unwrap()).unwrap())
    };
    // the points and the velocity vectors of a legacy VTK file
    let read = |text: &str| {
        let lines: Vec<&str> = text.lines().collect();
        let block = |head: &str| -> Vec<V3> {
            let at = lines.iter().position(|l| l.starts_with(head)).unwrap();
            let n: usize = if head == "POINTS" {
                lines[at]
                    .split_whitespace()
                    .nth(1)
                    .unwrap()
                    .parse()
                    .unwrap()
            } else {
                lines.len() - at - 1
            };
            lines[at + 1..at + 1 + n]
                .iter()
                .map(|l| {
                    let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
                    V3::new(v[0], v[1], v[2])
                })
                .collect()
        };
        (block("POINTS"), block("VECTORS velocity"))
    };
    let (run, whole) = frames(true);
    let (_, alone) = frames(false);
    let p = run.sim.system.particles();
    let s = three();
    let n = p.len();
    let (pos, vel) = read(&whole);
    assert_eq!((pos.len(), vel.len()), (3 * n, 3 * n));
    assert_eq!(read(&alone).0.len(), n);
    let close = |a: &V3, b: &V3, scale: f64| (a - b).norm() <= 1e-12 * scale;
    let speed = p.vel.iter().map(|v| v.norm()).fold(0.0f64, f64::max);
    for k in 0..3 {
        for i in 0..n {
            let (x, v) = (
                s.turn_by(&p.pos[i], k as i32),
                s.turn_by(&p.vel[i], k as i32),
            );
            assert!(
                close(&pos[k * n + i], &x, p.pos[i].norm()),
                "copy {k}, particle {i}"
            );
            assert!(close(&vel[k * n + i], &v, speed), "copy {k}, particle {i}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
