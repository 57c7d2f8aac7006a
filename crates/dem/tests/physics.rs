//! The contact law and integrator against analytic results (each test short).

use dem::engine::walls::{closest_on_triangle, Spin};
use dem::{
    rayleigh_time, Interaction, Laws, Material, Mesh, Particles, System, Wall, WallEntry, V3,
};
use std::f64::consts::PI;

mod common;
use common::on_threads;

const GLASS: Material = Material {
    youngs_modulus: 5.4e8,
    poisson_ratio: 0.25,
    density: 2500.0,
};
const STEEL: Material = Material {
    youngs_modulus: 2.08e10,
    poisson_ratio: 0.3,
    density: 7800.0,
};

fn laws(e: f64, mu: f64, mu_r: f64) -> Laws {
    let x = Interaction {
        restitution: e,
        friction: mu,
        rolling_friction: mu_r,
    };
    Laws::hertz_mindlin(&[GLASS], &[STEEL], |_, _| x, |_, _| x)
}

/// Two spheres of radius r approaching at ±v along x, no gravity; returns the system after
/// the collision and the largest force seen with the contact duration.
fn collide(e: f64, v: f64, r: f64) -> (System, f64, f64) {
    let mut p = Particles::default();
    p.push(0, r, GLASS.density, V3::new(-r * 1.001, 0.0, 0.0));
    p.push(0, r, GLASS.density, V3::new(r * 1.001, 0.0, 0.0));
    p.vel[0] = V3::new(v, 0.0, 0.0);
    p.vel[1] = V3::new(-v, 0.0, 0.0);
    let dt = 0.01 * rayleigh_time(r, &GLASS);
    let mut s = System::builder(p, laws(e, 0.0, 0.0))
        .time_step(dt)
        .skin(0.1 * r)
        .gravity(V3::zeros())
        .build()
        .unwrap();
    let (mut f_max, mut t_on, mut t_off) = (0.0f64, None, None);
    for _ in 0..2_000_000 {
        s.advance();
        let f = s.particles().force[1].x;
        f_max = f_max.max(f);
        let touching = (s.particles().pos[1] - s.particles().pos[0]).norm() < 2.0 * r;
        if touching && t_on.is_none() {
            t_on = Some(s.time());
        }
        if !touching && t_on.is_some() {
            t_off = Some(s.time());
            break;
        }
    }
    let t_c = t_off.expect("the spheres separate") - t_on.unwrap();
    (s, f_max, t_c)
}

/// Tsuji/EDEM damping gives the set restitution, within 1 %.
#[test]
fn head_on_collision_has_the_set_restitution() {
    for e in [0.3, 0.6, 0.9] {
        let v = 0.5;
        let (s, _, _) = collide(e, v, 1e-3);
        let e_out = (s.particles().vel[1].x - s.particles().vel[0].x) / (2.0 * v);
        assert!((e_out / e - 1.0).abs() < 0.01, "e = {e}: measured {e_out}");
    }
}

/// Elastic Hertz impact (e = 1): peak force and contact time against Hertz's solution
/// (Johnson, Contact Mechanics §11.1): δ_max = (15 m* v²/(16 E* √R*))^{2/5},
/// F_max = (4/3) E* √R* δ_max^{3/2}, t_c = 2.8683 (m*²/(R* E*² v))^{1/5} (v the approach speed),
/// and kinetic energy conserved.
#[test]
fn hertz_peak_force_contact_time_and_energy() {
    let (r, v) = (1e-3, 0.5);
    let (s, f_max, t_c) = collide(1.0, v / 2.0, r);
    let m = GLASS.density * 4.0 / 3.0 * PI * r.powi(3);
    let (m_eff, r_eff) = (0.5 * m, 0.5 * r);
    let e_star = 1.0 / (2.0 * (1.0 - 0.25f64.powi(2)) / GLASS.youngs_modulus);
    let d_max = (15.0 * m_eff * v * v / (16.0 * e_star * r_eff.sqrt())).powf(0.4);
    let f_hertz = 4.0 / 3.0 * e_star * r_eff.sqrt() * d_max.powf(1.5);
    let t_hertz = 2.8683 * (m_eff * m_eff / (r_eff * e_star * e_star * v)).powf(0.2);
    assert!(
        (f_max / f_hertz - 1.0).abs() < 0.01,
        "F_max {f_max} vs {f_hertz}"
    );
    assert!((t_c / t_hertz - 1.0).abs() < 0.01, "t_c {t_c} vs {t_hertz}");
    let ke = s.particles().kinetic_energy();
    let ke0 = 2.0 * 0.5 * m * (v / 2.0).powi(2);
    assert!((ke / ke0 - 1.0).abs() < 1e-4, "KE {ke} vs {ke0}");
}

