//! Liquid (paper §3.4): films on the particles and pendular bridges between them, with their
//! life cycle — formation at first contact, the capillary force while the bridge lives,
//! rupture at the model's rupture distance and the liquid's return by the transfer ratio.
//!
//! * **Films.** Every particle carries a film volume [m³] (the scene's loading).
//! * **Formation.** A bridge forms when the physical radii first touch, and only where there
//!   is liquid: each particle gives the part of its film on the spherical cap that the
//!   partner sees (Eqs. 18–19, the tangent construction of Fig. 8a):
//!
//!   ```text
//!     V_k,i = L_i/2 · (1 − √(1 − r_j²/(r_i + r_j)²)),   V = V_k,i + V_k,j
//!   ```
//!
//!   Derivation: at contact the centres are r_i + r_j apart; the cone from the centre of i
//!   tangent to sphere j has the half-angle α with sin α = r_j/(r_i + r_j), and the cap of i
//!   inside it carries the share (1 − cos α)/2 of i's surface, hence of its film. So it is
//!   the *partner's* radius that enters the numerator of particle i's term; of the print's
//!   "R_i or j" this is the reading the figure's construction supports (the other reading
//!   would give a small particle the larger share of a big one's film).
//! * **Life.** The bridge owns its liquid. Its force acts along the line of centres,
//!   attractive, F = F*(θ_i, θ_j, V, S)·γ·r_ij with S = 0 while the particles overlap
//!   (Eq. 7 normalisation, F* from the pair's [`BridgeModel`]); viscous and liquid-gravity
//!   forces are left out, as in the paper (Eq. 20).
//! * **Rupture.** Once s > S_B·r_ij the bridge ruptures: TF_i·V returns to particle i (the
//!   pair's "i" of the model: the larger particle, or the lower id for equal ones), V − TF_i·V
//!   to j, so that liquid is conserved to round-off.
//!
//! Bridges are keyed by particle ids, not by the neighbour list, so a bridge lives until it
//! ruptures whatever the Verlet skin or the rebuilds (LAMMPS lost such contacts at rebuilds,
//! fixed in its PR #4685). They are processed in key order, so the result is the same on any
//! thread count. Particle–wall bridges are not modelled yet: the liquid stays on the particle.

use crate::particles::{Particles, V3};
use bridge_models::{BridgeModel, Contact};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::Arc;

/// A bridge model shared by the pairs of kinds it serves.
pub type Model = Arc<dyn BridgeModel>;

/// Wetting and the bridge models of a scene.
#[derive(Clone)]
pub struct Wetting {
    /// Surface tension γ [N/m].
    pub gamma: f64,
    /// Contact angle of each particle kind [rad], below π/2.
    pub angle: Vec<f64>,
    /// The model of each pair of kinds, `model[a][b]` (symmetric).
    pub model: Vec<Vec<Model>>,
}

impl std::fmt::Debug for Wetting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<Vec<&str>> = self
            .model
            .iter()
            .map(|row| row.iter().map(|m| m.name()).collect())
            .collect();
        f.debug_struct("Wetting")
            .field("gamma", &self.gamma)
            .field("angle", &self.angle)
            .field("model", &names)
            .finish()
    }
}

/// What one bridge does in a step.
enum Outcome {
    /// It pulls particles a and b together: `f` on a, −`f` on b [N].
    Force { a: usize, b: usize, f: V3 },
    /// It ruptures: `tf_a` of its volume `v` goes back to the pair's first id.
    Rupture { key: (u32, u32), v: f64, tf_a: f64 },
}

/// What happened to the liquid in one step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Events {
    /// Bridges formed.
    pub formed: usize,
    /// Bridges ruptured.
    pub ruptured: usize,
}

/// A living bridge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bridge {
    /// Its liquid [m³].
    pub volume: f64,
    /// The surface separation at which it ruptures, S_B·r_ij [m]: fixed while it lives (its
    /// volume and the contact angles are), so evaluated once, at formation.
    pub rupture_at: f64,
}

