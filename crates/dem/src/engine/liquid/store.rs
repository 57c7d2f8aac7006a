//! The liquid's part of a checkpoint: films, bridges and wall bridges written, and restored
//! on the same particles (rupture distances and laws evaluated again: the same numbers).

use super::Liquid;
use crate::engine::particles::Particles;

impl Liquid {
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
    /// function of the same inputs). A rank's liquid keeps its part ([`Liquid::on_rank`]).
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
        let ranked = self.ranked.take();
        *self = Self::new(film, self.wetting.clone()).in_sector(self.sector);
        self.ranked = ranked;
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
}

/// Whether the pairs of a flat key list (a0, b0, a1, b1, …) ascend strictly.
fn sorted(flat: &[u32]) -> bool {
    let keys: Vec<(u32, u32)> = flat.chunks(2).map(|k| (k[0], k[1])).collect();
    keys.windows(2).all(|w| w[0] < w[1])
}
