//! Walls in the system: each with its material, and the per-particle pass over the walls a
//! particle may touch, with the contacts' histories.

use super::Laws;
use crate::contact::{History, Kinematics};
use crate::particles::{Particles, V3};
use crate::walls::{Wall, WallContact};

/// A wall with the index of its material.
#[derive(Debug, Clone, PartialEq)]
pub struct WallEntry {
    /// The geometry.
    pub wall: Wall,
    /// Its material (index into the wall materials of [`Laws`]).
    pub material: usize,
}

/// Adds to the force `f` [N] and torque `t` [N m] of particle `k` its contacts with the walls
/// of mask `near` (bit w for wall w), over a step `dt` [s]; `wh` holds the contacts' histories
/// (wall, contact key, history) and is replaced by this step's, every one of them (`last` is
/// scratch that keeps its capacity, so that steady steps do not allocate); `fresh` gets
/// (k, wall) for each wall that k touches with a contact it did not have in the last step.
#[allow(clippy::too_many_arguments)]
pub(super) fn add_wall_contacts(
    p: &Particles,
    k: usize,
    walls: &[WallEntry],
    near: u32,
    laws: &Laws,
    dt: f64,
    wh: &mut Vec<(u32, u32, History)>,
    last: &mut Vec<(u32, u32, History)>,
    fresh: &mut Vec<(u32, u32)>,
    f: &mut V3,
    t: &mut V3,
) {
    std::mem::swap(wh, last);
    wh.clear();
    for (w, entry) in walls.iter().enumerate() {
        if near & 1 << w.min(31) == 0 {
            continue;
        }
        entry
            .wall
            .contacts(k, p.pos[k], p.radius[k], &mut |c: WallContact| {
                let old = last.iter().find(|x| x.0 == w as u32 && x.1 == c.key);
                let new = (k as u32, w as u32);
                if old.is_none() && fresh.last() != Some(&new) {
                    fresh.push(new);
                }
                let mut h = old.map_or(History::default(), |x| x.2);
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
                    .with_wall(p.kind[k], entry.material)
                    .evaluate(&kin, &mut h, dt);
                *f += ef.force;
                *t += ef.torque[0];
                wh.push((w as u32, c.key, h));
            });
    }
}
