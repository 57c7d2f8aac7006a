//! Spheres in structure-of-arrays form: one vector per quantity.

use nalgebra::Vector3;

/// 3-vector of f64.
pub type V3 = Vector3<f64>;

/// The particles of a scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// Stable identity (survives re-sorting).
    pub id: Vec<u32>,
    /// Material / species index.
    pub kind: Vec<u8>,
    /// Radius [m].
    pub radius: Vec<f64>,
    /// Mass [kg].
    pub mass: Vec<f64>,
    /// Moment of inertia (2/5 m r²) [kg m²].
    pub inertia: Vec<f64>,
    /// Position [m].
    pub pos: Vec<V3>,
    /// Velocity [m/s].
    pub vel: Vec<V3>,
    /// Angular velocity [rad/s].
    pub omega: Vec<V3>,
    /// Force accumulated this step [N].
    pub force: Vec<V3>,
    /// Torque accumulated this step [N m].
    pub torque: Vec<V3>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.id.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// Adds a sphere at rest.
    pub fn push(&mut self, kind: u8, radius: f64, density: f64, pos: V3) {
        let mass = density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        self.id.push(self.id.len() as u32);
        self.kind.push(kind);
        self.radius.push(radius);
        self.mass.push(mass);
        self.inertia.push(0.4 * mass * radius * radius);
        self.pos.push(pos);
        self.vel.push(V3::zeros());
        self.omega.push(V3::zeros());
        self.force.push(V3::zeros());
        self.torque.push(V3::zeros());
    }

    /// Checks that every array has one entry per particle, the ids are 0..n in some order,
    /// and every radius and mass is positive and finite.
    ///
    /// # Errors
    /// A message naming the array or the particle and its value.
    pub fn check(&self) -> crate::Result<()> {
        let n = self.len();
        for (len, what) in [
            (self.kind.len(), "kind"),
            (self.radius.len(), "radius"),
            (self.mass.len(), "mass"),
            (self.inertia.len(), "inertia"),
            (self.pos.len(), "position"),
            (self.vel.len(), "velocity"),
            (self.omega.len(), "angular velocity"),
            (self.force.len(), "force"),
            (self.torque.len(), "torque"),
        ] {
            if len != n {
                return Err(
                    format!("particles: {what} has {len} entries for {n} particles").into(),
                );
            }
        }
        let mut seen = vec![false; n];
        for (k, &id) in self.id.iter().enumerate() {
            let slot = seen.get_mut(id as usize);
            match slot {
                Some(s) if !*s => *s = true,
                _ => {
                    return Err(format!(
                        "particles: particle {k} has the id {id}, outside 0..{n} or repeated"
                    )
                    .into())
                }
            }
        }
        for (what, v) in [("radius [m]", &self.radius), ("mass [kg]", &self.mass)] {
            if let Some((k, x)) = v
                .iter()
                .enumerate()
                .find(|(_, x)| !(**x > 0.0 && x.is_finite()))
            {
                return Err(format!(
                    "particles: particle {k} has {what} = {x}, outside the valid range (0, inf)"
                )
                .into());
            }
        }
        Ok(())
    }

    /// The index of each particle id in these arrays (`index[id]`), into `index` (resized;
    /// ids are 0..len, as [`Particles::check`] requires).
    pub fn index_of_ids(&self, index: &mut Vec<usize>) {
        index.resize(self.len(), 0);
        for k in 0..self.len() {
            index[self.id[k] as usize] = k;
        }
    }

    /// Reorders every array by `perm` (new index k holds old particle perm[k]).
    pub fn permute(&mut self, perm: &[usize]) {
        fn apply<T: Copy + Send + Sync>(v: &mut Vec<T>, perm: &[usize]) {
            use rayon::prelude::*;
            *v = perm.par_iter().map(|&k| v[k]).collect();
        }
        apply(&mut self.id, perm);
        apply(&mut self.kind, perm);
        apply(&mut self.radius, perm);
        apply(&mut self.mass, perm);
        apply(&mut self.inertia, perm);
        apply(&mut self.pos, perm);
        apply(&mut self.vel, perm);
        apply(&mut self.omega, perm);
        apply(&mut self.force, perm);
        apply(&mut self.torque, perm);
    }

    /// Kinetic energy, translational + rotational [J], summed in index order.
    pub fn kinetic_energy(&self) -> f64 {
        self.sum(|k| self.translational(k) + self.rotational(k))
    }

    /// Kinetic energy of the first `n` particles, translational + rotational [J], summed in
    /// index order (a rank's own particles, which come first).
    pub fn kinetic_energy_of_first(&self, n: usize) -> f64 {
        (0..n.min(self.len()))
            .map(|k| self.translational(k) + self.rotational(k))
            .sum()
    }

    /// Translational kinetic energy Σ ½mv² [J] (LIGGGHTS's thermo `ke`).
    pub fn translational_energy(&self) -> f64 {
        self.sum(|k| self.translational(k))
    }

    /// Rotational kinetic energy Σ ½Iω² [J] (LIGGGHTS's `compute erotate/sphere`).
    pub fn rotational_energy(&self) -> f64 {
        self.sum(|k| self.rotational(k))
    }

    fn translational(&self, k: usize) -> f64 {
        0.5 * self.mass[k] * self.vel[k].norm_squared()
    }

    fn rotational(&self, k: usize) -> f64 {
        0.5 * self.inertia[k] * self.omega[k].norm_squared()
    }

    /// Σ f(k) over the particles in index order.
    fn sum(&self, f: impl Fn(usize) -> f64) -> f64 {
        (0..self.len()).map(f).sum()
    }
}
