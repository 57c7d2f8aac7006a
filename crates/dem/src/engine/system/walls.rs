//! Walls in the system: each with its material, and the per-particle pass over the walls a
//! particle may touch, with the contacts' histories.

use super::Laws;
use crate::engine::contact::{History, Kinematics};
use crate::engine::particles::{Particles, V3};
use crate::engine::walls::{Wall, WallContact};

/// A wall with the index of its material.
#[derive(Debug, Clone, PartialEq)]
pub struct WallEntry {
    /// The geometry.
    pub wall: Wall,
    /// Its material (index into the wall materials of [`Laws`]).
    pub material: usize,
}

/// A particle's contacts with the walls, carried from step to step: each contact's (wall,
/// contact key, history) in the order the walls found them, and the pulls of the liquid
/// bridges it has with walls it touches, (wall, pull [N]): set by the liquid
/// ([`super::Adhesion::set_wall`]), added by the contact law ([`crate::engine::contact::adhesion`]) to
/// its deepest contact with that wall in every later step ([`add_wall_contacts`]), and gone
/// when it stops touching that wall.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WallContacts {
    pub(super) contacts: Vec<(u32, u32, History)>,
    pub(super) pulls: Vec<(u32, f64)>,
}

/// Scratch of the wall pass, kept per block of particles so that steady steps do not
/// allocate: the last step's contacts of the particle at hand, and this step's as found.
#[derive(Debug, Clone, Default)]
pub(super) struct WallScratch {
    last: Vec<(u32, u32, History)>,
    found: Vec<(u32, WallContact)>,
}

/// A block's wall contact events, in particle order: (particle index, wall) of the walls a
/// particle touches now and did not in the last step (`started`), and of those it touched
/// then and does not now (`stopped`; a pull it had there is gone).
#[derive(Debug, Clone, Default)]
pub(super) struct WallEvents {
    pub(super) started: Vec<(u32, u32)>,
    pub(super) stopped: Vec<(u32, u32)>,
}

/// Adds to the force `f` [N] and torque `t` [N m] of particle `k` its contacts with the walls
/// of mask `near` (bit w for wall w), over a step `dt` [s]; `wc` holds the contacts' histories
/// and the bridges' pulls and is replaced by this step's; `events` gets the walls k starts
/// and stops touching. A wall with a pull adds it to its deepest contact (the first of equal
/// ones): the closest point whose normal [`Wall::gap`] gives, as the liquid's own evaluation
/// of the bridge takes it. Without pulls (most particles) each contact is evaluated as the
/// wall finds it. `drive` is set to the torque about the +z axis [N m] that the turning walls
/// ([`Wall::turns`]: the impeller and its shaft) exert on the particle, (x × F + T)_z of
/// their contacts alone (T about the particle's centre).
#[allow(clippy::too_many_arguments)]
pub(super) fn add_wall_contacts(
    p: &Particles,
    k: usize,
    walls: &[WallEntry],
    near: u32,
    laws: &Laws,
    dt: f64,
    wc: &mut WallContacts,
    scratch: &mut WallScratch,
    events: &mut WallEvents,
    f: &mut V3,
    t: &mut V3,
    drive: &mut f64,
) {
    let WallScratch { last, found } = scratch;
    *drive = 0.0;
    std::mem::swap(&mut wc.contacts, last);
    wc.contacts.clear();
    let mut contact = |w: u32, c: &WallContact, pull: f64, out: &mut Vec<(u32, u32, History)>| {
        let old = last.iter().find(|x| x.0 == w && x.1 == c.key);
        let mut h = old.map_or(History::default(), |x| x.2);
        h.adhesion = pull;
        let arm = p.radius[k] - c.overlap;
        let kin = Kinematics {
            n: c.n,
            overlap: c.overlap,
            v_rel: p.vel[k] + p.omega[k].cross(&(-c.n * arm)) - c.velocity,
            omega_rel: p.omega[k],
            r_eff: p.radius[k],
            m_eff: p.mass[k],
            arm_i: arm,
            arm_j: 0.0,
        };
        let ef = laws
            .with_wall(p.kind[k], walls[w as usize].material)
            .evaluate(&kin, &mut h, dt);
        *f += ef.force;
        *t += ef.torque[0];
        if walls[w as usize].wall.turns() {
            *drive += p.pos[k].cross(&ef.force).z + ef.torque[0].z;
        }
        h.adhesion = 0.0;
        out.push((w, c.key, h));
    };
    let near_walls = (0..walls.len()).filter(|&w| near & 1 << w.min(31) != 0);
    if wc.pulls.is_empty() {
        for w in near_walls {
            let w32 = w as u32;
            walls[w]
                .wall
                .contacts(k, p.pos[k], p.radius[k], &mut |c: WallContact| {
                    contact(w32, &c, 0.0, &mut wc.contacts)
                });
        }
    } else {
        // the contacts first, so that each pull goes to its wall's deepest
        found.clear();
        for w in near_walls {
            let w32 = w as u32;
            walls[w]
                .wall
                .contacts(k, p.pos[k], p.radius[k], &mut |c: WallContact| {
                    found.push((w32, c))
                });
        }
        wc.pulls.retain(|&(w, _)| found.iter().any(|x| x.0 == w));
        let deepest = |w: u32| {
            (found.iter().enumerate())
                .filter(|(_, x)| x.0 == w)
                .fold(None, |best: Option<(usize, f64)>, (e, x)| match best {
                    Some((_, o)) if o >= x.1.overlap => best,
                    _ => Some((e, x.1.overlap)),
                })
                .map(|(e, _)| e)
        };
        for (e, (w, c)) in found.iter().enumerate() {
            let pull = (wc.pulls.iter())
                .find(|x| x.0 == *w && deepest(*w) == Some(e))
                .map_or(0.0, |x| x.1);
            contact(*w, c, pull, &mut wc.contacts);
        }
    }
    // the events: the walls of the last step's contacts against this step's (both in wall
    // order), merged
    let (now, mut a, mut b) = (&wc.contacts, 0, 0);
    while a < last.len() || b < now.len() {
        let (wa, wb) = (last.get(a).map(|x| x.0), now.get(b).map(|x| x.0));
        let w = wa.into_iter().chain(wb).min().expect("one of them");
        match (wa == Some(w), wb == Some(w)) {
            (true, false) => events.stopped.push((k as u32, w)),
            (false, true) => events.started.push((k as u32, w)),
            _ => {}
        }
        while last.get(a).is_some_and(|x| x.0 == w) {
            a += 1;
        }
        while now.get(b).is_some_and(|x| x.0 == w) {
            b += 1;
        }
    }
}
