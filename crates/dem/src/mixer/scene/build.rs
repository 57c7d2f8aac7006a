//! What a scene builds: the impeller, the particles' material and time step, the walls at
//! an impeller speed, the contact laws, the Verlet skin, the system's builder, and a wet
//! scene's wetting and liquid.

use super::{Scene, SKIN_PER_RADIUS};
use crate::engine::material::{Interaction, Material};
use crate::engine::particles::Particles;
use crate::engine::sector::Sector;
use crate::engine::system::{Builder, Laws, System, WallEntry};
use crate::engine::walls::{read_stl, Mesh, Spin, Wall};
use crate::mixer::impeller::Impeller;

impl Scene {
    /// The wetting of a wet scene — angles and the bridge models of every pair of kinds and
    /// of each kind with the walls, resolved from the scene's folder; `None` for a dry scene.
    ///
    /// # Errors
    /// A message naming the key, the model and why it cannot be used.
    pub fn wetting(&self) -> crate::Result<Option<crate::engine::liquid::Wetting>> {
        let Some(l) = &self.liquid else {
            return Ok(None);
        };
        let load = |key: &str, name: &str| {
            crate::engine::liquid::load_model(&self.dir, name)
                .map_err(|e| format!("liquid.{key}{e}"))
        };
        let (cross, same) = (
            load("cross_model", &l.cross_model)?,
            load("same_model", &l.same_model)?,
        );
        let n = self.species.len();
        let angle: Vec<f64> = l.contact_angle_deg.iter().map(|a| a.to_radians()).collect();
        let wall = if l.wall_model.wets() {
            Some(crate::engine::liquid::WallWetting {
                angle: match l.wall_contact_angle_deg {
                    Some(a) => vec![a.to_radians(); n],
                    None => angle.clone(),
                },
                model: (0..n)
                    .map(|k| load("wall_model", l.wall_model.of(k)))
                    .collect::<std::result::Result<_, String>>()?,
            })
        } else {
            None
        };
        Ok(Some(crate::engine::liquid::Wetting {
            gamma: l.surface_tension_n_m,
            model: (0..n)
                .map(|a| {
                    (0..n)
                        .map(|b| if a == b { same.clone() } else { cross.clone() })
                        .collect()
                })
                .collect(),
            angle,
            wall,
            min_volume: l.min_bridge_volume,
        }))
    }

    /// The liquid of a wet scene at the start of mixing: films of the scene's loading on the
    /// particles of `p` (by id), and its wetting; `None` for a dry scene.
    ///
    /// # Errors
    /// As [`Scene::wetting`].
    pub fn liquid(&self, p: &Particles) -> crate::Result<Option<crate::engine::liquid::Liquid>> {
        let (Some(l), Some(wetting)) = (&self.liquid, self.wetting()?) else {
            return Ok(None);
        };
        let mut film = vec![0.0; p.len()];
        for k in 0..p.len() {
            film[p.id[k] as usize] = l.loaded_film(p.kind[k], p.mass[k]);
        }
        let liquid = crate::engine::liquid::Liquid::new(film, wetting);
        Ok(Some(liquid.in_sector(self.sector())))
    }

    /// The parametric impeller [m, rad].
    pub fn impeller_shape(&self) -> Impeller {
        let i = &self.impeller;
        Impeller {
            hub_radius: i.hub_radius_mm * 1e-3,
            tip_radius: i.tip_radius_mm * 1e-3,
            height: i.height_mm * 1e-3,
            thickness: i.thickness_mm * 1e-3,
            pitch: i.pitch_deg.to_radians(),
            floor_clearance: i.floor_clearance_mm * 1e-3,
            blades: i.blades,
        }
    }

    /// The particle material.
    pub fn particle_material(&self) -> Material {
        let m = &self.materials;
        Material::from_shear(
            m.particle_shear_modulus_mpa * 1e6,
            m.particle_poisson,
            m.density_kg_m3,
        )
    }

    /// The time step [s].
    pub fn dt(&self) -> f64 {
        let r_min = self
            .species
            .iter()
            .map(|s| s.radius_mm)
            .fold(f64::INFINITY, f64::min)
            * 1e-3;
        self.time.rayleigh_fraction * crate::rayleigh_time(r_min, &self.particle_material())
    }

    /// The blades at mixing time `t` [s] (the impeller turned by its [`Scene::spin`] from its
    /// body frame, where blade b's centre line lies at azimuth 2πb/n), for
    /// [`crate::mixer::agglomerate`]; `None` for an impeller read from an STL file (its blades'
    /// azimuths are not known).
    pub fn blades(&self, t: f64) -> Option<crate::mixer::agglomerate::Blades> {
        if self.impeller.stl.is_some() {
            return None;
        }
        let shape = self.impeller_shape();
        let n = shape.blades;
        Some(crate::mixer::agglomerate::Blades {
            azimuth: (0..n)
                .map(|b| std::f64::consts::TAU * b as f64 / n as f64 + self.spin().angle(t))
                .collect(),
            counter_clockwise: self.omega() > 0.0,
            top: 2.0 * shape.centre_z() - shape.floor_clearance,
            tip: shape.tip_radius,
        })
    }

