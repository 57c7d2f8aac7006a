//! The simulated system and its time step: velocity Verlet for translation and rotation,
//! forces from the composed contact law over the Verlet pair list and the walls.
//!
//! **Deterministic in parallel**: the pair list is cut into chunks of a fixed size; each chunk
//! detects its contacts and evaluates their law (each contact independently) into the chunk's
//! compact effect list; then every particle sums its pairs' effects in ascending pair order
//! (indices built at each rebuild) and adds its wall contacts. No floating-point sum depends
//! on the schedule, so 1 and 2 threads give bit-identical trajectories.
//!
//! Per step the phases are timed ([`Stats`]): rebuilds (Morton re-sort, cell search, history
//! carried over, mesh candidates), the pair loop, the per-particle sums with the walls, and
//! the velocity-Verlet updates.

use crate::contact::{ContactLaw, Effect, History, Kinematics};
use crate::material::{Interaction, Material, PairConstants};
use crate::neighbor::Grid;
use crate::particles::{Particles, V3};
use crate::walls::{Wall, WallContact};
use rayon::prelude::*;

/// The contact laws of every pair of particle kinds and of every kind with every wall
/// material.
#[derive(Debug, Clone, PartialEq)]
pub struct Laws {
    kinds: usize,
    particle: Vec<ContactLaw>,
    wall: Vec<ContactLaw>,
}

impl Laws {
    /// Hertz–Mindlin laws for particle materials `kinds`, wall materials `walls`, with the
    /// interaction of particle kinds `pp(a, b)` and of a kind with a wall `pw(a, w)`.
    pub fn hertz_mindlin(
        kinds: &[Material],
        walls: &[Material],
        pp: impl Fn(usize, usize) -> Interaction,
        pw: impl Fn(usize, usize) -> Interaction,
    ) -> Self {
        // the law of every (particle kind, partner material) in row-major order
        fn table(
            kinds: &[Material],
            partners: &[Material],
            x: impl Fn(usize, usize) -> Interaction,
        ) -> Vec<ContactLaw> {
            kinds
                .iter()
                .enumerate()
                .flat_map(|(a, ma)| {
                    let x = &x;
                    partners.iter().enumerate().map(move |(b, mb)| {
                        ContactLaw::hertz_mindlin(PairConstants::new(ma, mb, &x(a, b)))
                    })
                })
                .collect()
        }
        let n = kinds.len();
        let particle = table(kinds, kinds, pp);
        let wall = table(kinds, walls, pw);
        Self {
            kinds: n,
            particle,
            wall,
        }
    }

    /// The law between particle kinds `a` and `b`.
    pub fn pair(&self, a: u8, b: u8) -> &ContactLaw {
        &self.particle[a as usize * self.kinds + b as usize]
    }

    /// The law between particle kind `a` and wall material `w`.
    pub fn with_wall(&self, a: u8, w: usize) -> &ContactLaw {
        let walls = self.wall.len() / self.kinds.max(1);
        &self.wall[a as usize * walls + w]
    }
}

/// Particle–particle contacts at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactStats {
    /// Pairs in contact.
    pub contacts: usize,
    /// Largest overlap relative to the smaller radius.
    pub max_overlap: f64,
    /// Mean overlap of the contacts relative to the smaller radius.
    pub mean_overlap: f64,
}

/// A wall with the index of its material.
#[derive(Debug, Clone, PartialEq)]
pub struct WallEntry {
    /// The geometry.
    pub wall: Wall,
    /// Its material (index into the wall materials of [`Laws`]).
    pub material: usize,
}

/// Counters of the run, and the wall time spent in each phase of the step (not part of the
/// state: a restored system starts them at zero).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Neighbour-list rebuilds.
    pub rebuilds: u64,
    /// Rebuilds of mesh candidate lists alone (a mesh moved skin/2, the particles did not;
    /// not part of the checkpointed state).
    pub mesh_rebuilds: u64,
    /// Wall time in neighbour-list rebuilds (sort, pair search, history carry-over) [s].
    pub rebuild_s: f64,
    /// Wall time in the pair loop (contact detection and the contact law) [s].
    pub pairs_s: f64,
    /// Wall time in the per-particle sums of pair effects and the wall contacts [s].
    pub particles_s: f64,
    /// Wall time in the velocity-Verlet updates [s].
    pub integrate_s: f64,
}

