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
//!
//! Resultants. Load points with the same bracketing stations and the same η (a chordwise
//! column of the lattice: one span station) share the connected nodes, W, c and J, so their
//! nodal forces depend on their loads only through the resultant force and moment about c,
//! R = (Σ F, Σ (p − c) × F): G = G_R C exactly, C the 6 n_g x 3 n_lp map to the resultants of
//! the n_g groups and G_R the nodal forces of a unit resultant,
//! f_i = w_i (F_R / W + (J⁻¹ M_R) × r_i) ([`Resultants`]). For the 6 x 24 load grid that is
//! 144 numbers instead of 432: the modal model works in that space.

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
    /// The load point's lattice panel covers no skin (the skin-pressure path on a box
    /// whose skins do not reach the panel: it needs `box.contour = full`).
    #[error("load point {index}: its lattice panel covers no skin (load_path = skin_pressure needs box.contour = full)")]
    NoSkin {
        /// Load point index.
        index: usize,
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

/// The resultants of the load points' groups (module docs): C and G_R. A *direct* space
/// ([`Resultants::direct`]) is the load-point forces themselves, C = I and G_R = G, for a map
/// that does not factor through the groups (the skin-pressure path, [`crate::pressure`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Resultants {
    /// Whether the space is the load-point forces themselves (C = I, dimension 3 n_lp).
    pub direct: bool,
    /// Number of groups n_g (the space has 6 n_g resultants: F then M about c per group).
    pub groups: usize,
    /// Group of each load point.
    pub group: Vec<usize>,
    /// Arm p − c of each load point from its group's centroid \[m\].
    pub arm: Vec<[f64; 3]>,
    /// Rows of G_R (the full dof count).
    pub n_dof: usize,
    /// G_R column pointers, length 6 n_g + 1.
    pub col_ptr: Vec<usize>,
    /// Row (dof) index of each entry of G_R.
    pub row: Vec<usize>,
    /// Value of each entry of G_R [N per N or per N·m].
    pub val: Vec<f64>,
}

impl Resultants {
    /// The direct space of a map G given as compressed columns (3 n_lp columns): C = I,
    /// G_R = G.
    pub fn direct(n_dof: usize, col_ptr: &[usize], row: &[usize], val: &[f64]) -> Self {
        Resultants {
            direct: true,
            groups: (col_ptr.len() - 1) / 3,
            group: Vec::new(),
            arm: Vec::new(),
            n_dof,
            col_ptr: col_ptr.to_vec(),
            row: row.to_vec(),
            val: val.to_vec(),
        }
    }

    /// Dimension of the resultant space: 6 n_g, or 3 n_lp for a direct space (whose
    /// `groups` is n_lp).
    pub fn dim(&self) -> usize {
        if self.direct {
            3 * self.groups
        } else {
            6 * self.groups
        }
    }

    /// R = C F: the resultants \[N, N·m\] of the load-point forces `f_lp` ((F_x, F_y, F_z) per
    /// point) into `r` (6 per group: force, then moment about the group's centroid).
    pub fn reduce(&self, f_lp: &[f64], r: &mut [f64]) {
        if self.direct {
            return r.copy_from_slice(&f_lp[..self.dim()]);
        }
        r.iter_mut().for_each(|x| *x = 0.0);
        for (p, (&g, a)) in self.group.iter().zip(&self.arm).enumerate() {
            let f = [f_lp[3 * p], f_lp[3 * p + 1], f_lp[3 * p + 2]];
            let m = cross(*a, f);
            let out = &mut r[6 * g..6 * g + 6];
            for d in 0..3 {
                out[d] += f[d];
                out[3 + d] += m[d];
            }
        }
    }

