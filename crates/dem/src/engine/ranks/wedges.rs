//! The decomposition: the simulated part of the vessel (a periodic sector of angle α, or the
//! whole vessel, α = 2π) cut into `ranks` equal wedges about the axis, β = α/ranks; rank r
//! owns the angles [rβ, (r + 1)β). A rank's two neighbours are the ranks of the wedges
//! beside its own; across a periodic face the neighbour's particles are seen turned by ±α.

use crate::engine::particles::V3;
use crate::engine::sector::Sector;
use std::f64::consts::{PI, TAU};

/// One side of a wedge: the face at its lower angle or at its upper one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The face θ = rβ.
    Lower,
    /// The face θ = (r + 1)β.
    Upper,
}

/// A rank's neighbour across one side of its wedge: the rank, and the turn (a multiple of α:
/// −1, 0 or +1) by which that rank's particles are seen from this one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Link {
    /// The neighbour's rank.
    pub rank: u32,
    /// Its particles are seen turned by `turn`·α.
    pub turn: i32,
}

/// Equal wedges of a sector (or of the whole vessel) about z, one per rank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wedges {
    sector: Option<Sector>,
    ranks: u32,
    /// α [rad], and β = α/ranks.
    alpha: f64,
    beta: f64,
}

impl Wedges {
    /// `ranks` wedges of `sector` (`None`: of the whole vessel).
    ///
    /// # Errors
    /// Zero ranks.
    pub fn new(sector: Option<Sector>, ranks: u32) -> crate::Result<Self> {
        if ranks == 0 {
            return Err("0 ranks is outside the valid range: 1 or more".into());
        }
        let alpha = sector.map_or(TAU, |s| s.angle());
        Ok(Self {
            sector,
            ranks,
            alpha,
            beta: alpha / ranks as f64,
        })
    }

    /// The number of wedges (ranks).
    pub fn ranks(&self) -> u32 {
        self.ranks
    }

    /// The copies of the simulated part that make the whole vessel (1 for the whole vessel).
    pub fn copies(&self) -> i32 {
        self.sector.map_or(1, |s| s.copies() as i32)
    }

    /// The wedge angle β [rad].
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// `v` turned by `turn`·α about z (the identity in the whole vessel, where α = 2π).
    pub fn turn(&self, v: &V3, turn: i32) -> V3 {
        match &self.sector {
            Some(s) if turn != 0 => s.turn_by(v, turn),
            _ => *v,
        }
    }

    /// Whether rank `r` has any neighbour (not when one rank holds the whole vessel).
    pub fn has_halo(&self) -> bool {
        self.ranks > 1 || self.sector.is_some()
    }

    /// Rank `r`'s neighbour across `side`.
    pub fn link(&self, r: u32, side: Side) -> Link {
        let last = self.ranks - 1;
        let periodic = |t: i32| if self.sector.is_some() { t } else { 0 };
        match side {
            Side::Lower if r == 0 => Link {
                rank: last,
                turn: periodic(-1),
            },
            Side::Lower => Link {
                rank: r - 1,
                turn: 0,
            },
            Side::Upper if r == last => Link {
                rank: 0,
                turn: periodic(1),
            },
            Side::Upper => Link {
                rank: r + 1,
                turn: 0,
            },
        }
    }

    /// Where `p` belongs: the turn t (a multiple of α, 0 in the whole vessel) that brings it
    /// into the simulated part, angles [0, α) (as [`Sector::wedge`] decides), and the rank
    /// whose wedge holds it turned.
    pub fn home(&self, p: &V3) -> (u32, i32) {
        let turn = self.sector.map_or(0, |s| {
            let c = s.copies();
            ((c - s.wedge(p)) % c) as i32
        });
        let q = self.turn(p, turn);
        let theta = q.y.atan2(q.x).rem_euclid(TAU).min(self.alpha);
        (((theta / self.beta) as u32).min(self.ranks - 1), turn)
    }

