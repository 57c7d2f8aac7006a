//! A system's complete dynamic state, written and restored bit for bit.

use super::{Laws, Stats, System, WallContacts, WallEntry};
use crate::engine::contact::History;
use crate::engine::particles::Particles;
use crate::engine::particles::V3;
use crate::engine::sector::Sector;
use crate::engine::walls::Wall;

/// The first bytes of a checkpoint of this format (changed with the format).
pub const CHECKPOINT_TAG: &[u8; 8] = b"MNSCKPT5";

/// A pair list as a checkpoint holds it: the pairs, their histories, their in-contact state.
type PairList = (Vec<(u32, u32)>, Vec<History>, Vec<bool>);

impl System {
    /// Writes the complete dynamic state (particles, forces, pair lists — direct and, in a
    /// sector, image pairs — with histories, the bridges' pulls and the in-contact state, wall histories with the bridges' pulls, mesh
    /// candidate lists, time): restored by
    /// [`System::restore`] over the same scene, the run continues bit-identically.
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn checkpoint(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        use crate::io::checkpoint::Writer;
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
        for (pairs, hist, chunks) in [
            (&self.pairs, &self.pair_history, &self.chunks),
            (&self.image_pairs, &self.image_history, &self.image_chunks),
        ] {
            o.u32s(&pairs.iter().flat_map(|&(i, j)| [i, j]).collect::<Vec<_>>())?;
            o.v3s(&hist.iter().map(|h| h.xi).collect::<Vec<_>>())?;
            o.f64s(&hist.iter().map(|h| h.adhesion).collect::<Vec<_>>())?;
            let on = System::in_contact(chunks, pairs.len());
            o.bytes(&on.into_iter().map(u8::from).collect::<Vec<_>>())?;
        }
        o.u64s(&[self.wall_history.len() as u64])?;
        for wh in &self.wall_history {
            let c = &wh.contacts;
            o.u32s(&c.iter().flat_map(|x| [x.0, x.1]).collect::<Vec<_>>())?;
            o.v3s(&c.iter().map(|x| x.2.xi).collect::<Vec<_>>())?;
            o.u32s(&wh.pulls.iter().map(|x| x.0).collect::<Vec<_>>())?;
            o.f64s(&wh.pulls.iter().map(|x| x.1).collect::<Vec<_>>())?;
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

    /// A system with the state of a [`System::checkpoint`], over the scene's `walls`, `laws`
    /// and periodic `sector` (the ones it was written with).
    ///
    /// # Errors
    /// A message saying what does not match or is truncated.
    pub fn restore(
        r: &mut impl std::io::Read,
        walls: Vec<WallEntry>,
        laws: Laws,
        sector: Option<Sector>,
    ) -> crate::Result<Self> {
        use crate::io::checkpoint::Reader;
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
        particles.check().map_err(|e| format!("checkpoint: {e}"))?;
        let n = particles.len();
        let reference = i.v3s()?;
        let mut list = || -> crate::Result<PairList> {
            let flat = i.u32s()?;
            let pairs: Vec<(u32, u32)> = flat.chunks(2).map(|c| (c[0], c[1])).collect();
            let (xi, adhesion) = (i.v3s()?, i.f64s()?);
            let history: Vec<History> = (xi.iter().zip(&adhesion))
                .map(|(&xi, &adhesion)| History { xi, adhesion })
                .collect();
            let in_contact: Vec<bool> = i.bytes()?.into_iter().map(|b| b != 0).collect();
            if history.len() != pairs.len()
                || adhesion.len() != pairs.len()
                || in_contact.len() != pairs.len()
                || pairs
                    .iter()
                    .any(|&(a, b)| a as usize >= n || b as usize >= n)
            {
                return Err("checkpoint: a pair list does not match the particles".into());
            }
            Ok((pairs, history, in_contact))
        };
        let (pairs, pair_history, in_contact) = list()?;
        let (image_pairs, image_history, image_in_contact) = list()?;
        if sector.is_none() && !image_pairs.is_empty() {
            return Err(
                "checkpoint: it holds image pairs of a periodic sector, and this \
                        scene is the whole vessel"
                    .into(),
            );
        }
        let [count] = i.u64_array()?;
        if count as usize != n {
            return Err(format!(
                "checkpoint: the wall history has {count} entries for {n} particles"
            )
            .into());
        }
        let mut wall_history = Vec::with_capacity(n);
        for _ in 0..n {
            let keys = i.u32s()?;
            let xis = i.v3s()?;
            let (pulled, pulls) = (i.u32s()?, i.f64s()?);
            if keys.len() != 2 * xis.len() || pulled.len() != pulls.len() {
                return Err("checkpoint: a wall history is truncated".into());
            }
            let contacts = keys
                .chunks(2)
                .zip(xis)
                .map(|(k, xi)| {
                    let h = History {
                        xi,
                        ..History::default()
                    };
                    (k[0], k[1], h)
                })
                .collect();
            let pulls = pulled.into_iter().zip(pulls).collect();
            wall_history.push(WallContacts { contacts, pulls });
        }
        let mesh_turns = super::rebuild::mesh_turns(&walls, sector.as_ref())?;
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
            chunks: super::rebuild::chunks_of(&in_contact),
            sector,
            mesh_turns,
            image_pairs,
            image_history,
            image_chunks: super::rebuild::chunks_of(&image_in_contact),
            wall_history,
            wall_events: Vec::new(),
            wall_scratch: Vec::new(),
            drive: Vec::new(),
            wall_pulls: Vec::new(),
            near_walls: vec![u32::MAX; n],
            reference,
            valid: valid != 0,
            owned: n,
            adopted: None,
        };
        for w in &mut s.walls {
            w.wall.set_time(s.time);
        }
        if s.reference.len() == n {
            s.index_walls();
        }
        Ok(s)
    }
}
