//! Neighbour search: a cell grid (cell size 2 r_max + skin) that yields the Verlet pair list
//! of all pairs closer than r_i + r_j + skin, and the cell order used to re-sort particles
//! for memory locality (Morton order of the cells: neighbouring cells are mostly close in
//! the order, so a contact's two particles are mostly close in memory). The list stays valid
//! until some particle has moved skin/2. In a periodic sector, the image pairs through its
//! faces ([`image_pairs`]).

use crate::engine::particles::V3;
use crate::engine::sector::Sector;

/// A cell grid over the particles' bounding box.
pub struct Grid {
    origin: V3,
    size: f64,
    dims: [usize; 3],
}

impl Grid {
    /// A grid for positions `pos` with cell size `size` [m].
    pub fn new(pos: &[V3], size: f64) -> Self {
        let mut lo = V3::repeat(f64::INFINITY);
        let mut hi = V3::repeat(f64::NEG_INFINITY);
        for p in pos {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if pos.is_empty() {
            (lo, hi) = (V3::zeros(), V3::zeros());
        }
        let dims = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / size).floor() as usize + 1).max(1));
        Self {
            origin: lo,
            size,
            dims,
        }
    }

    fn coords(&self, p: &V3) -> [usize; 3] {
        [0, 1, 2].map(|k| (((p[k] - self.origin[k]) / self.size) as usize).min(self.dims[k] - 1))
    }

    /// The linear cell index of a position.
    pub fn cell(&self, p: &V3) -> usize {
        let c = self.coords(p);
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// The sort key of a position: the Morton code (bits of the three cell coordinates
    /// interleaved), so that sorting by it keeps each cell's particles together.
    pub fn order(&self, p: &V3) -> u64 {
        /// Spreads the low 21 bits of `v` to every third bit.
        fn spread(v: usize) -> u64 {
            let mut x = v as u64 & 0x1f_ffff;
            x = (x | x << 32) & 0x1f_0000_0000_ffff;
            x = (x | x << 16) & 0x1f_0000_ff00_00ff;
            x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
            x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
            (x | x << 2) & 0x1249_2492_4924_9249
        }
        let c = self.coords(p);
        spread(c[0]) | spread(c[1]) << 1 | spread(c[2]) << 2
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// Whether the grid has no cells (never: at least one).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// All pairs (i < j) with |x_i − x_j| < r_i + r_j + skin, in ascending (i, j), for
    /// particles in any order.
    ///
    /// The particles are binned by cell in row-major order (a counting sort), with their
    /// positions and radii copied in that order: the three cells x − 1, x, x + 1 of a row are
    /// then one contiguous run, so each particle scans 9 runs of the packed copy, without a
    /// branch per candidate (partners of larger index are compacted), and sorts its few
    /// partners. Particles are searched in parallel in fixed blocks and the blocks concatenated
    /// in order, so the result does not depend on the thread count.
    pub fn pairs(&self, pos: &[V3], radius: &[f64], skin: f64) -> Vec<(u32, u32)> {
        use rayon::prelude::*;
        const BLOCK: usize = 1024;
        let n = pos.len();
        let cell: Vec<usize> = pos.par_iter().map(|x| self.cell(x)).collect();
        let mut start = vec![0u32; self.len() + 1];
        for &c in &cell {
            start[c + 1] += 1;
        }
        for c in 0..self.len() {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut packed = vec![[0.0f64; 4]; n];
        let mut ids = vec![0u32; n];
        for (k, &c) in cell.iter().enumerate() {
            let q = fill[c] as usize;
            packed[q] = [pos[k].x, pos[k].y, pos[k].z, radius[k]];
            ids[q] = k as u32;
            fill[c] += 1;
        }
        let [nx, ny, nz] = self.dims;
        let (start, packed, ids) = (&start, &packed, &ids);
        let blocks: Vec<Vec<(u32, u32)>> = (0..n.div_ceil(BLOCK))
            .into_par_iter()
            .map(|b| {
                let mut found = Vec::new();
                let mut near: Vec<u32> = Vec::new();
                let mut runs = [(0usize, 0usize); 9];
                for i in b * BLOCK..(b * BLOCK + BLOCK).min(n) {
                    let [cx, cy, cz] = self.coords(&pos[i]);
                    let (x0, x1) = (cx.saturating_sub(1), (cx + 1).min(nx - 1));
                    let mut count = 0;
                    let mut total = 0;
                    for z in cz.saturating_sub(1)..=(cz + 1).min(nz - 1) {
                        for y in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                            let row = (z * ny + y) * nx;
                            let run = (start[row + x0] as usize, start[row + x1 + 1] as usize);
                            total += run.1 - run.0;
                            runs[count] = run;
                            count += 1;
                        }
                    }
                    if near.len() < total {
                        near.resize(total, 0);
                    }
                    let [px, py, pz] = [pos[i].x, pos[i].y, pos[i].z];
                    let r_i = radius[i] + skin;
                    let mut m = 0;
                    for &(a, e) in &runs[..count] {
                        for (c, &j) in packed[a..e].iter().zip(&ids[a..e]) {
                            let (dx, dy, dz) = (c[0] - px, c[1] - py, c[2] - pz);
                            let cut = r_i + c[3];
                            near[m] = j;
                            m += usize::from(
                                (j as usize > i) & (dx * dx + dy * dy + dz * dz < cut * cut),
                            );
                        }
                    }
                    let near = &mut near[..m];
                    near.sort_unstable();
                    found.extend(near.iter().map(|&j| (i as u32, j)));
                }
                found
            })
            .collect();
        blocks.concat()
    }
}

/// The image pairs of a periodic sector: every (i, j) with |x_i − R(α)x_j| < r_i + r_j + skin
/// (i and the image of j turned by +α), in ascending (i, j), for particles in the sector.
///
/// Such a pair has i within reach (2 r_max + skin) of the face θ = α and j within reach of
/// the face θ = 0 (a path from the sector into the next one crosses the face between them):
/// those particles and the images of the second set are searched with a grid of their own,
/// keeping the pairs of one of each.
pub fn image_pairs(sector: &Sector, pos: &[V3], radius: &[f64], skin: f64) -> Vec<(u32, u32)> {
    let reach = 2.0 * radius.iter().copied().fold(0.0, f64::max) + skin;
    let near = |face: fn(&Sector, &V3) -> f64| -> Vec<u32> {
        (0..pos.len() as u32)
            .filter(|&k| face(sector, &pos[k as usize]) < reach)
            .collect()
    };
    let (second, first) = (near(Sector::to_second_face), near(Sector::to_first_face));
    let m = second.len();
    let x: Vec<V3> = (second.iter().map(|&k| pos[k as usize]))
        .chain(first.iter().map(|&k| sector.turn(&pos[k as usize])))
        .collect();
    let r: Vec<f64> = (second.iter().chain(&first))
        .map(|&k| radius[k as usize])
        .collect();
    if m == 0 || m == x.len() {
        return Vec::new();
    }
    let grid = Grid::new(&x, reach);
    (grid.pairs(&x, &r, skin).into_iter())
        .filter(|&(a, b)| (a as usize) < m && b as usize >= m)
        .map(|(a, b)| (second[a as usize], first[b as usize - m]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mixer::rsd::SplitMix64;

    /// The cell search finds exactly the pairs of the O(n²) definition, in ascending order,
    /// for a polydisperse cloud whose box is not a whole number of cells (partial boundary
    /// cells, a thin dimension of one cell).
    #[test]
    fn pairs_are_those_of_the_definition() {
        let mut rng = SplitMix64(11);
        let n = 1500;
        let mut pos: Vec<V3> = (0..n)
            .map(|_| {
                V3::new(
                    0.03 * rng.next_f64(),
                    0.017 * rng.next_f64(),
                    0.002 * rng.next_f64(),
                )
            })
            .collect();
        let mut radius: Vec<f64> = (0..n)
            .map(|k| if k % 2 == 0 { 0.92e-3 } else { 0.46e-3 })
            .collect();
        let skin = 0.4e-3;
        let grid = Grid::new(&pos, 2.0 * 0.92e-3 + skin);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&k| grid.order(&pos[k]));
        pos = order.iter().map(|&k| pos[k]).collect();
        radius = order.iter().map(|&k| radius[k]).collect();
        let found = grid.pairs(&pos, &radius, skin);
        let mut expected = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                let cut = radius[i] + radius[j] + skin;
                if (pos[i] - pos[j]).norm_squared() < cut * cut {
                    expected.push((i as u32, j as u32));
                }
            }
        }
        assert!(
            expected.len() > 1000,
            "the test needs pairs: {}",
            expected.len()
        );
        assert_eq!(found, expected);
    }

    /// The image pairs of a 120° sector are exactly those of the definition, by brute force
    /// over every pair and both images ±α (a pair (i, j, −α) is the pair (j, i, +α)): a
    /// polydisperse cloud in the sector, from 1 mm off the axis (where one particle is near
    /// both faces) to 20 mm.
    #[test]
    fn image_pairs_are_those_of_the_definition() {
        let s = Sector::new(3).unwrap();
        let mut rng = SplitMix64(5);
        let (mut pos, mut radius) = (Vec::new(), Vec::new());
        while pos.len() < 3000 {
            let (rho, theta) = (1e-3 + 0.019 * rng.next_f64(), s.angle() * rng.next_f64());
            pos.push(V3::new(
                rho * theta.cos(),
                rho * theta.sin(),
                0.004 * rng.next_f64(),
            ));
            radius.push(if pos.len() % 2 == 0 { 0.92e-3 } else { 0.46e-3 });
        }
        let skin = 0.37e-3;
        let found = image_pairs(&s, &pos, &radius, skin);
        let mut expected = Vec::new();
        for i in 0..pos.len() {
            for j in 0..pos.len() {
                let cut = radius[i] + radius[j] + skin;
                if (pos[i] - s.turn(&pos[j])).norm_squared() < cut * cut {
                    expected.push((i as u32, j as u32));
                }
            }
        }
        assert!(
            expected.len() > 300,
            "the test needs pairs: {}",
            expected.len()
        );
        assert_eq!(found, expected);
    }
}
