//! Walls: analytic planes, the inner side of a cylinder about the z axis, the outer side of a
//! shaft on it, and triangle meshes (STL) that may rotate about the z axis. Each reports its contacts with a sphere:
//! the closest point, the unit normal from the wall to the sphere centre, the overlap, and
//! the wall's velocity at that point.

use crate::engine::particles::V3;
use crate::engine::sector::Sector;
use nalgebra::{Rotation3, Vector3};

/// One sphere–wall contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallContact {
    /// Identifies the contact within its wall (the triangle for a mesh), for its history.
    pub key: u32,
    /// Unit normal from the wall towards the sphere centre.
    pub n: V3,
    /// Overlap δ = r − distance [m] (> 0).
    pub overlap: f64,
    /// Velocity of the wall at the contact point [m/s].
    pub velocity: V3,
}

/// How a turning wall's angle about +z follows time: from rest at t = 0, a constant angular
/// acceleration up to the steady rate `omega` [rad/s] over the first `ramp` [s], then that
/// rate (`ramp` = 0: at once, the angle ω·t exactly). A motor's spin-up: an impeller started
/// at full speed inside a settled bed squeezes the beads ahead of its blades before the packing
/// gives way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spin {
    /// The steady angular velocity about +z [rad/s].
    pub omega: f64,
    /// The time to reach it from rest [s] (≥ 0).
    pub ramp: f64,
}

impl Spin {
    /// A wall turning at `omega` [rad/s] from t = 0 on.
    pub fn steady(omega: f64) -> Self {
        Self { omega, ramp: 0.0 }
    }

    /// The angle [rad] at time `t` [s] ≥ 0: ω t²/(2 T) during the ramp, ω (t − T/2) after it.
    pub fn angle(&self, t: f64) -> f64 {
        if t >= self.ramp {
            self.omega * (t - 0.5 * self.ramp)
        } else {
            0.5 * self.omega * t * t / self.ramp
        }
    }

    /// The angular velocity [rad/s] at time `t` [s] ≥ 0: ω t/T during the ramp, ω after it.
    pub fn rate(&self, t: f64) -> f64 {
        if t >= self.ramp {
            self.omega
        } else {
            self.omega * t / self.ramp
        }
    }
}

/// Triangles per bounding box of the candidate search's first cull.
const CLUSTER: usize = 4;

/// A triangle mesh in its body frame, rotating about the z axis through the origin.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Triangles (vertices in the body frame) [m].
    pub triangles: Vec<[V3; 3]>,
    /// Angular velocity about +z at the time of the last [`Mesh::set_time`] [rad/s].
    pub omega_z: f64,
    /// How the mesh turns.
    pub spin: Spin,
    /// Largest distance of a vertex from the z axis [m] (broad phase).
    pub r_max: f64,
    /// z range of the vertices [m] (broad phase).
    pub z_range: (f64, f64),
    /// Axis-aligned bounding box (lower, upper corner) of each triangle, body frame
    /// (narrow-phase cull).
    bounds: Vec<(V3, V3)>,
    /// The bounding box of each run of [`CLUSTER`] consecutive triangles (a mesh's triangles
    /// are mostly listed part by part, so a run is compact): one test culls the run.
    clusters: Vec<(V3, V3)>,
    /// Rotation body → lab at the time of [`Mesh::set_time`], and its angle [rad].
    rotation: Rotation3<f64>,
    angle: f64,
    /// Per particle, the triangles within r + skin at the last [`Mesh::build_candidates`]
    /// (CSR: particle k's are `candidates[start[k]..start[k + 1]]`), and the angle then.
    start: Vec<u32>,
    candidates: Vec<u32>,
    built_angle: f64,
}

