//! The checks of a scene on load, one per section: each names the file, the key, the value
//! and its valid range.

use super::{
    Contacts, ImpellerSpec, LiquidSpec, Materials, Sampling, Scene, Species, Timing, Vessel,
    WallModel, MAX_RAYLEIGH_FRACTION, RANDOM_CLOSE_PACKING,
};
use crate::engine::walls::Spin;
use crate::error::{Error, Result};
use std::path::Path;

/// The checks of the scene file at a path.
struct Check<'a>(&'a Path);

impl Check<'_> {
    /// `key` = `value` is within `range` where `ok`.
    fn range(&self, ok: bool, key: &str, value: impl std::fmt::Display, range: &str) -> Result<()> {
        if ok {
            Ok(())
        } else {
            Err(Error::OutOfRange {
                path: self.0.into(),
                key: key.into(),
                value: value.to_string(),
                range: range.into(),
            })
        }
    }

    /// A positive, finite `value` of `key`.
    fn positive(&self, key: &str, value: f64) -> Result<()> {
        self.range(value > 0.0 && value.is_finite(), key, value, "(0, inf)")
    }

    /// A non-negative, finite `value` of `key`.
    fn non_negative(&self, key: &str, value: f64) -> Result<()> {
        self.range(value >= 0.0 && value.is_finite(), key, value, "[0, inf)")
    }

    /// A per-species list of `key` (of `len` values): one value for each of `n` species.
    fn per_species(&self, key: &str, len: usize, n: usize) -> Result<()> {
        if len == n {
            Ok(())
        } else {
            Err(format!(
                "{}: {key} has {len} values for {n} species (one per species)",
                self.0.display()
            )
            .into())
        }
    }
}

impl Vessel {
    fn check(&self, c: &Check) -> Result<()> {
        c.positive("vessel.radius_mm", self.radius_mm)?;
        c.positive("vessel.height_mm", self.height_mm)?;
        let n = 360.0 / self.sector_deg;
        c.range(
            self.sector_deg == 360.0 || (n >= 2.999_999 && (n - n.round()).abs() < 1e-9),
            "vessel.sector_deg",
            self.sector_deg,
            "360 (the whole vessel) or 360/n for a whole n >= 3 (120, 90, 72, ...)",
        )
    }
}

impl ImpellerSpec {
    /// In `vessel`, with its blades' top at `top` [m] above the floor.
    fn check(&self, vessel: &Vessel, top: f64, c: &Check) -> Result<()> {
        c.non_negative("impeller.rpm", self.rpm)?;
        c.non_negative("impeller.spin_up_s", self.spin_up_s)?;
        c.range(
            self.hub_radius_mm >= 0.0,
            "impeller.hub_radius_mm",
            self.hub_radius_mm,
            "[0, tip_radius_mm)",
        )?;
        c.range(
            self.tip_radius_mm > self.hub_radius_mm && self.tip_radius_mm < vessel.radius_mm,
            "impeller.tip_radius_mm",
            self.tip_radius_mm,
            &format!(
                "(hub_radius_mm, vessel.radius_mm) = ({}, {}) (the blades may not overlap the \
                 wall)",
                self.hub_radius_mm, vessel.radius_mm
            ),
        )?;
        c.range(
            self.height_mm > 0.0,
            "impeller.height_mm",
            self.height_mm,
            "(0, inf)",
        )?;
        c.range(
            self.thickness_mm > 0.0,
            "impeller.thickness_mm",
            self.thickness_mm,
            "(0, inf)",
        )?;
        c.range(
            self.pitch_deg.abs() <= 90.0,
            "impeller.pitch_deg",
            self.pitch_deg,
            "[-90, 90]",
        )?;
        c.range(
            self.floor_clearance_mm >= 0.0,
            "impeller.floor_clearance_mm",
            self.floor_clearance_mm,
            "[0, inf) (the blades may not cut the floor)",
        )?;
        c.range(self.blades >= 1, "impeller.blades", self.blades, "[1, inf)")?;
        c.range(
            self.shaft_radius_mm >= 0.0 && self.shaft_radius_mm <= self.hub_radius_mm,
            "impeller.shaft_radius_mm",
            self.shaft_radius_mm,
            &format!(
                "[0, hub_radius_mm] = [0, {}] (the blades start at the hub)",
                self.hub_radius_mm
            ),
        )?;
        let copies = (360.0 / vessel.sector_deg).round() as usize;
        if copies > 1 && self.stl.is_none() {
            c.range(
                self.blades % copies == 0,
                "impeller.blades",
                self.blades,
                &format!(
                    "a multiple of the {copies} copies of vessel.sector_deg = {} (a periodic \
                     sector needs an impeller with its symmetry)",
                    vessel.sector_deg
                ),
            )?;
        }
        c.range(
            top < vessel.height_mm * 1e-3,
            "impeller.height_mm",
            self.height_mm,
            "a blade lower than the vessel",
        )
    }
}

