//! The simulated system and its time step: velocity Verlet for translation and rotation,
//! forces from the composed contact law over the Verlet pair list and the walls.
//!
//! **Deterministic in parallel**: the pair list is cut into chunks of a fixed size; each chunk
//! detects its contacts and evaluates their law (four contacts per SIMD group, each contact
//! independently) into the chunk's compact contact list. Then contiguous blocks of particles
//! take, from those lists in ascending pair order, the contacts of their particles, and add
//! their wall contacts. Every particle adds its contacts in ascending pair order whatever the
//! blocks, so no floating-point sum depends on the schedule: 1 and 2 threads give
//! bit-identical trajectories.
//!
//! Per step the phases are timed ([`Stats`]): rebuilds (Morton re-sort, cell search, history
//! carried over, mesh candidates), the pair loop, the per-particle sums with the walls, and
//! the velocity-Verlet updates.

use crate::contact::{lane3, pack3, unpack3, Body, ContactLaw, Effect, History, Kinematics, Lanes};
use crate::material::{Interaction, Material, PairConstants};
use crate::neighbor::Grid;
use crate::particles::{Particles, V3};
use crate::walls::{Wall, WallContact};
use rayon::prelude::*;
use simba::simd::SimdValue;

/// The contact laws of every pair of particle kinds and of every kind with every wall
/// material.
#[derive(Debug, Clone, PartialEq)]
pub struct Laws {
    kinds: usize,
    /// Per pair of kinds (row-major), the index of its law in `distinct`.
    particle: Vec<u32>,
    /// The distinct particle–particle laws, and each of them in every lane.
    distinct: Vec<ContactLaw>,
    splat: Vec<ContactLaw<Lanes>>,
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
        let mut distinct: Vec<ContactLaw> = Vec::new();
        let particle = table(kinds, kinds, pp)
            .into_iter()
            .map(|law| {
                let k = distinct.iter().position(|d| *d == law).unwrap_or_else(|| {
                    distinct.push(law);
                    distinct.len() - 1
                });
                k as u32
            })
            .collect();
        Self {
            kinds: kinds.len(),
            particle,
            splat: distinct.iter().map(ContactLaw::splat).collect(),
            distinct,
            wall: table(kinds, walls, pw),
        }
    }

    /// The index in `distinct` of the law between particle kinds `a` and `b`.
    fn pair_index(&self, a: u8, b: u8) -> usize {
        self.particle[a as usize * self.kinds + b as usize] as usize
    }

    /// The law between particle kinds `a` and `b`.
    pub fn pair(&self, a: u8, b: u8) -> &ContactLaw {
        &self.distinct[self.pair_index(a, b)]
    }

    /// The laws between particle kinds `a[l]` and `b[l]`, lane by lane (most groups have one
    /// law in all their lanes, which is then taken whole).
    #[inline]
    pub fn pairs(&self, a: [u8; 4], b: [u8; 4]) -> ContactLaw<Lanes> {
        let id: [usize; 4] = std::array::from_fn(|l| self.pair_index(a[l], b[l]));
        if id.iter().all(|&k| k == id[0]) {
            self.splat[id[0]]
        } else {
            ContactLaw::gather(id.map(|k| &self.distinct[k]))
        }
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
    /// Wall time in the velocity-Verlet updates, with the check of displacements since the
    /// last rebuild [s].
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
    /// The contacts of each chunk of [`CHUNK`] pairs.
    chunks: Vec<ChunkContacts>,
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

/// The particles per thread of a per-particle pass (at least 1): these passes stream memory,
/// so each thread takes one contiguous share, the same share in every pass (rayon's caller
/// takes the first), rather than many small tasks.
fn share(n: usize) -> usize {
    n.div_ceil(rayon::current_num_threads()).max(1)
}

/// Four particles as the lanes of one contact body.
#[inline(always)]
fn bodies(p: &Particles, k: [usize; 4]) -> Body<Lanes> {
    let [a, b, c, d] = k;
    let s = |x: &[f64]| Lanes::from([x[a], x[b], x[c], x[d]]);
    let v = |x: &[V3]| pack3(k.map(|k| &x[k]));
    Body {
        pos: v(&p.pos),
        vel: v(&p.vel),
        omega: v(&p.omega),
        radius: s(&p.radius),
        mass: s(&p.mass),
    }
}

/// The contacts of one chunk of [`CHUNK`] pairs.
#[derive(Debug, Clone, Default)]
struct ChunkContacts {
    /// The pairs in contact at the last evaluation (indices within the chunk, ascending):
    /// only these may hold history, which is reset when a pair comes apart.
    touching: Vec<u16>,
    /// This step's contacts in pair order: the pair (i, j) and its effect (compact: only
    /// contacts are stored, so that they stay in cache).
    pairs: Vec<(u32, u32)>,
    effects: Vec<Effect>,
    /// This step's contacts that came with no history (new ones, and any whose history is
    /// still zero), in pair order.
    fresh: Vec<(u32, u32)>,
}

impl ChunkContacts {
    /// Detects the contacts among `pairs` (with their histories `hist`) and evaluates their
    /// laws over a step `dt` [s].
    fn evaluate(
        &mut self,
        p: &Particles,
        laws: &Laws,
        dt: f64,
        pairs: &[(u32, u32)],
        hist: &mut [History],
    ) {
        // detection first, compacting the contacts without a branch per pair (a branch on the
        // outcome would be mispredicted at every other pair); then the law over the contacts
        let mut on_list = [0u16; CHUNK];
        let mut m = 0;
        for (b, word) in pairs.chunks(64).enumerate() {
            // one bit per pair of the word, then the set bits in order
            let mut bits = 0u64;
            for (e, &(i, j)) in word.iter().enumerate() {
                let (i, j) = (i as usize, j as usize);
                let reach = p.radius[i] + p.radius[j];
                let d2 = (p.pos[i] - p.pos[j]).norm_squared();
                bits |= u64::from((d2 < reach * reach) & (d2 > 0.0)) << e;
            }
            while bits != 0 {
                on_list[m] = (64 * b) as u16 + bits.trailing_zeros() as u16;
                m += 1;
                bits &= bits - 1;
            }
        }
        let on = &on_list[..m];
        // pairs in contact before and not now lose their history (one merge of the two
        // ascending lists: nearly every contact persists, so its branches are predicted)
        let touching = &mut self.touching;
        let mut a = 0;
        for &e in on {
            while a < touching.len() && touching[a] < e {
                hist[touching[a] as usize] = History::default();
                a += 1;
            }
            a += usize::from(a < touching.len() && touching[a] == e);
        }
        for &e in &touching[a..] {
            hist[e as usize] = History::default();
        }
        touching.clear();
        touching.extend_from_slice(on);
        // the law four contacts at a time (a short last group repeats its last contact in the
        // spare lanes, whose results are dropped)
        self.pairs.clear();
        self.effects.clear();
        self.fresh.clear();
        let zero = History::default();
        self.fresh.extend(
            on.iter()
                .filter(|&&e| hist[e as usize] == zero)
                .map(|&e| pairs[e as usize]),
        );
        for group in on.chunks(4) {
            let e: [usize; 4] = std::array::from_fn(|l| group[l.min(group.len() - 1)] as usize);
            let i = e.map(|e| pairs[e].0 as usize);
            let j = e.map(|e| pairs[e].1 as usize);
            let k = Kinematics::between(&bodies(p, i), &bodies(p, j));
            let law = laws.pairs(i.map(|i| p.kind[i]), j.map(|j| p.kind[j]));
            let mut h = History {
                xi: pack3(e.map(|e| &hist[e].xi)),
            };
            let ef = law.evaluate(&k, &mut h, Lanes::splat(dt));
            let (xi, f) = (unpack3(&h.xi), unpack3(&ef.force));
            let (t_i, t_j) = (unpack3(&ef.torque[0]), unpack3(&ef.torque[1]));
            for (l, &e) in e.iter().enumerate().take(group.len()) {
                hist[e].xi = lane3(&xi, l);
                self.pairs.push(pairs[e]);
                self.effects.push(Effect {
                    force: lane3(&f, l),
                    torque: [lane3(&t_i, l), lane3(&t_j, l)],
                });
            }
        }
    }
}

/// Adds to the forces `f` [N] and torques `t` [N m] of particles `s..s + f.len()` their
/// contacts from `chunks`.
///
/// The block takes the contacts where one of its particles is j, then i, from the contact
/// lists in ascending pair order (every contact of a particle as j precedes those as i, since
/// j > i and the list is sorted by i), so each particle adds its contacts in ascending pair
/// order, whatever the blocks.
fn add_contacts(chunks: &[ChunkContacts], s: usize, f: &mut [V3], t: &mut [V3]) {
    let e = s + f.len();
    for c in chunks {
        for (&(i, j), x) in c.pairs.iter().zip(&c.effects) {
            let (i, j) = (i as usize, j as usize);
            if i >= e {
                return;
            }
            if (s..e).contains(&j) {
                f[j - s] -= x.force;
                t[j - s] += x.torque[1];
            }
            if i >= s {
                f[i - s] += x.force;
                t[i - s] += x.torque[0];
            }
        }
    }
}

/// Adds to the force `f` [N] and torque `t` [N m] of particle `k` its contacts with the walls
/// of mask `near` (bit w for wall w), over a step `dt` [s]; `wh` holds the contacts' histories
/// (wall, contact key, history) and is replaced by this step's, every one of them (`last` is
/// scratch that keeps its capacity, so that steady steps do not allocate).
#[allow(clippy::too_many_arguments)]
fn add_wall_contacts(
    p: &Particles,
    k: usize,
    walls: &[WallEntry],
    near: u32,
    laws: &Laws,
    dt: f64,
    wh: &mut Vec<(u32, u32, History)>,
    last: &mut Vec<(u32, u32, History)>,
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
                let mut h = last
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
                *f += ef.force;
                *t += ef.torque[0];
                wh.push((w as u32, c.key, h));
            });
    }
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
            chunks: Vec::new(),
            wall_history: vec![Vec::new(); n],
            near_walls: vec![u32::MAX; n],
            reference: Vec::new(),
            valid: false,
        };
        s.compute_forces(true);
        s
    }

    /// Rebuilds the pair list if some particle has `moved` skin/2 since the last build (or
    /// there is none): re-sorts particles by cell, and carries contact history over.
    fn maybe_rebuild(&mut self, moved: bool) {
        let n = self.particles.len();
        let still_valid = self.valid && self.reference.len() == n && !moved;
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
        // the old pairs index the particles in the order before `perm`: their history moves to
        // the same pairs in the new order (both lists sorted, merged in one pass)
        let new_pairs = grid.pairs(&p.pos, &p.radius, self.skin);
        let mut inv = vec![0u32; perm.len()];
        for (k, &o) in perm.iter().enumerate() {
            inv[o] = k as u32;
        }
        let mut old: Vec<((u32, u32), History)> = self
            .pairs
            .par_iter()
            .zip(self.pair_history.par_iter())
            .filter(|(_, h)| **h != History::default())
            .map(|(&(i, j), h)| {
                let (a, b) = (inv[i as usize], inv[j as usize]);
                ((a.min(b), a.max(b)), *h)
            })
            .collect();
        old.par_sort_unstable_by_key(|e| e.0);
        self.pair_history = vec![History::default(); new_pairs.len()];
        self.pair_history
            .par_chunks_mut(CHUNK)
            .zip(new_pairs.par_chunks(CHUNK))
            .for_each(|(hist, pairs)| {
                let mut a = old.partition_point(|e| e.0 < pairs[0]);
                for (h, pair) in hist.iter_mut().zip(pairs) {
                    while a < old.len() && old[a].0 < *pair {
                        a += 1;
                    }
                    if a < old.len() && old[a].0 == *pair {
                        *h = old[a].1;
                    }
                }
            });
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

    /// The per-chunk contact lists (a pair with history was in contact, so that its history is
    /// reset if it is apart at the next step).
    fn index_pairs(&mut self) {
        self.chunks = self
            .pair_history
            .par_chunks(CHUNK)
            .map(|h| ChunkContacts {
                touching: (0..h.len() as u16)
                    .filter(|&e| h[e as usize] != History::default())
                    .collect(),
                ..ChunkContacts::default()
            })
            .collect();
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

    /// Evaluates every force and torque at the current state, after a rebuild if some
    /// particle has `moved` skin/2 since the last.
    fn compute_forces(&mut self, moved: bool) {
        for w in &mut self.walls {
            w.wall.set_time(self.time);
        }
        let t0 = std::time::Instant::now();
        self.maybe_rebuild(moved);
        let t1 = std::time::Instant::now();
        self.stats.rebuild_s += (t1 - t0).as_secs_f64();
        let p = &self.particles;
        let laws = &self.laws;
        let dt = self.dt;
        // one pass over the pairs, in fixed chunks (each a task of its own: the chunks' costs
        // differ, 35-80 us, and rayon's default split leaves too few tasks to balance them)
        self.chunks
            .par_iter_mut()
            .zip(self.pairs.par_chunks(CHUNK))
            .zip(self.pair_history.par_chunks_mut(CHUNK))
            .with_max_len(1)
            .for_each(|((c, pairs), hist)| c.evaluate(p, laws, dt, pairs, hist));
        let t2 = std::time::Instant::now();
        self.stats.pairs_s += (t2 - t1).as_secs_f64();
        let chunks = &self.chunks;
        let (walls, g) = (&self.walls, self.gravity);
        let near_walls = &self.near_walls;
        let mut force = std::mem::take(&mut self.particles.force);
        let mut torque = std::mem::take(&mut self.particles.torque);
        let p = &self.particles;
        // particles in contiguous blocks, one per thread (see `add_contacts`)
        let per = share(p.len());
        force
            .par_chunks_mut(per)
            .zip(torque.par_chunks_mut(per))
            .zip(self.wall_history.par_chunks_mut(per))
            .enumerate()
            .for_each(|(b, ((f, t), wh))| {
                let s = b * per;
                for (k, (f, t)) in f.iter_mut().zip(t.iter_mut()).enumerate() {
                    *f = g * p.mass[s + k];
                    *t = V3::zeros();
                }
                add_contacts(chunks, s, f, t);
                let mut last = Vec::new();
                for (o, ((f, t), wh)) in f.iter_mut().zip(t).zip(wh).enumerate() {
                    let k = s + o;
                    if near_walls[k] == 0 {
                        wh.clear();
                    } else {
                        let near = near_walls[k];
                        add_wall_contacts(p, k, walls, near, laws, dt, wh, &mut last, f, t);
                    }
                }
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
        let per = share(self.particles.len());
        let p = &mut self.particles;
        p.vel
            .par_iter_mut()
            .zip(p.omega.par_iter_mut())
            .zip(p.force.par_iter().zip(p.torque.par_iter()))
            .zip(p.mass.par_iter().zip(p.inertia.par_iter()))
            .with_min_len(per)
            .for_each(|(((v, w), (f, t)), (m, i))| {
                *v += f * (h / m);
                *w += t * (h / i);
            });
    }

    /// Moves the particles over the step at their velocities; whether some particle is now
    /// skin/2 or more from its position at the last rebuild (always, without one).
    fn drift(&mut self) -> bool {
        let (dt, half2) = (self.dt, 0.25 * self.skin * self.skin);
        let per = share(self.particles.len());
        let p = &mut self.particles;
        if self.reference.len() != p.len() {
            p.pos
                .par_iter_mut()
                .zip(p.vel.par_iter())
                .with_min_len(per)
                .for_each(|(x, v)| *x += v * dt);
            return true;
        }
        p.pos
            .par_iter_mut()
            .zip(p.vel.par_iter().zip(self.reference.par_iter()))
            .with_min_len(per)
            .map(|(x, (v, x0))| {
                *x += v * dt;
                (*x - x0).norm_squared() >= half2
            })
            .reduce(|| false, |a, b| a | b)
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
            + self.chunks.capacity() * size_of::<ChunkContacts>()
            + self
                .chunks
                .iter()
                .map(|c| {
                    c.touching.capacity() * 2
                        + c.pairs.capacity() * size_of::<(u32, u32)>()
                        + c.effects.capacity() * size_of::<Effect>()
                        + c.fresh.capacity() * size_of::<(u32, u32)>()
                })
                .sum::<usize>()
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
            chunks: Vec::new(),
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
        self.advance_with(|_, _| {});
    }

    /// One velocity-Verlet step of `dt` with forces beyond contact: after the contact forces,
    /// `extra` gets the particles (to add to `force`) and this step's [`Touching`] pairs,
    /// before the second half kick. [`System::advance`] is this with nothing added (bit for
    /// bit the same trajectory).
    pub fn advance_with(&mut self, extra: impl FnOnce(&mut Particles, &Touching)) {
        let t0 = std::time::Instant::now();
        self.kick();
        let dt = self.dt;
        let moved = self.drift();
        self.time += dt;
        self.step += 1;
        self.stats.integrate_s += t0.elapsed().as_secs_f64();
        let rebuilds = self.stats.rebuilds;
        self.compute_forces(moved);
        let touching = Touching {
            chunks: self.chunks.iter().map(|c| c.pairs.as_slice()).collect(),
            fresh: self.chunks.iter().map(|c| c.fresh.as_slice()).collect(),
            reordered: self.stats.rebuilds != rebuilds,
            walls: &self.walls,
            wall_contacts: &self.wall_history,
        };
        extra(&mut self.particles, &touching);
        let t1 = std::time::Instant::now();
        self.kick();
        self.stats.integrate_s += t1.elapsed().as_secs_f64();
    }
}

/// What touches in this step (physical radii overlapping), as the contact loops found it:
/// particle pairs, and particles with walls.
#[derive(Debug, Clone, Default)]
pub struct Touching<'a> {
    /// The touching pairs (i, j) of particle indices, i < j, in chunks: in ascending order
    /// within and across chunks (each chunk can be scanned on its own thread).
    pub chunks: Vec<&'a [(u32, u32)]>,
    /// Of those, the pairs that came into this step with no contact history: the ones that
    /// were apart in the last step (and any whose history is still exactly zero). A function
    /// of the checkpointed state, so the same after a resume.
    pub fresh: Vec<&'a [(u32, u32)]>,
    /// Whether the particles were re-sorted (their indices changed) in this step.
    pub reordered: bool,
    /// The walls, at this step's positions.
    pub walls: &'a [WallEntry],
    /// This step's wall contacts of each particle (by index): (wall, contact key, history).
    wall_contacts: &'a [Vec<(u32, u32, History)>],
}

impl<'a> Touching<'a> {
    /// Touching particle pairs alone (no walls), all of them fresh, with the particles not
    /// re-sorted.
    pub fn pairs(chunks: Vec<&'a [(u32, u32)]>) -> Self {
        Self {
            fresh: chunks.clone(),
            chunks,
            ..Self::default()
        }
    }

    /// The walls particle `k` (an index) touches in this step, each once, in ascending order.
    pub fn walls_of(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let c = self.wall_contacts.get(k).map_or(&[][..], |c| c.as_slice());
        // a particle's contacts are listed wall by wall: keep the first of each run
        c.iter()
            .enumerate()
            .filter(move |(e, x)| *e == 0 || c[e - 1].0 != x.0)
            .map(|(_, x)| x.0 as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two kinds of different materials: each lane of [`Laws::pairs`] holds the constants of
    /// its own pair of kinds, whether the lanes share one law (taken whole) or not (gathered).
    /// The expected E* = 1/((1 − ν_a²)/E_a + (1 − ν_b²)/E_b) and β = ln e/√(ln² e + π²) come
    /// from their definitions (relative tolerance 1e-14: a few roundings of the same formula
    /// written in another order).
    #[test]
    fn lanes_take_the_law_of_their_pair_of_kinds() {
        let mats = [
            Material::from_shear(2.16e8, 0.25, 2500.0),
            Material::from_shear(8e10, 0.3, 7800.0),
        ];
        let e = |a: usize, b: usize| 0.5 + 0.1 * (a + b) as f64;
        let x = |a: usize, b: usize| Interaction {
            restitution: e(a, b),
            friction: 0.5,
            rolling_friction: 0.005,
        };
        let laws = Laws::hertz_mindlin(&mats, &mats[1..], x, |a, _| x(a, a));
        assert_eq!(laws.distinct.len(), 3, "(0,0), (0,1) = (1,0), (1,1)");
        let e_star = |a: usize, b: usize| {
            let c = |m: &Material| (1.0 - m.poisson_ratio.powi(2)) / m.youngs_modulus;
            1.0 / (c(&mats[a]) + c(&mats[b]))
        };
        let beta = |a: usize, b: usize| {
            let l = e(a, b).ln();
            l / (l * l + std::f64::consts::PI.powi(2)).sqrt()
        };
        let close = |got: f64, want: f64| (got / want - 1.0).abs() < 1e-14;
        for (a, b) in [
            ([0u8, 1, 1, 0], [0u8, 0, 1, 1]),
            ([1; 4], [1; 4]),
            ([0; 4], [1; 4]),
        ] {
            let c = laws.pairs(a, b).constants;
            let (got_e, got_b) = (c.e_star.into_arr(), c.beta.into_arr());
            for l in 0..4 {
                let (i, j) = (a[l] as usize, b[l] as usize);
                assert!(
                    close(got_e[l], e_star(i, j)),
                    "E*, lane {l} of {a:?} with {b:?}"
                );
                assert!(
                    close(got_b[l], beta(i, j)),
                    "beta, lane {l} of {a:?} with {b:?}"
                );
            }
        }
        assert_ne!(laws.pair(0, 0), laws.pair(1, 1));
        assert_eq!(laws.pair(0, 1), laws.pair(1, 0));
    }
}
