//! The bridges a wet scene can form — model only what a scene needs: per pair of species and
//! per species with the walls, the radii, the contact angles and the range of volumes from
//! Eqs. 18–19 and the scene's loading. `meniscus fit --for-scene` fits this and no more;
//! `meniscus mix` checks at start that each pair's model covers it.
//!
//! The volumes are an estimate, stated here so that it can be argued with:
//! * **Films.** A loaded species carries L = loading·m/ρ_liquid. A dry species carries only
//!   what ruptures hand it: at most the cap a fresh loaded partner gives one bridge, L_dry =
//!   max over loaded species w of L_w·cap(r_w, r_dry) (the liquid of one such bridge).
//! * **Largest bridge**: both films whole, V = L_a·cap(a, b) + L_b·cap(b, a) (a wall takes
//!   half the film, Eq. 18 as R_j → ∞).
//! * **Smallest bridge**: both films thinned by [`FORMATIONS`] earlier bridges, each taking
//!   the largest cap the particle gives any species, and by one wall bridge where the walls
//!   wet: L·(1 − cap_max)^12·(1 − ½).
//!
//! Films also grow by transfer, so a run can leave this range; the liquid records the volumes
//! its bridges actually form with ([`crate::engine::liquid::Liquid::seen`]).

use crate::engine::liquid::{cap_share, WALL_CAP_SHARE};
use crate::mixer::scene::Scene;
use bridge_models::Contact;

/// Earlier bridges a film is assumed to have fed before the smallest bridge forms: the
/// kissing number of equal spheres, the most neighbours a particle can touch at once.
pub const FORMATIONS: i32 = 12;

/// The bridges of one pair class of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct PairDomain {
    /// The species (indices), `None` for the walls.
    pub kinds: (u8, Option<u8>),
    /// The pair in words, e.g. "filler–additive", "filler–wall".
    pub pair: String,
    /// The scene key of its model (`liquid.cross_model`, …).
    pub key: &'static str,
    /// The model's contact (oriented as the DEM orients it: the larger particle is i) at the
    /// smallest and the largest volume, S = 0.
    pub smallest: Contact,
    /// See `smallest`.
    pub largest: Contact,
    /// The same volumes [m³].
    pub volume_m3: [f64; 2],
    /// r_ij [m] (Eq. 7; 2r at a wall).
    pub r_ij: f64,
}

impl Scene {
    /// The bridge domains of a wet scene (empty for a dry one), species pairs (a ≤ b) first,
    /// then each species with the walls where the walls wet.
    pub fn bridge_domains(&self) -> Vec<PairDomain> {
        let Some(l) = &self.liquid else {
            return Vec::new();
        };
        let n = self.species.len();
        let rho = self.materials.density_kg_m3;
        let r: Vec<f64> = self.species.iter().map(|s| s.radius_mm * 1e-3).collect();
        let loaded: Vec<f64> = (0..n)
            .map(|k| {
                let m = rho * 4.0 / 3.0 * std::f64::consts::PI * r[k].powi(3);
                l.loaded_film(k as u8, m)
            })
            .collect();
        let film: Vec<f64> = (0..n)
            .map(|k| {
                if loaded[k] > 0.0 {
                    return loaded[k];
                }
                (0..n)
                    .map(|w| loaded[w] * cap_share(r[w], r[k]))
                    .fold(0.0, f64::max)
            })
            .collect();
        let walls_wet = l.wall_model.wets();
        let thin: Vec<f64> = (0..n)
            .map(|k| {
                let cap = (0..n).map(|o| cap_share(r[k], r[o])).fold(0.0, f64::max);
                let wall = if walls_wet { 1.0 - WALL_CAP_SHARE } else { 1.0 };
                film[k] * (1.0 - cap).powi(FORMATIONS) * wall
            })
            .collect();
        let deg = |k: usize| l.contact_angle_deg[k].to_radians();
        let name = |k: usize| self.species[k].name.clone();
        let mut out = Vec::new();
        for a in 0..n {
            for b in a..n {
                let (ca, cb) = (cap_share(r[a], r[b]), cap_share(r[b], r[a]));
                let v = [thin[a] * ca + thin[b] * cb, film[a] * ca + film[b] * cb];
                if v[1] <= 0.0 {
                    continue;
                }
                // the DEM's orientation: the larger particle is the model's i
                let (i, j) = if r[b] > r[a] { (b, a) } else { (a, b) };
                let at = |v: f64| Contact::from_physical(r[i], Some(r[j]), deg(i), deg(j), v, 0.0);
                let ((lo, r_ij), (hi, _)) = (at(v[0]), at(v[1]));
                out.push(PairDomain {
                    kinds: (a as u8, Some(b as u8)),
                    pair: format!("{}–{}", name(a), name(b)),
                    key: if a == b {
                        "liquid.same_model"
                    } else {
                        "liquid.cross_model"
                    },
                    smallest: lo,
                    largest: hi,
                    volume_m3: v,
                    r_ij,
                });
            }
        }
        if walls_wet {
            for a in 0..n {
                let v = [WALL_CAP_SHARE * thin[a], WALL_CAP_SHARE * film[a]];
                if v[1] <= 0.0 {
                    continue;
                }
                let wall = l.wall_contact_angle_deg.map_or(deg(a), f64::to_radians);
                let at = |v: f64| Contact::from_physical(r[a], None, deg(a), wall, v, 0.0);
                let ((lo, r_ij), (hi, _)) = (at(v[0]), at(v[1]));
                out.push(PairDomain {
                    kinds: (a as u8, None),
                    pair: format!("{}–wall", name(a)),
                    key: "liquid.wall_model",
                    smallest: lo,
                    largest: hi,
                    volume_m3: v,
                    r_ij,
                });
            }
        }
        out
    }
}