/// The liquid of a system: films by particle id, bridges by pair of ids.
#[derive(Debug, Clone)]
pub struct Liquid {
    /// Film volume of each particle, indexed by particle id [m³].
    pub film: Vec<f64>,
    /// Living bridges by (lower id, higher id).
    pub bridges: BTreeMap<(u32, u32), Bridge>,
    /// Wetting and models.
    pub wetting: Wetting,
    /// The bridge partners of each particle id (a handful each): the formation test scans
    /// these instead of searching the map.
    partners: Vec<Vec<u32>>,
}

/// The share of particle `r_own`'s film on the cap that a touching partner of radius
/// `r_other` sees (Eq. 18 by the tangent construction, see the module docs).
pub fn cap_share(r_own: f64, r_other: f64) -> f64 {
    let sin_a = r_other / (r_own + r_other);
    0.5 * (1.0 - (1.0 - sin_a * sin_a).sqrt())
}

impl Liquid {
    /// Films `film` [m³] by particle id, no bridges.
    pub fn new(film: Vec<f64>, wetting: Wetting) -> Self {
        Self {
            partners: vec![Vec::new(); film.len()],
            film,
            bridges: BTreeMap::new(),
            wetting,
        }
    }

    /// Puts back checkpointed bridges (`keys` by ids, `volumes` [m³]) on particles `p` whose
    /// index of each id is `index`, their rupture distances evaluated again (the same
    /// numbers: the same function of the same inputs).
    pub fn restore(
        &mut self,
        p: &Particles,
        index: &[usize],
        bridges: impl Iterator<Item = ((u32, u32), f64)>,
    ) {
        for (key, volume) in bridges {
            let (a, b) = (index[key.0 as usize], index[key.1 as usize]);
            let rupture_at = self.rupture_at(p, a, b, volume);
            self.insert(key, Bridge { volume, rupture_at });
        }
    }

    fn insert(&mut self, key: (u32, u32), bridge: Bridge) {
        self.partners[key.0 as usize].push(key.1);
        self.partners[key.1 as usize].push(key.0);
        self.bridges.insert(key, bridge);
    }

    fn remove(&mut self, key: (u32, u32)) -> Option<Bridge> {
        self.partners[key.0 as usize].retain(|&x| x != key.1);
        self.partners[key.1 as usize].retain(|&x| x != key.0);
        self.bridges.remove(&key)
    }

    /// S_B·r_ij [m] of a bridge of volume `v` between particles a and b (indices).
    fn rupture_at(&self, p: &Particles, a: usize, b: usize, v: f64) -> f64 {
        let (c, r_ij, _) = self.contact(p, a, b, v, 0.0);
        let m = &self.wetting.model[p.kind[a] as usize][p.kind[b] as usize];
        m.rupture(&c).map_or(f64::INFINITY, |s_b| s_b * r_ij)
    }

    /// All the liquid: films plus bridges [m³] (summed in id and key order).
    pub fn total(&self) -> f64 {
        self.film.iter().fold(0.0, |a, b| a + b) + self.in_bridges()
    }

    /// Liquid held in bridges [m³].
    pub fn in_bridges(&self) -> f64 {
        self.bridges.values().fold(0.0, |a, b| a + b.volume)
    }

    /// Liquid held by the particles of `kind` (their films) [m³].
    pub fn on_kind(&self, p: &Particles, kind: u8) -> f64 {
        (0..p.len())
            .filter(|&k| p.kind[k] == kind)
            .map(|k| self.film[p.id[k] as usize])
            .fold(0.0, |a, b| a + b)
    }

    /// The model contact of the pair (a, b) (particle indices), oriented as the model's i
    /// (the larger particle, the lower id for equal radii), with its r_ij, and whether the
    /// orientation swapped a and b.
    fn contact(&self, p: &Particles, a: usize, b: usize, v: f64, s: f64) -> (Contact, f64, bool) {
        let swap = p.radius[b] > p.radius[a] || (p.radius[b] == p.radius[a] && p.id[b] < p.id[a]);
        let (i, j) = if swap { (b, a) } else { (a, b) };
        let w = &self.wetting;
        let (c, r_ij) = Contact::from_physical(
            p.radius[i],
            Some(p.radius[j]),
            w.angle[p.kind[i] as usize],
            w.angle[p.kind[j] as usize],
            v,
            s.max(0.0),
        );
        (c, r_ij, swap)
    }