/// A wall of the vessel or tool.
#[derive(Debug, Clone, PartialEq)]
pub enum Wall {
    /// The plane z = `z`, material on the side `up` (true: particles above it).
    Plane {
        /// Height [m].
        z: f64,
        /// Particles live above (floor) or below (lid).
        up: bool,
    },
    /// The inside of the cylinder x² + y² = radius² (particles inside).
    Cylinder {
        /// Radius [m].
        radius: f64,
    },
    /// The outside of the cylinder x² + y² = radius² (particles outside): a shaft on the
    /// axis, turning about +z by `spin`.
    Shaft {
        /// Radius [m].
        radius: f64,
        /// How the shaft turns.
        spin: Spin,
        /// Angular velocity about +z at the time of the last [`Wall::set_time`] [rad/s].
        omega_z: f64,
    },
    /// A triangle mesh (boxed: it is far larger than the analytic walls).
    Mesh(Box<Mesh>),
}

impl Wall {
    /// Whether the wall turns about the axis (a mesh with a non-zero `omega_z`, or a shaft):
    /// the impeller, whose torque on the particles [`crate::System::impeller_torque`] sums.
    pub fn turns(&self) -> bool {
        match self {
            Wall::Mesh(m) => m.spin.omega != 0.0,
            Wall::Shaft { .. } => true,
            Wall::Plane { .. } | Wall::Cylinder { .. } => false,
        }
    }
}

/// Closest point on triangle `t` to `p` (Ericson, Real-Time Collision Detection §5.1.5),
/// with the feature it lies on (0: face, 1: edge, 2: vertex).
pub fn closest_on_triangle(p: V3, t: &[V3; 3]) -> (V3, u8) {
    let (a, b, c) = (t[0], t[1], t[2]);
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, 2);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, 2);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * (d1 / (d1 - d3)), 1);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, 2);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * (d2 / (d2 - d6)), 1);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), 1);
    }
    let denom = 1.0 / (va + vb + vc);
    (a + ab * (vb * denom) + ac * (vc * denom), 0)
}

impl Mesh {
    /// A mesh from triangles, rotating at `omega_z` [rad/s] about +z from t = 0 on.
    pub fn new(triangles: Vec<[V3; 3]>, omega_z: f64) -> Self {
        Self::spinning(triangles, Spin::steady(omega_z))
    }

