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
//! * **Periodic sectors.** In a sector ([`crate::engine::sector`]) a bridge forms on an image
//!   pair too: it joins a particle and the image of its partner through a face, turned by ±α
//!   (its *turn*); its force acts along the line from the one to the other's image, and the
//!   partner takes it turned back. Its liquid moves only between the two (real) particles'
//!   films, so liquid is conserved to round-off across the faces. A pair has at most one
//!   bridge, through one image: the nearest, which the sector's clearance makes the only one
//!   within a bridge's reach; it is set again at every re-sort, when particles that left the
//!   sector are turned back in.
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
//! **On ranks** ([`crate::engine::ranks`]) a liquid holds the bridges of its rank's own
//! particles, across wedge faces too, and each particle's film is decided by its owner alone
//! ([`ranked`]).
//!
//! Submodules, by idea: [`wetting`] (angles and models), `formation` (Eqs. 18–19 and what a
//! bridge keeps from its formation), [`ranked`] (the liquid of one rank's part), `step` (one step: [`Liquid::apply`]), `force` (the
//! bridges' force pass, SIMD lanes over the bridges' laws, one array per term), `walls`
//! (particle–wall bridges), `partners` (each particle's bridge partners), `order` (the
//! bridges in their particles' memory order through re-sorts), `measures` (totals and
//! shares) and `store` (checkpoints).

mod force;
mod formation;
mod measures;
mod order;
mod partners;
pub mod ranked;
mod step;
mod store;
mod walls;
pub mod wetting;

use crate::engine::particles::{Particles, V3};
use crate::engine::sector::Sector;
use crate::engine::system::{Adhesion, ContactHook, Slot, Touching};
pub use formation::{cap_share, WALL_CAP_SHARE};
pub use measures::LiquidSums;
use order::ResortBuffers;
pub use walls::WallBridge;
pub use wetting::{load_model, Model, WallWetting, Wetting, MIN_BRIDGE_VOLUME};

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
    /// In a periodic sector, each bridge's image, in the same order: its second particle
    /// meets the first turned by `turns[k]`·α (0 within the sector, ±1 through a face; set
    /// again when the particles are re-sorted, some of them turned back into the sector), and
    /// how many bridges have one.
    turns: Vec<i8>,
    turned: usize,
    /// The periodic sector (`None`: the whole vessel).
    sector: Option<Sector>,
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
    /// order (the fresh pairs come in index order).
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
    /// On a rank: which particles are its own, and their ids in the whole system (`None`:
    /// one process).
    ranked: Option<ranked::OnRank>,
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

impl Liquid {
    /// Films `film` [m³] by particle id, no bridges.
    pub fn new(film: Vec<f64>, wetting: Wetting) -> Self {
        Self {
            partners: partners::Partners::new(film.len()),
            film,
            bridges: Vec::new(),
            ends: Vec::new(),
            laws: force::Laws::default(),
            turns: Vec::new(),
            turned: 0,
            sector: None,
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
            ranked: None,
            stats: LiquidStats::default(),
            events: Events::default(),
        }
    }

    /// The liquid of particles in the periodic sector `sector` (`None`: the whole vessel):
    /// a bridge through a face joins a particle and the image of its partner. A system's step
    /// sets the system's own ([`Touching::sector`]).
    pub fn in_sector(mut self, sector: Option<Sector>) -> Self {
        self.sector = sector;
        self
    }

    /// The image of each bridge's second particle that the bridge joins, in the order of
    /// [`Liquid::bridges`]: a multiple of the sector's angle (0 within the sector, ±1
    /// through a face).
    pub fn turns(&self) -> &[i8] {
        &self.turns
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
}
