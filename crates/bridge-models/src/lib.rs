/*!
Closed-form liquid-bridge models — force, rupture distance and transfer ratio — with their
references and validity ranges, cheap enough for a DEM inner loop (no allocation).

Every model sees a [`Contact`] dimensionless by the harmonic radius r_ij = 2 r_i r_j/(r_i + r_j)
(the paper's Eq. 7; 2 r_i for a wall) and returns F* = F/(γ r_ij), S_B = s_B/r_ij and
TF_i = V_i/V; each converts to its own authors' normalisation inside (documented per module).

```
use bridge_models::{by_name, BridgeModel, Contact};
// two equal spheres r = 1 mm, theta = 0, v = 1e-3 mm^3, s = 0.01 mm
let (c, r_ij) = Contact::from_physical(1.0, Some(1.0), 0.0, 0.0, 1e-3, 0.01);
let willett = by_name("willett-simple").unwrap();
let f_star = willett.force(&c).unwrap();
assert!(f_star > 0.0 && f_star < 2.0 * std::f64::consts::PI);
assert!(willett.check(&c).is_ok());
# let _ = r_ij;
```
*/
#![warn(missing_docs)]

pub mod combined;
pub mod contact;
pub mod fitted;
pub mod lian_seville;
pub mod mikami;
pub mod model;
pub mod paper;
pub mod poly;
pub mod simple;
pub mod table;
pub mod toroidal;
pub mod willett;

pub use contact::Contact;
pub use fitted::{FitsError, FittedBridge};
pub use model::{
    BridgeModel, OutOfRange, PreparedForce, Reference, Validity, VolumeScale, PREPARED_DEGREE,
};

/// Every built-in model, the paper's (with its printed coefficients) first.
pub fn builtin() -> Vec<Box<dyn BridgeModel>> {
    use simple::{Lian, Rabinovich, Soulie, Weigert};
    use willett::{Willett, WillettForm};
    vec![
        Box::new(FittedBridge::paper_published()),
        Box::new(mikami::Mikami),
        Box::new(Willett(WillettForm::Full)),
        Box::new(Willett(WillettForm::Simple)),
        Box::new(Lian),
        Box::new(Soulie),
        Box::new(Rabinovich { lambert: false }),
        Box::new(Rabinovich { lambert: true }),
        Box::new(Weigert),
        Box::new(lian_seville::LianSeville),
        Box::new(toroidal::Toroidal),
    ]
}

/// The built-in model called `name`, or `FORCE+RUPTURE`: the force of one built-in model
/// with the rupture distance (and transfer ratio) of another ([`combined::Combined`]).
pub fn by_name(name: &str) -> Option<Box<dyn BridgeModel>> {
    if let Some((f, r)) = name.split_once('+') {
        return Some(Box::new(combined::Combined::new(by_name(f)?, by_name(r)?)));
    }
    builtin().into_iter().find(|m| m.name() == name)
}

/// A model by name: a fits file where `name` ends in `.toml` (relative to `dir`), else a
/// built-in model or `FORCE+RUPTURE` ([`by_name`]). The one lookup behind every command and
/// scene key that names a model.
///
/// # Errors
/// The fits file's error, or a message naming `name` and the built-in models.
pub fn resolve(dir: &std::path::Path, name: &str) -> Result<Box<dyn BridgeModel>, String> {
    if name.ends_with(".toml") {
        return FittedBridge::from_path(&dir.join(name))
            .map(|m| Box::new(m) as Box<dyn BridgeModel>)
            .map_err(|e| e.to_string());
    }
    by_name(name).ok_or_else(|| {
        let names: Vec<String> = builtin().iter().map(|m| m.name().to_string()).collect();
        format!(
            "no such built-in model '{name}' (the built-in ones are {}; FORCE+RUPTURE pairs \
             two) and not a fits file (*.toml)",
            names.join(", ")
        )
    })
}
