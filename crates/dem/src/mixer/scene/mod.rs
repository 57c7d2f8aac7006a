//! Scenes: a TOML description of the vessel, impeller, particles, materials, time and
//! sampling (units in the key names): its sections ([`spec`]), checked on load section by
//! section with messages that name the key and its valid range ([`validate`]), and the
//! system, walls, laws and liquid built from one ([`build`]).

mod build;
mod spec;
mod validate;

pub use spec::*;

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A scene file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name.
    pub name: String,
    /// What it is and what is scaled.
    pub description: String,
    /// Seed of insertion and sampling.
    pub seed: u64,
    /// The vessel.
    pub vessel: Vessel,
    /// The impeller.
    pub impeller: ImpellerSpec,
    /// Species: the first is the filler (inserted first), the second the additive.
    pub species: Vec<Species>,
    /// Materials.
    pub materials: Materials,
    /// Contact coefficients.
    pub contact: Contacts,
    /// Time.
    pub time: Timing,
    /// Mixing index.
    pub mixing: Sampling,
    /// Liquid (a wet scene); absent for a dry one.
    #[serde(default)]
    pub liquid: Option<LiquidSpec>,
    /// The folder of the scene file (for relative paths).
    #[serde(skip)]
    pub dir: PathBuf,
}

/// The solid fraction of a random close packing of equal spheres (Scott & Kilgour 1969,
/// 0.64). A poured bed of frictional beads settles looser (0.58–0.62); a binary mixture
/// compacted can pass it by a few per cent, but not as it is poured. So a bed whose beads
/// need more than the vessel at this fraction cannot be filled.
pub const RANDOM_CLOSE_PACKING: f64 = 0.64;

/// The Verlet skin of a scene, as a share of its largest radius: the pair list is rebuilt when
/// a particle has moved half of it. A thicker skin lists more pairs that do not touch, a
/// thinner one rebuilds more often; at 0.4 r the stirred-bed benchmark rebuilds about every
/// 50 steps (61 rebuilds in 3,000 steps).
pub const SKIN_PER_RADIUS: f64 = 0.4;

/// The species index of the additive: the scene's second `[[species]]` (the filler, inserted
/// first, is 0), whose share in each sample is the mixing index's (Eqs. 3–5).
pub const ADDITIVE: u8 = 1;

/// Largest Rayleigh fraction accepted: explicit Hertzian DEM is unstable well before 1, and
/// codes warn above 0.2–0.3.
pub const MAX_RAYLEIGH_FRACTION: f64 = 0.4;

impl Scene {
    /// Reads and checks a scene file.
    ///
    /// # Errors
    /// A message naming the file, the key and the valid range (or TOML's line and column).
    pub fn load(path: &Path) -> crate::Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the scene: {e}", path.display()))?;
        Self::parse(&text, path, path.parent().unwrap_or(Path::new("")))
    }

    /// Parses and checks the text of a scene (`path` names it in messages; relative paths in
    /// it are taken from `dir`).
    ///
    /// # Errors
    /// As [`Scene::load`].
    pub fn parse(text: &str, path: &Path, dir: &Path) -> crate::Result<Self> {
        let mut s: Scene = toml::from_str(text).map_err(|e| {
            format!(
                "{}: {}",
                path.display(),
                e.to_string().trim_end().replace('\n', " | ")
            )
        })?;
        s.dir = dir.to_path_buf();
        s.validate(path)?;
        Ok(s)
    }

    /// A hash of everything the scene says (not where it was read from): a checkpoint
    /// records it, and a run resumes only with the scene it was started with. A file the
    /// scene names (a fits file, the mesh) counts by its contents, not its path, so that a
    /// run folder's copy of the scene, naming the copies of its files ([`crate::io::bundle`]),
    /// has its original's hash.
    pub fn hash(&self) -> u64 {
        let mut s = self.clone();
        s.dir = PathBuf::new();
        s.impeller.stl = self
            .impeller
            .stl
            .as_ref()
            .map(|f| self.file_identity(f).into());
        if let Some(l) = &mut s.liquid {
            let id = |m: &mut String| {
                if m.ends_with(".toml") {
                    *m = self.file_identity(Path::new(m));
                }
            };
            id(&mut l.cross_model);
            id(&mut l.same_model);
            match &mut l.wall_model {
                WallModel::All(m) => id(m),
                WallModel::PerSpecies(v) => v.iter_mut().for_each(id),
            }
        }
        crate::io::hash::fnv1a(format!("{s:?}").as_bytes())
    }

    /// A file the scene names (relative to its folder), by its contents: "file" and the
    /// FNV-1a hash of its bytes, or its name where it cannot be read.
    pub fn file_identity(&self, name: &Path) -> String {
        std::fs::read(self.dir.join(name)).map_or_else(
            |_| name.display().to_string(),
            |b| format!("file {:016x}", crate::io::hash::fnv1a(&b)),
        )
    }
}