impl Species {
    fn check(all: &[Species], c: &Check) -> Result<()> {
        c.range(
            all.len() == 2,
            "species",
            all.len(),
            "2 entries (filler, then additive)",
        )?;
        for sp in all {
            c.positive("species.radius_mm", sp.radius_mm)?;
            c.range(sp.count >= 1, "species.count", sp.count, "[1, inf)")?;
        }
        Ok(())
    }
}

impl Materials {
    fn check(&self, c: &Check) -> Result<()> {
        c.range(
            self.density_kg_m3 > 0.0,
            "materials.density_kg_m3",
            self.density_kg_m3,
            "(0, inf)",
        )?;
        c.range(
            self.particle_shear_modulus_mpa > 0.0,
            "materials.particle_shear_modulus_MPa",
            self.particle_shear_modulus_mpa,
            "(0, inf)",
        )?;
        c.range(
            self.steel_shear_modulus_mpa > 0.0,
            "materials.steel_shear_modulus_MPa",
            self.steel_shear_modulus_mpa,
            "(0, inf)",
        )?;
        for (k, nu) in [
            ("materials.particle_poisson", self.particle_poisson),
            ("materials.steel_poisson", self.steel_poisson),
        ] {
            c.range((0.0..0.5).contains(&nu), k, nu, "[0, 0.5)")?;
        }
        Ok(())
    }
}

impl Contacts {
    fn check(&self, c: &Check) -> Result<()> {
        for (k, e) in [
            ("contact.particle_restitution", self.particle_restitution),
            ("contact.steel_restitution", self.steel_restitution),
        ] {
            c.range(e > 0.0 && e <= 1.0, k, e, "(0, 1]")?;
        }
        for (k, mu) in [
            ("contact.particle_friction", self.particle_friction),
            (
                "contact.particle_rolling_friction",
                self.particle_rolling_friction,
            ),
            ("contact.steel_friction", self.steel_friction),
            (
                "contact.steel_rolling_friction",
                self.steel_rolling_friction,
            ),
        ] {
            c.non_negative(k, mu)?;
        }
        Ok(())
    }
}

impl Timing {
    fn check(&self, c: &Check) -> Result<()> {
        c.range(
            self.rayleigh_fraction > 0.0 && self.rayleigh_fraction <= MAX_RAYLEIGH_FRACTION,
            "time.rayleigh_fraction",
            self.rayleigh_fraction,
            &format!("(0, {MAX_RAYLEIGH_FRACTION}] (the stability limit of the time step)"),
        )?;
        for (k, x) in [
            ("time.settle_s", self.settle_s),
            ("time.mix_s", self.mix_s),
            ("time.vtk_every_s", self.vtk_every_s),
        ] {
            c.non_negative(k, x)?;
        }
        for (k, x) in [
            ("time.sample_every_s", self.sample_every_s),
            ("time.checkpoint_every_s", self.checkpoint_every_s),
        ] {
            c.positive(k, x)?;
        }
        Ok(())
    }
}

impl Sampling {
    /// For a bed of `n` particles.
    fn check(&self, n: usize, c: &Check) -> Result<()> {
        c.range(
            self.samples >= 2,
            "mixing.samples",
            self.samples,
            "[2, inf)",
        )?;
        c.range(
            self.sample_particles >= 1 && self.sample_particles <= n,
            "mixing.sample_particles",
            self.sample_particles,
            &format!("[1, {n}] (the particle count)"),
        )
    }
}

impl LiquidSpec {
    /// For `n` species.
    fn check(&self, n: usize, c: &Check) -> Result<()> {
        c.positive("liquid.surface_tension_N_m", self.surface_tension_n_m)?;
        c.positive("liquid.density_kg_m3", self.density_kg_m3)?;
        c.per_species("liquid.contact_angle_deg", self.contact_angle_deg.len(), n)?;
        c.per_species(
            "liquid.loading_wt_percent",
            self.loading_wt_percent.len(),
            n,
        )?;
        if let WallModel::PerSpecies(v) = &self.wall_model {
            if v.len() != n || v.iter().any(|m| m == "none") {
                return Err(format!(
                    "{}: liquid.wall_model has {} models for {n} species (one per species, \
                     none of them \"none\"; or one name for all, \"none\" for dry walls)",
                    c.0.display(),
                    v.len(),
                )
                .into());
            }
        }
        for &a in &self.contact_angle_deg {
            c.range(
                (0.0..90.0).contains(&a),
                "liquid.contact_angle_deg",
                a,
                "[0, 90)",
            )?;
        }
        for &w in &self.loading_wt_percent {
            c.non_negative("liquid.loading_wt_percent", w)?;
        }
        c.range(
            (0.0..1.0).contains(&self.min_bridge_volume),
            "liquid.min_bridge_volume",
            self.min_bridge_volume,
            "[0, 1)",
        )?;
        if let Some(a) = self.wall_contact_angle_deg {
            c.range(
                (0.0..90.0).contains(&a),
                "liquid.wall_contact_angle_deg",
                a,
                "[0, 90)",
            )?;
        }
        Ok(())
    }
}

