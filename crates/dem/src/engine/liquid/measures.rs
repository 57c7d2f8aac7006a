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
    /// bridges and all of its wall bridges [m³] (Fig. 11b); on a rank, its own particles'
    /// (a ghost's is its owner's: zero here).
    pub fn held(&self, p: &Particles) -> Vec<f64> {
        let own = |k: usize| self.is_own(p, k);
        let mut held: Vec<f64> = (0..p.len())
            .map(|k| {
                if own(k) {
                    self.film[p.id[k] as usize]
                } else {
                    0.0
                }
            })
            .collect();
        let mut index = Vec::new();
        p.index_of_ids(&mut index);
        for br in &self.bridges {
            for id in [br.key.0, br.key.1] {
                let k = index[id as usize];
                if own(k) {
                    held[k] += 0.5 * br.volume;
                }
            }
        }
        for br in &self.wall_bridges {
            held[index[br.key.0 as usize]] += br.volume;
        }
        held
    }

    /// The measures of `liquid.csv` over this liquid's own particles ([`LiquidSums`]): all of
    /// them in one process, a rank's own on a rank (whose sums over the ranks are the whole
    /// system's). Films in index order, then the bridges in list order, each adding its own
    /// particles' shares by its transfer ratio (TF_i of Eq. 17: what they would hold were it
    /// to rupture now), then the wall bridges; the bridges' forces at the positions of `p`
    /// (the step's that left them there), each weighted by its share of own particles.
    pub fn sums(&self, p: &Particles) -> LiquidSums {
        let kinds = self.wetting.angle.len();
        let mut s = LiquidSums {
            film: vec![0.0; kinds],
            with_bridges: vec![0.0; kinds],
            ..LiquidSums::default()
        };
        for k in (0..p.len()).filter(|&k| self.is_own(p, k)) {
            s.film[p.kind[k] as usize] += self.film[p.id[k] as usize];
        }
        s.with_bridges.clone_from(&s.film);
        let mut forces = Vec::new();
        let ruptured = if self.index.len() == p.len() {
            self.bridge_forces(p, self.bridges.len(), &mut forces, &mut Vec::new())
        } else {
            Vec::new()
        };
        let mut gone = ruptured.iter().peekable();
        for (k, br) in self.bridges.iter().enumerate() {
            let ends = self.ends[k].map(|e| e as usize);
            let own = ends.map(|e| self.is_own(p, e));
            let tf = self.transfer(p, k);
            let share = [tf, 1.0 - tf];
            let weight = 0.5 * (f64::from(u8::from(own[0])) + f64::from(u8::from(own[1])));
            for e in 0..2 {
                if own[e] {
                    let v = br.volume * share[e];
                    s.with_bridges[p.kind[ends[e]] as usize] += v;
                    s.in_bridges += v;
                }
            }
            s.bridges += weight;
            if let Some(f) = forces.get(k) {
                if gone.next_if_eq(&&(k as u32)).is_none() {
                    s.force_sum += weight * f.norm();
                    s.force_weight += weight;
                    s.force_max = s.force_max.max(f.norm());
                }
            }
        }
        let mut index = Vec::new();
        p.index_of_ids(&mut index);
        for br in &self.wall_bridges {
            let k = index[br.key.0 as usize];
            s.with_bridges[p.kind[k] as usize] += br.volume;
            s.in_bridges += br.volume;
            s.wall_bridges += 1.0;
        }
        s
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

/// What a liquid measures of its own particles ([`Liquid::sums`]), in sums that add over
/// ranks ([`LiquidSums::add`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LiquidSums {
    /// Films [m³], by species.
    pub film: Vec<f64>,
    /// Films and the particles' shares of their bridges (by TF_i) and their wall bridges
    /// [m³], by species.
    pub with_bridges: Vec<f64>,
    /// Liquid in bridges, particle–particle and particle–wall [m³] (on a rank, its own
    /// particles' shares).
    pub in_bridges: f64,
    /// Particle–particle bridges (one across ranks counts ½ on each).
    pub bridges: f64,
    /// Particle–wall bridges.
    pub wall_bridges: f64,
    /// The bridges' forces [N], weighted as `bridges`, their weight, and the largest.
    pub force_sum: f64,
    /// See `force_sum`.
    pub force_weight: f64,
    /// See `force_sum`.
    pub force_max: f64,
}

impl LiquidSums {
    /// All the liquid [m³].
    pub fn total(&self) -> f64 {
        self.film.iter().sum::<f64>() + self.in_bridges
    }

    /// The mean bridge force [N] (0 without bridges).
    pub fn mean_force(&self) -> f64 {
        if self.force_weight > 0.0 {
            self.force_sum / self.force_weight
        } else {
            0.0
        }
    }

    /// The numbers, for a message ([`LiquidSums::from_numbers`] reads them back).
    pub fn numbers(&self) -> Vec<f64> {
        let mut x = vec![self.film.len() as f64];
        x.extend_from_slice(&self.film);
        x.extend_from_slice(&self.with_bridges);
        x.extend_from_slice(&[
            self.in_bridges,
            self.bridges,
            self.wall_bridges,
            self.force_sum,
            self.force_weight,
            self.force_max,
        ]);
        x
    }

    /// The sums of [`LiquidSums::numbers`]; `None` if they are not such numbers.
    pub fn from_numbers(x: &[f64]) -> Option<Self> {
        let n = *x.first()? as usize;
        if x.len() != 1 + 2 * n + 6 {
            return None;
        }
        let r = &x[1 + 2 * n..];
        Some(Self {
            film: x[1..1 + n].to_vec(),
            with_bridges: x[1 + n..1 + 2 * n].to_vec(),
            in_bridges: r[0],
            bridges: r[1],
            wall_bridges: r[2],
            force_sum: r[3],
            force_weight: r[4],
            force_max: r[5],
        })
    }

    /// Adds `o` (another rank's): sums summed, the largest force the larger.
    pub fn add(&mut self, o: &Self) {
        for (a, b) in self.film.iter_mut().zip(&o.film) {
            *a += b;
        }
        for (a, b) in self.with_bridges.iter_mut().zip(&o.with_bridges) {
            *a += b;
        }
        self.in_bridges += o.in_bridges;
        self.bridges += o.bridges;
        self.wall_bridges += o.wall_bridges;
        self.force_sum += o.force_sum;
        self.force_weight += o.force_weight;
        self.force_max = self.force_max.max(o.force_max);
    }
}
