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
//! * **Walls** (when the scene wets them): a particle touching a wall forms a bridge with
//!   the hemisphere of its film that faces the wall (Eq. 18 with R_j → ∞: the tangent
//!   cone opens to 90°; the wall is dry, so V = L_i/2), pulls towards the wall's closest
//!   point with the wall model's force (r_ij = 2r), and on rupture gives all its liquid back
//!   to the particle (TF_i = 1: the wall stays dry, §3.4).
//! * **No bridge below [`Wetting::min_volume`]** (V = v/r_ij³, 1e-5 by default): the liquid
//!   of such a contact stays on the films.
//! * **Models without a transfer ratio** split the liquid evenly (LIGGGHTS's rule); a model
//!   without a rupture distance is refused ([`load_model`]).
//!
//! Bridges are keyed by particle ids (and wall index), not by the neighbour list, so a bridge
//! lives until it ruptures whatever the Verlet skin or the rebuilds (LAMMPS lost such contacts
//! at rebuilds, fixed in its PR #4685): no contact radius has to reach S_B, and none has to
//! be set (the paper's 1.3 r of Fig. 8b is how a code that keeps bridges in its neighbour
//! lists makes them reach S_B). They are processed in an order that is a function of the
//! state (particle–particle bridges in two parts, each in the memory order of their
//! particles as of the last re-sort, with bridges swapped in and out at the parts' boundary
//! in pair order; wall bridges by key), so the result is the same on any thread count and
//! across a resume.
//!
//! **Touching bridges pull through the contact law.** While a bridge's particles overlap its
//! force is its contact value F(S = 0), the same every step (its volume is fixed), so the
//! liquid hands it to the contact law in the step the pair touches (formation, or touching
//! again), in the contact's history ([`crate::engine::system::Adhesion`],
//! [`crate::engine::contact::adhesion`]); the contact law adds it while the contact lasts, and the
//! pair's parting ([`Touching::stopped`]) gives the bridge back to the liquid, which evaluates
//! it from that step on. In the benchmark's bed about two thirds of the bridges touch
//! (23,000 of 36,000 after 1,000 wet steps), and the force pass reads only the other third.
//! The forces are the same to round-off (the pull joins the contact's sum instead of the
//! bridges'), so wet trajectories changed in their last bits with it (test
//! `touching_bridges_pull_through_the_contact_law`: forces within 1.2e-12 relative of the
//! liquid's own over 3,000 steps of a touching pair).
//!
//! Submodules: [`force`] (the bridges' force pass, SIMD lanes over the bridges' laws, one array per term)
//! and [`walls`] (particle–wall bridges).

mod force;
mod partners;
mod walls;

use crate::engine::particles::{Particles, V3};
use crate::engine::system::{Adhesion, ContactHook, Slot, System, Touching};
use bridge_models::{BridgeModel, Contact, PreparedForce};
use rayon::prelude::*;
use std::sync::Arc;
pub use walls::WallBridge;

/// A bridge model shared by the pairs of kinds it serves.
pub type Model = Arc<dyn BridgeModel>;

/// The bridge model `name`: a fits file (`*.toml`, relative to `dir`) or a built-in model of
/// `bridge-models` (`FORCE+RUPTURE` pairs two). It must have a rupture distance: a bridge
/// without one would never rupture.
///
/// # Errors
/// A message that starts with ` = "name": ` (so a caller can prefix the key that named it)
/// and says why the model cannot be used.
pub fn load_model(dir: &std::path::Path, name: &str) -> crate::Result<Model> {
    let m: Model = if name.ends_with(".toml") {
        bridge_models::FittedBridge::from_path(&dir.join(name))
            .map(|m| Arc::new(m) as Model)
            .map_err(|e| format!(" = \"{name}\": {e}"))?
    } else {
        bridge_models::by_name(name).map(Arc::from).ok_or_else(|| {
            format!(
                " = \"{name}\": no such built-in model (see `meniscus models list`; \
                 FORCE+RUPTURE pairs two) and not a fits file (*.toml)"
            )
        })?
    };
    let (probe, _) = Contact::from_physical(1.0, Some(1.0), 0.0, 0.0, 0.01, 0.0);
    if m.rupture(&probe).is_none() {
        return Err(format!(
            " = \"{name}\": the model has no rupture distance, and a bridge needs one; pair its \
             force with another model's rupture distance, e.g. \"{name}+lian\""
        )
        .into());
    }
    Ok(m)
}