    /// One step of the liquid on particles `p` whose index of each id is `index`: bridges
    /// form on the touching pairs `touching` (particle indices), living ones rupture past
    /// their S_B or add their force to `p.force`.
    pub fn apply(
        &mut self,
        p: &mut Particles,
        index: &[usize],
        touching: impl Iterator<Item = (usize, usize)>,
    ) -> Events {
        let mut ev = Events::default();
        for (a, b) in touching {
            let (ia, ib) = (p.id[a], p.id[b]);
            if self.partners[ia as usize].contains(&ib) {
                continue;
            }
            let (fa, fb) = (self.film[ia as usize], self.film[ib as usize]);
            if fa <= 0.0 && fb <= 0.0 {
                continue;
            }
            let va = fa * cap_share(p.radius[a], p.radius[b]);
            let vb = fb * cap_share(p.radius[b], p.radius[a]);
            self.film[ia as usize] = fa - va;
            self.film[ib as usize] = fb - vb;
            let volume = va + vb;
            let rupture_at = self.rupture_at(p, a, b, volume);
            self.insert((ia.min(ib), ia.max(ib)), Bridge { volume, rupture_at });
            ev.formed += 1;
        }
        // each bridge's outcome in parallel (rayon keeps the key order), applied in key order
        let gamma = self.wetting.gamma;
        let items: Vec<(&(u32, u32), &Bridge)> = self.bridges.iter().collect();
        let this = &*self;
        let q = &*p;
        let outcomes: Vec<Outcome> = items
            .par_iter()
            .map(|(&(ia, ib), br)| {
                let (a, b) = (index[ia as usize], index[ib as usize]);
                let d = q.pos[b] - q.pos[a];
                let dist = d.norm();
                let s = dist - q.radius[a] - q.radius[b];
                let (c, r_ij, swap) = this.contact(q, a, b, br.volume, s);
                let m = &this.wetting.model[q.kind[a] as usize][q.kind[b] as usize];
                if s > br.rupture_at {
                    let tf = m.transfer(&c).unwrap_or(0.5).clamp(0.0, 1.0);
                    return Outcome::Rupture {
                        key: (ia, ib),
                        v: br.volume,
                        tf_a: if swap { 1.0 - tf } else { tf },
                    };
                }
                let f = m.force(&c).unwrap_or(0.0) * gamma * r_ij;
                Outcome::Force {
                    a,
                    b,
                    f: d * (f / dist),
                }
            })
            .collect();
        for o in outcomes {
            match o {
                Outcome::Force { a, b, f } => {
                    p.force[a] += f;
                    p.force[b] -= f;
                }
                Outcome::Rupture { key, v, tf_a } => {
                    self.remove(key);
                    let to_a = tf_a * v;
                    self.film[key.0 as usize] += to_a;
                    self.film[key.1 as usize] += v - to_a;
                    ev.ruptured += 1;
                }
            }
        }
        ev
    }
}

#[cfg(test)]
mod tests {
    use super::cap_share;

    /// Equal spheres: sin α = ½, the cap carries (1 − √3/2)/2 of the film; a sphere against a
    /// much larger one sees almost half of its own surface covered, and the cap of a large
    /// sphere under a small one is small (the reading of Eq. 18 the tangent construction
    /// gives).
    #[test]
    fn cap_shares_follow_the_tangent_construction() {
        assert!((cap_share(1.0, 1.0) - 0.5 * (1.0 - 0.75f64.sqrt())).abs() < 1e-15);
        // against a sphere 1e9 times larger: 1/2 − √(2·1e-9)/2 to first order
        let big = cap_share(1.0, 1e9);
        assert!((big - 0.5 * (1.0 - (2e-9f64).sqrt())).abs() < 1e-9, "{big}");
        assert!(cap_share(2.0, 1.0) < cap_share(1.0, 2.0));
        // r_i = 2 r_j: sin α = 1/3 for the big one, 2/3 for the small one
        assert!((cap_share(2.0, 1.0) - 0.5 * (1.0 - (8.0f64 / 9.0).sqrt())).abs() < 1e-15);
    }
}