/// Where a pair's model does not cover its domain: one message per pair, naming the pair,
/// the scene key, the model's range it leaves and the volumes the scene's bridges reach.
pub fn uncovered(domains: &[PairDomain], w: &crate::engine::liquid::Wetting) -> Vec<String> {
    domains
        .iter()
        .filter_map(|d| {
            let (a, b) = (d.kinds.0 as usize, d.kinds.1.map(usize::from));
            let model = match b {
                Some(b) => &w.model[a][b],
                None => &w.wall.as_ref()?.model[a],
            };
            let err = model
                .check(&d.smallest)
                .and_then(|()| model.check(&d.largest))
                .err()?;
            Some(format!(
                "{} bridges ({} = \"{}\"): {err}; this scene's bridges reach V = {:.3e} to \
                 {:.3e} (v/r_ij³; {:.3e} to {:.3e} m³, Eqs. 18–19 with its loading)",
                d.pair,
                d.key,
                model.name(),
                d.smallest.v,
                d.largest.v,
                d.volume_m3[0],
                d.volume_m3[1],
            ))
        })
        .collect()
}

/// For each pair class that formed bridges in a run of liquid `l`: the volumes they formed
/// with against the estimate, and whether its model covers them (`Err` with the range it
/// leaves), one line each.
pub fn formed(
    domains: &[PairDomain],
    l: &crate::engine::liquid::Liquid,
) -> Vec<Result<String, String>> {
    domains
        .iter()
        .filter_map(|d| {
            let [lo, hi] = l.seen(d.kinds.0, d.kinds.1)?;
            let (a, b) = (d.kinds.0 as usize, d.kinds.1.map(usize::from));
            let w = &l.wetting;
            let model = match b {
                Some(b) => &w.model[a][b],
                None => &w.wall.as_ref()?.model[a],
            };
            let line = format!(
                "{} bridges formed with V = {lo:.3e} to {hi:.3e} (v/r_ij³; the scene's \
                 estimate: {:.3e} to {:.3e})",
                d.pair, d.smallest.v, d.largest.v
            );
            let at = |v: f64| Contact { v, ..d.smallest };
            Some(
                match model.check(&at(lo)).and_then(|()| model.check(&at(hi))) {
                    Ok(()) => Ok(line),
                    Err(e) => Err(format!("{line}: {e}")),
                },
            )
        })
        .collect()
}
