//! Filling the vessel: each species in turn (filler first, then additive) by random
//! sequential insertion of non-overlapping spheres in a column above the bed — in batches
//! that fit below the lid, each let fall for a while — then settling under gravity with the
//! impeller at rest: the fully segregated start of the paper (§2.1). In a periodic sector,
//! into the sector's wedge, each sphere clear of the others' images through the faces.

use crate::engine::particles::{Particles, V3};
use crate::engine::sector::Sector;
use crate::engine::system::System;
use crate::engine::walls::{closest_on_triangle, Spin, Wall};
use crate::mixer::rsd::SplitMix64;
use crate::mixer::scene::Scene;
use std::collections::HashMap;

/// Packing fraction of the insertion column (loose, so that random insertion succeeds).
pub const INSERT_PACKING: f64 = 0.2;

/// Time a batch falls before the next is inserted above it [s].
pub const BATCH_FALL_S: f64 = 0.05;

/// Height of the bed's highest sphere top [m] (0 when empty).
pub fn bed_top(p: &Particles) -> f64 {
    p.pos
        .iter()
        .zip(&p.radius)
        .map(|(x, r)| x.z + r)
        .fold(0.0f64, f64::max)
}

/// A batch of equal spheres to insert.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Batch {
    /// Species index.
    pub kind: u8,
    /// Radius [m].
    pub radius: f64,
    /// Density [kg/m³].
    pub density: f64,
    /// How many.
    pub count: usize,
}

/// Where particles go: a vessel of a radius and height [m], with a shaft of a radius [m] (0:
/// none) on its axis, whole or a periodic sector of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// The vessel's radius [m].
    pub radius: f64,
    /// The vessel's height [m].
    pub height: f64,
    /// The shaft's radius [m] (0: none).
    pub shaft: f64,
    /// The periodic sector (`None`: the whole vessel).
    pub sector: Option<Sector>,
}

impl Region {
    /// The region of `scene`.
    pub fn of(scene: &Scene) -> Self {
        Self {
            radius: scene.vessel.radius_mm * 1e-3,
            height: scene.vessel.height_mm * 1e-3,
            shaft: scene.impeller.shaft_radius_mm * 1e-3,
            sector: scene.sector(),
        }
    }

    /// The radii [m] between which the centres of spheres of radius `r` [m] go (clear of the
    /// wall and the shaft by 1 %), and the area of the floor they cover [m²].
    fn annulus(&self, r: f64) -> (f64, f64, f64) {
        let (inner, outer) = (
            if self.shaft > 0.0 {
                self.shaft + r * 1.01
            } else {
                0.0
            },
            self.radius - r * 1.01,
        );
        let angle = self.sector.map_or(std::f64::consts::TAU, |s| s.angle());
        (inner, outer, 0.5 * angle * (outer * outer - inner * inner))
    }
}

