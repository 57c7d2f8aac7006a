//! The discrete-element engine: spheres ([`particles`]), the composed contact law
//! ([`contact`]), cell-list neighbours ([`neighbor`]), walls and meshes ([`walls`]), periodic
//! sectors of an n-fold symmetric vessel ([`sector`]), a system cut into wedges over ranks
//! ([`ranks`]), the
//! stepped system with its contact events ([`system`]), the liquid that hooks into the step
//! ([`liquid`]) and the one owner of a step and its state ([`simulation`]). Nothing here knows
//! the mixer; the mixer ([`crate::mixer`]) builds scenes from it.

pub mod contact;
pub mod liquid;
pub mod material;
pub mod neighbor;
pub mod particles;
pub mod ranks;
pub mod sector;
pub mod simd;
pub mod simulation;
pub mod system;
pub mod walls;
