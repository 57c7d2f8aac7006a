//! The liquid of one rank's part of a system cut over ranks ([`crate::engine::ranks`]).
//!
//! A rank's liquid holds every bridge with at least one of the rank's own particles. A bridge
//! across a wedge face is held by both ranks (as its contact is: `newton off`); each copy
//! pulls on both particles, and only the force on the rank's own is used (a ghost's is
//! overwritten by its owner's motion). At rupture each copy returns its own particle's share
//! (TF_i or 1 − TF_i of Eq. 17; both ranks orient a pair by its ids in the whole system, so the
//! two shares are the bridge). A rank accounts only for its own particles (their films, their
//! shares of their bridges, their wall bridges: [`Liquid::sums`]), so the sum over the ranks
//! is all the liquid, conserved to round-off.
//!
//! **One owner per film.** A particle's film changes on its owner alone. Formation takes the
//! cap shares (Eqs. 18–19) of the rank's own particles in the rank's pair order. What a ghost
//! gives comes from its owner as an *offer* (one exchange a step, [`Offers`]): each rank sends,
//! for each pair of its own particle and a ghost that starts touching, the volume its particle
//! gives, and adds the volume the ghost's owner offers. Both ranks then know both shares and
//! form the same bridge (V = v_i + v_j: the same rupture distance and force law) or, below the
//! least volume, none (each rank puts its particle's share back). A pair that only one rank
//! saw start touching (a ghost turned through a periodic face differs from its owner in the
//! last bits) forms on both, the particle whose rank missed it giving nothing. Pairs of ghosts
//! form no bridge, and ghosts no wall bridges: a ghost's liquid is its owner's.
//!
//! What differs from one process: a particle forming several bridges in one step gives them
//! its film in its rank's pair order, not in the whole system's. So the volumes differ where
//! two bridges formed in one step share a particle (in the first step, when the bed's
//! standing contacts all form theirs, and now and then after), in their last digits or more;
//! the rule (Eq. 18 on what is left of the film, in pair order) is the same.
//!
//! **Migration** at a rebuild: a particle that changes rank takes its liquid with it
//! ([`Carried`]: its film, its bridges by partner id, its wall bridges), and each rank
//! rebuilds its liquid on its new part ([`Liquid::regrouped`]). A bridge's partners are in the
//! new part when the halo is as wide as the farthest a bridge reaches ([`Liquid::rupture_bound`]
//! sets it; a partner missing is an error that says so).

use super::formation::cap_share;
use super::{Events, Liquid};
use crate::engine::particles::Particles;
use bridge_models::Contact;
use std::collections::HashMap;

/// What a rank's liquid knows of its part.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OnRank {
    /// The rank's own particles have the local ids 0..owned (the others are ghosts).
    pub owned: usize,
    /// By local id: the particle's id in the whole system.
    pub gid: Vec<u32>,
}

/// Where a rank's offers of film go: to the owners of the ghosts they are made to.
pub trait Offers {
    /// Sends each offer of `out` (the ghost's index, the own particle's index, the volume its
    /// film gives [m³]) to the ghost's owner, and returns the offers the other ranks (or this
    /// one, through a periodic face) made to this rank's particles: (the giver's index here,
    /// a ghost; the own particle's index; the volume).
    ///
    /// # Errors
    /// The exchange's, or an offer for a particle this rank does not hold.
    fn trade(
        &mut self,
        p: &Particles,
        out: &[(usize, usize, f64)],
    ) -> crate::Result<Vec<(usize, usize, f64)>>;
}

/// The liquid a particle takes to another rank.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Carried {
    /// Its film [m³].
    pub film: f64,
    /// Its bridges: the partner's id in the whole system, and the bridge's volume [m³].
    pub bridges: Vec<(u32, f64)>,
    /// Its wall bridges: the wall's index, and the bridge's volume [m³].
    pub walls: Vec<(u32, f64)>,
}

impl Liquid {
    /// This liquid as a rank's, on the part `on_rank` describes (its films by local id).
    pub fn on_rank(mut self, on_rank: OnRank) -> Self {
        self.ranked = Some(on_rank);
        self
    }