/// Inserts `batch` into `p` above its current top, inside `region`, avoiding the existing
/// spheres (and their images through a sector's faces) and the meshes of `walls`; the column
/// grows when insertion stalls.
///
/// # Errors
/// When the vessel is too short for the column.
pub fn insert(
    p: &mut Particles,
    walls: &[crate::engine::system::WallEntry],
    region: &Region,
    batch: Batch,
    rng: &mut SplitMix64,
) -> crate::Result<()> {
    let Batch {
        kind,
        radius,
        density,
        count,
    } = batch;
    let vessel_height = region.height;
    let (inner, outer, area) = region.annulus(radius);
    let top = bed_top(p);
    let mut height =
        count as f64 * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) / (INSERT_PACKING * area);
    let cell = 2.0 * p.radius.iter().copied().fold(radius, f64::max);
    let key = |x: &V3| {
        (
            (x.x / cell).floor() as i64,
            (x.y / cell).floor() as i64,
            (x.z / cell).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (k, x) in p.pos.iter().enumerate() {
        grid.entry(key(x)).or_default().push(k);
    }
    let meshes: Vec<&crate::engine::walls::Mesh> = walls
        .iter()
        .filter_map(|w| match &w.wall {
            Wall::Mesh(m) => Some(m.as_ref()),
            _ => None,
        })
        .collect();
    let mut placed = 0;
    let mut misses = 0usize;
    while placed < count {
        if top + height > vessel_height - radius {
            return Err(format!(
                "the vessel (height {:.4} m) is too short to insert {count} particles of radius \
                 {radius} m above a bed {top:.4} m high",
                vessel_height
            )
            .into());
        }
        // uniform over the annulus (of the sector)
        let angle = region.sector.map_or(std::f64::consts::TAU, |s| s.angle());
        let (a, rr) = (
            angle * rng.next_f64(),
            (inner * inner + (outer * outer - inner * inner) * rng.next_f64()).sqrt(),
        );
        let x = V3::new(
            rr * a.cos(),
            rr * a.sin(),
            top + radius + (height - 2.0 * radius).max(0.0) * rng.next_f64(),
        );
        let images = match &region.sector {
            Some(s) => vec![x, s.turn(&x), s.turn_back(&x)],
            None => vec![x],
        };
        let mut free = true;
        'near: for x in &images {
            let (cx, cy, cz) = key(x);
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        if let Some(list) = grid.get(&(cx + dx, cy + dy, cz + dz)) {
                            for &k in list {
                                if (p.pos[k] - x).norm() < p.radius[k] + radius {
                                    free = false;
                                    break 'near;
                                }
                            }
                        }
                    }
                }
            }
        }
        if free {
            free = meshes.iter().all(|m| {
                m.triangles
                    .iter()
                    .all(|t| (closest_on_triangle(x, t).0 - x).norm() >= radius)
            });
        }
        if free {
            grid.entry(key(&x)).or_default().push(p.len());
            p.push(kind, radius, density, x);
            placed += 1;
            misses = 0;
        } else {
            misses += 1;
            if misses > 200 {
                height *= 1.2;
                misses = 0;
            }
        }
    }
    Ok(())
}

/// Fills the scene: filler inserted and settled, then additive inserted and settled;
/// `progress(fraction)` is called as settling advances (0..1 over both).
///
/// # Errors
/// As [`insert`] and [`Scene::walls`].
pub fn fill(scene: &Scene, progress: &mut dyn FnMut(f64)) -> crate::Result<System> {
    let mut rng = SplitMix64(scene.seed);
    // the impeller at rest while the bed settles
    let walls = scene.walls(Spin::steady(0.0))?;
    let mut p = Particles::default();
    let region = Region::of(scene);
    let h_v = region.height;
    let total: usize = (0..scene.species.len())
        .map(|k| scene.simulated_count(k))
        .sum();
    let mut done = 0usize;
    let mut last: Option<System> = None;
    let run = |p: Particles, t: f64, progress: &mut dyn FnMut(f64), base_frac: f64, span: f64| {
        let mut s = scene.builder(p, walls.clone()).build()?;
        let every = ((t / s.dt()) as u64 / 50).max(1);
        while s.time() < t {
            s.advance();
            if s.steps() % every == 0 {
                progress(base_frac + span * s.time() / t);
            }
        }
        Ok::<System, crate::Error>(s)
    };
    for (stage, sp) in scene.species.iter().enumerate() {
        let radius = sp.radius_mm * 1e-3;
        let mut left = scene.simulated_count(stage);
        while left > 0 {
            // as many as fit, loosely packed, between the bed and the lid
            let top = bed_top(&p);
            let room = (h_v - top - 4.0 * radius).max(0.0);
            let fits = (INSERT_PACKING * region.annulus(radius).2 * room
                / (4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)))
                as usize;
            let batch = left.min(fits);
            if batch == 0 {
                return Err(format!(
                    "the vessel (height {h_v} m) is full: {left} particles of radius {radius} m \
                     do not fit above a bed {top:.4} m high"
                )
                .into());
            }
            let b = Batch {
                kind: stage as u8,
                radius,
                density: scene.materials.density_kg_m3,
                count: batch,
            };
            insert(&mut p, &walls, &region, b, &mut rng)?;
            left -= batch;
            done += batch;
            let frac = 0.5 * done as f64 / total as f64;
            p = run(p, BATCH_FALL_S, progress, frac, 0.0)?.into_particles();
        }
        let s = run(
            p,
            scene.time.settle_s,
            progress,
            0.5 + 0.5 * stage as f64 / scene.species.len() as f64,
            0.5 / scene.species.len() as f64,
        )?;
        p = s.particles().clone();
        last = Some(s);
    }
    let mut s = last.ok_or("a scene needs at least one species")?;
    s.restart_clock();
    Ok(s)
}
