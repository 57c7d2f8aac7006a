//! The bladed mixer of the paper (§2) on the engine: scenes ([`scene`]), the fill and settling
//! ([`fill`]), the parametric impeller ([`impeller`]), the mixing run and its schedule
//! ([`run`]), the mixing index ([`rsd`]), the bridges a scene can form ([`domain`]), the
//! agglomerates behind the blades ([`agglomerate`]) and the benchmark bed shared with
//! LIGGGHTS ([`benchmark`]).

pub mod agglomerate;
pub mod benchmark;
pub mod domain;
pub mod fill;
pub mod impeller;
pub mod rsd;
pub mod run;
pub mod scene;