fn on_floor(v0: V3, omega0: V3, mu: f64, mu_r: f64) -> System {
    let r = 1e-3;
    let mut p = Particles::default();
    // resting at its static Hertz overlap is not needed: damping settles it within steps
    p.push(0, r, GLASS.density, V3::new(0.0, 0.0, r));
    p.vel[0] = v0;
    p.omega[0] = omega0;
    let dt = 0.05 * rayleigh_time(r, &GLASS);
    System::builder(p, laws(0.6, mu, mu_r))
        .walls(vec![WallEntry {
            wall: Wall::Plane { z: 0.0, up: true },
            material: 0,
        }])
        .time_step(dt)
        .skin(0.1 * r)
        .build()
        .unwrap()
}

/// A sphere sliding on the floor decelerates at μ g until it rolls (at 5/7 of its speed).
#[test]
fn sliding_sphere_decelerates_at_the_coulomb_rate() {
    let mu = 0.3;
    let mut s = on_floor(V3::new(0.2, 0.0, 0.0), V3::zeros(), mu, 0.0);
    // let it settle onto the floor first
    while s.time() < 2e-3 {
        s.advance();
    }
    let (t0, v0) = (s.time(), s.particles().vel[0].x);
    while s.time() < t0 + 5e-3 {
        s.advance();
    }
    let a = (v0 - s.particles().vel[0].x) / (s.time() - t0);
    assert!(
        (a / (mu * 9.81) - 1.0).abs() < 0.01,
        "deceleration {a} vs μg {}",
        mu * 9.81
    );
    // it ends rolling at 5/7 of the speed it had when sliding began (0.2)
    while s.time() < 0.2 {
        s.advance();
    }
    let p = s.particles();
    assert!(
        (p.vel[0].x / (5.0 / 7.0 * 0.2) - 1.0).abs() < 0.02,
        "rolls at {}",
        p.vel[0].x
    );
    // rolling without slip: v_x = ω_y r
    assert!((p.vel[0].x - p.omega[0].y * 1e-3).abs() < 1e-3 * p.vel[0].x);
}

/// A rolling sphere under a constant directional torque μ_r F_n r decelerates at
/// a = μ_r g / (1 + I/(m r²)) = (5/7) μ_r g.
#[test]
fn rolling_friction_decelerates_at_the_expected_rate() {
    let (r, mu_r, v) = (1e-3, 0.05, 0.05);
    let mut s = on_floor(V3::new(v, 0.0, 0.0), V3::new(0.0, v / r, 0.0), 0.5, mu_r);
    while s.time() < 2e-3 {
        s.advance();
    }
    let (t0, v0) = (s.time(), s.particles().vel[0].x);
    while s.time() < t0 + 0.05 {
        s.advance();
    }
    let a = (v0 - s.particles().vel[0].x) / (s.time() - t0);
    let expect = 5.0 / 7.0 * mu_r * 9.81;
    assert!(
        (a / expect - 1.0).abs() < 0.02,
        "deceleration {a} vs {expect}"
    );
}

/// Spin about the contact normal meets no rolling resistance (the CDT torque acts on the
/// rolling part of ω_rel only, as LIGGGHTS's `rolling_friction cdt`, which removes the
/// torque's normal part): a sphere spinning about the vertical on the floor keeps its spin
/// exactly (no torque acts: the contact point does not slide either), while the old full-ω
/// torque would stop it at 2.5 μ_r g/r ≈ 1200 rad/s².
#[test]
fn spin_about_the_normal_meets_no_rolling_torque() {
    let spin = V3::new(0.0, 0.0, 100.0);
    let mut s = on_floor(V3::zeros(), spin, 0.5, 0.05);
    let mut touched = 0;
    while s.time() < 2e-3 {
        s.advance();
        touched += usize::from(s.particles().pos[0].z < 1e-3);
    }
    assert!(touched > 100, "the sphere never sat on the floor");
    assert_eq!(s.particles().omega[0], spin);
}