impl Scene {
    /// Checks every section (the liquid's models loaded), then that the bed fits its vessel.
    pub(super) fn validate(&self, p: &Path) -> Result<()> {
        let c = Check(p);
        if let Some(l) = &self.liquid {
            l.check(self.species.len(), &c)?;
            self.wetting()
                .map_err(|e| format!("{}: {e}", p.display()))?;
        }
        self.vessel.check(&c)?;
        let top = self.impeller_shape().centre_z() * 2.0 - self.impeller.floor_clearance_mm * 1e-3;
        self.impeller.check(&self.vessel, top, &c)?;
        Species::check(&self.species, &c)?;
        self.check_sector(p)?;
        self.check_bed_fits(p)?;
        self.materials.check(&c)?;
        self.contact.check(&c)?;
        self.time.check(&c)?;
        let n = (0..self.species.len())
            .map(|k| self.simulated_count(k))
            .sum::<usize>();
        self.mixing.check(n, &c)
    }

    /// A periodic sector: a shaft that keeps every particle far enough from the axis that it
    /// meets no image but those through the faces, within twice a pair's reach (so that a
    /// bridge, shorter than that, finds its image unambiguously:
    /// [`crate::engine::sector::Sector::check_clearance`]); every species represented; an STL
    /// impeller with the sector's symmetry.
    fn check_sector(&self, p: &Path) -> Result<()> {
        let Some(sector) = self.sector() else {
            return Ok(());
        };
        let at = |e: String| Error::Invalid(format!("{}: {e}", p.display()));
        let radii = self.species.iter().map(|s| s.radius_mm * 1e-3);
        let r_max = radii.fold(0.0f64, f64::max);
        let reach = 2.0 * (2.0 * r_max + self.skin());
        sector
            .check_clearance(self.axis_clearance(), reach)
            .map_err(|e| {
                at(format!(
                    "vessel.sector_deg = {}: {e} (impeller.shaft_radius_mm)",
                    self.vessel.sector_deg
                ))
            })?;
        for (k, sp) in self.species.iter().enumerate() {
            if self.simulated_count(k) == 0 {
                return Err(at(format!(
                    "species.count = {} of {} leaves no particle in a sector of {} deg (1/{} \
                     of the vessel)",
                    sp.count,
                    sp.name,
                    self.vessel.sector_deg,
                    self.copies()
                )));
            }
        }
        if self.impeller.stl.is_some() {
            let walls = self
                .walls(Spin::steady(0.0))
                .map_err(|e| at(e.to_string()))?;
            crate::engine::system::Builder::check_walls(&walls, Some(&sector)).map_err(|e| {
                at(format!(
                    "vessel.sector_deg = {}: {e}",
                    self.vessel.sector_deg
                ))
            })?;
        }
        Ok(())
    }

    /// Refuses, before any work, a bed whose beads could not fit the vessel even at a random
    /// close packing ([`RANDOM_CLOSE_PACKING`]): their solid volume over that fraction
    /// against the vessel's free volume (the cylinder less the parametric blades' boxes and
    /// the shaft; an STL impeller's volume is not subtracted). The whole vessel's counts in
    /// the whole vessel: a sector holds the same share of both.
    fn check_bed_fits(&self, p: &Path) -> Result<()> {
        let ball = |r_mm: f64| 4.0 / 3.0 * std::f64::consts::PI * (r_mm * 1e-1).powi(3);
        let solid: f64 = self
            .species
            .iter()
            .map(|s| s.count as f64 * ball(s.radius_mm))
            .sum();
        let (v, i) = (&self.vessel, &self.impeller);
        let cylinder = std::f64::consts::PI * (v.radius_mm * 0.1).powi(2) * v.height_mm * 0.1;
        let blades = match i.stl {
            Some(_) => 0.0,
            None => {
                i.blades as f64
                    * (i.tip_radius_mm - i.hub_radius_mm)
                    * i.height_mm
                    * i.thickness_mm
                    * 1e-3
            }
        };
        let shaft = std::f64::consts::PI * (i.shaft_radius_mm * 0.1).powi(2) * v.height_mm * 0.1;
        let free = cylinder - blades - shaft;
        let packed = solid / RANDOM_CLOSE_PACKING;
        if packed <= free {
            return Ok(());
        }
        let counts: Vec<String> = self
            .species
            .iter()
            .map(|s| format!("{} {}", s.count, s.name))
            .collect();
        Err(Error::Invalid(format!(
            "{}: the bed does not fit its vessel: {} beads (species.count) are {solid:.1} cm³ \
             of solid, {packed:.1} cm³ at a random close packing (φ = {RANDOM_CLOSE_PACKING}), \
             against the vessel's free volume of {free:.1} cm³ (the cylinder of \
             vessel.radius_mm = {} and vessel.height_mm = {}, {cylinder:.1} cm³, less the \
             blades' {blades:.2} cm³ and the shaft's {shaft:.2} cm³); lower species.count or \
             enlarge the vessel",
            p.display(),
            counts.join(" + "),
            v.radius_mm,
            v.height_mm,
        )))
    }
}