/// A DEM system.
#[derive(Debug, Clone)]
pub struct System {
    /// The particles.
    pub particles: Particles,
    /// The walls.
    pub walls: Vec<WallEntry>,
    /// The contact laws.
    pub laws: Laws,
    /// Gravity [m/s²].
    pub gravity: V3,
    /// Time step [s].
    pub dt: f64,
    /// Simulated time [s].
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// Verlet skin [m].
    pub skin: f64,
    /// Counters.
    pub stats: Stats,
    pairs: Vec<(u32, u32)>,
    pair_history: Vec<History>,
    /// Per pair, its effect's index within its chunk's effects this step, or [`APART`]; a
    /// pair may hold history only when its slot is not [`APART`].
    slot: Vec<u32>,
    /// The effects of this step's contacts, per chunk of [`CHUNK`] pairs in pair order
    /// (compact: only contacts are stored, so they stay in cache), after
    /// [`Effect::NONE`] at index [`APART`]: the sums add every pair without a branch.
    effects: Vec<Vec<Effect>>,
    /// Per particle k, the pairs where it is j (CSR: `as_j[as_j_start[k]..as_j_start[k + 1]]`,
    /// ascending); the pairs where it is i are `as_i_start[k]..as_i_start[k + 1]` (the list is
    /// sorted by i). Every pair of k as j precedes every pair of k as i, so j-side then i-side
    /// is ascending pair order.
    as_j_start: Vec<u32>,
    as_j: Vec<u32>,
    as_i_start: Vec<u32>,
    wall_history: Vec<Vec<(u32, u32, History)>>,
    /// Per particle, the walls it may touch until the next rebuild (bit w for wall w; walls
    /// from 31 on share bit 31): most particles touch none and skip the walls.
    near_walls: Vec<u32>,
    reference: Vec<V3>,
    valid: bool,
}

/// The first bytes of a checkpoint of this format (changed with the format).
pub const CHECKPOINT_TAG: &[u8; 8] = b"MNSCKPT2";

/// Pairs per chunk of the parallel pair loop (a fixed size, so the chunks and everything in
/// them do not depend on the number of threads).
const CHUNK: usize = 2048;

/// The slot of a pair not in contact (its chunk's [`Effect::NONE`]).
const APART: u32 = 0;

#[inline]
fn pair_kinematics(p: &Particles, i: usize, j: usize) -> Option<Kinematics> {
    let d = p.pos[i] - p.pos[j];
    let reach = p.radius[i] + p.radius[j];
    let d2 = d.norm_squared();
    if d2 >= reach * reach || d2 == 0.0 {
        return None;
    }
    let dist = d2.sqrt();
    let overlap = reach - dist;
    let n = d * (1.0 / dist);
    let (a_i, a_j) = (p.radius[i] - 0.5 * overlap, p.radius[j] - 0.5 * overlap);
    let v_i = p.vel[i] + p.omega[i].cross(&(-n * a_i));
    let v_j = p.vel[j] + p.omega[j].cross(&(n * a_j));
    Some(Kinematics {
        n,
        overlap,
        v_rel: v_i - v_j,
        omega_rel: p.omega[i] - p.omega[j],
        r_eff: p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]),
        m_eff: p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]),
        arm_i: a_i,
        arm_j: a_j,
    })
}