/// A rotating mesh reports ω × r at the contact point, and a sphere held on a rotating
/// horizontal plate by friction ends with no slip at its contact point.
#[test]
fn rotating_blade_moves_its_contacts() {
    let omega = 20.0;
    let plate = vec![
        [
            V3::new(-0.05, -0.05, 0.0),
            V3::new(0.05, -0.05, 0.0),
            V3::new(0.05, 0.05, 0.0),
        ],
        [
            V3::new(-0.05, -0.05, 0.0),
            V3::new(0.05, 0.05, 0.0),
            V3::new(-0.05, 0.05, 0.0),
        ],
    ];
    let mut mesh = Mesh::new(plate, omega);
    let probes = [V3::new(0.02, 0.01, 0.9e-3), V3::new(0.01, 0.01, 0.9e-3)];
    mesh.build_candidates(&probes, &[1e-3, 1e-3], 1e-4);
    let mut got = vec![];
    mesh.contacts(0, probes[0], 1e-3, &mut |c| got.push(c));
    assert_eq!(
        got.len(),
        1,
        "one contact across the shared diagonal edge? {got:?}"
    );
    let v = got[0].velocity;
    assert!((v - V3::new(-omega * 0.01, omega * 0.02, 0.0)).norm() < 1e-12);
    // a sphere on the diagonal edge: the two triangles give one contact
    let mut on_edge = vec![];
    mesh.contacts(1, probes[1], 1e-3, &mut |c| on_edge.push(c));
    assert_eq!(on_edge.len(), 1, "{on_edge:?}");
    // dynamic: friction drags the sphere until its contact point moves with the plate
    let r = 1e-3;
    let mut parts = Particles::default();
    parts.push(0, r, GLASS.density, V3::new(0.02, 0.0, r));
    let dt = 0.2 * rayleigh_time(r, &GLASS);
    let mut s = System::builder(parts, laws(0.6, 0.5, 0.0))
        .walls(vec![WallEntry {
            wall: Wall::Mesh(Box::new(mesh)),
            material: 0,
        }])
        .time_step(dt)
        .skin(0.1 * r)
        .build()
        .unwrap();
    // sliding at μg ≈ 5 m/s² brings the contact to the plate's 0.4 m/s within ~0.03 s
    while s.time() < 0.1 {
        s.advance();
    }
    let q = s.particles();
    let x = q.pos[0];
    let contact_v = q.vel[0] + q.omega[0].cross(&V3::new(0.0, 0.0, -r));
    let plate_v = V3::new(-omega * x.y, omega * x.x, 0.0);
    let slip = (contact_v - plate_v).norm();
    assert!(
        slip < 1e-3 * plate_v.norm(),
        "slip {slip} vs plate speed {}",
        plate_v.norm()
    );
}

#[test]
fn closest_point_regions() {
    let t = [
        V3::new(0.0, 0.0, 0.0),
        V3::new(1.0, 0.0, 0.0),
        V3::new(0.0, 1.0, 0.0),
    ];
    let (c, f) = closest_on_triangle(V3::new(0.2, 0.2, 1.0), &t);
    assert!((c - V3::new(0.2, 0.2, 0.0)).norm() < 1e-15 && f == 0);
    let (c, f) = closest_on_triangle(V3::new(0.5, -1.0, 0.0), &t);
    assert!((c - V3::new(0.5, 0.0, 0.0)).norm() < 1e-15 && f == 1);
    assert_eq!(closest_on_triangle(V3::new(-1.0, -1.0, 0.0), &t).1, 2);
}

/// A stirred bed of 1,960 beads in contact: bit-identical on 1 and 2 threads (the code against
/// itself on another schedule: determinism, not physics, is what this checks). Its contacts
/// (5,200 at the start, before the lattice's slight overlaps push it apart) fill several of
/// the pair loop's work chunks of 2,048 pairs, so the cross-chunk merges run (asserted: more
/// contacts after the first step than two chunks, which the pair list holds at least).
#[test]
fn one_and_two_threads_are_bit_identical() {
    let run = |threads| {
        on_threads(threads, || {
            let (mut s, _, _) = dense_stirred();
            s.advance();
            let first = s.contact_stats().contacts;
            for _ in 1..3000 {
                s.advance();
            }
            (s, first)
        })
    };
    let ((a, first), (b, _)) = (run(1), run(2));
    assert!(first > 2 * 2048, "{first} contacts after the first step");
    assert_eq!(a.particles(), b.particles());
    assert!(a.stats.rebuilds > 1, "the neighbour list was rebuilt");
}

/// The dense stirred bed made wet (5 wt % water, Mikami et al.'s bridges): its 5,000 bridges
/// form in the first step and fill several of the liquid's work chunks of 1,024 bridges
/// (asserted), and the run is the same bit for bit on 1 and 2 threads, films and bridges too.
#[test]
fn a_wet_bed_of_many_chunks_is_bit_identical_on_one_and_two_threads() {
    use dem::engine::liquid::{Liquid, Model, Wetting};
    let run = |threads| {
        on_threads(threads, || {
            let (mut s, _, _) = dense_stirred();
            let p = s.particles();
            let film: Vec<f64> = (0..p.len()).map(|k| 0.05 * p.mass[k] / 1000.0).collect();
            let mikami: Model = std::sync::Arc::new(bridge_models::mikami::Mikami);
            let mut liquid = Liquid::new(
                film,
                Wetting {
                    gamma: 0.073,
                    angle: vec![0.0],
                    model: vec![vec![mikami]],
                    wall: None,
                    min_volume: dem::engine::liquid::MIN_BRIDGE_VOLUME,
                },
            );
            let mut most = 0;
            for _ in 0..1000 {
                s.advance_with(|p, t, adhesion| {
                    liquid.apply(p, t, adhesion);
                });
                most = most.max(liquid.bridges().len());
            }
            (s, liquid, most)
        })
    };
    let ((a, la, most), (b, lb, _)) = (run(1), run(2));
    assert!(most > 2 * 1024, "{most} bridges at most");
    assert_eq!(a.particles(), b.particles());
    assert_eq!(la.film, lb.film);
    assert_eq!(la.bridges(), lb.bridges());
}

