//! A particle's state as the ranks send it: a fixed run of numbers per particle.

use super::wedges::Wedges;
use super::FULL;
use crate::engine::particles::{Particles, V3};

/// A particle's full state, as sent: the numbers of [`FULL`].
#[derive(Debug, Clone, Copy)]
pub(super) struct State {
    pub(super) gid: u32,
    pub(super) kind: u8,
    pub(super) radius: f64,
    pub(super) mass: f64,
    pub(super) inertia: f64,
    pub(super) pos: V3,
    pub(super) vel: V3,
    pub(super) omega: V3,
}

impl State {
    pub(super) fn of(p: &Particles, k: usize, gid: u32) -> Self {
        Self {
            gid,
            kind: p.kind[k],
            radius: p.radius[k],
            mass: p.mass[k],
            inertia: p.inertia[k],
            pos: p.pos[k],
            vel: p.vel[k],
            omega: p.omega[k],
        }
    }

    pub(super) fn turned(self, w: &Wedges, turn: i32) -> Self {
        Self {
            pos: w.turn(&self.pos, turn),
            vel: w.turn(&self.vel, turn),
            omega: w.turn(&self.omega, turn),
            ..self
        }
    }

    pub(super) fn write(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&[
            self.gid as f64,
            self.kind as f64,
            self.radius,
            self.mass,
            self.inertia,
        ]);
        for v in [self.pos, self.vel, self.omega] {
            out.extend_from_slice(v.as_slice());
        }
    }

    pub(super) fn read(x: &[f64]) -> Self {
        let v = |k: usize| V3::new(x[k], x[k + 1], x[k + 2]);
        Self {
            gid: x[0] as u32,
            kind: x[1] as u8,
            radius: x[2],
            mass: x[3],
            inertia: x[4],
            pos: v(5),
            vel: v(8),
            omega: v(11),
        }
    }

    pub(super) fn push(&self, p: &mut Particles) {
        p.id.push(p.id.len() as u32);
        p.kind.push(self.kind);
        p.radius.push(self.radius);
        p.mass.push(self.mass);
        p.inertia.push(self.inertia);
        p.pos.push(self.pos);
        p.vel.push(self.vel);
        p.omega.push(self.omega);
        p.force.push(V3::zeros());
        p.torque.push(V3::zeros());
    }
}

pub(super) fn states(x: &[f64]) -> impl Iterator<Item = State> + '_ {
    x.chunks_exact(FULL).map(State::read)
}
