//! What the liquid measures of itself: the totals, each particle's and each species' liquid
//! (with and without their bridges), the bridges' forces, and the volumes its bridges formed
//! with.

use super::Liquid;
use crate::engine::particles::Particles;

impl Liquid {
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
    pub(super) fn note(&mut self, k: usize, v_star: f64) {
        let n = self.wetting.angle.len();
        if self.seen.is_empty() {
            self.seen = vec![[f64::INFINITY, f64::NEG_INFINITY]; n * n + n];
        }
        let r = &mut self.seen[k];
        *r = [r[0].min(v_star), r[1].max(v_star)];
    }
}