    /// The walls, with the impeller (and its shaft) turning by `spin` (the scene's
    /// [`Scene::spin`] while mixing, at rest while filling): the floor, the vessel's cylinder,
    /// the impeller's mesh, then the shaft and the lid where the scene has them.
    ///
    /// # Errors
    /// When the STL file cannot be read.
    pub fn walls(&self, spin: Spin) -> crate::Result<Vec<WallEntry>> {
        let v = &self.vessel;
        let tris = match &self.impeller.stl {
            Some(f) => read_stl(&self.dir.join(f))?,
            None => self.impeller_shape().triangles(),
        };
        let mut walls = vec![
            WallEntry {
                wall: Wall::Plane { z: 0.0, up: true },
                material: 0,
            },
            WallEntry {
                wall: Wall::Cylinder {
                    radius: v.radius_mm * 1e-3,
                },
                material: 0,
            },
            WallEntry {
                wall: Wall::Mesh(Box::new(Mesh::spinning(tris, spin))),
                material: 0,
            },
        ];
        if self.impeller.shaft_radius_mm > 0.0 {
            walls.push(WallEntry {
                wall: Wall::shaft(self.impeller.shaft_radius_mm * 1e-3, spin),
                material: 0,
            });
        }
        if v.lid {
            walls.push(WallEntry {
                wall: Wall::Plane {
                    z: v.height_mm * 1e-3,
                    up: false,
                },
                material: 0,
            });
        }
        Ok(walls)
    }

    /// The periodic sector simulated (`None`: the whole vessel, `vessel.sector_deg = 360`).
    pub fn sector(&self) -> Option<Sector> {
        (self.copies() > 1).then(|| Sector::new(self.copies()).expect("checked on load"))
    }

    /// How near the axis a particle's centre can come [m]: the shaft's radius plus the
    /// smallest particle radius (the smallest radius without a shaft).
    pub fn axis_clearance(&self) -> f64 {
        let r_min = (self.species.iter())
            .map(|s| s.radius_mm * 1e-3)
            .fold(f64::INFINITY, f64::min);
        self.impeller.shaft_radius_mm * 1e-3 + r_min
    }

    /// The copies of the simulated part that make the whole vessel: 360/`vessel.sector_deg`
    /// (1 for the whole vessel).
    pub fn copies(&self) -> u32 {
        (360.0 / self.vessel.sector_deg).round() as u32
    }

    /// The particles of species `k` simulated: its `count`, the whole vessel's, over the
    /// copies, rounded (a sector of 50,000 beads in three holds 16,667).
    pub fn simulated_count(&self, k: usize) -> usize {
        (self.species[k].count as f64 / f64::from(self.copies())).round() as usize
    }

    /// How the impeller turns while mixing: at [`Scene::omega`], reached over
    /// `impeller.spin_up_s`.
    pub fn spin(&self) -> Spin {
        Spin {
            omega: self.omega(),
            ramp: self.impeller.spin_up_s,
        }
    }

    /// The impeller's angular speed [rad/s].
    pub fn omega(&self) -> f64 {
        self.impeller.rpm * 2.0 * std::f64::consts::PI / 60.0
    }

    /// The contact laws (species share the particle material; walls are steel).
    pub fn laws(&self) -> Laws {
        let m = &self.materials;
        let steel = Material::from_shear(
            m.steel_shear_modulus_mpa * 1e6,
            m.steel_poisson,
            crate::engine::material::STEEL_DENSITY_KG_M3,
        );
        let c = &self.contact;
        let pp = Interaction {
            restitution: c.particle_restitution,
            friction: c.particle_friction,
            rolling_friction: c.particle_rolling_friction,
        };
        let pw = Interaction {
            restitution: c.steel_restitution,
            friction: c.steel_friction,
            rolling_friction: c.steel_rolling_friction,
        };
        let mat = self.particle_material();
        Laws::hertz_mindlin(&[mat, mat], &[steel], |_, _| pp, |_, _| pw)
    }

    /// The Verlet skin [m]: [`SKIN_PER_RADIUS`] of the largest radius.
    pub fn skin(&self) -> f64 {
        SKIN_PER_RADIUS * self.species.iter().map(|s| s.radius_mm).fold(0.0, f64::max) * 1e-3
    }

    /// A builder of this scene's system of `particles` in the walls `walls` (the scene's at
    /// some impeller speed, [`Scene::walls`]): its laws, time step, skin and sector.
    pub fn builder(&self, particles: Particles, walls: Vec<WallEntry>) -> Builder {
        System::builder(particles, self.laws())
            .walls(walls)
            .time_step(self.dt())
            .skin(self.skin())
            .sector(self.sector())
    }
}