    /// u_lp = Cᵀ y: the load-point displacements of the generalised displacements `y` of the
    /// resultants (a translation and a rotation per group): u_p = y_F + y_M × (p − c).
    pub fn expand(&self, y: &[f64], u_lp: &mut [f64]) {
        if self.direct {
            return u_lp.copy_from_slice(&y[..self.dim()]);
        }
        for (p, (&g, a)) in self.group.iter().zip(&self.arm).enumerate() {
            let (t, w) = (&y[6 * g..6 * g + 3], &y[6 * g + 3..6 * g + 6]);
            let rot = cross([w[0], w[1], w[2]], *a);
            for d in 0..3 {
                u_lp[3 * p + d] = t[d] + rot[d];
            }
        }
    }

    /// Nodal forces f = G_R R \[N\] of the resultants `r`; `f` (n_dof) is overwritten.
    pub fn spread(&self, r: &[f64], f: &mut [f64]) {
        f.iter_mut().for_each(|x| *x = 0.0);
        for (col, &rc) in r.iter().enumerate().take(self.dim()) {
            if rc != 0.0 {
                for e in self.col_ptr[col]..self.col_ptr[col + 1] {
                    f[self.row[e]] += self.val[e] * rc;
                }
            }
        }
    }

    /// y = G_Rᵀ u (length 6 n_g) of the full displacement `u`; `y` is overwritten.
    pub fn gather(&self, u: &[f64], y: &mut [f64]) {
        for (col, out) in y.iter_mut().enumerate().take(self.dim()) {
            *out = (self.col_ptr[col]..self.col_ptr[col + 1])
                .map(|e| self.val[e] * u[self.row[e]])
                .sum();
        }
    }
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
    /// The same map through the resultants of the load points' groups, G = G_R C.
    pub resultants: Resultants,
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

/// Appends the six columns of G_R of one group (connected nodes `conn` with weights, centroid
/// `c`, W = `wsum`, J⁻¹ = `jinv`): a unit force e_k gives f_i = w_i e_k / W, a unit moment e_k
/// about c gives f_i = w_i (J⁻¹ e_k) × r_i.
fn push_resultant_columns(
    res: &mut Resultants,
    conn: &[(usize, f64)],
    nodes: &[[f64; 3]],
    c: [f64; 3],
    wsum: f64,
    jinv: &[[f64; 3]; 3],
) {
    for k in 0..6 {
        let mut entries: Vec<(usize, f64)> = Vec::with_capacity(3 * conn.len());
        for &(n, w) in conn {
            let r = [nodes[n][0] - c[0], nodes[n][1] - c[1], nodes[n][2] - c[2]];
            let f = if k < 3 {
                let mut e = [0.0; 3];
                e[k] = 1.0 / wsum;
                e
            } else {
                cross([jinv[0][k - 3], jinv[1][k - 3], jinv[2][k - 3]], r)
            };
            entries.extend(f.iter().enumerate().map(|(d, fd)| (6 * n + d, w * fd)));
        }
        entries.sort_by_key(|e| e.0);
        for (r, v) in entries {
            res.row.push(r);
            res.val.push(v);
        }
        res.col_ptr.push(res.row.len());
    }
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
        let mut res = Resultants {
            direct: false,
            groups: 0,
            group: Vec::with_capacity(load_points.len()),
            arm: Vec::with_capacity(load_points.len()),
            n_dof: wb.mesh.dof_count(),
            col_ptr: vec![0],
            row: Vec::new(),
            val: Vec::new(),
        };
        // Groups by (station, η bits): their centroid.
        let mut known: Vec<((usize, u64), [f64; 3])> = Vec::new();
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
            let id = (s, eta.to_bits());
            let g = match known.iter().position(|(k, _)| *k == id) {
                Some(g) => g,
                None => {
                    known.push((id, c));
                    push_resultant_columns(&mut res, &conn, nodes, c, wsum, &jinv);
                    known.len() - 1
                }
            };
            res.group.push(g);
            res.arm.push(arm);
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
        res.groups = known.len();
        Ok(LoadMap {
            n_dof: wb.mesh.dof_count(),
            n_points: load_points.len(),
            col_ptr,
            row,
            val,
            resultants: res,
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
