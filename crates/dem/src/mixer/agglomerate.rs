//! Agglomerates (the paper's §4: heteroagglomerates of filler and additive behind the
//! blades): the particles joined by living particle–particle bridges.
//!
//! * **Components** of the bridge graph: in a pendular bed of a few wt % the graph
//!   percolates (one component holds nearly every particle), so connectivity alone does not
//!   separate agglomerates; the largest component's share says whether it does.
//! * **Bonded additive**: an additive (species 1) particle with at least one bridge to a
//!   filler (species 0) particle, the seed of a heteroagglomerate; its share of the additive,
//!   and the mean number of such bridges per additive particle.
//! * **Behind the blades**: in the blades' layer (below the blades' top), a particle's lag
//!   is the angle by which the nearest blade ahead of it has passed it, in the sense of
//!   rotation, in [0, 2π/n) for n blades; "behind" is the first third of that sector. The
//!   bonded share of the additive there is set against its share in the whole layer.
//! * **The gap at the wall**: the particles of the layer that reach beyond the blades' tip
//!   (centre distance from the axis plus radius; the paper sees the additive gather there,
//!   more at the higher contact angle): the additive's share of them by number, against its
//!   share of the whole layer.

use crate::engine::liquid::Bridge;
use crate::engine::particles::Particles;

/// The blades at the time of a state: their centre lines' azimuths in the lab [rad], the
/// sense of rotation, the height of their top and their tip radius [m].
#[derive(Debug, Clone, PartialEq)]
pub struct Blades {
    /// Azimuth of each blade's centre line [rad].
    pub azimuth: Vec<f64>,
    /// Whether they turn counter-clockwise seen from above (ω_z > 0).
    pub counter_clockwise: bool,
    /// Height of the blades' top above the floor [m].
    pub top: f64,
    /// The blades' tip radius [m].
    pub tip: f64,
}

/// The make-up of the bridges in one region of the bed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bonding {
    /// Additive particles in the region.
    pub additive: usize,
    /// The share of them with at least one bridge to a filler particle (`None`: no additive
    /// there).
    pub bonded_share: Option<f64>,
    /// Filler–additive bridges per additive particle (`None`: no additive there).
    pub cross_per_additive: Option<f64>,
}

/// The agglomerates of a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agglomerates {
    /// Components of the bridge graph with two or more particles.
    pub components: usize,
    /// Particles in the largest component (1 where no bridge joins any two).
    pub largest: usize,
    /// The whole bed.
    pub bed: Bonding,
    /// The blades' layer, and its part just behind the blades (when the blades are given).
    pub layer: Option<[Bonding; 2]>,
    /// The additive's share by number of the particles of the blades' layer, and of those
    /// reaching into its gap beyond the tip (`None` where it holds none), when the blades
    /// are given.
    pub additive_share: Option<[Option<f64>; 2]>,
}

/// The root of `k` in the union–find forest `parent`, halving the path on the way.
fn root(parent: &mut [usize], mut k: usize) -> usize {
    while parent[k] != k {
        parent[k] = parent[parent[k]];
        k = parent[k];
    }
    k
}

/// The agglomerates of particles `p` joined by `bridges` (a wet run's living ones; none for
/// a dry run, the baseline of the shares), and how the additive is bonded against `blades`.
pub fn agglomerates(p: &Particles, bridges: &[Bridge], blades: Option<&Blades>) -> Agglomerates {
    let n = p.len();
    let mut index = Vec::new();
    p.index_of_ids(&mut index);
    let mut parent: Vec<usize> = (0..n).collect();
    let mut cross = vec![0usize; n];
    for br in bridges {
        let (a, b) = (index[br.key.0 as usize], index[br.key.1 as usize]);
        if p.kind[a] != p.kind[b] {
            for k in [a, b] {
                cross[k] += usize::from(p.kind[k] == 1);
            }
        }
        let (a, b) = (root(&mut parent, a), root(&mut parent, b));
        parent[a.max(b)] = a.min(b);
    }
    let mut size = vec![0usize; n];
    for k in 0..n {
        size[root(&mut parent, k)] += 1;
    }
    let bonding = |keep: &dyn Fn(usize) -> bool| {
        let additive: Vec<usize> = (0..n).filter(|&k| p.kind[k] == 1 && keep(k)).collect();
        let m = additive.len() as f64;
        let some = |x: f64| (!additive.is_empty()).then_some(x / m);
        Bonding {
            additive: additive.len(),
            bonded_share: some(additive.iter().filter(|&&k| cross[k] > 0).count() as f64),
            cross_per_additive: some(additive.iter().map(|&k| cross[k]).sum::<usize>() as f64),
        }
    };
    let layer = blades.map(|b| {
        let sector = std::f64::consts::TAU / b.azimuth.len() as f64;
        let behind = |k: usize| {
            let phi = p.pos[k].y.atan2(p.pos[k].x);
            let lag = (b.azimuth.iter())
                .map(|&beta| {
                    let d = if b.counter_clockwise {
                        beta - phi
                    } else {
                        phi - beta
                    };
                    d.rem_euclid(std::f64::consts::TAU)
                })
                .fold(f64::INFINITY, f64::min);
            lag < sector / 3.0
        };
        let in_layer = |k: usize| p.pos[k].z <= b.top;
        [bonding(&in_layer), bonding(&|k| in_layer(k) && behind(k))]
    });
    let additive_share = blades.map(|b| {
        let share = |keep: &dyn Fn(usize) -> bool| {
            let all: Vec<usize> = (0..n).filter(|&k| keep(k)).collect();
            let additive = all.iter().filter(|&&k| p.kind[k] == 1).count();
            (!all.is_empty()).then(|| additive as f64 / all.len() as f64)
        };
        let in_layer = |k: usize| p.pos[k].z <= b.top;
        let in_gap = |k: usize| in_layer(k) && p.pos[k].x.hypot(p.pos[k].y) + p.radius[k] > b.tip;
        [share(&in_layer), share(&in_gap)]
    });
    Agglomerates {
        components: size.iter().filter(|&&s| s >= 2).count(),
        largest: size.iter().copied().max().unwrap_or(0),
        bed: bonding(&|_| true),
        layer,
        additive_share,
    }
}
