//! Neighbour search: a cell grid (cell size 2 r_max + skin) that yields the Verlet pair list
//! of all pairs closer than r_i + r_j + skin, and the cell order used to re-sort particles
//! for memory locality. The list stays valid until some particle has moved skin/2.

use crate::particles::V3;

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

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// Whether the grid has no cells (never: at least one).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// All pairs (i < j) with |x_i − x_j| < r_i + r_j + skin, for positions already sorted by
    /// cell (`start[c]..start[c + 1]` are the particles of cell c), in ascending (i, j).
    ///
    /// With particles sorted by cell, j > i exactly when j is later in i's cell or in a cell
    /// of larger index, so each particle searches its own cell and the 13 neighbour cells of
    /// larger index (in increasing order, so its partners come out ascending). Particles are
    /// searched in parallel in fixed blocks and the blocks concatenated in order, so the result
    /// does not depend on the thread count.
    pub fn pairs(&self, pos: &[V3], radius: &[f64], skin: f64, start: &[usize]) -> Vec<(u32, u32)> {
        use rayon::prelude::*;
        /// The neighbour cells of larger linear index, (dx, dy, dz) in increasing index order.
        const FORWARD: [(i64, i64, i64); 13] = [
            (1, 0, 0),
            (-1, 1, 0),
            (0, 1, 0),
            (1, 1, 0),
            (-1, -1, 1),
            (0, -1, 1),
            (1, -1, 1),
            (-1, 0, 1),
            (0, 0, 1),
            (1, 0, 1),
            (-1, 1, 1),
            (0, 1, 1),
            (1, 1, 1),
        ];
        const BLOCK: usize = 1024;
        let [nx, ny, nz] = self.dims.map(|d| d as i64);
        let n = pos.len();
        let blocks: Vec<Vec<(u32, u32)>> = (0..n.div_ceil(BLOCK))
            .into_par_iter()
            .map(|b| {
                let mut found = Vec::new();
                for i in b * BLOCK..(b * BLOCK + BLOCK).min(n) {
                    let c = self.coords(&pos[i]).map(|x| x as i64);
                    let mut scan = |js: std::ops::Range<usize>| {
                        for j in js {
                            let cut = radius[i] + radius[j] + skin;
                            if (pos[i] - pos[j]).norm_squared() < cut * cut {
                                found.push((i as u32, j as u32));
                            }
                        }
                    };
                    let own = (c[2] * ny + c[1]) * nx + c[0];
                    scan(i + 1..start[own as usize + 1]);
                    for (dx, dy, dz) in FORWARD {
                        let (x, y, z) = (c[0] + dx, c[1] + dy, c[2] + dz);
                        if x < 0 || y < 0 || x >= nx || y >= ny || z >= nz {
                            continue;
                        }
                        let cell = ((z * ny + y) * nx + x) as usize;
                        scan(start[cell]..start[cell + 1]);
                    }
                }
                found
            })
            .collect();
        blocks.concat()
    }
}
