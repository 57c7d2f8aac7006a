//! Velocity Verlet: the half kicks and the drift, with the check of displacements since the
//! last rebuild.

use super::System;
use rayon::prelude::*;

/// The particles per thread of a per-particle pass (at least 1): these passes stream memory,
/// so each thread takes one contiguous share, the same share in every pass (rayon's caller
/// takes the first), rather than many small tasks.
pub(super) fn share(n: usize) -> usize {
    n.div_ceil(rayon::current_num_threads()).max(1)
}

impl System {
    /// Half a velocity kick with the current forces.
    pub(super) fn kick(&mut self) {
        let h = 0.5 * self.dt;
        let per = share(self.particles.len());
        let p = &mut self.particles;
        p.vel
            .par_iter_mut()
            .zip(p.omega.par_iter_mut())
            .zip(p.force.par_iter().zip(p.torque.par_iter()))
            .zip(p.mass.par_iter().zip(p.inertia.par_iter()))
            .with_min_len(per)
            .for_each(|(((v, w), (f, t)), (m, i))| {
                *v += f * (h / m);
                *w += t * (h / i);
            });
    }

    /// Moves the particles over the step at their velocities; whether some particle is now
    /// skin/2 or more from its position at the last rebuild (always, without one).
    pub(super) fn drift(&mut self) -> bool {
        let (dt, half2) = (self.dt, 0.25 * self.skin * self.skin);
        let per = share(self.particles.len());
        let p = &mut self.particles;
        if self.reference.len() != p.len() {
            p.pos
                .par_iter_mut()
                .zip(p.vel.par_iter())
                .with_min_len(per)
                .for_each(|(x, v)| *x += v * dt);
            return true;
        }
        p.pos
            .par_iter_mut()
            .zip(p.vel.par_iter().zip(self.reference.par_iter()))
            .with_min_len(per)
            .map(|(x, (v, x0))| {
                *x += v * dt;
                (*x - x0).norm_squared() >= half2
            })
            .reduce(|| false, |a, b| a | b)
    }
}
