//! What a closed shot reports: the bridge's outputs at its end (S, β_j, the mismatch and the
//! volume with their Jacobian) and its neck (interior, or at a contact line).

use super::events::{Bracket, Event};
use super::{Neck, ShootingProblem, Shot, Z};
use crate::error::SolveError;
use crate::geometry::{cap_height, cap_volume_beta, cap_volume_beta_derivative, Partner};
use std::f64::consts::FRAC_PI_2;

impl ShootingProblem {
    /// Mismatch, V and their Jacobian at the end event; `phys` = (H*, β_i, S asked for).
    pub(super) fn outputs(
        &self,
        phys: [f64; 3],
        end: (Event, [f64; 2]),
        s_end: f64,
        z: &Z,
    ) -> Shot {
        let [h_star, beta_i, s_target] = phys;
        let (event, dpos) = end;
        let g = &self.geom;
        let sc = &self.scales;
        let l = sc.len;
        let (x, y, psi) = (z[0] * l, z[1] * l, z[2]);
        let w = z[3] * sc.vol;
        let h_i = cap_height(g.r_i, beta_i);
        let cap_i = cap_volume_beta(g.r_i, beta_i);
        // per output Q ∈ {mismatch, V}: ∇_ζ Q, ∂Q/∂P̃, explicit ∂Q/∂(h, b, σ)
        let (s, mismatch, v): (f64, f64, f64);
        let beta_j: Option<f64>;
        let dq: [[f64; 4]; 2];
        let (dq_pos, dq_u): ([f64; 2], [[f64; 3]; 2]);
        let cap_i_b = -cap_volume_beta_derivative(g.r_i, beta_i) * sc.b;
        match (event, g.partner) {
            (Event::Sphere { theta_j, .. }, Partner::Sphere { radius: r_j }) => {
                let bj = FRAC_PI_2 - theta_j - psi;
                s = x - cap_height(r_j, bj) - h_i;
                mismatch = (s - s_target) / sc.s;
                v = w - cap_i - cap_volume_beta(r_j, bj);
                beta_j = Some(bj);
                dq = [
                    [l / sc.s, 0.0, r_j * (theta_j + psi).cos() / sc.s, 0.0],
                    [0.0, 0.0, cap_volume_beta_derivative(r_j, bj), sc.vol],
                ];
                dq_pos = [0.0; 2];
                dq_u = [
                    [0.0, -g.r_i * beta_i.sin() * sc.b / sc.s, -1.0],
                    [0.0, cap_i_b, 0.0],
                ];
            }
            (Event::WallTangent { .. }, _) => {
                s = x - h_i;
                mismatch = (s - s_target) / sc.s;
                v = w - cap_i;
                beta_j = None;
                dq = [[l / sc.s, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, sc.vol]];
                dq_pos = [0.0; 2];
                dq_u = [
                    [0.0, -g.r_i * beta_i.sin() * sc.b / sc.s, -1.0],
                    [0.0, cap_i_b, 0.0],
                ];
            }
            (Event::Distance { p, rho }, Partner::Sphere { radius: r_j }) => {
                let (xx, yy) = (rho - (z[0] - p), z[1]);
                let rho2 = xx * xx + yy * yy;
                let bj = yy.atan2(xx);
                s = s_target;
                mismatch = psi + bj + g.theta_j - FRAC_PI_2;
                let cj = cap_volume_beta_derivative(r_j, bj);
                v = w - cap_i - cap_volume_beta(r_j, bj);
                beta_j = Some(bj);
                dq = [
                    [yy / rho2, xx / rho2, 1.0, 0.0],
                    [-cj * yy / rho2, -cj * xx / rho2, 0.0, sc.vol],
                ];
                // ∂/∂p: X = ρ − x̃ + p, so ∂X/∂p = 1 (as ∂X/∂c̃)
                dq_pos = [-yy / rho2, cj * yy / rho2];
                dq_u = [[0.0; 3], [0.0, cap_i_b, 0.0]];
            }
            (Event::Plane { .. }, _) => {
                s = s_target;
                mismatch = psi - (FRAC_PI_2 - g.theta_j);
                v = w - cap_i;
                beta_j = None;
                dq = [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, sc.vol]];
                dq_pos = [0.0; 2];
                dq_u = [[0.0; 3], [0.0, cap_i_b, 0.0]];
            }
            _ => unreachable!("end events match the partner by construction"),
        }
        let mut f = Z::zeros();
        self.rhs(h_star, None).eval(z, &mut f);
        let gr = event.grad(z);
        let g_pos = event.d_position(z);
        let gf: f64 = (0..4).map(|k| gr[k] * f[k]).sum();
        let mut jac = [[0.0; 3]; 2];
        for p in 0..3 {
            // sensitivities of the state (σ does not enter the ODE) and of the position P̃
            let zp: [f64; 4] = if p < 2 {
                std::array::from_fn(|k| z[4 + 4 * p + k])
            } else {
                [0.0; 4]
            };
            let pos_p = if p == 0 { 0.0 } else { dpos[p - 1] };
            let dsdp = -((0..4).map(|k| gr[k] * zp[k]).sum::<f64>() + g_pos * pos_p) / gf;
            for q in 0..2 {
                jac[q][p] = (0..4)
                    .map(|k| dq[q][k] * (zp[k] + f[k] * dsdp))
                    .sum::<f64>()
                    + dq_pos[q] * pos_p
                    + dq_u[q][p];
            }
        }
        Shot {
            h_star,
            beta_i,
            s,
            mismatch,
            v,
            beta_j,
            end: (x, y, psi),
            arc_length: s_end * l,
            jac,
            neck: None,
        }
    }

    /// The deepest interior minimum of y, or the thinner contact line if there is none.
    /// `y0`, `y_end` are the scaled contact-line radii.
    pub(super) fn neck(
        &self,
        h_star: f64,
        brackets: &[Bracket],
        y0: f64,
        y_end: f64,
    ) -> Result<Neck, SolveError> {
        let l = self.scales.len;
        let mut best: Option<(f64, f64, f64)> = None;
        for b in brackets {
            let (_, z) = self.refine(h_star, Event::Neck, *b)?;
            let y = z[1] * l;
            if best.is_none_or(|(_, yb, _)| y < yb) {
                best = Some((z[0] * l, y, z[3] * self.scales.vol));
            }
        }
        Ok(match best {
            Some((x, y, w)) if y <= y0.min(y_end) * l => Neck::Interior { x, y, w },
            // equal contact-line radii (to 1e-9): a symmetric bridge, split at its middle
            _ if (y0 - y_end).abs() <= 1e-9 * y0.max(y_end) => Neck::Symmetric,
            _ if y0 < y_end => Neck::ContactLineI,
            _ => Neck::ContactLineJ,
        })
    }
}