    /// A mesh from triangles, turning about +z by `spin`.
    pub fn spinning(triangles: Vec<[V3; 3]>, spin: Spin) -> Self {
        let verts = triangles.iter().flatten();
        let r_max = verts.clone().map(|v| v.x.hypot(v.y)).fold(0.0, f64::max);
        let z_range = verts.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v.z), hi.max(v.z))
        });
        let bounds: Vec<(V3, V3)> = triangles
            .iter()
            .map(|t| (t[0].inf(&t[1]).inf(&t[2]), t[0].sup(&t[1]).sup(&t[2])))
            .collect();
        let clusters = bounds
            .chunks(CLUSTER)
            .map(|b| {
                b.iter()
                    .fold(b[0], |(lo, hi), (l, h)| (lo.inf(l), hi.sup(h)))
            })
            .collect();
        Self {
            triangles,
            omega_z: spin.rate(0.0),
            spin,
            r_max,
            z_range,
            bounds,
            clusters,
            rotation: Rotation3::identity(),
            angle: 0.0,
            start: Vec::new(),
            candidates: Vec::new(),
            built_angle: f64::NAN,
        }
    }

    /// Sets the mesh's rotation to its angle at time `t` [s].
    pub fn set_time(&mut self, t: f64) {
        self.angle = self.spin.angle(t);
        self.omega_z = self.spin.rate(t);
        self.rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), self.angle);
    }

    /// Whether the mesh has moved more than `skin`/2 at its outermost point since the
    /// candidate lists were built (or they never were).
    pub fn needs_rebuild(&self, skin: f64, particles: usize) -> bool {
        self.start.len() != particles + 1 || {
            // NaN (never built) counts as moved
            let moved = (self.angle - self.built_angle).abs() * self.r_max;
            moved.is_nan() || moved >= 0.5 * skin
        }
    }

    /// The triangles in the lab frame at the angle of the last [`Mesh::set_time`].
    pub fn lab_triangles(&self) -> impl Iterator<Item = [V3; 3]> + '_ {
        self.triangles.iter().map(|t| t.map(|v| self.rotation * v))
    }

    /// The candidate lists and the angle they were built at (for checkpoints).
    pub fn candidate_state(&self) -> (&[u32], &[u32], f64) {
        (&self.start, &self.candidates, self.built_angle)
    }

    /// Restores candidate lists written by [`Mesh::candidate_state`] for `particles`.
    ///
    /// # Errors
    /// When they do not fit the particles or the mesh.
    pub fn set_candidate_state(
        &mut self,
        start: Vec<u32>,
        candidates: Vec<u32>,
        built_angle: f64,
        particles: usize,
    ) -> crate::Result<()> {
        let fits = start.len() == particles + 1
            && start
                .last()
                .is_some_and(|&e| e as usize == candidates.len())
            && start.windows(2).all(|w| w[0] <= w[1])
            && candidates
                .iter()
                .all(|&t| (t as usize) < self.triangles.len());
        if !fits {
            return Err("checkpoint: the mesh candidate lists do not fit this scene".into());
        }
        (self.start, self.candidates, self.built_angle) = (start, candidates, built_angle);
        Ok(())
    }

    /// For each triangle, the triangle it becomes turned by +α about z (`sector`'s angle):
    /// the one whose vertices are its own turned, in the same cyclic order, within 1e-6 of the
    /// mesh's radius (an STL file's single-precision vertices turned by α match their images
    /// to about 1e-7 of it).
    ///
    /// # Errors
    /// When a triangle has no image: the mesh lacks the sector's symmetry.
    pub fn turn_map(&self, sector: &Sector) -> crate::Result<Vec<u32>> {
        let tol = 1e-6 * self.r_max.max(f64::MIN_POSITIVE);
        let centroid = |t: &[V3; 3]| (t[0] + t[1] + t[2]) / 3.0;
        let mut by_x: Vec<(f64, u32)> = (self.triangles.iter().enumerate())
            .map(|(k, t)| (centroid(t).x, k as u32))
            .collect();
        by_x.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let same = |a: &[V3; 3], b: &[V3; 3]| {
            (0..3).any(|shift| (0..3).all(|v| (a[v] - b[(v + shift) % 3]).norm() <= tol))
        };
        (self.triangles.iter().enumerate())
            .map(|(k, t)| {
                let turned = t.map(|v| sector.turn(&v));
                let x = centroid(&turned).x;
                let from = by_x.partition_point(|e| e.0 < x - tol);
                (by_x[from..].iter())
                    .take_while(|e| e.0 <= x + tol)
                    .find(|e| same(&turned, &self.triangles[e.1 as usize]))
                    .map(|e| e.1)
                    .ok_or_else(|| {
                        format!(
                            "the mesh of {} triangles is not {}-fold symmetric about the z                              axis: triangle {k} has no image turned by {:.1} deg, so a                              periodic sector of it would not be periodic; use the whole                              vessel (sector_deg = 360) or a symmetric mesh",
                            self.triangles.len(),
                            sector.copies(),
                            sector.angle().to_degrees()
                        )
                        .into()
                    })
            })
            .collect()
    }

    /// Builds, for every particle, the list of triangles within r + skin of it.
    pub fn build_candidates(&mut self, pos: &[V3], radius: &[f64], skin: f64) {
        use rayon::prelude::*;
        let lists: Vec<Vec<u32>> = pos
            .par_iter()
            .zip(radius)
            .map(|(p, r)| {
                let reach = self.r_max + r + skin;
                let near_axis = p.x * p.x + p.y * p.y <= reach * reach;
                if !near_axis || p.z < self.z_range.0 - r - skin || p.z > self.z_range.1 + r + skin
                {
                    return Vec::new();
                }
                let q = self.rotation.inverse_transform_vector(p);
                let cut = r + skin;
                let reaches =
                    |(lo, hi): &(V3, V3)| (q - q.sup(lo).inf(hi)).norm_squared() < cut * cut;
                let mut near = Vec::new();
                for (c, cluster) in self.clusters.iter().enumerate() {
                    if !reaches(cluster) {
                        continue;
                    }
                    let run = c * CLUSTER..((c + 1) * CLUSTER).min(self.triangles.len());
                    for k in run {
                        if reaches(&self.bounds[k]) && {
                            let (c, _) = closest_on_triangle(q, &self.triangles[k]);
                            (q - c).norm() < cut
                        } {
                            near.push(k as u32);
                        }
                    }
                }
                near
            })
            .collect();
        self.start.clear();
        self.candidates.clear();
        self.start.push(0);
        for l in &lists {
            self.candidates.extend_from_slice(l);
            self.start.push(self.candidates.len() as u32);
        }
        self.built_angle = self.angle;
    }

    /// Contacts of particle `k` at `p` (lab frame) of radius `r`, with the mesh at the angle
    /// of the last [`Mesh::set_time`], among its candidate triangles. A sphere touching
    /// several triangles at one point (a shared edge or vertex) gets one contact there: the
    /// candidates are taken deepest first and one within 1e-9 r of an accepted point is dropped.
    pub fn contacts(&self, k: usize, p: V3, r: f64, out: &mut impl FnMut(WallContact)) {
        let (a, b) = (self.start[k] as usize, self.start[k + 1] as usize);
        if a == b {
            return;
        }
        let rot = &self.rotation;
        let q = rot.inverse_transform_vector(&p);
        FOUND.with_borrow_mut(|found| {
            found.clear();
            for &t in &self.candidates[a..b] {
                let tri = &self.triangles[t as usize];
                let (c, _) = closest_on_triangle(q, tri);
                let d = (q - c).norm();
                if d < r && d > 0.0 {
                    found.push((t, c, d, false));
                }
            }
            found.sort_by(|a, b| a.2.total_cmp(&b.2).then(a.0.cmp(&b.0)));
            for e in 0..found.len() {
                let (key, c, d, _) = found[e];
                if found[..e]
                    .iter()
                    .any(|a| a.3 && (a.1 - c).norm() <= 1e-9 * r)
                {
                    continue;
                }
                found[e].3 = true;
                let c_lab = rot * c;
                out(WallContact {
                    key,
                    n: (p - c_lab) / d,
                    overlap: r - d,
                    velocity: Vector3::new(-self.omega_z * c_lab.y, self.omega_z * c_lab.x, 0.0),
                });
            }
        });
    }

    /// The surface separation [m] of particle `k` at `p` (lab frame) of radius `r` from the
    /// closest point of the whole mesh (at the angle of the last [`Mesh::set_time`]),
    /// negative when they overlap, and the unit normal from that point to the centre.
    ///
    /// Exact, and cheap near the mesh: the particle's candidate triangles give a first
    /// closest point; if that touches the particle (no farther than `r`), it is the closest of
    /// all, for every other triangle lies farther than `r` until the next rebuild of the
    /// candidates (they hold every triangle within r + skin of the particle's position at the
    /// last rebuild, and since then the particle and the mesh have each moved less than
    /// skin/2); otherwise a run of [`CLUSTER`] triangles, or a triangle, is skipped only when
    /// its bounding box is no nearer than the closest point found so far.
    pub fn gap(&self, k: usize, p: V3, r: f64) -> (f64, V3) {
        let q = self.rotation.inverse_transform_vector(&p);
        let box_dist = |(lo, hi): &(V3, V3)| (q - q.sup(lo).inf(hi)).norm();
        let (mut c, mut d) = (q, f64::INFINITY);
        let visit = |t: usize, c: &mut V3, d: &mut f64| {
            let (x, _) = closest_on_triangle(q, &self.triangles[t]);
            let e = (q - x).norm();
            if e < *d {
                (*c, *d) = (x, e);
            }
        };
        if k + 1 < self.start.len() {
            for &t in &self.candidates[self.start[k] as usize..self.start[k + 1] as usize] {
                visit(t as usize, &mut c, &mut d);
            }
        }
        let touching = d <= r;
        for (i, cluster) in self.clusters.iter().enumerate().filter(|_| !touching) {
            if box_dist(cluster) >= d {
                continue;
            }
            for t in i * CLUSTER..((i + 1) * CLUSTER).min(self.triangles.len()) {
                if box_dist(&self.bounds[t]) < d {
                    visit(t, &mut c, &mut d);
                }
            }
        }
        (d - r, self.rotation * (q - c) / d)
    }
}