/// Contact events follow the pair list's explicit in-contact state: a head-on collision (no
/// tangential motion, so its spring stays exactly zero) starts once and stops once, through a
/// neighbour-list rebuild and a checkpoint taken while it lasts (a contact recognised by a
/// non-zero history would be reported as starting again after either), and a sphere that
/// bounces off the floor starts touching it once and stops once.
#[test]
fn contact_events_start_and_stop_once_through_rebuilds_and_checkpoints() {
    let r = 1e-3;
    let mut p = Particles::default();
    p.push(0, r, GLASS.density, V3::new(-r * 1.001, 0.0, 0.01));
    p.push(0, r, GLASS.density, V3::new(r * 1.001, 0.0, 0.01));
    // a third sphere, far away, moves fast: the list is rebuilt during the collision
    p.push(0, r, GLASS.density, V3::new(0.0, 0.008, 0.01));
    // a fourth falls onto the floor and bounces off it
    p.push(0, r, GLASS.density, V3::new(0.0, -0.008, r + 1e-6));
    p.vel[0] = V3::new(0.05, 0.0, 0.0);
    p.vel[1] = V3::new(-0.05, 0.0, 0.0);
    p.vel[2] = V3::new(0.0, 0.0, 2.0);
    p.vel[3] = V3::new(0.0, 0.0, -0.05);
    let floor = WallEntry {
        wall: Wall::Plane { z: 0.0, up: true },
        material: 0,
    };
    let dt = 0.01 * rayleigh_time(r, &GLASS);
    let mut s = System::builder(p, laws(0.5, 0.5, 0.0))
        .walls(vec![floor.clone()])
        .time_step(dt)
        .skin(0.1 * r)
        .gravity(V3::zeros())
        .build()
        .unwrap();
    let step = |s: &mut System, counts: &mut [usize; 4]| {
        s.advance_with(|_, t, _| {
            let n = |v: &Vec<&[(u32, u32)]>| v.iter().map(|c| c.len()).sum::<usize>();
            counts[0] += n(&t.pairs.started);
            counts[1] += n(&t.pairs.stopped);
            counts[2] += n(&t.walls_started);
            counts[3] += n(&t.walls_stopped);
        });
    };
    let mut counts = [0usize; 4];
    let rebuilds = s.stats.rebuilds;
    let touching = |s: &System| {
        let q = s.particles();
        let at = |id: u32| q.pos[q.id.iter().position(|&i| i == id).unwrap()];
        (at(1) - at(0)).norm() < 2.0 * r
    };
    let mut checkpointed = false;
    for _ in 0..200_000 {
        step(&mut s, &mut counts);
        if touching(&s) && !checkpointed && s.stats.rebuilds > rebuilds {
            let mut buf = Vec::new();
            s.checkpoint(&mut buf).unwrap();
            s = System::restore(
                &mut buf.as_slice(),
                vec![floor.clone()],
                s.laws().clone(),
                None,
            )
            .unwrap();
            checkpointed = true;
        }
        if checkpointed && !touching(&s) && counts[3] > 0 {
            break;
        }
    }
    assert!(checkpointed, "no rebuild during the collision");
    assert_eq!(
        counts,
        [1, 1, 1, 1],
        "pair started, stopped; wall started, stopped"
    );
}

/// A small stirred bed: 384 beads over a rotating two-triangle paddle in a cylinder.
fn stirred(dt_fraction: f64) -> (System, Vec<WallEntry>, Laws) {
    let mut p = Particles::default();
    let mut k = 0u64;
    for iz in 0..6 {
        for iy in -4i32..4 {
            for ix in -4i32..4 {
                k = k
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let j = (k >> 40) as f64 / (1u64 << 24) as f64 * 0.2e-3;
                let z = 3.5e-3 + 2.3e-3 * iz as f64;
                p.push(
                    0,
                    1e-3,
                    GLASS.density,
                    V3::new(2.3e-3 * ix as f64 + j, 2.3e-3 * iy as f64, z),
                );
            }
        }
    }
    stirred_bed(p, dt_fraction)
}

