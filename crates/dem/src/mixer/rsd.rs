//! The mixing index of the paper (§2.2): N random samples of about n particles each, their
//! number composition c_i (share of additive particles), the empirical variance
//! s² = (1/N) Σ (c_i − c̄)² (Eq. 3), RSD = s/c̄ (Eq. 4) and the random-mixture limit
//! RSD_r = √(c̄(1 − c̄) m_A/m_P)/c̄ (Eq. 5, m_A one additive particle's mass, m_P the mean
//! sample mass). A sample is the n particles nearest to a centre drawn uniformly among the
//! particles (so sample locations follow the bed); c̄ is the bed's additive share.

use crate::engine::particles::V3;
use crate::engine::sector::Sector;

/// A small, seeded pseudo-random generator (SplitMix64, Steele et al. 2014): enough for
/// sample locations and insertion; no dependency for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_f64() * n as f64) as usize % n.max(1)
    }
}

/// One evaluation of the mixing index.
#[derive(Debug, Clone, PartialEq)]
pub struct MixingIndex {
    /// Number composition of each sample.
    pub compositions: Vec<f64>,
    /// The bed's additive share c̄.
    pub mean: f64,
    /// RSD (Eq. 4).
    pub rsd: f64,
    /// RSD_r of the random mixture (Eq. 5).
    pub rsd_random: f64,
}

/// The mixing index of particles at `pos` with masses `mass`, `is_additive` telling the
/// species: `samples` samples of `per_sample` particles, locations from `rng`. In a periodic
/// `sector` a sample is taken as in the whole vessel: the particles whose nearest image
/// (themselves, or turned by ±α through a face) is nearest to the centre, so that a sample
/// near a face reaches across it.
pub fn mixing_index(
    (pos, sector): (&[V3], Option<&Sector>),
    mass: &[f64],
    is_additive: &[bool],
    samples: usize,
    per_sample: usize,
    rng: &mut SplitMix64,
) -> MixingIndex {
    let n = pos.len();
    let per = per_sample.min(n).max(1);
    let additive = is_additive.iter().filter(|a| **a).count();
    let mean = additive as f64 / n.max(1) as f64;
    let mut d2: Vec<(f64, usize)> = Vec::with_capacity(n);
    let mut compositions = Vec::with_capacity(samples);
    let mut sample_mass = 0.0;
    for _ in 0..samples {
        let centre = pos[rng.below(n)];
        d2.clear();
        let near = |p: &V3| match sector {
            Some(s) => (p - centre)
                .norm_squared()
                .min((s.turn(p) - centre).norm_squared())
                .min((s.turn_back(p) - centre).norm_squared()),
            None => (p - centre).norm_squared(),
        };
        d2.extend(pos.iter().enumerate().map(|(k, p)| (near(p), k)));
        d2.select_nth_unstable_by(per - 1, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let chosen = &d2[..per];
        let a = chosen.iter().filter(|(_, k)| is_additive[*k]).count();
        compositions.push(a as f64 / per as f64);
        sample_mass += chosen.iter().map(|(_, k)| mass[*k]).sum::<f64>();
    }
    let s2 = compositions.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / samples.max(1) as f64;
    let m_a = (0..n).find(|&k| is_additive[k]).map_or(0.0, |k| mass[k]);
    let m_p = sample_mass / samples.max(1) as f64;
    MixingIndex {
        compositions,
        mean,
        rsd: s2.sqrt() / mean,
        rsd_random: (mean * (1.0 - mean) * m_a / m_p).sqrt() / mean,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bed(k: usize) -> (Vec<V3>, Vec<f64>) {
        // a 20 × 20 × k lattice
        let mut pos = Vec::new();
        for z in 0..k {
            for y in 0..20 {
                for x in 0..20 {
                    pos.push(V3::new(x as f64, y as f64, z as f64));
                }
            }
        }
        let mass = vec![1.0; pos.len()];
        (pos, mass)
    }

    /// Fully segregated (additive on top, half the bed): pure samples, RSD = 1 exactly when
    /// no sample straddles the interface — which small samples far from it ensure mostly;
    /// all samples pure gives s = c̄ = ½.
    #[test]
    fn segregated_bed_has_rsd_one() {
        let (pos, mass) = bed(40);
        let additive: Vec<bool> = pos.iter().map(|p| p.z >= 20.0).collect();
        let mut rng = SplitMix64(7);
        let m = mixing_index((&pos, None), &mass, &additive, 16, 8, &mut rng);
        let pure = m
            .compositions
            .iter()
            .filter(|c| **c == 0.0 || **c == 1.0)
            .count();
        assert!(pure >= 12, "{:?}", m.compositions);
        assert!(m.rsd > 0.85 && m.rsd <= 1.0 + 1e-12, "RSD {}", m.rsd);
        assert_eq!(m.mean, 0.5);
    }

    /// A random mixture: E[s²] = c̄(1 − c̄)/n for number composition of n-particle samples,
    /// which Eq. 5 gives with equal masses (m_A/m_P = 1/n); over 400 samples the estimate is
    /// within 20 % (its relative standard error is √(2/400) ≈ 7 %).
    #[test]
    fn random_mixture_reaches_rsd_r() {
        let (pos, mass) = bed(40);
        let mut labels = SplitMix64(11);
        let additive: Vec<bool> = pos.iter().map(|_| labels.next_f64() < 0.5).collect();
        let mut rng = SplitMix64(3);
        let m = mixing_index((&pos, None), &mass, &additive, 400, 50, &mut rng);
        let expect = (m.mean * (1.0 - m.mean) / 50.0).sqrt() / m.mean;
        assert!((m.rsd_random / expect - 1.0).abs() < 1e-12);
        assert!(
            (m.rsd / m.rsd_random - 1.0).abs() < 0.2,
            "RSD {} vs RSD_r {}",
            m.rsd,
            m.rsd_random
        );
    }

    #[test]
    fn generator_is_uniform_enough_and_seeded() {
        let mut a = SplitMix64(1);
        let mut b = SplitMix64(1);
        let xs: Vec<f64> = (0..10000).map(|_| a.next_f64()).collect();
        assert!(xs
            .iter()
            .zip((0..10000).map(|_| b.next_f64()))
            .all(|(x, y)| *x == y));
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        // the mean of 10⁴ uniforms has standard deviation 0.0029
        assert!((mean - 0.5).abs() < 0.015, "{mean}");
    }
}
