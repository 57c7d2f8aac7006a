//! A parametric three-blade impeller (the paper's mixer CAD model is not public): flat blades
//! at 120°, each a box from the hub radius to the tip, of a height and thickness, pitched
//! about its radial axis, standing a clearance above the floor. 12 triangles per blade.

use crate::engine::particles::V3;

/// Impeller parameters [m, rad].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impeller {
    /// Inner (hub) radius of the blades.
    pub hub_radius: f64,
    /// Outer (tip) radius.
    pub tip_radius: f64,
    /// Blade height (its extent across the radial axis before pitching).
    pub height: f64,
    /// Blade thickness.
    pub thickness: f64,
    /// Pitch about the radial axis (0: vertical blades).
    pub pitch: f64,
    /// Gap between the floor and the blade's lowest point.
    pub floor_clearance: f64,
    /// Number of blades.
    pub blades: usize,
}

impl Impeller {
    /// Height of the blade centres above the floor.
    pub fn centre_z(&self) -> f64 {
        self.floor_clearance
            + 0.5 * (self.height * self.pitch.cos().abs() + self.thickness * self.pitch.sin().abs())
    }

    /// The blades' triangles (outward-wound boxes), in the body frame (axis z through 0).
    pub fn triangles(&self) -> Vec<[V3; 3]> {
        let z_c = self.centre_z();
        let mut out = Vec::with_capacity(12 * self.blades);
        for b in 0..self.blades {
            let phi = 2.0 * std::f64::consts::PI * b as f64 / self.blades as f64;
            let e_r = V3::new(phi.cos(), phi.sin(), 0.0);
            let e_t = V3::new(-phi.sin(), phi.cos(), 0.0);
            let e_z = V3::z();
            let u = e_z * self.pitch.cos() + e_t * self.pitch.sin();
            let w = -e_z * self.pitch.sin() + e_t * self.pitch.cos();
            let corner = |i: usize| {
                let r = if i & 1 == 0 {
                    self.hub_radius
                } else {
                    self.tip_radius
                };
                let a = if i & 2 == 0 { -0.5 } else { 0.5 } * self.height;
                let c = if i & 4 == 0 { -0.5 } else { 0.5 } * self.thickness;
                e_r * r + u * a + w * c + e_z * z_c
            };
            // the six faces of the box, two triangles each (corner index bits: r, a, c)
            for f in [
                [0, 2, 6, 4],
                [1, 5, 7, 3],
                [0, 4, 5, 1],
                [2, 3, 7, 6],
                [0, 1, 3, 2],
                [4, 6, 7, 5],
            ] {
                let q = f.map(corner);
                out.push([q[0], q[1], q[2]]);
                out.push([q[0], q[2], q[3]]);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(t: &[[V3; 3]]) -> f64 {
        t.iter()
            .map(|t| 0.5 * (t[1] - t[0]).cross(&(t[2] - t[0])).norm())
            .sum()
    }

    /// The benchmark's blade (../shared/peers/liggghts/make_blade_stl.py 45): the same surface
    /// area (3 boxes of 2(Lh + Lt + ht)) and bounds as the shipped STL file.
    #[test]
    fn matches_the_benchmark_blade() {
        let imp = Impeller {
            hub_radius: 0.006,
            tip_radius: 0.0537,
            height: 0.012,
            thickness: 0.003,
            pitch: 45f64.to_radians(),
            floor_clearance: 0.0085 - 0.5 * (0.012 + 0.003) * 45f64.to_radians().cos(),
            blades: 3,
        };
        let t = imp.triangles();
        assert_eq!(t.len(), 36);
        let (l, h, w) = (0.0537 - 0.006, 0.012, 0.003);
        let exact = 3.0 * 2.0 * (l * h + l * w + h * w);
        assert!((area(&t) / exact - 1.0).abs() < 1e-12);
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared/peers/liggghts/blade.stl");
        if let Ok(stl) = crate::engine::walls::read_stl(&path) {
            assert!(
                (area(&stl) / exact - 1.0).abs() < 1e-6,
                "STL area {}",
                area(&stl)
            );
            let z = |ts: &[[V3; 3]]| {
                ts.iter()
                    .flatten()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(v.z), b.max(v.z))
                    })
            };
            let (a, b) = (z(&t), z(&stl));
            assert!(
                (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9,
                "{a:?} vs {b:?}"
            );
        }
        // every box is closed and outward-wound: its signed volume is L h t
        let vol: f64 = t.iter().map(|t| t[0].dot(&t[1].cross(&t[2])) / 6.0).sum();
        assert!((vol / (3.0 * l * h * w) - 1.0).abs() < 1e-9, "volume {vol}");
    }
}
