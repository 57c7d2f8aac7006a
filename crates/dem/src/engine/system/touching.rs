//! What a step hands beyond the contact law: the [`ContactHook`] it calls between its contact
//! forces and its second half kick, the step's contacts with their events ([`Touching`]:
//! particle pairs, image pairs through a sector's faces, walls), and the bridges' pulls the
//! hook may set in those contacts ([`Adhesion`]).

use super::pairs::{ChunkContacts, CHUNK};
use super::{WallContacts, WallEntry};
use crate::engine::contact::History;
use crate::engine::particles::Particles;
use crate::engine::sector::Sector;

/// What a step does beyond the contact law, between its contact forces and its second half
/// kick: forces of its own (added to the particles' `force`), fed the step's contacts and
/// their events ([`Touching`]: pairs and walls that started or stopped touching), and pulls it
/// may hand to the contact law for later steps ([`Adhesion`]). The liquid is one
/// ([`crate::engine::liquid::Liquid`]: bridges formed on `started`, handed to the contact law, taken
/// back on `stopped`); a dry system's is `()`, which does nothing.
pub trait ContactHook {
    /// This step's forces beyond contact on `p`, given its `contacts`; `pulls` sets a
    /// bridge's pull in a touching contact from the next step on.
    fn after_contacts(&mut self, p: &mut Particles, contacts: &Touching, pulls: &mut Adhesion);
}

/// The dry step: nothing beyond contact.
impl ContactHook for () {
    fn after_contacts(&mut self, _: &mut Particles, _: &Touching, _: &mut Adhesion) {}
}

/// A closure as a [`ContactHook`] ([`super::System::advance_with`]).
pub(super) struct FnHook<F>(pub(super) F);

impl<F: FnMut(&mut Particles, &Touching, &mut Adhesion)> ContactHook for FnHook<F> {
    fn after_contacts(&mut self, p: &mut Particles, contacts: &Touching, pulls: &mut Adhesion) {
        (self.0)(p, contacts, pulls);
    }
}

/// The touching pairs of one pair list in this step, with their events, in chunks: in
/// ascending pair order within and across chunks (each chunk can be scanned on its own
/// thread).
#[derive(Debug, Clone, Default)]
pub struct Contacts<'a> {
    /// The touching pairs (i, j) of particle indices.
    pub chunks: Vec<&'a [(u32, u32)]>,
    /// Contact events: of those, the pairs that started touching in this step (they were
    /// apart in the last). The pair lists' in-contact state is part of the checkpoint, so the
    /// events are the same after a resume.
    pub started: Vec<&'a [(u32, u32)]>,
    /// Contact events: the pairs that touched in the last step and are apart now (a
    /// bridge's pull set in the contact's history, [`Adhesion::set`], is gone with it).
    pub stopped: Vec<&'a [(u32, u32)]>,
    /// The places in the pair list's chunks of `chunks` and of `started` ([`Contacts::slot`]).
    at: Vec<&'a [u16]>,
    started_at: Vec<&'a [u16]>,
    /// Whether these are image pairs (their slots are in the image list).
    images: bool,
}

impl<'a> Contacts<'a> {
    /// The contacts of the chunks of a pair list (`images`: the image pairs').
    pub(super) fn of(chunks: &'a [ChunkContacts], images: bool) -> Self {
        let all = |f: fn(&'a ChunkContacts) -> &'a [(u32, u32)]| chunks.iter().map(f).collect();
        Self {
            chunks: all(|c| c.pairs.as_slice()),
            started: all(|c| c.started.as_slice()),
            stopped: all(|c| c.stopped.as_slice()),
            at: chunks.iter().map(|c| c.touching.as_slice()).collect(),
            started_at: chunks.iter().map(|c| c.started_at.as_slice()).collect(),
            images,
        }
    }

    /// The contact of pair `k` of chunk `c` of [`Contacts::chunks`] (`started`: of
    /// [`Contacts::started`]).
    pub fn slot(&self, c: usize, k: usize, started: bool) -> Slot {
        let at = if started { &self.started_at } else { &self.at };
        let place = (c * CHUNK) as u32 + u32::from(at[c][k]);
        Slot(place | if self.images { IMAGE } else { 0 })
    }
}

/// The bit of a [`Slot`] that marks a contact of the image list.
const IMAGE: u32 = 1 << 31;

/// What touches in this step (physical radii overlapping), as the contact loops found it:
/// particle pairs, image pairs through a sector's faces, and particles with walls.
#[derive(Debug, Clone, Default)]
pub struct Touching<'a> {
    /// The touching pairs (i, j) of particle indices, i < j.
    pub pairs: Contacts<'a>,
    /// In a periodic sector, the touching image pairs (i, j): particle i and the image of
    /// particle j turned by +α (`sector`); ascending, i and j in any order of size.
    pub images: Contacts<'a>,
    /// The periodic sector (`None`: the whole vessel, no image pairs).
    pub sector: Option<Sector>,
    /// Whether the particles were re-sorted (their indices changed) in this step; in a
    /// sector, particles that crossed a face were turned back into it then.
    pub reordered: bool,
    /// The walls, at this step's positions.
    pub walls: &'a [WallEntry],
    /// This step's wall contacts of each particle (by index).
    pub(super) wall_contacts: &'a [WallContacts],
    /// Wall contact events: the (particle index, wall) of the walls a particle touches in this
    /// step and did not in the last (`walls_started`), and of those it touched then and does
    /// not now (`walls_stopped`: a bridge's pull set there, [`Adhesion::set_wall`], is gone),
    /// in particle order, in blocks.
    pub walls_started: Vec<&'a [(u32, u32)]>,
    /// See `walls_started`.
    pub walls_stopped: Vec<&'a [(u32, u32)]>,
}