    /// Which particles are the rank's own, and their ids in the whole system (`None`: one
    /// process).
    pub fn ranked(&self) -> Option<&OnRank> {
        self.ranked.as_ref()
    }

    /// Whether the particle at index `k` is this liquid's own (every particle of one
    /// process; a rank's own particles, not its ghosts).
    pub(super) fn is_own(&self, p: &Particles, k: usize) -> bool {
        self.ranked
            .as_ref()
            .is_none_or(|r| (p.id[k] as usize) < r.owned)
    }

    /// Forms the bridges of the `candidates` (pairs of indices that start touching, with no
    /// bridge and liquid on a side as far as this rank knows) on a rank: each own particle
    /// gives its cap share of what is left of its film (Eq. 18, in the candidates' order), the
    /// ghosts' owners offer theirs through `offers`, and a bridge forms where the two make at
    /// least the least volume (see the module docs).
    ///
    /// # Errors
    /// The offers'.
    pub(super) fn form_on_rank(
        &mut self,
        p: &Particles,
        candidates: &[(u32, u32)],
        offers: &mut dyn Offers,
        ev: &mut Events,
    ) -> crate::Result<()> {
        // each pair with an own particle: its ends and what each gives
        let mut pairs: Vec<([usize; 2], [f64; 2])> = Vec::with_capacity(candidates.len());
        let mut out = Vec::new();
        for &(a, b) in candidates {
            let ends = [a as usize, b as usize];
            let own = ends.map(|k| self.is_own(p, k));
            if !(own[0] || own[1]) {
                continue;
            }
            let mut give = [0.0; 2];
            for e in 0..2 {
                let (x, y) = (ends[e], ends[1 - e]);
                if own[e] {
                    let id = p.id[x] as usize;
                    give[e] = self.film[id] * cap_share(p.radius[x], p.radius[y]);
                    self.film[id] -= give[e];
                    if give[e] > 0.0 && !own[1 - e] {
                        out.push((y, x, give[e]));
                    }
                }
            }
            pairs.push((ends, give));
        }
        let got = offers.trade(p, &out)?;
        if !got.is_empty() {
            let key = |a: usize, b: usize| (a.min(b), a.max(b));
            let mut at: HashMap<(usize, usize), usize> = (pairs.iter().enumerate())
                .map(|(k, (e, _))| (key(e[0], e[1]), k))
                .collect();
            for (ghost, own, v) in got {
                match at.get(&key(ghost, own)) {
                    Some(&k) => {
                        let e = usize::from(pairs[k].0[1] == ghost);
                        pairs[k].1[e] = v;
                    }
                    // a pair this rank did not see start (or one whose bridge lives here: its
                    // rank's copy went on without this one's)
                    None if self.partners.find(own, p.id[own], p.id[ghost]).is_none() => {
                        at.insert(key(ghost, own), pairs.len());
                        pairs.push(([own, ghost], [0.0, v]));
                    }
                    None => {}
                }
            }
        }
        for ([a, b], [va, vb]) in pairs {
            let volume = va + vb;
            if volume <= 0.0 {
                continue;
            }
            if !self.holds_a_bridge(p, (a, b), volume) {
                for (k, v) in [(a, va), (b, vb)] {
                    if self.is_own(p, k) {
                        self.film[p.id[k] as usize] += v;
                    }
                }
                continue;
            }
            self.form_with(p, (a, b), volume, ev);
        }
        Ok(())
    }

