//! How a scene wets: the surface tension, the contact angles, the bridge model of each pair of
//! kinds and of each kind with the walls ([`Wetting`]), and the models by name
//! ([`load_model`]).

use bridge_models::{BridgeModel, Contact};
use std::sync::Arc;

/// A bridge model shared by the pairs of kinds it serves.
pub type Model = Arc<dyn BridgeModel>;

/// The bridge model `name`: a fits file (`*.toml`, relative to `dir`) or a built-in model of
/// `bridge-models` (`FORCE+RUPTURE` pairs two). It must have a rupture distance: a bridge
/// without one would never rupture.
///
/// # Errors
/// A message that starts with ` = "name": ` (so a caller can prefix the key that named it)
/// and says why the model cannot be used.
pub fn load_model(dir: &std::path::Path, name: &str) -> crate::Result<Model> {
    let m: Model = bridge_models::resolve(dir, name)
        .map(Arc::from)
        .map_err(|e| format!(" = \"{name}\": {e}"))?;
    let (probe, _) = Contact::from_physical(1.0, Some(1.0), 0.0, 0.0, 0.01, 0.0);
    if m.rupture(&probe).is_none() {
        return Err(format!(
            " = \"{name}\": the model has no rupture distance, and a bridge needs one; pair its \
             force with another model's rupture distance, e.g. \"{name}+lian\""
        )
        .into());
    }
    Ok(m)
}

/// Wetting and the bridge models of a scene.
#[derive(Clone)]
pub struct Wetting {
    /// Surface tension γ [N/m].
    pub gamma: f64,
    /// Contact angle of each particle kind [rad], below π/2.
    pub angle: Vec<f64>,
    /// The model of each pair of kinds, `model[a][b]` (symmetric).
    pub model: Vec<Vec<Model>>,
    /// Particle–wall bridges, if the scene has them.
    pub wall: Option<WallWetting>,
    /// The least volume a bridge forms with, V = v/r_ij³: where the films would give less,
    /// no bridge forms and the liquid stays on them ([`MIN_BRIDGE_VOLUME`] by default).
    pub min_volume: f64,
}

/// The default least bridge volume V = v/r_ij³: the lower end of Mikami et al.'s range, the
/// widest of the shipped models'. Films thinned by many transfers would otherwise form
/// bridges of 1e-29 r³ (seen in a quick wet run), far outside every model and physically
/// nothing.
pub const MIN_BRIDGE_VOLUME: f64 = 1e-5;

/// How the walls wet: by particle kind, the wall's contact angle and the bridge model.
#[derive(Clone)]
pub struct WallWetting {
    /// The wall's contact angle against each particle kind's liquid [rad], below π/2.
    pub angle: Vec<f64>,
    /// The model of a bridge between a particle of each kind and a wall.
    pub model: Vec<Model>,
}

impl std::fmt::Debug for Wetting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<Vec<&str>> = self
            .model
            .iter()
            .map(|row| row.iter().map(|m| m.name()).collect())
            .collect();
        let wall = self.wall.as_ref().map(|w| {
            let m: Vec<&str> = w.model.iter().map(|m| m.name()).collect();
            (w.angle.clone(), m)
        });
        f.debug_struct("Wetting")
            .field("gamma", &self.gamma)
            .field("angle", &self.angle)
            .field("model", &names)
            .field("wall", &wall)
            .field("min_volume", &self.min_volume)
            .finish()
    }
}