impl System {
    /// A system; forces are evaluated once so that the first step can start.
    pub fn new(
        particles: Particles,
        walls: Vec<WallEntry>,
        laws: Laws,
        dt: f64,
        skin: f64,
    ) -> Self {
        let n = particles.len();
        let mut s = Self {
            particles,
            walls,
            laws,
            gravity: V3::new(0.0, 0.0, -9.81),
            dt,
            time: 0.0,
            step: 0,
            skin,
            stats: Stats::default(),
            pairs: Vec::new(),
            pair_history: Vec::new(),
            slot: Vec::new(),
            effects: Vec::new(),
            as_j_start: vec![0; n + 1],
            as_j: Vec::new(),
            as_i_start: vec![0; n + 1],
            wall_history: vec![Vec::new(); n],
            near_walls: vec![u32::MAX; n],
            reference: Vec::new(),
            valid: false,
        };
        s.compute_forces();
        s
    }

    /// Rebuilds the pair list if some particle moved more than skin/2 since the last build:
    /// re-sorts particles by cell, and carries contact history over by particle identity.
    fn maybe_rebuild(&mut self) {
        let half = 0.5 * self.skin;
        let n = self.particles.len();
        let still_valid = self.valid
            && self.reference.len() == n
            && self
                .particles
                .pos
                .par_iter()
                .zip(self.reference.par_iter())
                .all(|(a, b)| (a - b).norm_squared() < half * half);
        if still_valid {
            // the particles are within skin/2 of where the lists were built: a mesh that has
            // moved skin/2 gets new candidates for those positions (a particle then moves
            // < skin/2 and the mesh < skin/2, so a triangle beyond r + skin cannot be reached)
            let mut moved = false;
            for w in &mut self.walls {
                if let Wall::Mesh(m) = &mut w.wall {
                    if m.needs_rebuild(self.skin, n) {
                        m.build_candidates(&self.reference, &self.particles.radius, self.skin);
                        moved = true;
                    }
                }
            }
            if moved {
                self.index_walls();
                self.stats.mesh_rebuilds += 1;
            }
            return;
        }
        let p = &mut self.particles;
        let r_max = p.radius.iter().copied().fold(0.0, f64::max);
        let grid = Grid::new(&p.pos, 2.0 * r_max + self.skin);
        // sort by cell in Morton order (stable: ties keep their order)
        let keys: Vec<u64> = p.pos.par_iter().map(|x| grid.order(x)).collect();
        let mut perm: Vec<usize> = (0..p.len()).collect();
        perm.par_sort_by_key(|&k| keys[k]);
        p.permute(&perm);
        self.wall_history = perm
            .iter()
            .map(|&k| std::mem::take(&mut self.wall_history[k]))
            .collect();
        let ranges = grid.ranges(&p.pos);
        // the old pairs index the particles in the order before `perm`: their history moves to
        // the same pairs in the new order (both lists sorted, merged in one pass)
        let new_pairs = grid.pairs(&p.pos, &p.radius, self.skin, &ranges);
        let mut inv = vec![0u32; perm.len()];
        for (k, &o) in perm.iter().enumerate() {
            inv[o] = k as u32;
        }
        let mut old: Vec<((u32, u32), History)> = self
            .pairs
            .iter()
            .zip(&self.pair_history)
            .filter(|(_, h)| **h != History::default())
            .map(|(&(i, j), h)| {
                let (a, b) = (inv[i as usize], inv[j as usize]);
                ((a.min(b), a.max(b)), *h)
            })
            .collect();
        old.sort_unstable_by_key(|e| e.0);
        self.pair_history = vec![History::default(); new_pairs.len()];
        let mut a = 0;
        for (e, pair) in new_pairs.iter().enumerate() {
            while a < old.len() && old[a].0 < *pair {
                a += 1;
            }
            if a < old.len() && old[a].0 == *pair {
                self.pair_history[e] = old[a].1;
            }
        }
        self.pairs = new_pairs;
        for w in &mut self.walls {
            if let Wall::Mesh(m) = &mut w.wall {
                m.build_candidates(&p.pos, &p.radius, self.skin);
            }
        }
        self.reference = p.pos.clone();
        self.index_pairs();
        self.index_walls();
        self.valid = true;
        self.stats.rebuilds += 1;
    }