    /// The distance [m] from `p` to rank `r`'s wedge (0 inside it): to the nearer of its two
    /// faces, half-planes that end on the axis.
    pub fn distance(&self, r: u32, p: &V3) -> f64 {
        if !self.has_halo() {
            return 0.0;
        }
        let middle = (r as f64 + 0.5) * self.beta;
        let off = (p.y.atan2(p.x) - middle + PI).rem_euclid(TAU) - PI;
        if off.abs() < 0.5 * self.beta {
            return 0.0;
        }
        let face = |phi: f64| {
            let (s, c) = phi.sin_cos();
            if p.x * c + p.y * s >= 0.0 {
                (p.x * s - p.y * c).abs()
            } else {
                p.x.hypot(p.y)
            }
        };
        face(r as f64 * self.beta).min(face((r + 1) as f64 * self.beta))
    }

    /// Checks that the wedges are wide enough for particles at least `rho_min` [m] from the
    /// axis to meet, within `reach` [m], only the particles of their own and the two
    /// neighbouring wedges (images included): as [`Sector::check_clearance`] for a sector of
    /// β (any β works for one wedge or two of the whole vessel, whose neighbours are one
    /// rank).
    ///
    /// # Errors
    /// The clearance needed and the one given, and the rank count.
    pub fn check_clearance(&self, rho_min: f64, reach: f64) -> crate::Result<()> {
        let wedges = (TAU / self.beta).round() as u32;
        if wedges < 3 {
            return Ok(());
        }
        Sector::new(wedges)?
            .check_clearance(rho_min, reach)
            .map_err(|e| format!("{} ranks: {e} (or fewer ranks)", self.ranks).into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(deg: f64, rho: f64) -> V3 {
        let a = deg.to_radians();
        V3::new(rho * a.cos(), rho * a.sin(), 0.0)
    }

    /// Two ranks of a 120° sector: wedges [0, 60°) and [60°, 120°); rank 0's lower
    /// neighbour is rank 1 turned by −α, rank 1's upper one rank 0 turned by +α; in the
    /// whole vessel every turn is the identity; one rank of a sector is its own neighbour.
    #[test]
    fn links_owners_and_distances() {
        let w = Wedges::new(Some(Sector::new(3).unwrap()), 2).unwrap();
        assert_eq!(w.link(0, Side::Lower), Link { rank: 1, turn: -1 });
        assert_eq!(w.link(0, Side::Upper), Link { rank: 1, turn: 0 });
        assert_eq!(w.link(1, Side::Upper), Link { rank: 0, turn: 1 });
        assert_eq!(w.home(&at(10.0, 0.02)), (0, 0));
        assert_eq!(w.home(&at(70.0, 0.02)), (1, 0));
        // beyond the faces: turned back in, by −α past 120°, by +α below 0°
        assert_eq!(w.home(&at(121.0, 0.02)), (0, -1 + 3));
        assert_eq!(w.home(&at(-1.0, 0.02)), (1, 1));
        // 2° beyond the face at 60°, 20 mm out: 20 sin 2° mm; beyond 90° the axis is nearest
        let d = w.distance(0, &at(62.0, 0.02));
        assert!((d - 0.02 * 2f64.to_radians().sin()).abs() < 1e-15, "{d}");
        assert!((w.distance(0, &at(200.0, 0.02)) - 0.02).abs() < 1e-15);
        assert_eq!(w.distance(1, &at(100.0, 0.02)), 0.0);
        let whole = Wedges::new(None, 2).unwrap();
        assert_eq!(whole.link(0, Side::Lower), Link { rank: 1, turn: 0 });
        assert_eq!(whole.home(&at(190.0, 0.02)), (1, 0));
        let one = Wedges::new(Some(Sector::new(3).unwrap()), 1).unwrap();
        assert_eq!(one.link(0, Side::Upper), Link { rank: 0, turn: 1 });
        assert!(!Wedges::new(None, 1).unwrap().has_halo());
        assert!(Wedges::new(None, 0).is_err());
    }

    /// Six 20° wedges of a 120° sector need 2ρ sin 10° > reach: ρ = 10 mm clears 3.4 mm,
    /// not 3.5 mm, and the refusal names the rank count.
    #[test]
    fn narrow_wedges_are_refused_near_the_axis() {
        let w = Wedges::new(Some(Sector::new(3).unwrap()), 6).unwrap();
        assert!(w.check_clearance(0.01, 3.4e-3).is_ok());
        let e = w.check_clearance(0.01, 3.5e-3).unwrap_err().to_string();
        assert!(e.contains("6 ranks"), "{e}");
    }
}
