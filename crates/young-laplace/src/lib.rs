/*!
Young–Laplace solver for pendular liquid bridges between two unequal spheres, or a sphere and
a flat wall, with different contact angles, at constant liquid volume (paper §3.1).

Everything is dimensionless by the harmonic radius r_ij = 2 r_i r_j/(r_i + r_j) (Eq. 7; 2 r_i
for a wall): R = r/r_ij, S = s/r_ij, V = v/r_ij³, F* = F/(γ r_ij). Angles are radians.
**Sign convention** (Eq. 6): the mean curvature H* > 0 when the liquid is below ambient
pressure; the force F* = 2π Y_min (1 + H* Y_min) (Eq. 14a) is positive when attractive.

Data flow:

* [`shooting`] is the problem: unknowns (H*, β_i) ↦ the gap S and the volume V the profile
  implies, with their Jacobian (variational equations), integrated in arc length with DOP853;
* [`newton`] is a damped corrector, [`continuation`] a pseudo-arclength tracer with fold
  location — both ignorant of bridges;
* [`family`] traces the constant-volume family; its fold is the rupture distance S_B
  ([`rupture`]), where the profile split at the neck gives TF_i ([`transfer`]);
* [`tabulate`] runs grids in parallel; [`paper_method`] is the paper's own procedure, kept as
  the benchmark baseline.

```
use young_laplace::{Bridge, Branch, Geometry, Tolerances};
// The paper's case: r_i = 2 r_j, θ_i = 0, θ_j = 20°, V = 0.01.
let geom = Geometry::spheres(1.5, 0.75, 0.0, 20f64.to_radians())?;
let family = Bridge::new(geom, 0.01, Tolerances::default())?.family()?;
let rupture = family.rupture()?;
let state = family.state(0.05, Branch::Stable)?;
assert!(state.s <= rupture.s_rupture && state.f_star > 0.0);
// The neck and both contact lines give the same force (Eq. 14a = Eq. 14b).
assert!((state.f_star - state.f_star_neck).abs() < 1e-9 * state.f_star);
# Ok::<(), young_laplace::SolveError>(())
```
*/
#![warn(missing_docs)]

pub mod continuation;
pub mod error;
pub mod family;
pub mod geometry;
pub mod newton;
pub mod paper_method;
pub mod rupture;
pub mod shooting;
pub mod state;
pub mod tabulate;
pub mod transfer;

pub use error::{Short, SolveError};
pub use family::{Bridge, FamilyTrace};
pub use geometry::{Geometry, Partner};
pub use rupture::Rupture;
pub use state::{Branch, BridgeState, NeckAt, Tolerances};
