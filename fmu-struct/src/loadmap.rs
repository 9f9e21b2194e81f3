//! Load mapping from the aerodynamic load points to the wing-box nodes in the manner of an
//! RBE3 interpolation element (MSC Nastran Quick Reference Guide, RBE3; docs/design.md section 6).
//!
//! Each load point p (the reference, "dependent" point) is connected to the ring nodes of the
//! two box stations that bracket it in span, with weights w_i = 1 − η on the inboard ring and
//! η on the outboard ring (η the linear span coordinate of p between them). Translational
//! dofs only. With W = Σ w_i, the weighted centroid c = Σ w_i x_i / W, r_i = x_i − c and
//! the weighted polar tensor J = Σ w_i (|r_i|² I − r_i r_iᵀ), the nodal forces equivalent to
//! a force F at p are
//!
//! f_i = w_i (F / W + b × r_i),   b = J⁻¹ ((p − c) × F),
//!
//! which is the weighted least-squares distribution of RBE3: Σ f_i = F and
//! Σ (x_i − o) × f_i = (p − o) × F for every point o (force and moment equivalence; the
//! moment about p of the nodal forces vanishes). Writing f = G F (G: n_dof × 3 n_lp, column
//! 3 p + c for the force component c of load point p), the displacement of the load points is
//! u_lp = Gᵀ u (virtual work F·u_p = Σ f_i·u_i); for any rigid-body motion of the box it is
//! the rigid motion of the load points.

use crate::wingbox::WingBox;
use thiserror::Error;
use wing::vec3::cross;

/// A load point the RBE3 mapping cannot connect to the box.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LoadMapError {
    /// The load point's span station lies outside the box.
    #[error("load point {index} at y = {y} m lies outside the box span [0, {span}] m")]
    OutsideSpan {
        /// Load point index (`i * ns + j`).
        index: usize,
        /// Its span station \[m\].
        y: f64,
        /// The box span b/2 \[m\].
        span: f64,
    },
    /// The connected nodes are (nearly) collinear, so the moment cannot be distributed.
    #[error(
        "load point {index}: the connected box nodes cannot carry a moment (singular polar tensor)"
    )]
    Singular {
        /// Load point index.
        index: usize,
    },
}

/// The RBE3 map G as a compressed-column sparse matrix (n_dof rows, 3 n_lp columns).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadMap {
    /// Rows (full dof count 6 n_nodes).
    pub n_dof: usize,
    /// Number of load points n_lp (columns = 3 n_lp).
    pub n_points: usize,
    /// Column pointers, length 3 n_lp + 1.
    pub col_ptr: Vec<usize>,
    /// Row (dof) index of each entry.
    pub row: Vec<usize>,
    /// Value of each entry [N per N].
    pub val: Vec<f64>,
}