thread_local! {
    /// Scratch of [`Mesh::contacts`]: the triangles a sphere touches (triangle, closest point,
    /// distance, whether accepted), kept per thread so that steady steps do not allocate and
    /// no contact is dropped however many there are.
    static FOUND: std::cell::RefCell<Vec<(u32, V3, f64, bool)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

impl Wall {
    /// A shaft of `radius` [m] on the axis, turning by `spin`.
    pub fn shaft(radius: f64, spin: Spin) -> Self {
        Wall::Shaft {
            radius,
            spin,
            omega_z: spin.rate(0.0),
        }
    }

    /// Moves the wall to its position at time `t` [s] (meshes rotate, a shaft takes its
    /// speed then; the rest is fixed).
    pub fn set_time(&mut self, t: f64) {
        match self {
            Wall::Mesh(m) => m.set_time(t),
            Wall::Shaft { spin, omega_z, .. } => *omega_z = spin.rate(t),
            Wall::Plane { .. } | Wall::Cylinder { .. } => {}
        }
    }

    /// Whether particle `k` at `p` of radius `r` can touch the wall before it moves `skin`/2
    /// (static walls: distance below r + skin; meshes: a candidate triangle in its list).
    pub fn near(&self, k: usize, p: V3, r: f64, skin: f64) -> bool {
        match self {
            Wall::Plane { z, up } => (if *up { p.z - z } else { z - p.z }) < r + skin,
            Wall::Cylinder { radius } => radius - (p.x * p.x + p.y * p.y).sqrt() < r + skin,
            Wall::Shaft { radius, .. } => (p.x * p.x + p.y * p.y).sqrt() - radius < r + skin,
            Wall::Mesh(m) => m.start[k] != m.start[k + 1],
        }
    }

    /// The surface separation [m] of particle `k` at `p` of radius `r` from the wall
    /// (negative when they overlap), and the unit normal from the wall to the centre (meshes:
    /// their closest point of all, at their last [`Wall::set_time`]).
    pub fn gap(&self, k: usize, p: V3, r: f64) -> (f64, V3) {
        match self {
            Wall::Plane { z, up } => {
                let sign = if *up { 1.0 } else { -1.0 };
                (sign * (p.z - z) - r, Vector3::new(0.0, 0.0, sign))
            }
            Wall::Cylinder { radius } => {
                let rho = p.x.hypot(p.y);
                // on the axis every direction is closest: take −x
                let n = if rho > 0.0 {
                    Vector3::new(-p.x / rho, -p.y / rho, 0.0)
                } else {
                    -Vector3::x()
                };
                (radius - rho - r, n)
            }
            Wall::Shaft { radius, .. } => {
                let rho = p.x.hypot(p.y);
                // on the axis every direction is closest: take +x
                let n = if rho > 0.0 {
                    Vector3::new(p.x / rho, p.y / rho, 0.0)
                } else {
                    Vector3::x()
                };
                (rho - radius - r, n)
            }
            Wall::Mesh(m) => m.gap(k, p, r),
        }
    }

    /// Contacts of particle `k` at `p` of radius `r` (walls at their last
    /// [`Wall::set_time`]; meshes among the candidates of their last build).
    pub fn contacts(&self, k: usize, p: V3, r: f64, out: &mut impl FnMut(WallContact)) {
        match self {
            Wall::Plane { z, up } => {
                let d = if *up { p.z - z } else { z - p.z };
                if d < r {
                    let n = Vector3::new(0.0, 0.0, if *up { 1.0 } else { -1.0 });
                    out(WallContact {
                        key: 0,
                        n,
                        overlap: r - d,
                        velocity: V3::zeros(),
                    });
                }
            }
            Wall::Cylinder { radius } => {
                let rho = (p.x * p.x + p.y * p.y).sqrt();
                let d = radius - rho;
                if d < r && rho > 0.0 {
                    out(WallContact {
                        key: 0,
                        n: Vector3::new(-p.x / rho, -p.y / rho, 0.0),
                        overlap: r - d,
                        velocity: V3::zeros(),
                    });
                }
            }
            Wall::Shaft {
                radius, omega_z, ..
            } => {
                let rho = (p.x * p.x + p.y * p.y).sqrt();
                let d = rho - radius;
                if d < r && rho > 0.0 {
                    let n = Vector3::new(p.x / rho, p.y / rho, 0.0);
                    out(WallContact {
                        key: 0,
                        n,
                        overlap: r - d,
                        velocity: Vector3::new(-n.y, n.x, 0.0) * (omega_z * radius),
                    });
                }
            }
            Wall::Mesh(m) => m.contacts(k, p, r, out),
        }
    }
}

/// Reads an STL file (ASCII or binary) into triangles [the file's length unit].
///
/// # Errors
/// A message naming the file and what is wrong.
pub fn read_stl(path: &std::path::Path) -> crate::Result<Vec<[V3; 3]>> {
    let bytes = std::fs::read(path)
        .map_err(|e| format!("{}: cannot read the STL file: {e}", path.display()))?;
    let text_start = bytes.iter().take(5).copied().collect::<Vec<u8>>();
    let binary_len = bytes
        .get(80..84)
        .map(|b| 84 + 50 * u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
    if text_start != b"solid" || binary_len == Some(bytes.len()) {
        let n =
            binary_len.ok_or_else(|| format!("{}: too short for a binary STL", path.display()))?;
        if n != bytes.len() {
            return Err(format!(
                "{}: binary STL header says {} bytes, the file has {}",
                path.display(),
                n,
                bytes.len()
            )
            .into());
        }
        let f = |o: usize| {
            f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64
        };
        return Ok((0..(n - 84) / 50)
            .map(|k| {
                let o = 84 + 50 * k + 12;
                [0, 1, 2].map(|v| Vector3::new(f(o + 12 * v), f(o + 12 * v + 4), f(o + 12 * v + 8)))
            })
            .collect());
    }
    let text = String::from_utf8_lossy(&bytes);
    let mut verts = Vec::new();
    for (line_no, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        if it.next() == Some("vertex") {
            let xyz: Vec<f64> = it
                .map(|w| w.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| format!("{}: line {}: {e}", path.display(), line_no + 1))?;
            if xyz.len() != 3 {
                return Err(format!(
                    "{}: line {}: a vertex needs 3 numbers",
                    path.display(),
                    line_no + 1
                )
                .into());
            }
            verts.push(Vector3::new(xyz[0], xyz[1], xyz[2]));
        }
    }
    if verts.is_empty() || verts.len() % 3 != 0 {
        return Err(format!(
            "{}: {} vertices, not a positive multiple of 3",
            path.display(),
            verts.len()
        )
        .into());
    }
    Ok(verts.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
}

#[cfg(test)]
mod tests {
    use super::Spin;

    /// The angle is the time integral of the rate: the trapezoid rule is exact for a rate
    /// linear in time on each piece (the ramp's end a node), so the sum matches to round-off;
    /// both are continuous at the ramp's end; without a ramp the angle is ω·t bit for bit
    /// (the runs of scenes without a spin-up do not change).
    #[test]
    fn the_angle_is_the_integral_of_the_rate() {
        let s = Spin {
            omega: 22.6,
            ramp: 0.05,
        };
        let (n, t_end) = (1000, 0.2);
        let dt = t_end / n as f64;
        let mut integral = 0.0;
        for k in 0..n {
            let (a, b) = (k as f64 * dt, (k + 1) as f64 * dt);
            integral += 0.5 * (s.rate(a) + s.rate(b)) * dt;
            assert!((integral - s.angle(b)).abs() < 1e-12, "t = {b}");
        }
        let e = 1e-12;
        assert!((s.angle(s.ramp - e) - s.angle(s.ramp)).abs() < 1e-9);
        assert!((s.rate(s.ramp - e) - s.omega).abs() < 1e-9);
        let steady = Spin::steady(22.6);
        for t in [0.0, 0.013, 0.5, 7.25] {
            assert_eq!(steady.angle(t), 22.6 * t);
            assert_eq!(steady.rate(t), 22.6);
        }
    }
}