    /// What each particle of `leaving` (indices of the rank's own) takes to another rank:
    /// its film, its bridges (partner ids in the whole system) and its wall bridges.
    pub fn carried(&self, p: &Particles, leaving: &[usize]) -> Vec<Carried> {
        let Some(r) = &self.ranked else {
            return Vec::new();
        };
        let mut at: HashMap<u32, usize> = HashMap::with_capacity(leaving.len());
        let mut out: Vec<Carried> = (leaving.iter().enumerate())
            .map(|(k, &i)| {
                at.insert(p.id[i], k);
                Carried {
                    film: self.film[p.id[i] as usize],
                    ..Carried::default()
                }
            })
            .collect();
        for br in &self.bridges {
            let (a, b) = br.key;
            for (x, y) in [(a, b), (b, a)] {
                if let Some(&k) = at.get(&x) {
                    out[k].bridges.push((r.gid[y as usize], br.volume));
                }
            }
        }
        for br in &self.wall_bridges {
            if let Some(&k) = at.get(&br.key.0) {
                out[k].walls.push((br.key.1, br.volume));
            }
        }
        out
    }

    /// The liquid of a rank's new part after a regroup: the particles were `old`, are now
    /// `new` (`from[k]`: the index in `old` of new particle k, `u32::MAX` if new here), the
    /// part `on_rank`; the particles that arrived brought `arrived` (by id in the whole
    /// system). The rank keeps its own particles' films and wall bridges, and every bridge
    /// with an own particle of the new part: the ones it held whose particles it still holds,
    /// and the arrived particles' (partners found by id, the image nearest to the particle).
    ///
    /// # Errors
    /// An own particle with no liquid (neither held before nor carried), or a bridge partner
    /// that is not in the new part (a halo narrower than the bridges reach).
    pub fn regrouped(
        &mut self,
        old: &Particles,
        new: &Particles,
        from: &[u32],
        on_rank: OnRank,
        arrived: &HashMap<u32, Carried>,
    ) -> crate::Result<()> {
        let was = self.ranked.take().unwrap_or_default();
        let (owned, gid) = (on_rank.owned, &on_rank.gid);
        let own = |k: usize| (new.id[k] as usize) < owned;
        let was_own = |o: u32| o != u32::MAX && (old.id[o as usize] as usize) < was.owned;
        let mut now = vec![usize::MAX; old.len()];
        for (k, &o) in from.iter().enumerate() {
            if o != u32::MAX {
                now[o as usize] = k;
            }
        }
        let mut copies: HashMap<u32, Vec<usize>> = HashMap::new();
        for k in 0..new.len() {
            copies.entry(gid[new.id[k] as usize]).or_default().push(k);
        }
        let mut film = vec![0.0; new.len()];
        for k in (0..new.len()).filter(|&k| own(k)) {
            let g = gid[new.id[k] as usize];
            film[new.id[k] as usize] = match arrived.get(&g) {
                Some(c) => c.film,
                None if was_own(from[k]) => self.film[old.id[from[k] as usize] as usize],
                None => {
                    return Err(format!(
                        "particle {g} came to this rank without its liquid: a damaged exchange"
                    )
                    .into())
                }
            };
        }
        // the bridges it keeps, then the arrived particles'
        let mut bridges: Vec<((u32, u32), f64)> = Vec::new();
        let mut add = |a: usize, b: usize, v: f64| {
            let (x, y) = (new.id[a], new.id[b]);
            bridges.push(((x.min(y), x.max(y)), v));
        };
        for (k, br) in self.bridges.iter().enumerate() {
            let [a, b] = self.ends[k].map(|e| now[e as usize]);
            if a != usize::MAX && b != usize::MAX && (own(a) || own(b)) {
                add(a, b, br.volume);
            }
        }
        let mut walls: Vec<((u32, u32), f64)> = Vec::new();
        for br in &self.wall_bridges {
            let o = self.index[br.key.0 as usize];
            let k = now[o];
            if was_own(o as u32)
                && k != usize::MAX
                && own(k)
                && !arrived.contains_key(&gid[new.id[k] as usize])
            {
                walls.push(((new.id[k], br.key.1), br.volume));
            }
        }
        let mut ids: Vec<&u32> = arrived.keys().collect();
        ids.sort_unstable();
        for &g in ids {
            let c = &arrived[&g];
            let here = copies.get(&g).into_iter().flatten().copied();
            let Some(k) = here.clone().find(|&k| own(k)) else {
                return Err(format!("particle {g} arrived and is not this rank's own").into());
            };
            for &(q, v) in &c.bridges {
                let near = (copies.get(&q).into_iter().flatten().copied()).min_by(|&x, &y| {
                    let d = |j: usize| (new.pos[j] - new.pos[k]).norm_squared();
                    d(x).total_cmp(&d(y))
                });
                let Some(j) = near else {
                    return Err(format!(
                        "particle {g} arrived with a bridge to particle {q}, which is not in \
                         this rank's part: the halo is narrower than the bridges reach"
                    )
                    .into());
                };
                add(k, j, v);
            }
            walls.extend(c.walls.iter().map(|&(w, v)| ((new.id[k], w), v)));
        }
        bridges.sort_by_key(|b| b.0);
        bridges.dedup_by_key(|b| b.0);
        walls.sort_by_key(|b| b.0);
        let (primed, seen, stats) = (self.primed, std::mem::take(&mut self.seen), self.stats);
        *self = Liquid::new(film, self.wetting.clone()).on_rank(on_rank);
        (self.primed, self.seen, self.stats) = (primed, seen, stats);
        self.reindex(new);
        for &(key, v) in &bridges {
            self.push_bridge(new, key, v);
        }
        self.pulled_from = self.bridges.len();
        for &((id, w), v) in &walls {
            let bridge = self
                .wall_bridge(new, self.index[id as usize], w, v)
                .ok_or("a particle arrived with wall bridges, and this scene's walls form none")?;
            self.wall_bridges.push(bridge);
        }
        Ok(())
    }