/// Inverse of a symmetric 3x3 matrix by cofactors; `None` when its determinant is below
/// `1e-12` times the cube of its largest diagonal entry (relative singularity).
fn inverse3(a: [[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let c = |r: usize, s: usize| {
        let (r1, r2, s1, s2) = ((r + 1) % 3, (r + 2) % 3, (s + 1) % 3, (s + 2) % 3);
        a[r1][s1] * a[r2][s2] - a[r1][s2] * a[r2][s1]
    };
    let det = a[0][0] * c(0, 0) + a[0][1] * c(0, 1) + a[0][2] * c(0, 2);
    let scale = a[0][0].max(a[1][1]).max(a[2][2]);
    if !(det.is_finite() && det > 1e-12 * scale * scale * scale) {
        return None;
    }
    let mut inv = [[0.0; 3]; 3];
    for (r, row) in inv.iter_mut().enumerate() {
        for (s, v) in row.iter_mut().enumerate() {
            *v = c(s, r) / det;
        }
    }
    Some(inv)
}

impl LoadMap {
    /// Builds G for `load_points` \[m\] (order of the lattice, `i * ns + j`) on the box `wb`.
    pub fn rbe3(wb: &WingBox, load_points: &[[f64; 3]]) -> Result<Self, LoadMapError> {
        let nodes = &wb.mesh.nodes;
        let st = &wb.stations;
        let span = st[st.len() - 1].y;
        let tol = 1e-9 * span;
        let mut col_ptr = vec![0];
        let (mut row, mut val) = (Vec::new(), Vec::new());
        for (index, &p) in load_points.iter().enumerate() {
            let y = p[1];
            if !(y.is_finite() && y >= -tol && y <= span + tol) {
                return Err(LoadMapError::OutsideSpan { index, y, span });
            }
            // Bracketing stations: y_s <= y <= y_{s+1}.
            let s = st.partition_point(|q| q.y <= y).clamp(1, st.len() - 1) - 1;
            let eta = ((y - st[s].y) / (st[s + 1].y - st[s].y)).clamp(0.0, 1.0);
            let mut conn: Vec<(usize, f64)> = Vec::new();
            for (ring, w) in [(&st[s].ring, 1.0 - eta), (&st[s + 1].ring, eta)] {
                if w > 0.0 {
                    conn.extend(ring.iter().map(|&n| (n, w)));
                }
            }
            let wsum: f64 = conn.iter().map(|c| c.1).sum();
            let mut c = [0.0; 3];
            for &(n, w) in &conn {
                for d in 0..3 {
                    c[d] += w * nodes[n][d] / wsum;
                }
            }
            let mut jt = [[0.0; 3]; 3];
            for &(n, w) in &conn {
                let r = [nodes[n][0] - c[0], nodes[n][1] - c[1], nodes[n][2] - c[2]];
                let rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                for a in 0..3 {
                    for b in 0..3 {
                        jt[a][b] += w * (if a == b { rr } else { 0.0 } - r[a] * r[b]);
                    }
                }
            }
            let jinv = inverse3(jt).ok_or(LoadMapError::Singular { index })?;
            let arm = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            for comp in 0..3 {
                let mut e = [0.0; 3];
                e[comp] = 1.0;
                let m = cross(arm, e);
                let b =
                    [0, 1, 2].map(|a| jinv[a][0] * m[0] + jinv[a][1] * m[1] + jinv[a][2] * m[2]);
                let mut entries: Vec<(usize, f64)> = Vec::with_capacity(3 * conn.len());
                for &(n, w) in &conn {
                    let r = [nodes[n][0] - c[0], nodes[n][1] - c[1], nodes[n][2] - c[2]];
                    let br = cross(b, r);
                    for d in 0..3 {
                        entries.push((6 * n + d, w * (e[d] / wsum + br[d])));
                    }
                }
                entries.sort_by_key(|e| e.0);
                for (r, v) in entries {
                    row.push(r);
                    val.push(v);
                }
                col_ptr.push(row.len());
            }
        }
        Ok(LoadMap {
            n_dof: wb.mesh.dof_count(),
            n_points: load_points.len(),
            col_ptr,
            row,
            val,
        })
    }

    /// Nodal forces f = G F \[N\]: `loads` holds (F_x, F_y, F_z) of each load point in turn
    /// (length 3 n_lp); `f` (length n_dof) is overwritten.
    pub fn spread(&self, loads: &[f64], f: &mut [f64]) {
        f.iter_mut().for_each(|x| *x = 0.0);
        for (col, &fc) in loads.iter().enumerate().take(3 * self.n_points) {
            if fc != 0.0 {
                for e in self.col_ptr[col]..self.col_ptr[col + 1] {
                    f[self.row[e]] += self.val[e] * fc;
                }
            }
        }
    }

    /// Load-point displacements u_lp = Gᵀ u \[m\] (length 3 n_lp, (u_x, u_y, u_z) per point) of
    /// the full displacement vector `u`; `u_lp` is overwritten.
    pub fn gather(&self, u: &[f64], u_lp: &mut [f64]) {
        for (col, out) in u_lp.iter_mut().enumerate().take(3 * self.n_points) {
            *out = (self.col_ptr[col]..self.col_ptr[col + 1])
                .map(|e| self.val[e] * u[self.row[e]])
                .sum();
        }
    }

    /// Column `col` of G as (dof, value) pairs.
    pub fn column(&self, col: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        (self.col_ptr[col]..self.col_ptr[col + 1]).map(move |e| (self.row[e], self.val[e]))
    }
}