/// 7 × 7 × 40 beads on a simple cubic lattice of 1.999 mm (each touching its six
/// neighbours, overlaps 1 µm), inside the stirred bed's cylinder.
fn dense_stirred() -> (System, Vec<WallEntry>, Laws) {
    let mut p = Particles::default();
    for iz in 0..40 {
        for iy in -3i32..=3 {
            for ix in -3i32..=3 {
                let at = |i: i32| 1.999e-3 * f64::from(i);
                p.push(
                    0,
                    1e-3,
                    GLASS.density,
                    V3::new(at(ix), at(iy), 3.5e-3 + at(iz)),
                );
            }
        }
    }
    stirred_bed(p, 0.2)
}

/// The beads `p` (radius 1 mm) over a rotating two-triangle paddle in a cylinder of 12 mm.
fn stirred_bed(p: Particles, dt_fraction: f64) -> (System, Vec<WallEntry>, Laws) {
    let r = 1e-3;
    let paddle = vec![
        [
            V3::new(-0.01, -0.002, 1.0e-3),
            V3::new(0.01, -0.002, 1.0e-3),
            V3::new(0.01, 0.002, 2.5e-3),
        ],
        [
            V3::new(-0.01, -0.002, 1.0e-3),
            V3::new(0.01, 0.002, 2.5e-3),
            V3::new(-0.01, 0.002, 2.5e-3),
        ],
    ];
    let walls = vec![
        WallEntry {
            wall: Wall::Plane { z: 0.0, up: true },
            material: 0,
        },
        WallEntry {
            wall: Wall::Cylinder { radius: 0.012 },
            material: 0,
        },
        WallEntry {
            wall: Wall::Mesh(Box::new(Mesh::new(paddle, 30.0))),
            material: 0,
        },
    ];
    let l = laws(0.6, 0.5, 0.005);
    let dt = dt_fraction * rayleigh_time(r, &GLASS);
    (
        System::builder(p, l.clone())
            .walls(walls.clone())
            .time_step(dt)
            .skin(0.2 * r)
            .build()
            .unwrap(),
        walls,
        l,
    )
}

/// A run continued from a checkpoint is bit-identical to the uninterrupted one.
#[test]
fn resume_from_a_checkpoint_is_bit_identical() {
    let (mut a, walls, l) = stirred(0.2);
    for _ in 0..800 {
        a.advance();
    }
    let mut buf = Vec::new();
    a.checkpoint(&mut buf).unwrap();
    let mut b = System::restore(&mut buf.as_slice(), walls.clone(), l.clone(), None).unwrap();
    for _ in 0..800 {
        a.advance();
        b.advance();
    }
    assert_eq!(a.particles(), b.particles());
    assert_eq!(a.time(), b.time());
    assert!(a.stats.rebuilds > 2);
    // a truncated checkpoint is refused with a message, not a panic
    let e = System::restore(&mut &buf[..buf.len() / 2], walls, l, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("truncated") || e.contains("match"), "{e}");
}

/// No particle leaves the vessel while the paddle stirs.
#[test]
fn stirred_particles_stay_in_the_vessel() {
    let (mut s, _, _) = stirred(0.2);
    for _ in 0..3000 {
        s.advance();
    }
    for x in &s.particles().pos {
        assert!(x.z > 0.0 && x.x.hypot(x.y) < 0.012, "escaped: {x:?}");
    }
    assert!(s.particles().kinetic_energy() > 0.0);
}