    /// The per-particle pair index (pairs as i: ranges; as j: CSR) and the effect slots.
    fn index_pairs(&mut self) {
        let n = self.particles.len();
        let mut as_i = vec![0u32; n + 1];
        let mut as_j = vec![0u32; n + 1];
        for &(i, j) in &self.pairs {
            as_i[i as usize + 1] += 1;
            as_j[j as usize + 1] += 1;
        }
        for k in 0..n {
            as_i[k + 1] += as_i[k];
            as_j[k + 1] += as_j[k];
        }
        let mut fill = as_j.clone();
        self.as_j = vec![0; self.pairs.len()];
        for (e, &(_, j)) in self.pairs.iter().enumerate() {
            self.as_j[fill[j as usize] as usize] = e as u32;
            fill[j as usize] += 1;
        }
        self.as_i_start = as_i;
        self.as_j_start = as_j;
        // pairs with history were in contact: their slot is not APART, so that the history is
        // reset if they are apart at the next step
        self.slot = self
            .pair_history
            .iter()
            .map(|h| if *h == History::default() { APART } else { 1 })
            .collect();
        self.effects = vec![Vec::new(); self.pairs.len().div_ceil(CHUNK)];
    }

    /// The walls each particle may touch before it has moved skin/2 from its position at the
    /// last rebuild.
    fn index_walls(&mut self) {
        let (p, walls, skin) = (&self.particles, &self.walls, self.skin);
        self.near_walls = self
            .reference
            .par_iter()
            .enumerate()
            .map(|(k, x)| {
                walls.iter().enumerate().fold(0u32, |m, (w, e)| {
                    if e.wall.near(k, *x, p.radius[k], skin) {
                        m | 1 << w.min(31)
                    } else {
                        m
                    }
                })
            })
            .collect();
    }

