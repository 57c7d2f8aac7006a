//! One model's force with another's rupture distance (and transfer ratio), as codes pair
//! them: LIGGGHTS's `easo/capillary/viscous` takes Soulié et al.'s force with Lian et al.'s
//! rupture distance. Named `FORCE+RUPTURE` on the command line and in scenes
//! (`soulie+lian`).

use crate::model::{BridgeModel, OutOfRange, Reference, Validity};
use crate::Contact;

/// The force of `force`, the rupture distance of `rupture`, and the transfer ratio of
/// `rupture` where it has one, else of `force`.
pub struct Combined {
    name: String,
    force: Box<dyn BridgeModel>,
    rupture: Box<dyn BridgeModel>,
}

impl Combined {
    /// `force`'s force with `rupture`'s rupture distance.
    pub fn new(force: Box<dyn BridgeModel>, rupture: Box<dyn BridgeModel>) -> Self {
        Self {
            name: format!("{}+{}", force.name(), rupture.name()),
            force,
            rupture,
        }
    }
}

impl BridgeModel for Combined {
    fn name(&self) -> &str {
        &self.name
    }
    fn reference(&self) -> Reference {
        let (f, r) = (self.force.reference(), self.rupture.reference());
        Reference::new(
            &format!("force: {}; rupture: {}", f.authors, r.authors),
            &format!("{}; {}", f.journal, r.journal),
            &format!("force {}; rupture {}", f.equations, r.equations),
        )
    }
    /// The force model's range (both are checked by [`BridgeModel::check`]).
    fn validity(&self) -> Validity {
        self.force.validity()
    }
    fn force(&self, c: &Contact) -> Option<f64> {
        self.force.force(c)
    }
    fn prepare_force(&self, c: &Contact) -> Option<crate::PreparedForce> {
        self.force.prepare_force(c)
    }
    fn rupture(&self, c: &Contact) -> Option<f64> {
        self.rupture.rupture(c)
    }
    fn transfer(&self, c: &Contact) -> Option<f64> {
        self.rupture.transfer(c).or_else(|| self.force.transfer(c))
    }
    fn check(&self, c: &Contact) -> Result<(), OutOfRange> {
        self.force.check(c)?;
        self.rupture.check(c)
    }
}

#[cfg(test)]
mod tests {
    use crate::{by_name, Contact};

    /// `soulie+lian` is Soulié's force and Lian's rupture distance, exactly (the same calls).
    #[test]
    fn combined_models_take_each_part_from_its_model() {
        let m = by_name("soulie+lian").unwrap();
        let (soulie, lian) = (by_name("soulie").unwrap(), by_name("lian").unwrap());
        let (c, _) = Contact::from_physical(1.0, Some(0.5), 0.35, 0.35, 0.01, 0.02);
        assert_eq!(m.name(), "soulie+lian");
        assert_eq!(m.force(&c), soulie.force(&c));
        assert_eq!(m.rupture(&c), lian.rupture(&c));
        assert!(soulie.rupture(&c).is_none() && m.rupture(&c).is_some());
        assert!(by_name("soulie+nothing").is_none());
    }
}
