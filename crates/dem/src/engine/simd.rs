//! The SIMD scalar of the contact law: four contacts in the lanes of one value, and the
//! packing of vectors into lanes and back (a leaf module: the contact law, the materials and
//! the pair loop all build on it).

use nalgebra::Vector3;
use simba::simd::SimdRealField;

/// Four contacts evaluated together, one per SIMD lane.
pub type Lanes = simba::simd::WideF64x4;

/// The scalar of the law: `f64` or [`Lanes`].
pub trait Real: SimdRealField<Element = f64> + Copy {}

impl<T: SimdRealField<Element = f64> + Copy> Real for T {}

/// Four vectors in the lanes of one.
#[inline(always)]
pub fn pack3([a, b, c, d]: [&Vector3<f64>; 4]) -> Vector3<Lanes> {
    Vector3::new(
        Lanes::from([a.x, b.x, c.x, d.x]),
        Lanes::from([a.y, b.y, c.y, d.y]),
        Lanes::from([a.z, b.z, c.z, d.z]),
    )
}

/// The lanes of a vector of lanes, one array per component (one store each; lane `l` is then
/// `[x[l], y[l], z[l]]`, a plain load, where `extract(l)` costs a spill per value).
#[inline(always)]
pub fn unpack3(v: &Vector3<Lanes>) -> [[f64; 4]; 3] {
    [v.x.into_arr(), v.y.into_arr(), v.z.into_arr()]
}

/// Lane `l` of a vector unpacked by [`unpack3`].
#[inline(always)]
pub fn lane3(v: &[[f64; 4]; 3], l: usize) -> Vector3<f64> {
    Vector3::new(v[0][l], v[1][l], v[2][l])
}