/// Wetting and the bridge models of a scene.
#[derive(Clone)]
pub struct Wetting {
    /// Surface tension γ [N/m].
    pub gamma: f64,
    /// Contact angle of each particle kind [rad], below π/2.
    pub angle: Vec<f64>,
    /// The model of each pair of kinds, `model[a][b]` (symmetric).
    pub model: Vec<Vec<Model>>,
    /// Particle–wall bridges, if the scene has them.
    pub wall: Option<WallWetting>,
    /// The least volume a bridge forms with, V = v/r_ij³: where the films would give less,
    /// no bridge forms and the liquid stays on them ([`MIN_BRIDGE_VOLUME`] by default).
    pub min_volume: f64,
}

/// The default least bridge volume V = v/r_ij³: the lower end of Mikami et al.'s range, the
/// widest of the shipped models'. Films thinned by many transfers would otherwise form
/// bridges of 1e-29 r³ (seen in a quick wet run), far outside every model and physically
/// nothing.
pub const MIN_BRIDGE_VOLUME: f64 = 1e-5;

/// How the walls wet: by particle kind, the wall's contact angle and the bridge model.
#[derive(Clone)]
pub struct WallWetting {
    /// The wall's contact angle against each particle kind's liquid [rad], below π/2.
    pub angle: Vec<f64>,
    /// The model of a bridge between a particle of each kind and a wall.
    pub model: Vec<Model>,
}

impl std::fmt::Debug for Wetting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<Vec<&str>> = self
            .model
            .iter()
            .map(|row| row.iter().map(|m| m.name()).collect())
            .collect();
        let wall = self.wall.as_ref().map(|w| {
            let m: Vec<&str> = w.model.iter().map(|m| m.name()).collect();
            (w.angle.clone(), m)
        });
        f.debug_struct("Wetting")
            .field("gamma", &self.gamma)
            .field("angle", &self.angle)
            .field("model", &names)
            .field("wall", &wall)
            .field("min_volume", &self.min_volume)
            .finish()
    }
}

/// What happened to the liquid in one step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Events {
    /// Bridges formed.
    pub formed: usize,
    /// Bridges ruptured.
    pub ruptured: usize,
    /// Particle–wall bridges formed.
    pub wall_formed: usize,
    /// Particle–wall bridges ruptured.
    pub wall_ruptured: usize,
}

/// The wall time spent in each phase of the liquid's steps [s] (not part of the state: a
/// restored liquid starts them at zero).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LiquidStats {
    /// Putting the bridges in the particles' new memory order after a re-sort.
    pub resort_s: f64,
    /// Finding the pairs that first touch with liquid, and forming their bridges.
    pub formation_s: f64,
    /// The bridges' forces, in SIMD lanes over the chunks ([`force`]).
    pub forces_s: f64,
    /// Adding those forces to the particles, in list order.
    pub sums_s: f64,
    /// Returning the liquid of ruptured bridges and removing them.
    pub rupture_s: f64,
    /// Particle–wall bridges: formation, force and rupture.
    pub walls_s: f64,
}