impl<'a> Touching<'a> {
    /// Touching particle pairs alone (no images, no walls), all of them started in this step,
    /// with the particles not re-sorted, and no pair list behind them (no
    /// [`Contacts::slot`]: a liquid is stepped on them with [`Adhesion::none`]).
    pub fn pairs(chunks: Vec<&'a [(u32, u32)]>) -> Self {
        Self {
            pairs: Contacts {
                started: chunks.clone(),
                chunks,
                ..Contacts::default()
            },
            ..Self::default()
        }
    }

    /// The walls particle `k` (an index) touches in this step, each once, in ascending order.
    pub fn walls_of(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let c = self
            .wall_contacts
            .get(k)
            .map_or(&[][..], |c| c.contacts.as_slice());
        // a particle's contacts are listed wall by wall: keep the first of each run
        c.iter()
            .enumerate()
            .filter(move |(e, x)| *e == 0 || c[e - 1].0 != x.0)
            .map(|(_, x)| x.0 as usize)
    }
}

/// A contact of a pair list (the direct pairs' or the image pairs'): where its history is,
/// until the contact ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Slot(u32);

/// The bridges' pulls in the contacts' histories: set by the liquid for a touching pair, added
/// by the contact law ([`crate::engine::contact::adhesion`]) in every later step while the pair
/// touches, and gone with the contact's history when it ends (the pair is then in
/// [`Contacts::stopped`]).
#[derive(Debug)]
pub struct Adhesion<'a> {
    /// The histories of the direct pairs and of the image pairs.
    history: Option<(&'a mut [History], &'a mut [History])>,
    /// (particle index, wall, pull) set in this step, given to the wall contacts after it.
    wall_pulls: Option<&'a mut Vec<(u32, u32, f64)>>,
}

impl<'a> Adhesion<'a> {
    /// Pulls set in `pairs` and `images` (the histories of the two pair lists) and, for the
    /// walls, pushed to `walls`.
    pub(super) fn new(
        pairs: &'a mut [History],
        images: &'a mut [History],
        walls: &'a mut Vec<(u32, u32, f64)>,
    ) -> Self {
        Self {
            history: Some((pairs, images)),
            wall_pulls: Some(walls),
        }
    }

    /// Sets the pull [N] (≥ 0 attracts; not 0, so that the contact's end is reported) of the
    /// contact at `slot`, from the next step on (nothing without a system).
    pub fn set(&mut self, slot: Slot, pull: f64) {
        if let Some((pairs, images)) = &mut self.history {
            let list = if slot.0 & IMAGE != 0 { images } else { pairs };
            list[(slot.0 & !IMAGE) as usize].adhesion = pull;
        }
    }

    /// Sets the pull [N] (≥ 0 attracts) of the bridge between particle `k` (an index) and
    /// wall `w`, which it touches in this step, from the next step on: added to the particle's
    /// deepest contact with that wall ([`WallContacts`]) until it stops touching it
    /// ([`Touching::walls_stopped`]); nothing without a system.
    pub fn set_wall(&mut self, k: usize, w: u32, pull: f64) {
        if let Some(v) = &mut self.wall_pulls {
            v.push((k as u32, w, pull));
        }
    }

    /// Without a system: nowhere to set pulls (a liquid given none evaluates its bridges
    /// itself).
    pub fn none() -> Adhesion<'static> {
        Adhesion {
            history: None,
            wall_pulls: None,
        }
    }

    /// Whether there are contacts to set pulls in.
    pub fn is_some(&self) -> bool {
        self.history.is_some()
    }
}