/// The VTK files are well-formed: the counts they declare match the lines that follow.
#[test]
fn vtk_files_are_consistent() {
    let (s, _, _) = stirred(0.2);
    let mut buf = Vec::new();
    dem::io::vtk::write_particles(s.particles(), s.time(), &mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let n = s.particles().len();
    assert_eq!(lines[4], format!("POINTS {n} double"));
    assert_eq!(lines[5 + n], format!("VERTICES {n} {}", 2 * n));
    assert!(text.contains(&format!("POINT_DATA {n}")) && text.contains("VECTORS velocity double"));
    // radius, type and velocity blocks: 3 headers' worth of lines plus n each
    let after = lines
        .iter()
        .position(|l| l.starts_with("POINT_DATA"))
        .unwrap();
    assert_eq!(lines.len() - after, 1 + 2 + n + 2 + n + 1 + n);
    let mut buf = Vec::new();
    dem::io::vtk::write_geometry(&s, 16, &mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    // paddle 2 + cylinder 32 + floor 16 triangles
    assert!(text.contains("POLYGONS 50 200"), "{}", &text[..200]);
    assert!(text.contains("POINTS 150 double"));
}

/// The mesh's candidate lists (rebuilt with the pair list, or alone when only the paddle has
/// moved skin/2) never miss a contact: after every step, each particle's deepest contact
/// through its candidates equals the one found over all triangles. The particles float at
/// rest (no gravity) in the paddle's path, so the lists are rebuilt for the moving paddle
/// alone until it reaches them.
#[test]
fn mesh_candidates_never_miss_a_contact() {
    let (stirred, walls, l) = stirred(0.2);
    let mut p = Particles::default();
    for k in 0..24 {
        let a = (60.0 + 30.0 * (k % 12) as f64 / 12.0 + 180.0 * (k / 12) as f64).to_radians();
        let rho = 3.5e-3 + 4.5e-3 * (k % 5) as f64 / 4.0;
        let z = 1.2e-3 + 1.1e-3 * (k % 3) as f64 / 2.0;
        p.push(
            0,
            0.4e-3,
            GLASS.density,
            V3::new(rho * a.cos(), rho * a.sin(), z),
        );
    }
    let mut s = System::builder(p, l)
        .walls(walls)
        .time_step(stirred.dt())
        .skin(0.2e-3)
        .gravity(V3::zeros())
        .build()
        .unwrap();
    let Wall::Mesh(m) = &s.walls()[2].wall else {
        unreachable!("the third wall of the stirred scene is the paddle")
    };
    // until the paddle (half-width up to 35 degrees at these radii) has turned 100 degrees
    let steps = (100f64.to_radians() / m.omega_z / s.dt()) as usize;
    let mut touching = 0;
    for _ in 0..steps {
        s.advance();
        let Wall::Mesh(m) = &s.walls()[2].wall else {
            unreachable!()
        };
        let tris: Vec<[V3; 3]> = m.lab_triangles().collect();
        for k in 0..s.particles().len() {
            let (x, r) = (s.particles().pos[k], s.particles().radius[k]);
            let brute = tris
                .iter()
                .map(|t| (x - closest_on_triangle(x, t).0).norm())
                .fold(f64::INFINITY, f64::min);
            let mut deepest: Option<f64> = None;
            m.contacts(k, x, r, &mut |c| {
                deepest = Some(deepest.map_or(c.overlap, |d: f64| d.max(c.overlap)));
            });
            match deepest {
                // round-off of the body-frame transform: 1e-12 of the radius
                Some(d) => assert!((d - (r - brute)).abs() < 1e-12 * r, "{d} vs {}", r - brute),
                None => assert!(brute >= r, "particle {k} missed at overlap {}", r - brute),
            }
            touching += usize::from(deepest.is_some());
        }
    }
    assert!(
        touching > 100,
        "the paddle must touch particles: {touching}"
    );
    assert!(
        s.stats.mesh_rebuilds > 0,
        "no candidate-only rebuild was exercised"
    );
}

/// The builder refuses what would make a system wrong from its first step, naming the value
/// and its range: a time step that is not positive, a negative skin, non-finite gravity, and
/// particles whose arrays disagree or whose ids repeat.
#[test]
fn the_builder_refuses_bad_systems() {
    let mut p = Particles::default();
    p.push(0, 1e-3, GLASS.density, V3::zeros());
    p.push(0, 1e-3, GLASS.density, V3::new(0.01, 0.0, 0.0));
    let build = |p: Particles, dt: f64, skin: f64, g: V3| {
        System::builder(p, laws(0.6, 0.5, 0.0))
            .time_step(dt)
            .skin(skin)
            .gravity(g)
            .build()
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    let g = V3::new(0.0, 0.0, -9.81);
    assert!(build(p.clone(), 0.0, 1e-4, g)
        .contains("time step [s] = 0 is outside the valid range (0, inf)"));
    assert!(build(p.clone(), 1e-6, -1.0, g).contains("skin [m] = -1"));
    assert!(build(p.clone(), 1e-6, 1e-4, V3::new(f64::NAN, 0.0, 0.0)).contains("gravity"));
    let mut twice = p.clone();
    twice.id[1] = 0;
    assert!(build(twice, 1e-6, 1e-4, g).contains("repeated"));
    let mut short = p.clone();
    short.vel.pop();
    assert!(build(short, 1e-6, 1e-4, g).contains("velocity has 1 entries for 2 particles"));
    assert_eq!(build(p, 1e-6, 1e-4, g), "");
}

/// A mesh's gap is the distance to its closest point of all, exactly: its box-pruned search
/// returns the brute-force minimum over every triangle (the same arithmetic, so bit for bit),
/// for seeded triangles and points around them, at an angle of rotation.
#[test]
fn mesh_gap_is_the_closest_point_of_all() {
    let mut rng = dem::mixer::rsd::SplitMix64(7);
    let mut u = || rng.next_f64() - 0.5;
    let tris: Vec<[V3; 3]> = (0..41)
        .map(|_| {
            let c = V3::new(u(), u(), u()) * 0.1;
            [0, 1, 2].map(|_| c + V3::new(u(), u(), u()) * 0.01)
        })
        .collect();
    let mut mesh = Mesh::new(tris.clone(), 3.0);
    mesh.set_time(0.4);
    let rot = nalgebra::Rotation3::from_axis_angle(&V3::z_axis(), 3.0 * 0.4);
    for k in 0..500 {
        let p = V3::new(u(), u(), u()) * 0.15;
        // half of the probes come with candidate triangles (within r + 0.02 m), which seed
        // the search; the others search from nothing
        let mut m = mesh.clone();
        if k % 2 == 0 {
            m.build_candidates(&[p], &[1e-3], 0.02);
        }
        let (s, n) = Wall::Mesh(Box::new(m)).gap(0, p, 1e-3);
        let q = rot.inverse_transform_vector(&p);
        let best = tris
            .iter()
            .map(|t| (q - closest_on_triangle(q, t).0).norm())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(s, best - 1e-3);
        assert!((n.norm() - 1.0).abs() < 1e-12);
    }
    // probes near the mesh (a point of a triangle and off it), with candidates built at a
    // position up to 0.9 skin/2 away and the mesh turned since by 0.8 skin/2 at its rim: for
    // a touching probe the candidates alone give the closest point (the search stops there),
    // which is still the brute-force minimum, and the others search on
    let (r, skin) = (1e-3, 0.02);
    let r_max = tris
        .iter()
        .flatten()
        .map(|v| v.x.hypot(v.y))
        .fold(0.0, f64::max);
    let dt = 0.8 * 0.5 * skin / (3.0 * r_max);
    let mut touching = 0;
    for k in 0..500 {
        let t = &tris[k % tris.len()];
        let (a, b) = (u() + 0.5, u() + 0.5);
        let (a, b) = if a + b > 1.0 {
            (1.0 - a, 1.0 - b)
        } else {
            (a, b)
        };
        let on = t[0] + (t[1] - t[0]) * a + (t[2] - t[0]) * b;
        // half of them touching (up to 0.9 r off), half up to r + skin off
        let reach = if k % 2 == 0 { 0.9 * r } else { r + skin };
        let off = V3::new(u(), u(), u()).normalize() * (reach * (u() + 0.5));
        let q = on + off; // the probe in the mesh's frame at the end (to round-off)
        let mut m = mesh.clone();
        m.set_time(0.4 + dt);
        let rot = nalgebra::Rotation3::from_axis_angle(&V3::z_axis(), 3.0 * (0.4 + dt));
        let p = rot * q;
        let reference = p + V3::new(u(), u(), u()).normalize() * (0.9 * 0.5 * skin * (u() + 0.5));
        let mut m0 = mesh.clone();
        m0.build_candidates(&[reference], &[r], skin);
        let (start, candidates, built) = m0.candidate_state();
        m.set_candidate_state(start.to_vec(), candidates.to_vec(), built, 1)
            .unwrap();
        let (s, _) = Wall::Mesh(Box::new(m)).gap(0, p, r);
        let q = rot.inverse_transform_vector(&p);
        let best = tris
            .iter()
            .map(|t| (q - closest_on_triangle(q, t).0).norm())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(s, best - r, "probe {k}");
        touching += usize::from(s <= 0.0);
    }
    assert!(touching >= 250, "{touching} of 500 probes touching");
}

/// A contact's tangential spring is its first particle's displacement relative to the second,
/// so a re-sort that swaps the pair's order in memory must negate it. A sphere driven around
/// another (held by a central pull, turned by a tangential couple; sticking at μ = 0.5) with
/// a far third sphere fixing the cell grid, so that the pair's Morton order flips as it
/// turns: re-sorted every step (skin 0) against never re-sorted (a skin wider than the path),
/// the orbits agree to round-off (1e-12 relative; with the spring carried unnegated they
/// parted by 1e-5 after the flips).
#[test]
fn a_spring_survives_a_re_sort_that_swaps_its_pair() {
    let run = |skin: f64| {
        let r = 1e-3;
        let mut p = Particles::default();
        p.push(0, r, GLASS.density, V3::new(0.9 * r, 0.9 * r, 0.5 * r));
        p.push(0, r, GLASS.density, V3::new(2.899 * r, 0.9 * r, 0.5 * r));
        p.push(
            0,
            r,
            GLASS.density,
            V3::new(-10.0 * r, -10.0 * r, -10.0 * r),
        );
        let dt = 0.05 * rayleigh_time(r, &GLASS);
        let mut s = System::builder(p, laws(0.6, 0.5, 0.0))
            .time_step(dt)
            .skin(skin)
            .gravity(V3::zeros())
            .build()
            .unwrap();
        let at = |p: &Particles, id: u32| p.id.iter().position(|&i| i == id).unwrap();
        let mut flips = 0;
        let mut first = true;
        for _ in 0..40_000 {
            s.advance_with(|p, _, _| {
                let (a, b) = (at(p, 0), at(p, 1));
                let n = (p.pos[b] - p.pos[a]).normalize();
                let f = n * 2e-3 - V3::new(-n.y, n.x, 0.0) * 5e-4;
                p.force[a] += f;
                p.force[b] -= f;
            });
            let now = at(s.particles(), 0) < at(s.particles(), 1);
            flips += usize::from(now != first);
            first = now;
        }
        let p = s.particles();
        (p.vel[at(p, 1)], p.omega[at(p, 1)], flips)
    };
    let (resorted, kept) = (run(0.0), run(1e-2));
    assert!(
        resorted.2 >= 2 && kept.2 == 0,
        "flips {} {}",
        resorted.2,
        kept.2
    );
    assert!(
        (resorted.0 - kept.0).norm() <= 1e-12 * kept.0.norm(),
        "{resorted:?} {kept:?}"
    );
    assert!(
        (resorted.1 - kept.1).norm() <= 1e-12 * kept.1.norm(),
        "{resorted:?} {kept:?}"
    );
}

/// The impeller's torque on the bed is the rate of the bed's angular momentum about the axis
/// when nothing else acts: a sphere without gravity thrown at a two-triangle paddle and a
/// shaft that spin up and then turn steadily (friction and rolling friction on). Velocity Verlet changes
/// L_z = m (x × v)_z + I ω_z over a step by exactly dt (τ_n + τ_{n+1})/2 (the drift moves x
/// along v, which leaves x × v), so the change over the run is the trapezoid sum of the
/// reported torques, to round-off: 20,000 steps that each round L_z's terms (m|x||v|, 15
/// times the change) at 1e-16, 1e-10 of the largest change at most (3.0e-12 measured).
#[test]
fn the_impeller_torque_is_the_rate_of_the_beds_angular_momentum() {
    let r = 1e-3;
    let paddle = vec![
        [
            V3::new(0.002, -0.004, 0.0),
            V3::new(0.012, -0.004, 0.0),
            V3::new(0.012, 0.004, 0.0),
        ],
        [
            V3::new(0.002, -0.004, 0.0),
            V3::new(0.012, 0.004, 0.0),
            V3::new(0.002, 0.004, 0.0),
        ],
    ];
    // the impeller spins up over the first half of the run (its rate, and so the walls'
    // velocity at the contacts, changes from step to step), then turns steadily
    let dt = 0.02 * rayleigh_time(r, &GLASS);
    let spin = Spin {
        omega: 40.0,
        ramp: 10_000.0 * dt,
    };
    let walls = vec![
        WallEntry {
            wall: Wall::Mesh(Box::new(Mesh::spinning(paddle, spin))),
            material: 0,
        },
        WallEntry {
            wall: Wall::shaft(0.0015, spin),
            material: 0,
        },
    ];
    let mut p = Particles::default();
    p.push(0, r, GLASS.density, V3::new(0.006, 0.0015, 0.0012));
    p.vel[0] = V3::new(-0.3, 0.05, -0.4);
    p.omega[0] = V3::new(10.0, -30.0, 20.0);
    let l_z = |p: &Particles| p.mass[0] * p.pos[0].cross(&p.vel[0]).z + p.inertia[0] * p.omega[0].z;
    let mut s = System::builder(p, laws(0.6, 0.5, 0.02))
        .walls(walls)
        .time_step(dt)
        .skin(0.1 * r)
        .gravity(V3::zeros())
        .build()
        .unwrap();
    let l0 = l_z(s.particles());
    let (mut sum, mut last, mut largest, mut touched) = (0.0, 0.0, 0.0f64, 0);
    for _ in 0..20_000 {
        s.advance();
        let tau = s.impeller_torque();
        sum += 0.5 * dt * (last + tau);
        last = tau;
        touched += usize::from(tau != 0.0);
        largest = largest.max((l_z(s.particles()) - l0).abs());
    }
    let dl = l_z(s.particles()) - l0;
    assert!(touched > 10, "{touched} steps with an impeller contact");
    assert!(largest > 0.0 && dl.abs() > 1e-3 * largest, "ΔL_z {dl}");
    assert!(
        (dl - sum).abs() <= 1e-10 * largest,
        "ΔL_z {dl} against the torque's integral {sum}"
    );
}