    /// Evaluates every force and torque at the current state.
    fn compute_forces(&mut self) {
        for w in &mut self.walls {
            w.wall.set_time(self.time);
        }
        let t0 = std::time::Instant::now();
        self.maybe_rebuild();
        let t1 = std::time::Instant::now();
        self.stats.rebuild_s += (t1 - t0).as_secs_f64();
        let p = &self.particles;
        let laws = &self.laws;
        let dt = self.dt;
        // one pass over the pairs, in fixed chunks: contacts append their effect to their
        // chunk's list and note its index in their slot; pairs that came apart lose history
        self.effects
            .par_iter_mut()
            .zip(self.slot.par_chunks_mut(CHUNK))
            .zip(self.pairs.par_chunks(CHUNK))
            .zip(self.pair_history.par_chunks_mut(CHUNK))
            .for_each(|(((out, slots), pairs), hist)| {
                out.clear();
                out.push(Effect::NONE);
                // detection first, compacting the contacts without a branch; then the contact
                // law over the contacts alone, so that no mispredicted branch separates them
                let mut touching = [0u16; CHUNK];
                let mut m = 0;
                for (e, (s, &(i, j))) in slots.iter_mut().zip(pairs).enumerate() {
                    let (i, j) = (i as usize, j as usize);
                    let reach = p.radius[i] + p.radius[j];
                    let d2 = (p.pos[i] - p.pos[j]).norm_squared();
                    let on = (d2 < reach * reach) & (d2 > 0.0);
                    touching[m] = e as u16;
                    m += usize::from(on);
                    if (*s != APART) & !on {
                        *s = APART;
                        hist[e] = History::default();
                    }
                }
                for &e in &touching[..m] {
                    let e = e as usize;
                    let (i, j) = (pairs[e].0 as usize, pairs[e].1 as usize);
                    // (the detection above is the same test, so this is always Some)
                    if let Some(k) = pair_kinematics(p, i, j) {
                        slots[e] = out.len() as u32;
                        out.push(
                            laws.pair(p.kind[i], p.kind[j])
                                .evaluate(&k, &mut hist[e], dt),
                        );
                    } else {
                        slots[e] = APART;
                    }
                }
            });
        let t2 = std::time::Instant::now();
        self.stats.pairs_s += (t2 - t1).as_secs_f64();
        let (effects, slot) = (&self.effects, &self.slot);
        let (as_i, as_j, as_j_start) = (&self.as_i_start, &self.as_j, &self.as_j_start);
        let (walls, g) = (&self.walls, self.gravity);
        let near_walls = &self.near_walls;
        let mut force = std::mem::take(&mut self.particles.force);
        let mut torque = std::mem::take(&mut self.particles.torque);
        let p = &self.particles;
        force
            .par_iter_mut()
            .zip(torque.par_iter_mut())
            .zip(self.wall_history.par_iter_mut())
            .enumerate()
            .for_each(|(k, ((f_out, t_out), wh))| {
                let mut f = g * p.mass[k];
                let mut tq = V3::zeros();
                // in ascending pair order (j-side pairs come first); branch-free: pairs apart
                // add Effect::NONE
                for &e in &as_j[as_j_start[k] as usize..as_j_start[k + 1] as usize] {
                    let e = e as usize;
                    let ef = &effects[e / CHUNK][slot[e] as usize];
                    f -= ef.force;
                    tq += ef.torque[1];
                }
                for e in as_i[k] as usize..as_i[k + 1] as usize {
                    let ef = &effects[e / CHUNK][slot[e] as usize];
                    f += ef.force;
                    tq += ef.torque[0];
                }
                *f_out = f;
                *t_out = tq;
                let near = near_walls[k];
                if near == 0 {
                    wh.clear();
                    return;
                }
                // this step's wall contacts, with their history (at most 8 per particle)
                let mut kept = [(0u32, 0u32, History::default()); 8];
                let mut m = 0;
                for (w, entry) in walls.iter().enumerate() {
                    if near & 1 << w.min(31) == 0 {
                        continue;
                    }
                    entry
                        .wall
                        .contacts(k, p.pos[k], p.radius[k], &mut |c: WallContact| {
                            let mut h = wh
                                .iter()
                                .find(|x| x.0 == w as u32 && x.1 == c.key)
                                .map_or(History::default(), |x| x.2);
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
                            f += ef.force;
                            tq += ef.torque[0];
                            if m < kept.len() {
                                kept[m] = (w as u32, c.key, h);
                                m += 1;
                            }
                        });
                }
                wh.clear();
                wh.extend_from_slice(&kept[..m]);
                *f_out = f;
                *t_out = tq;
            });
        self.particles.force = force;
        self.particles.torque = torque;
        self.stats.particles_s += t2.elapsed().as_secs_f64();
    }

    /// Particle–particle contacts now, with the largest and the mean overlap relative to the
    /// smaller radius (summed in fixed chunks: the same on any thread count).
    pub fn contact_stats(&self) -> ContactStats {
        let p = &self.particles;
        let parts: Vec<(usize, f64, f64)> = self
            .pairs
            .par_chunks(CHUNK)
            .map(|pairs| {
                pairs
                    .iter()
                    .filter_map(|&(i, j)| {
                        let (i, j) = (i as usize, j as usize);
                        let d = p.radius[i] + p.radius[j] - (p.pos[i] - p.pos[j]).norm();
                        (d > 0.0).then(|| d / p.radius[i].min(p.radius[j]))
                    })
                    .fold((0, 0.0, 0.0), |(n, m, s), d| (n + 1, f64::max(m, d), s + d))
            })
            .collect();
        let (contacts, max_overlap, sum) =
            parts.iter().fold((0, 0.0, 0.0), |(n, m, s), &(a, b, c)| {
                (n + a, f64::max(m, b), s + c)
            });
        ContactStats {
            contacts,
            max_overlap,
            mean_overlap: if contacts > 0 {
                sum / contacts as f64
            } else {
                0.0
            },
        }
    }

