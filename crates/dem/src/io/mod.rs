//! Files: the binary checkpoint primitives ([`checkpoint`]), legacy VTK for ParaView
//! ([`vtk`]), a run folder's files ([`folder`]) and the inputs it holds ([`bundle`]), and the
//! FNV-1a hash behind checksums and cache keys ([`hash`]).

pub mod bundle;
pub mod checkpoint;
pub mod folder;
pub mod hash;
pub mod vtk;