impl LiquidStats {
    /// The phases as (name, seconds), in the order of a step.
    pub fn phases(&self) -> [(&'static str, f64); 6] {
        [
            ("re-sort", self.resort_s),
            ("formation", self.formation_s),
            ("forces", self.forces_s),
            ("sums", self.sums_s),
            ("rupture", self.rupture_s),
            ("walls", self.walls_s),
        ]
    }
}

/// A living bridge.
#[derive(Debug, Clone, Copy)]
pub struct Bridge {
    /// The particle ids it joins, (lower, higher).
    pub key: (u32, u32),
    /// Its liquid [m³].
    pub volume: f64,
    /// The surface separation at which it ruptures, S_B·r_ij [m]: fixed while it lives (its
    /// volume and the contact angles are), so evaluated once, at formation.
    pub rupture_at: f64,
    /// Whether its model prepared its force law (else the model is evaluated each step).
    prepared: bool,
    /// Its force while the particles touch, F(S = 0) [N]: what the contact law pulls with
    /// ([`crate::engine::contact::adhesion`]).
    at_contact: f64,
    /// Its handle among the partners ([`partners`]).
    handle: u32,
}

/// Two bridges are the same bridge with the same key, volume, rupture distance and force at
/// contact (and a prepared law or not); the handle is bookkeeping ([`partners`]), which a
/// restored liquid numbers anew.
impl PartialEq for Bridge {
    fn eq(&self, o: &Self) -> bool {
        (
            self.key,
            self.volume,
            self.rupture_at,
            self.prepared,
            self.at_contact,
        ) == (o.key, o.volume, o.rupture_at, o.prepared, o.at_contact)
    }
}

/// The liquid of a system: films by particle id, bridges by pair of ids.
#[derive(Debug, Clone)]
pub struct Liquid {
    /// Film volume of each particle, indexed by particle id [m³].
    pub film: Vec<f64>,
    /// Living bridges in two parts: first those the liquid evaluates, then, from
    /// `pulled_from` on, those the contact law pulls with (their particles touch, and touched
    /// in an earlier step: [`crate::engine::contact::adhesion`]). Each part is in the order of its
    /// bridges' particles in memory (re-sorted when the system re-sorts its particles; new
    /// ones, and ones moved between the parts, swapped in at the parts' boundary): the force
    /// pass then reads the first part alone, and positions nearly in order.
    bridges: Vec<Bridge>,
    /// What the force pass reads of each bridge, in the same order: the indices of its
    /// particles in the system's arrays (lower id first; set again when they are re-sorted)
    /// and its law.
    ends: Vec<[u32; 2]>,
    laws: force::Laws,
    /// Where the bridges the contact law pulls with begin.
    pulled_from: usize,
    /// How many living bridges have no prepared force law.
    general: usize,
    /// Living particle–wall bridges in ascending key order.
    wall_bridges: Vec<WallBridge>,
    /// Wetting and models.
    pub wetting: Wetting,
    /// The bridge partners (ids) of each particle, by its index in the system's arrays
    /// (moved with it when they are re-sorted): the formation test reads these instead of
    /// searching the bridges. By index, not by id, so that the test reads them nearly in
    /// order (the fresh pairs come in index order): in the benchmark's bed, with ~420 fresh
    /// pairs a step, a list per particle id cost 50–90 µs a step on one thread.
    partners: partners::Partners,
    /// The index of each particle id in the system's arrays (rebuilt when they are re-sorted).
    index: Vec<usize>,
    /// Scratch: this step's force of each bridge of the first part on its first particle
    /// [N], and the bridges whose pull goes to the contact law after the force pass (their
    /// handles, and the contacts' slots).
    forces: Vec<V3>,
    handoff: Vec<(u32, Slot)>,
    /// Scratch of the re-sorts.
    resort_buffers: ResortBuffers,
    /// Whether a step has run: the first forms bridges on every touching pair (the bed's
    /// standing contacts), later ones on the pairs that come into contact.
    primed: bool,
    /// The volumes V = v/r_ij³ bridges formed with, [least, largest], by pair of kinds
    /// (a·n + b, a ≤ b) and then by kind with the walls (n² + a).
    seen: Vec<[f64; 2]>,
    /// Wall time by phase (free to reset: not part of the state).
    pub stats: LiquidStats,
    /// What happened in the last step (not part of the state).
    pub events: Events,
}

/// The liquid as a step's [`ContactHook`]: [`Liquid::apply`], its events kept in
/// [`Liquid::events`].
impl ContactHook for Liquid {
    fn after_contacts(&mut self, p: &mut Particles, contacts: &Touching, pulls: &mut Adhesion) {
        self.events = self.apply(p, contacts, pulls);
    }
}

/// The share of a particle's film on the cap a wall sees: the tangent construction against
/// a partner of infinite radius (Eq. 18 with R_j → ∞) gives the hemisphere facing the wall.
pub const WALL_CAP_SHARE: f64 = 0.5;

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
            partners: partners::Partners::new(film.len()),
            film,
            bridges: Vec::new(),
            ends: Vec::new(),
            laws: force::Laws::default(),
            pulled_from: 0,
            general: 0,
            wall_bridges: Vec::new(),
            wetting,
            index: Vec::new(),
            forces: Vec::new(),
            handoff: Vec::new(),
            resort_buffers: ResortBuffers::default(),
            primed: false,
            seen: Vec::new(),
            stats: LiquidStats::default(),
            events: Events::default(),
        }
    }

    /// The least and the largest volume V = v/r_ij³ that bridges between kinds `a` and `b`
    /// (`None`: a kind `a` with the walls) formed with in this run; `None` before any did.
    pub fn seen(&self, a: u8, b: Option<u8>) -> Option<[f64; 2]> {
        let n = self.wetting.angle.len();
        let k = match b {
            Some(b) => usize::from(a.min(b)) * n + usize::from(a.max(b)),
            None => n * n + usize::from(a),
        };
        self.seen.get(k).copied().filter(|r| r[0] <= r[1])
    }

    /// Notes a bridge formed with volume `v` [m³] in the class `k` of [`Liquid::seen`].
    fn note(&mut self, k: usize, v_star: f64) {
        let n = self.wetting.angle.len();
        if self.seen.is_empty() {
            self.seen = vec![[f64::INFINITY, f64::NEG_INFINITY]; n * n + n];
        }
        let r = &mut self.seen[k];
        *r = [r[0].min(v_star), r[1].max(v_star)];
    }

    /// The living bridges (in the order their forces are added: a function of the state).
    pub fn bridges(&self) -> &[Bridge] {
        &self.bridges
    }

    /// The pull [N] the contact law adds for bridge `k` (of [`Liquid::bridges`]) while its
    /// particles touch, its force at contact; `None` while the liquid evaluates it itself.
    pub fn contact_pull(&self, k: usize) -> Option<f64> {
        (self.bridges.get(k))
            .filter(|_| k >= self.pulled_from)
            .map(|b| b.at_contact)
    }

    /// The living particle–wall bridges, in ascending key order.
    pub fn wall_bridges(&self) -> &[WallBridge] {
        &self.wall_bridges
    }

    /// The living bridge between particle ids `a` and `b`, if any (a linear search).
    pub fn bridge(&self, a: u32, b: u32) -> Option<&Bridge> {
        let key = (a.min(b), a.max(b));
        self.bridges.iter().find(|b| b.key == key)
    }

    /// Writes the films and the bridges (keys and volumes in list order, and where those the
    /// contact law pulls with begin; the wall bridges with whether their wall's contact law
    /// pulls with them; rupture distances and laws are recomputed on restore) for
    /// [`Liquid::restore`].
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn checkpoint(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        let mut o = crate::io::checkpoint::Writer(w);
        o.u64s(&[u64::from(self.primed)])?;
        o.f64s(&self.seen.iter().flatten().copied().collect::<Vec<_>>())?;
        o.f64s(&self.film)?;
        o.u32s(
            &self
                .bridges
                .iter()
                .flat_map(|b| [b.key.0, b.key.1])
                .collect::<Vec<_>>(),
        )?;
        o.f64s(&self.bridges.iter().map(|b| b.volume).collect::<Vec<_>>())?;
        o.u64s(&[self.pulled_from as u64])?;
        let walls = &self.wall_bridges;
        o.u32s(
            &walls
                .iter()
                .flat_map(|b| [b.key.0, b.key.1])
                .collect::<Vec<_>>(),
        )?;
        o.f64s(&walls.iter().map(|b| b.volume).collect::<Vec<_>>())?;
        o.bytes(&walls.iter().map(|b| u8::from(b.pulled)).collect::<Vec<_>>())
    }

    /// Puts back the films and bridges of a [`Liquid::checkpoint`] on particles `p` (those it
    /// was written with), the rupture distances evaluated again (the same numbers: the same
    /// function of the same inputs).
    ///
    /// # Errors
    /// When it is truncated, does not fit the particles, a bridge is not a pair of its ids
    /// or comes twice, the wall bridges are not ascending, or it holds wall bridges for a
    /// scene without them.
    pub fn restore(&mut self, p: &Particles, r: &mut impl std::io::Read) -> crate::Result<()> {
        let mut i = crate::io::checkpoint::Reader(r);
        let [primed] = i.u64_array()?;
        let seen = i.f64s()?;
        let film = i.f64s()?;
        let (keys, volumes, [pulled_from]) = (i.u32s()?, i.f64s()?, i.u64_array()?);
        let (wall_keys, wall_volumes, wall_pulled) = (i.u32s()?, i.f64s()?, i.bytes()?);
        let n = p.len();
        if film.len() != n
            || keys.len() != 2 * volumes.len()
            || pulled_from as usize > volumes.len()
            || wall_keys.len() != 2 * wall_volumes.len()
            || wall_pulled.len() != wall_volumes.len()
        {
            return Err("its liquid does not fit its particles".into());
        }
        *self = Self::new(film, self.wetting.clone());
        self.primed = primed != 0;
        let kinds = self.wetting.angle.len();
        if !(seen.is_empty() || seen.len() == 2 * (kinds * kinds + kinds)) {
            return Err("its record of bridge volumes does not fit the scene's species".into());
        }
        self.seen = seen.chunks(2).map(|c| [c[0], c[1]]).collect();
        self.reindex(p);
        let pairs_ok = keys.chunks(2).all(|k| k[0] < k[1] && (k[1] as usize) < n);
        let walls_ok = wall_keys.chunks(2).all(|k| (k[0] as usize) < n);
        if !(pairs_ok && walls_ok && sorted(&wall_keys)) {
            return Err(
                "its bridges are not pairs of its particle ids (or its wall bridges \
                        are not in order)"
                    .into(),
            );
        }
        for (k, &volume) in keys.chunks(2).zip(&volumes) {
            let key = (k[0], k[1]);
            let a = self.index[key.0 as usize];
            if self.partners.find(a, key.0, key.1).is_some() {
                return Err(format!("it holds the bridge {key:?} twice").into());
            }
            self.push_bridge(p, key, volume);
        }
        self.pulled_from = pulled_from as usize;
        for ((k, &volume), &pulled) in wall_keys.chunks(2).zip(&wall_volumes).zip(&wall_pulled) {
            let mut bridge = self
                .wall_bridge(p, self.index[k[0] as usize], k[1], volume)
                .ok_or("it holds wall bridges, and this scene's walls form none")?;
            bridge.pulled = pulled != 0;
            self.wall_bridges.push(bridge);
        }
        Ok(())
    }

    /// The index of each particle id of `p`.
    fn reindex(&mut self, p: &Particles) {
        p.index_of_ids(&mut self.index);
    }

    /// Appends the bridge `key` (ids, lower first) of volume `v` [m³] between the particles
    /// of `p` (indexed), at the end of the list: its rupture distance
    /// S_B·r_ij [m], its force law, prepared in SI units where the model can, and its force
    /// at contact; returns its r_ij [m].
    fn push_bridge(&mut self, p: &Particles, key: (u32, u32), v: f64) -> f64 {
        let (a, b) = (self.index[key.0 as usize], self.index[key.1 as usize]);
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

    /// What a bridge keeps from its formation, for its model `m` at contact `c` (S = 0) with
    /// r_ij [m]: its rupture distance S_B·r_ij [m] (∞ for a model without one) and its force
    /// law prepared in SI units [N at the separation in m], where the model can.
    fn law_at_formation(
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

    /// All the liquid: films plus bridges [m³] (summed in id and key order).
    pub fn total(&self) -> f64 {
        self.film.iter().fold(0.0, |a, b| a + b) + self.in_bridges()
    }

    /// Liquid held in bridges, particle–particle and particle–wall [m³].
    pub fn in_bridges(&self) -> f64 {
        let pairs = self.bridges.iter().fold(0.0, |a, b| a + b.volume);
        self.wall_bridges.iter().fold(pairs, |a, b| a + b.volume)
    }

    /// The liquid each particle of `p` holds, by index: its film, half of each of its
    /// bridges and all of its wall bridges [m³] (Fig. 11b).
    pub fn held(&self, p: &Particles) -> Vec<f64> {
        let mut held: Vec<f64> = (0..p.len()).map(|k| self.film[p.id[k] as usize]).collect();
        let mut index = Vec::new();
        p.index_of_ids(&mut index);
        for br in &self.bridges {
            held[index[br.key.0 as usize]] += 0.5 * br.volume;
            held[index[br.key.1 as usize]] += 0.5 * br.volume;
        }
        for br in &self.wall_bridges {
            held[index[br.key.0 as usize]] += br.volume;
        }
        held
    }

    /// Liquid the particles of `kind` hold with their bridges [m³]: their films, each
    /// particle–particle bridge's liquid by its own transfer ratio (the share its model's
    /// TF_i gives the particle at rupture, Eq. 17), and all of each of their wall bridges
    /// (which return all their liquid to the particle). Over all kinds this is all the liquid:
    /// what the particles would hold were every bridge to rupture now.
    pub fn on_kind_with_bridges(&self, p: &Particles, kind: u8) -> f64 {
        let mut v = self.on_kind(p, kind);
        for (k, br) in self.bridges.iter().enumerate() {
            let [a, b] = self.ends[k].map(|e| p.kind[e as usize] == kind);
            if a || b {
                let tf = self.transfer(p, k);
                v += br.volume * (if a { tf } else { 0.0 } + if b { 1.0 - tf } else { 0.0 });
            }
        }
        let mut index = Vec::new();
        p.index_of_ids(&mut index);
        self.wall_bridges
            .iter()
            .filter(|br| p.kind[index[br.key.0 as usize]] == kind)
            .fold(v, |a, br| a + br.volume)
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

    /// The mean and the largest force of the living particle–particle bridges at the
    /// positions of `p` (the forces of the step that left them there) [N]; zeros without
    /// bridges. Summed in list order.
    pub fn force_stats(&self, p: &Particles) -> (f64, f64) {
        if self.index.len() != p.len() {
            return (0.0, 0.0);
        }
        let (mut sum, mut max) = (0.0, 0.0f64);
        let mut forces = Vec::new();
        let ruptured = self.bridge_forces(p, self.bridges.len(), &mut forces, &mut Vec::new());
        let mut gone = ruptured.iter().peekable();
        for (k, f) in forces.iter().enumerate() {
            if gone.next_if_eq(&&(k as u32)).is_none() {
                (sum, max) = (sum + f.norm(), max.max(f.norm()));
            }
        }
        let n = self.bridges.len() - ruptured.len();
        (if n > 0 { sum / n as f64 } else { 0.0 }, max)
    }

    /// One step of `system` with the liquid's forces (formation, force, rupture after the
    /// contact forces, before the second half kick): what happened to the liquid.
    pub fn advance(&mut self, system: &mut System) -> Events {
        system.step(self);
        self.events
    }

    /// One step of the liquid on particles `p`: bridges form where `touching` pairs first
    /// touch (in the first step, on every touching pair), living ones rupture past their S_B
    /// or add their force to `p.force`.
    ///
    /// With a system's `adhesion`, a bridge whose particles touch hands its force at contact
    /// to the contact law from the next step on ([`crate::engine::contact::adhesion`]: F is constant
    /// while S = 0), and is evaluated here again once its pair parts ([`Touching::stopped`]):
    /// in the benchmark's bed two thirds of the bridges touch. Without one
    /// ([`Adhesion::none`], a liquid on particles of no system), every bridge is evaluated
    /// here.
    ///
    /// Formation scans the fresh contacts chunk by chunk in parallel for pairs with liquid
    /// and no bridge (and bridged pairs touching again), then forms them in pair order (a
    /// formation cannot change whether another pair qualifies: a film with liquid keeps
    /// some, a pair is touched once); the bridges' forces are evaluated in parallel in fixed
    /// chunks and added in list order, the ruptures then handled in list order. So the
    /// result is the same on any thread count.
    pub fn apply(
        &mut self,
        p: &mut Particles,
        touching: &Touching,
        adhesion: &mut Adhesion,
    ) -> Events {
        let mut clock = std::time::Instant::now();
        let mut lap = || {
            let now = std::time::Instant::now();
            let s = (now - clock).as_secs_f64();
            clock = now;
            s
        };
        if touching.reordered || self.index.len() != p.len() {
            self.resort(p);
        }
        self.stats.resort_s += lap();
        let mut ev = Events::default();
        let handing = adhesion.is_some();
        if !handing {
            // without a system every bridge is the liquid's (a list handed over before, then
            // stepped alone, is evaluated whole)
            self.pulled_from = self.bridges.len();
        }
        // the bridges of the pairs that stopped touching back to the liquid
        for &(a, b) in touching.stopped.iter().copied().flatten() {
            let (a, b) = (a as usize, b as usize);
            if let Some(k) = self.partners.find(a, p.id[a], p.id[b]) {
                if k as usize >= self.pulled_from {
                    self.swap(k as usize, self.pulled_from);
                    self.pulled_from += 1;
                }
            }
        }
        let first = !self.primed;
        let candidates = if first {
            &touching.chunks
        } else {
            &touching.started
        };
        self.primed = true;
        // per chunk: (place in it, the pair's bridge if it has one) of the pairs that form a
        // bridge, or touch again with one the liquid evaluates
        let fresh: Vec<Vec<(usize, Option<u32>)>> = {
            let (film, partners, q) = (&self.film, &self.partners, &*p);
            let pulled_from = self.pulled_from;
            candidates
                .par_iter()
                .map(|pairs| {
                    (pairs.iter().enumerate())
                        .filter_map(|(k, &(a, b))| {
                            // the partners first: most fresh pairs already have a bridge
                            let (a, b) = (a as usize, b as usize);
                            let (ia, ib) = (q.id[a], q.id[b]);
                            match partners.find(a, ia, ib) {
                                Some(br) => (handing && (br as usize) < pulled_from)
                                    .then_some((k, Some(br))),
                                None => (film[ia as usize] > 0.0 || film[ib as usize] > 0.0)
                                    .then_some((k, None)),
                            }
                        })
                        .collect()
                })
                .collect()
        };
        let mut handoff = std::mem::take(&mut self.handoff);
        handoff.clear();
        for (c, chunk) in fresh.into_iter().enumerate() {
            for (k, bridge) in chunk {
                let place = match bridge {
                    Some(br) => Some(br),
                    None => self.form(p, candidates[c][k], &mut ev),
                };
                if let (Some(br), true) = (place, handing) {
                    let handle = self.bridges[br as usize].handle;
                    handoff.push((handle, touching.slot(c, k, !first)));
                }
            }
        }
        self.stats.formation_s += lap();
        // the forces in parallel, added in list order; then the ruptures in list order
        let (mut forces, mut spans) = (std::mem::take(&mut self.forces), Vec::new());
        let ruptured = self.bridge_forces(p, self.pulled_from, &mut forces, &mut spans);
        self.stats.forces_s += lap();
        let block = p.len().div_ceil(rayon::current_num_threads()).max(1);
        let ends = &self.ends[..self.pulled_from];
        force::add_forces(ends, &forces, &spans, block, &mut p.force);
        self.forces = forces;
        self.stats.sums_s += lap();
        // (a bridge touching now cannot be past its rupture distance, unless a model's S_B is
        // negative: then it ruptures and hands nothing over)
        handoff
            .retain(|&(h, _)| (ruptured.binary_search(&(self.partners.place(h) as u32))).is_err());
        for &k in &ruptured {
            let tf_a = self.transfer(p, k as usize);
            let br = &self.bridges[k as usize];
            let (ia, ib) = br.key;
            let ends = [self.index[ia as usize], self.index[ib as usize]];
            self.partners.remove(ends, [ia, ib], br.handle);
            let to_a = tf_a * br.volume;
            self.film[ia as usize] += to_a;
            self.film[ib as usize] += br.volume - to_a;
            self.general -= usize::from(!br.prepared);
        }
        // each ruptured bridge replaced by the last of the first part, and that by the last
        // bridge (from the back, so a moved bridge lives)
        for &k in ruptured.iter().rev() {
            self.pulled_from -= 1;
            self.swap(k as usize, self.pulled_from);
            self.swap(self.pulled_from, self.bridges.len() - 1);
            self.bridges.pop();
            self.ends.pop();
            self.laws.pop();
        }
        ev.ruptured = ruptured.len();
        // the touching pairs' pulls to the contact law (a pull of 0 would not report its
        // contact's end, so such a bridge stays with the liquid)
        for &(handle, slot) in &handoff {
            let k = self.partners.place(handle);
            let pull = self.bridges[k].at_contact;
            if k < self.pulled_from && pull != 0.0 && pull.is_finite() {
                self.pulled_from -= 1;
                self.swap(k, self.pulled_from);
                adhesion.set(slot, pull);
            }
        }
        self.handoff = handoff;
        self.stats.rupture_s += lap();
        if self.wetting.wall.is_some() {
            self.apply_walls(p, touching, adhesion, first, &mut ev);
        }
        self.stats.walls_s += lap();
        ev
    }

    /// Swaps the bridges at places `i` and `j` of the list.
    fn swap(&mut self, i: usize, j: usize) {
        if i != j {
            self.bridges.swap(i, j);
            self.ends.swap(i, j);
            self.laws.swap(i, j);
            self.partners.moved(self.bridges[i].handle, i as u32);
            self.partners.moved(self.bridges[j].handle, j as u32);
        }
    }

    /// Forms the bridge of the touching pair (a, b) (indices) from both films by the
    /// spherical-cap model (Eqs. 18–19), unless it would be smaller than the least bridge
    /// volume, at the end of the list's first part; returns its place.
    fn form(&mut self, p: &Particles, (a, b): (u32, u32), ev: &mut Events) -> Option<u32> {
        let (a, b) = (a as usize, b as usize);
        let (ia, ib) = (p.id[a], p.id[b]);
        let (fa, fb) = (self.film[ia as usize], self.film[ib as usize]);
        let va = fa * cap_share(p.radius[a], p.radius[b]);
        let vb = fb * cap_share(p.radius[b], p.radius[a]);
        let volume = va + vb;
        let (ra, rb) = (p.radius[a], p.radius[b]);
        if volume < self.wetting.min_volume * (2.0 * ra * rb / (ra + rb)).powi(3) {
            return None;
        }
        self.film[ia as usize] = fa - va;
        self.film[ib as usize] = fb - vb;
        let r_ij = self.push_bridge(p, (ia.min(ib), ia.max(ib)), volume);
        let place = self.pulled_from;
        self.swap(self.bridges.len() - 1, place);
        self.pulled_from += 1;
        let (ka, kb) = (p.kind[a].min(p.kind[b]), p.kind[a].max(p.kind[b]));
        let n = self.wetting.angle.len();
        self.note(usize::from(ka) * n + usize::from(kb), volume / r_ij.powi(3));
        ev.formed += 1;
        Some(place as u32)
    }

    /// After the system re-sorted its particles: the index of each id, and each part of the
    /// bridge list in the new memory order of its bridges' particles (pairs are unique, so
    /// the order is a function of the state).
    fn resort(&mut self, p: &Particles) {
        std::mem::swap(&mut self.index, &mut self.resort_buffers.old_index);
        self.reindex(p);
        let buf = &mut self.resort_buffers;
        let (old, index) = (&buf.old_index, &self.index);
        if old.len() == p.len() {
            // each particle's partners to its new index (before the first step they are all
            // empty, and there is no old index)
            (self.partners).permute(p.id.iter().map(|&id| old[id as usize]));
        }
        // (lower, higher) index of each bridge, then a counting sort by the lower one and
        // each bucket (a particle's few bridges) by the higher: O(bridges + particles)
        let keys = &mut buf.keys;
        keys.clear();
        keys.extend(self.bridges.iter().map(|br| {
            let (a, b) = (index[br.key.0 as usize], index[br.key.1 as usize]);
            [a.min(b) as u32, a.max(b) as u32]
        }));
        let start = &mut buf.start;
        start.clear();
        start.resize(p.len() + 1, 0);
        for k in keys.iter() {
            start[k[0] as usize + 1] += 1;
        }
        for i in 0..p.len() {
            start[i + 1] += start[i];
        }
        let (order, next) = (&mut buf.order, &mut buf.next);
        order.clear();
        order.resize(keys.len(), 0);
        next.clone_from(start);
        for (k, key) in keys.iter().enumerate() {
            order[next[key[0] as usize]] = k;
            next[key[0] as usize] += 1;
        }
        for w in start.windows(2) {
            order[w[0]..w[1]].sort_unstable_by_key(|&k| keys[k][1]);
        }
        // each of the list's two parts in that order
        let (split, b) = (&mut buf.split, self.pulled_from);
        split.clear();
        split.extend(order.iter().filter(|&&k| k < b));
        split.extend(order.iter().filter(|&&k| k >= b));
        std::mem::swap(order, split);
        // into the buffers and back, every list keeping its capacity (see `Laws::permute`)
        self.laws.permute(order, &mut buf.column);
        buf.bridges.clear();
        (buf.bridges).extend(order.iter().map(|&k| self.bridges[k]));
        std::mem::swap(&mut self.bridges, &mut buf.bridges);
        self.ends.clear();
        (self.ends).extend(
            (self.bridges.iter())
                .map(|br| [br.key.0, br.key.1].map(|id| index[id as usize] as u32)),
        );
        for (k, br) in self.bridges.iter().enumerate() {
            self.partners.moved(br.handle, k as u32);
        }
    }
}

/// The buffers of [`Liquid::resort`], kept from one re-sort to the next (not part of the
/// state), so that the bridge lists keep their capacity: lists collected to their exact
/// length were reallocated whole by the next formation, which in the benchmark's bed took
/// 0.3–2.5 ms after each re-sort (a timer around that formation's push).
#[derive(Debug, Clone, Default)]
struct ResortBuffers {
    /// The index of each particle id before the re-sort.
    old_index: Vec<usize>,
    /// Each bridge's (lower, higher) particle index after it.
    keys: Vec<[u32; 2]>,
    /// The counting sort's bucket starts and next free places, and the new order.
    start: Vec<usize>,
    next: Vec<usize>,
    order: Vec<usize>,
    /// The order within each part of the list.
    split: Vec<usize>,
    /// The bridges and a law column in the new order, swapped with the old.
    bridges: Vec<Bridge>,
    column: Vec<f64>,
}

/// Whether the pairs of a flat key list (a0, b0, a1, b1, …) ascend strictly.
fn sorted(flat: &[u32]) -> bool {
    let keys: Vec<(u32, u32)> = flat.chunks(2).map(|k| (k[0], k[1])).collect();
    keys.windows(2).all(|w| w[0] < w[1])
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