    /// Half a velocity kick with the current forces.
    fn kick(&mut self) {
        let h = 0.5 * self.dt;
        let p = &mut self.particles;
        p.vel
            .par_iter_mut()
            .zip(p.omega.par_iter_mut())
            .zip(p.force.par_iter().zip(p.torque.par_iter()))
            .zip(p.mass.par_iter().zip(p.inertia.par_iter()))
            .for_each(|(((v, w), (f, t)), (m, i))| {
                *v += f * (h / m);
                *w += t * (h / i);
            });
    }

    /// Heap bytes held by the particle arrays, the pair list with its history and scratch, and
    /// the wall-contact history (capacities, not lengths).
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        let p = &self.particles;
        let v3 = size_of::<V3>();
        p.id.capacity() * 4
            + p.kind.capacity()
            + (p.radius.capacity() + p.mass.capacity() + p.inertia.capacity()) * 8
            + (p.pos.capacity() + p.vel.capacity() + p.omega.capacity()) * v3
            + (p.force.capacity() + p.torque.capacity()) * v3
            + self.pairs.capacity() * size_of::<(u32, u32)>()
            + self.pair_history.capacity() * size_of::<History>()
            + self.slot.capacity() * 4
            + self.effects.capacity() * size_of::<Vec<Effect>>()
            + self
                .effects
                .iter()
                .map(|e| e.capacity() * size_of::<Effect>())
                .sum::<usize>()
            + self.as_j.capacity() * 4
            + (self.as_j_start.capacity() + self.as_i_start.capacity()) * 4
            + self.reference.capacity() * v3
            + self.near_walls.capacity() * 4
            + self.wall_history.capacity() * size_of::<Vec<(u32, u32, History)>>()
            + self
                .wall_history
                .iter()
                .map(|w| w.capacity() * size_of::<(u32, u32, History)>())
                .sum::<usize>()
    }

    /// Writes the complete dynamic state (particles, forces, pair list with histories, wall
    /// histories, mesh candidate lists, time): restored by [`System::restore`] over the same
    /// scene, the run continues bit-identically.
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn checkpoint(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        use crate::checkpoint::Writer;
        let mut o = Writer(w);
        o.tag(CHECKPOINT_TAG)?;
        let g = self.gravity;
        o.f64s(&[self.time, self.dt, self.skin, g.x, g.y, g.z])?;
        o.u64s(&[self.step, self.stats.rebuilds, u64::from(self.valid)])?;
        let p = &self.particles;
        o.u32s(&p.id)?;
        o.bytes(&p.kind)?;
        o.f64s(&p.radius)?;
        o.f64s(&p.mass)?;
        o.f64s(&p.inertia)?;
        for v in [
            &p.pos,
            &p.vel,
            &p.omega,
            &p.force,
            &p.torque,
            &self.reference,
        ] {
            o.v3s(v)?;
        }
        o.u32s(
            &self
                .pairs
                .iter()
                .flat_map(|&(i, j)| [i, j])
                .collect::<Vec<_>>(),
        )?;
        o.v3s(&self.pair_history.iter().map(|h| h.xi).collect::<Vec<_>>())?;
        o.u64s(&[self.wall_history.len() as u64])?;
        for wh in &self.wall_history {
            o.u32s(&wh.iter().flat_map(|x| [x.0, x.1]).collect::<Vec<_>>())?;
            o.v3s(&wh.iter().map(|x| x.2.xi).collect::<Vec<_>>())?;
        }
        for entry in &self.walls {
            if let Wall::Mesh(m) = &entry.wall {
                let (start, candidates, built) = m.candidate_state();
                o.u32s(start)?;
                o.u32s(candidates)?;
                o.f64s(&[built])?;
            }
        }
        Ok(())
    }

    /// A system with the state of a [`System::checkpoint`], over the scene's `walls` and
    /// `laws` (the ones it was written with).
    ///
    /// # Errors
    /// A message saying what does not match or is truncated.
    pub fn restore(
        r: &mut impl std::io::Read,
        walls: Vec<WallEntry>,
        laws: Laws,
    ) -> Result<Self, String> {
        use crate::checkpoint::Reader;
        let mut i = Reader(r);
        i.tag(CHECKPOINT_TAG)?;
        let [time, dt, skin, gx, gy, gz] = i.f64_array()?;
        let [step, rebuilds, valid] = i.u64_array()?;
        let particles = Particles {
            id: i.u32s()?,
            kind: i.bytes()?,
            radius: i.f64s()?,
            mass: i.f64s()?,
            inertia: i.f64s()?,
            pos: i.v3s()?,
            vel: i.v3s()?,
            omega: i.v3s()?,
            force: i.v3s()?,
            torque: i.v3s()?,
        };
        let n = particles.len();
        let same = |len: usize, what: &str| {
            if len == n {
                Ok(())
            } else {
                Err(format!(
                    "checkpoint: {what} has {len} entries for {n} particles"
                ))
            }
        };
        for (len, what) in [
            (particles.kind.len(), "kind"),
            (particles.radius.len(), "radius"),
            (particles.mass.len(), "mass"),
            (particles.inertia.len(), "inertia"),
            (particles.pos.len(), "position"),
            (particles.vel.len(), "velocity"),
            (particles.omega.len(), "angular velocity"),
            (particles.force.len(), "force"),
            (particles.torque.len(), "torque"),
        ] {
            same(len, what)?;
        }
        let reference = i.v3s()?;
        let flat = i.u32s()?;
        let pairs: Vec<(u32, u32)> = flat.chunks(2).map(|c| (c[0], c[1])).collect();
        let pair_history: Vec<History> = i.v3s()?.into_iter().map(|xi| History { xi }).collect();
        if pair_history.len() != pairs.len()
            || pairs
                .iter()
                .any(|&(a, b)| a as usize >= n || b as usize >= n)
        {
            return Err("checkpoint: the pair list does not match the particles".into());
        }
        let [count] = i.u64_array()?;
        same(count as usize, "wall history")?;
        let mut wall_history = Vec::with_capacity(n);
        for _ in 0..n {
            let keys = i.u32s()?;
            let xis = i.v3s()?;
            if keys.len() != 2 * xis.len() {
                return Err("checkpoint: a wall history is truncated".into());
            }
            wall_history.push(
                keys.chunks(2)
                    .zip(xis)
                    .map(|(k, xi)| (k[0], k[1], History { xi }))
                    .collect(),
            );
        }
        let mut walls = walls;
        for entry in &mut walls {
            if let Wall::Mesh(m) = &mut entry.wall {
                let start = i.u32s()?;
                let candidates = i.u32s()?;
                let [built] = i.f64_array()?;
                m.set_candidate_state(start, candidates, built, n)?;
            }
        }
        let mut s = Self {
            particles,
            walls,
            laws,
            gravity: V3::new(gx, gy, gz),
            dt,
            time,
            step,
            skin,
            stats: Stats {
                rebuilds,
                ..Stats::default()
            },
            pairs,
            pair_history,
            slot: Vec::new(),
            effects: Vec::new(),
            as_j_start: Vec::new(),
            as_j: Vec::new(),
            as_i_start: Vec::new(),
            wall_history,
            near_walls: vec![u32::MAX; n],
            reference,
            valid: valid != 0,
        };
        s.index_pairs();
        for w in &mut s.walls {
            w.wall.set_time(s.time);
        }
        if s.reference.len() == n {
            s.index_walls();
        }
        Ok(s)
    }

    /// One velocity-Verlet step of `dt`.
    pub fn advance(&mut self) {
        let t0 = std::time::Instant::now();
        self.kick();
        let dt = self.dt;
        let p = &mut self.particles;
        p.pos
            .par_iter_mut()
            .zip(p.vel.par_iter())
            .for_each(|(x, v)| *x += v * dt);
        self.time += dt;
        self.step += 1;
        self.stats.integrate_s += t0.elapsed().as_secs_f64();
        self.compute_forces();
        let t1 = std::time::Instant::now();
        self.kick();
        self.stats.integrate_s += t1.elapsed().as_secs_f64();
    }
}
