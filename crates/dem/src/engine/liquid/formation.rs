//! Formation (Eqs. 18–19): the cap of each film a touching partner sees, a new bridge's
//! volume from the two films, and what it keeps from its formation (its rupture distance, its
//! force law prepared in SI units, its force at contact).

use super::{Bridge, Events, Liquid};
use crate::engine::particles::{Particles, V3};
use crate::engine::sector::Sector;
use bridge_models::{BridgeModel, Contact, PreparedForce};

/// The share of a particle's film on the cap a wall sees: the tangent construction against
/// a partner of infinite radius (Eq. 18 with R_j → ∞) gives the hemisphere facing the wall.
pub const WALL_CAP_SHARE: f64 = 0.5;

/// The share of particle `r_own`'s film on the cap that a touching partner of radius
/// `r_other` sees (Eq. 18 by the tangent construction, see the module docs).
pub fn cap_share(r_own: f64, r_other: f64) -> f64 {
    let sin_a = r_other / (r_own + r_other);
    0.5 * (1.0 - (1.0 - sin_a * sin_a).sqrt())
}

/// The turn of the image of the particle at `x_b` [m] nearest to the particle at `x_a`, as
/// a multiple of `sector`'s angle: 0, 1 or −1 (0 without a sector). The images turned by ±α
/// are the only ones within a bridge's reach (`Sector::check_clearance`), and of those at
/// most one is: a bridge's is the nearest.
pub(super) fn nearest_turn(sector: Option<&Sector>, x_a: &V3, x_b: &V3) -> i8 {
    let Some(s) = sector else {
        return 0;
    };
    let d = |x: V3| (x - x_a).norm_squared();
    let (own, up, down) = (d(*x_b), d(s.turn(x_b)), d(s.turn_back(x_b)));
    if own <= up && own <= down {
        0
    } else if up <= down {
        1
    } else {
        -1
    }
}

impl Liquid {
    /// Forms the bridge of the touching pair (a, b) (indices) from both films by the
    /// spherical-cap model (Eqs. 18–19), unless it would be smaller than the least bridge
    /// volume, at the end of the list's first part; returns its place.
    pub(super) fn form(
        &mut self,
        p: &Particles,
        (a, b): (u32, u32),
        ev: &mut Events,
    ) -> Option<u32> {
        let (a, b) = (a as usize, b as usize);
        let (ia, ib) = (p.id[a] as usize, p.id[b] as usize);
        let (fa, fb) = (self.film[ia], self.film[ib]);
        let va = fa * cap_share(p.radius[a], p.radius[b]);
        let vb = fb * cap_share(p.radius[b], p.radius[a]);
        let volume = va + vb;
        if !self.holds_a_bridge(p, (a, b), volume) {
            return None;
        }
        self.film[ia] = fa - va;
        self.film[ib] = fb - vb;
        Some(self.form_with(p, (a, b), volume, ev))
    }

    /// Whether `volume` [m³] makes a bridge between the particles at indices a and b: at
    /// least the least bridge volume ([`super::Wetting::min_volume`], relative to r_ij³).
    pub(super) fn holds_a_bridge(
        &self,
        p: &Particles,
        (a, b): (usize, usize),
        volume: f64,
    ) -> bool {
        let (ra, rb) = (p.radius[a], p.radius[b]);
        volume >= self.wetting.min_volume * (2.0 * ra * rb / (ra + rb)).powi(3)
    }

    /// Forms the bridge of volume `volume` [m³] (taken from the films already) between the
    /// particles at indices a and b, at the end of the list's first part; returns its place.
    pub(super) fn form_with(
        &mut self,
        p: &Particles,
        (a, b): (usize, usize),
        volume: f64,
        ev: &mut Events,
    ) -> u32 {
        let (ia, ib) = (p.id[a], p.id[b]);
        let r_ij = self.push_bridge(p, (ia.min(ib), ia.max(ib)), volume);
        let place = self.pulled_from;
        self.swap(self.bridges.len() - 1, place);
        self.pulled_from += 1;
        let (ka, kb) = (p.kind[a].min(p.kind[b]), p.kind[a].max(p.kind[b]));
        let n = self.wetting.angle.len();
        self.note(usize::from(ka) * n + usize::from(kb), volume / r_ij.powi(3));
        ev.formed += 1;
        place as u32
    }