    /// The farthest surface separation [m] at which a bridge between particles of `p` is
    /// expected to live: for each pair of species, the rupture distance S_B·r_ij of a bridge
    /// twice as large as the largest films of those species make at formation (their cap
    /// shares, Eq. 18), so that films may grow to twice their largest by what bridges return
    /// to them. It sets the halo of ranks ([`crate::engine::ranks::RankHalo::with_bridges`]),
    /// which refuses to go on with a bridge beyond it.
    ///
    /// # Errors
    /// A model that gives no finite rupture distance there.
    pub fn rupture_bound(&self, p: &Particles) -> crate::Result<f64> {
        let kinds = self.wetting.angle.len();
        let (mut film, mut radius) = (vec![0.0f64; kinds], vec![0.0f64; kinds]);
        for k in 0..p.len() {
            let s = p.kind[k] as usize;
            film[s] = film[s].max(self.film[p.id[k] as usize]);
            radius[s] = radius[s].max(p.radius[k]);
        }
        let mut farthest = 0.0f64;
        for a in 0..kinds {
            for b in a..kinds {
                if radius[a] == 0.0 || radius[b] == 0.0 {
                    continue;
                }
                let v = 2.0
                    * (film[a] * cap_share(radius[a], radius[b])
                        + film[b] * cap_share(radius[b], radius[a]));
                if v <= 0.0 {
                    continue;
                }
                let (i, j) = if radius[b] > radius[a] {
                    (b, a)
                } else {
                    (a, b)
                };
                let w = &self.wetting;
                let (c, r_ij) = Contact::from_physical(
                    radius[i],
                    Some(radius[j]),
                    w.angle[i],
                    w.angle[j],
                    v,
                    0.0,
                );
                let s = w.model[i][j].rupture(&c).map(|s_b| s_b * r_ij);
                match s {
                    Some(s) if s.is_finite() => farthest = farthest.max(s),
                    _ => {
                        return Err(format!(
                            "the bridge model of species {i} and {j} gives no rupture distance \
                             for {v:.3e} m³ (twice the bridge of the largest films): the reach \
                             of the bridges over ranks is unknown"
                        )
                        .into())
                    }
                }
            }
        }
        Ok(farthest)
    }

    /// The farthest rupture distance of the living bridges [m] (0 without any).
    pub fn farthest_rupture(&self) -> f64 {
        (self.bridges.iter()).fold(0.0, |a, b| a.max(b.rupture_at))
    }
}
