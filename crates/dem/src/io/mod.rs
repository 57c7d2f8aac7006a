//! Files: the binary checkpoint primitives ([`checkpoint`]), legacy VTK for ParaView
//! ([`vtk`]), a run folder that holds its inputs ([`bundle`]) and the FNV-1a hash behind
//! checksums and cache keys ([`hash`]).

pub mod bundle;
pub mod checkpoint;
pub mod hash;
pub mod vtk;