    /// Appends the bridge `key` (ids, lower first) of volume `v` [m³] between the particles
    /// of `p` (indexed), at the end of the list: its turn (the nearest image of its second
    /// particle, in a sector), its rupture distance
    /// S_B·r_ij [m], its force law, prepared in SI units where the model can, and its force
    /// at contact; returns its r_ij [m].
    pub(super) fn push_bridge(&mut self, p: &Particles, key: (u32, u32), v: f64) -> f64 {
        let (a, b) = (self.index[key.0 as usize], self.index[key.1 as usize]);
        let turn = self.turn_of(p, a, b);
        self.turns.push(turn);
        self.turned += usize::from(turn != 0);
        let (c, r_ij, _) = self.contact(p, a, b, v, 0.0);
        let m = &self.wetting.model[p.kind[a] as usize][p.kind[b] as usize];
        let (rupture_at, law) = self.law_at_formation(m.as_ref(), &c, r_ij);
        let at_contact = law.map_or_else(
            || m.force(&c).unwrap_or(0.0) * self.wetting.gamma * r_ij,
            |l| l.eval(0.0),
        );
        let place = self.bridges.len() as u32;
        let handle = self.partners.add([a, b], [key.0, key.1], place);
        let reach = p.radius[a] + p.radius[b];
        self.ends.push([a, b].map(|k| k as u32));
        self.laws.push(reach, rupture_at, law);
        self.bridges.push(Bridge {
            key,
            volume: v,
            rupture_at,
            prepared: law.is_some(),
            at_contact,
            handle,
        });
        self.general += usize::from(law.is_none());
        r_ij
    }

    /// The turn of the image of particle `b` (an index) nearest to particle `a`
    /// ([`nearest_turn`]).
    pub(super) fn turn_of(&self, p: &Particles, a: usize, b: usize) -> i8 {
        nearest_turn(self.sector.as_ref(), &p.pos[a], &p.pos[b])
    }

    /// The position [m] of bridge `k`'s second particle as the bridge meets it: its image
    /// turned by the bridge's turn.
    pub(super) fn far_end(&self, p: &Particles, k: usize) -> V3 {
        let x = p.pos[self.ends[k][1] as usize];
        match (&self.sector, self.turns[k]) {
            (Some(s), t) if t != 0 => s.turn_by(&x, i32::from(t)),
            _ => x,
        }
    }

    /// What a bridge keeps from its formation, for its model `m` at contact `c` (S = 0) with
    /// r_ij [m]: its rupture distance S_B·r_ij [m] (∞ for a model without one) and its force
    /// law prepared in SI units [N at the separation in m], where the model can.
    pub(super) fn law_at_formation(
        &self,
        m: &dyn BridgeModel,
        c: &Contact,
        r_ij: f64,
    ) -> (f64, Option<PreparedForce>) {
        (
            m.rupture(c).map_or(f64::INFINITY, |s_b| s_b * r_ij),
            (m.prepare_force(c)).map(|f| f.in_units(r_ij, self.wetting.gamma * r_ij)),
        )
    }

    /// The model contact of the pair (a, b) (particle indices), oriented as the model's i
    /// (the larger particle, the lower id for equal radii: on a rank, the lower id in the
    /// whole system, so that both ranks of a bridge across a face orient it alike), with its
    /// r_ij, and whether the orientation swapped a and b.
    pub(super) fn contact(
        &self,
        p: &Particles,
        a: usize,
        b: usize,
        v: f64,
        s: f64,
    ) -> (Contact, f64, bool) {
        let tie = |k: usize| {
            self.ranked
                .as_ref()
                .map_or(p.id[k], |r| r.gid[p.id[k] as usize])
        };
        let swap = p.radius[b] > p.radius[a] || (p.radius[b] == p.radius[a] && tie(b) < tie(a));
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
