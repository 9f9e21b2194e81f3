//! Load mapping from the aerodynamic load points to the beam nodes, and the load-point
//! displacements back through its transpose.
//!
//! A load point p (position x_p) with span station y_p lies in the element [y_i, y_{i+1}]
//! that brackets it, at η = (y_p − y_i)/(y_{i+1} − y_i). Its force F is moved to the axis point
//! a = (1 − η) X_i + η X_{i+1} with the transfer moment (x_p − a) × F (the chordwise offset
//! of the load from the shear-centre axis gives the torsion moment), and force and moment are
//! split between the two nodes by the lever rule:
//!
//! ```text
//! f_i = (1 − η) F,  m_i = (1 − η) r × F,   f_{i+1} = η F,  m_{i+1} = η r × F,   r = x_p − a,
//! ```
//!
//! which is statically equivalent: Σ f = F and Σ (X_n × f_n + m_n) = x_p × F about any point
//! (Σ_n w_n X_n = a). Writing f = G F, the load-point displacement is u_p = Gᵀ u =
//! (1 − η)(u_i + θ_i × r) + η (u_{i+1} + θ_{i+1} × r) (virtual work F·u_p = fᵀu): the rigid
//! section carried by the linearly interpolated axis motion, exact for a rigid-body motion of
//! the beam.

use crate::error::{BeamError, BeamFailure};
use wing::vec3::cross;

/// The map G of every load point: two nodes, their weights and the lever arm.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadMap {
    /// Per load point: (node i, node i + 1, η, r = x_p − a \[m\]).
    pub points: Vec<(usize, usize, f64, [f64; 3])>,
    /// Full dof count of the beam (6 per node).
    pub n_dof: usize,
}

impl LoadMap {
    /// The map of `load_points` \[m\] onto the beam with nodes `nodes` \[m\] (increasing y).
    pub fn new(nodes: &[[f64; 3]], load_points: &[[f64; 3]]) -> Result<Self, BeamError> {
        let (y0, y1) = (nodes[0][1], nodes[nodes.len() - 1][1]);
        let tol = 1e-9 * (y1 - y0).abs().max(1.0);
        let points = load_points
            .iter()
            .enumerate()
            .map(|(index, p)| {
                let y = p[1];
                if !(y >= y0 - tol && y <= y1 + tol) || nodes.len() < 2 {
                    return Err(BeamError::from(BeamFailure::LoadPointOutside {
                        index,
                        y,
                        span: y1,
                    }));
                }
                let e = nodes
                    .windows(2)
                    .position(|w| y <= w[1][1])
                    .unwrap_or(nodes.len() - 2);
                let (a, b) = (nodes[e], nodes[e + 1]);
                let eta = ((y - a[1]) / (b[1] - a[1])).clamp(0.0, 1.0);
                let axis = [0, 1, 2].map(|d| (1.0 - eta) * a[d] + eta * b[d]);
                Ok((e, e + 1, eta, [0, 1, 2].map(|d| p[d] - axis[d])))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(LoadMap {
            points,
            n_dof: 6 * nodes.len(),
        })
    }

    /// f = G F: nodal forces and moments (full length) of the load-point forces `f_lp`
    /// (3 per point, F_x, F_y, F_z) [N, N·m].
    pub fn spread(&self, f_lp: &[f64], f: &mut [f64]) {
        f.iter_mut().for_each(|v| *v = 0.0);
        for (p, &(i, j, eta, r)) in self.points.iter().enumerate() {
            let force = [f_lp[3 * p], f_lp[3 * p + 1], f_lp[3 * p + 2]];
            let moment = cross(r, force);
            for (node, w) in [(i, 1.0 - eta), (j, eta)] {
                for d in 0..3 {
                    f[6 * node + d] += w * force[d];
                    f[6 * node + 3 + d] += w * moment[d];
                }
            }
        }
    }

    /// u_lp = Gᵀ u: load-point displacements (3 per point) \[m\] of the full dof vector `u`.
    pub fn gather(&self, u: &[f64], u_lp: &mut [f64]) {
        for (p, &(i, j, eta, r)) in self.points.iter().enumerate() {
            let mut out = [0.0; 3];
            for (node, w) in [(i, 1.0 - eta), (j, eta)] {
                let t = [u[6 * node], u[6 * node + 1], u[6 * node + 2]];
                let th = [u[6 * node + 3], u[6 * node + 4], u[6 * node + 5]];
                let rot = cross(th, r);
                for d in 0..3 {
                    out[d] += w * (t[d] + rot[d]);
                }
            }
            u_lp[3 * p..3 * p + 3].copy_from_slice(&out);
        }
    }
}
