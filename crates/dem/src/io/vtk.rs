//! Legacy VTK (ASCII POLYDATA) output that ParaView opens: particles as points with radius,
//! type and velocity; the geometry (meshes at their current angle, the cylinder, shaft, floor
//! and lid) as triangles.

use crate::engine::particles::Particles;
use crate::engine::system::System;
use crate::engine::walls::Wall;
use std::io::Write;

/// Writes the particles: POINTS with point data `radius` [m], `type`, `velocity` [m/s].
///
/// # Errors
/// The writer's I/O error.
pub fn write_particles(p: &Particles, time: f64, w: &mut impl Write) -> std::io::Result<()> {
    writeln!(w, "# vtk DataFile Version 3.0")?;
    writeln!(w, "meniscus particles t = {time:.6} s")?;
    writeln!(w, "ASCII\nDATASET POLYDATA\nPOINTS {} double", p.len())?;
    for x in &p.pos {
        writeln!(w, "{:e} {:e} {:e}", x.x, x.y, x.z)?;
    }
    writeln!(w, "VERTICES {} {}", p.len(), 2 * p.len())?;
    for k in 0..p.len() {
        writeln!(w, "1 {k}")?;
    }
    writeln!(
        w,
        "POINT_DATA {}\nSCALARS radius double 1\nLOOKUP_TABLE default",
        p.len()
    )?;
    for r in &p.radius {
        writeln!(w, "{r:e}")?;
    }
    writeln!(w, "SCALARS type int 1\nLOOKUP_TABLE default")?;
    for t in &p.kind {
        writeln!(w, "{t}")?;
    }
    writeln!(w, "VECTORS velocity double")?;
    for v in &p.vel {
        writeln!(w, "{:e} {:e} {:e}", v.x, v.y, v.z)?;
    }
    Ok(())
}

/// Appends a particle scalar `name` (one value per particle, in particle order) to a file
/// written by [`write_particles`]: for wet runs, each particle's liquid (paper Fig. 11b).
///
/// # Errors
/// The writer's I/O error.
pub fn write_scalar(name: &str, values: &[f64], w: &mut impl Write) -> std::io::Result<()> {
    writeln!(w, "SCALARS {name} double 1\nLOOKUP_TABLE default")?;
    for v in values {
        writeln!(w, "{v:e}")?;
    }
    Ok(())
}

/// Writes the walls as triangles at the system's time (cylinders and planes triangulated with
/// `segments` around, the planes as discs of the cylinder's radius).
///
/// # Errors
/// The writer's I/O error.
pub fn write_geometry(s: &System, segments: usize, w: &mut impl Write) -> std::io::Result<()> {
    let radius = s
        .walls()
        .iter()
        .find_map(|e| match e.wall {
            Wall::Cylinder { radius } => Some(radius),
            _ => None,
        })
        .unwrap_or(0.05);
    let (z_lo, z_hi) = s
        .walls()
        .iter()
        .fold((0.0f64, 0.0f64), |(a, b), e| match e.wall {
            Wall::Plane { z, .. } => (a.min(z), b.max(z)),
            _ => (a, b),
        });
    let n = segments.max(3);
    let ring = |k: usize, z: f64| {
        let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
        [radius * a.cos(), radius * a.sin(), z]
    };
    let mut tris: Vec<[[f64; 3]; 3]> = Vec::new();
    for e in s.walls() {
        match &e.wall {
            Wall::Mesh(m) => tris.extend(m.lab_triangles().map(|t| t.map(|v| [v.x, v.y, v.z]))),
            Wall::Cylinder { .. } => {
                let h = if z_hi > z_lo { z_hi } else { 2.0 * radius };
                for k in 0..n {
                    let (a, b) = (ring(k, z_lo), ring(k + 1, z_lo));
                    let (c, d) = (ring(k + 1, h), ring(k, h));
                    tris.push([a, b, c]);
                    tris.push([a, c, d]);
                }
            }
            Wall::Plane { z, .. } => {
                for k in 0..n {
                    tris.push([[0.0, 0.0, *z], ring(k, *z), ring(k + 1, *z)]);
                }
            }
            Wall::Shaft { radius: r, .. } => {
                let h = if z_hi > z_lo { z_hi } else { 2.0 * radius };
                let at = |k: usize, z: f64| {
                    let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                    [r * a.cos(), r * a.sin(), z]
                };
                for k in 0..n {
                    let (a, b) = (at(k, z_lo), at(k + 1, z_lo));
                    let (c, d) = (at(k + 1, h), at(k, h));
                    tris.push([a, c, b]);
                    tris.push([a, d, c]);
                }
            }
        }
    }
    writeln!(w, "# vtk DataFile Version 3.0")?;
    writeln!(w, "meniscus geometry t = {:.6} s", s.time())?;
    writeln!(
        w,
        "ASCII\nDATASET POLYDATA\nPOINTS {} double",
        3 * tris.len()
    )?;
    for t in &tris {
        for v in t {
            writeln!(w, "{:e} {:e} {:e}", v[0], v[1], v[2])?;
        }
    }
    writeln!(w, "POLYGONS {} {}", tris.len(), 4 * tris.len())?;
    for k in 0..tris.len() {
        writeln!(w, "3 {} {} {}", 3 * k, 3 * k + 1, 3 * k + 2)?;
    }
    Ok(())
}
