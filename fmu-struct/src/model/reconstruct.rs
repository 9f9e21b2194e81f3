//! The full displacement of the modal model at every step, for outputs that need every degree
//! of freedom (the KS aggregate `ks_displacement`, `struct_interface::aggregate`).
//!
//! With the modes Φ, the resultants r = C F and the residual flexibility R = K⁻¹ − ΦΩ⁻²Φᵀ
//! (`crate::modal`, module docs), u = Φ q + R G_R r + R f_c, f_c the constant (gravity) load.
//! The n × n_r matrix S = R G_R = K⁻¹G_R − Φ Ω⁻² Φ_Rᵀ is formed once from n_r static solves
//! (batched) once per process ([`super::Prepared::reconstruction`]), so a step costs one dense
//! product n × (m + n_r) and no sparse solve.

use crate::modal::{unit_resultant_responses, ModalBasis};
use faer::linalg::matmul::matmul;
use faer::reborrow::ReborrowMut;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use struct_interface::{StaticSolver, StructError};

/// The dense maps of u = [Φ S] [q; r] + u_c (module docs), shared by every model of a
/// prepared structure.
#[derive(Debug, Clone)]
pub struct Maps {
    /// [Φ S], n × (m + n_r), column-major.
    map: Mat<f64>,
    /// R f_c \[m, rad\], full length (zeros without a constant load).
    constant: Vec<f64>,
}

/// A model's reconstruction: the shared maps and its scratch.
#[derive(Debug, Clone)]
pub struct Reconstruction {
    maps: std::sync::Arc<Maps>,
    /// [q; r] (scratch).
    coords: Vec<f64>,
    /// u (scratch).
    u: Vec<f64>,
}

impl Reconstruction {
    /// Scratch for `maps`.
    pub fn new(maps: std::sync::Arc<Maps>) -> Self {
        let (n, k) = (maps.map.nrows(), maps.map.ncols());
        Reconstruction {
            maps,
            coords: vec![0.0; k],
            u: vec![0.0; n],
        }
    }

    /// u = Φ q + S r + R f_c \[m, rad\] for the modal coordinates `q` and the resultants `r`.
    pub fn displacement(&mut self, q: &[f64], r: &[f64]) -> &[f64] {
        let m = q.len();
        self.coords[..m].copy_from_slice(q);
        self.coords[m..].copy_from_slice(r);
        self.u.copy_from_slice(&self.maps.constant);
        let n = self.u.len();
        matmul(
            MatMut::from_column_major_slice_mut(&mut self.u, n, 1),
            Accum::Add,
            self.maps.map.as_ref(),
            MatRef::from_column_major_slice(&self.coords, self.coords.len(), 1),
            1.0,
            Par::Seq,
        );
        &self.u
    }
}

impl Maps {
    /// Forms Φ and S of `basis` with the factorised K of `solver`, and R f_c for the
    /// constant load `f_c` (full length) if any.
    pub fn new(
        basis: &ModalBasis,
        solver: &StaticSolver,
        f_c: Option<&[f64]>,
    ) -> Result<Self, StructError> {
        let (m, n_r) = (basis.m, basis.n_r);
        let n = basis.shapes.first().map_or(0, Vec::len);
        let mut map = Mat::<f64>::zeros(n, m + n_r);
        for (i, phi) in basis.shapes.iter().enumerate() {
            map.col_mut(i)
                .iter_mut()
                .zip(phi)
                .for_each(|(a, p)| *a = *p);
        }
        let w2inv: Vec<f64> = basis.omega.iter().map(|w| 1.0 / (w * w)).collect();
        unit_resultant_responses(&basis.space, solver, n, |c, u| {
            // S e_c = K⁻¹ G_R e_c − Σ_i φ_i ω_i⁻² (Φ_R)_ci.
            let mut col = map.col_mut(m + c);
            col.rb_mut().iter_mut().zip(u).for_each(|(a, v)| *a = *v);
            for (i, phi) in basis.shapes.iter().enumerate() {
                let s = w2inv[i] * basis.phi_r[c * m + i];
                col.rb_mut()
                    .iter_mut()
                    .zip(phi)
                    .for_each(|(a, p)| *a -= s * p);
            }
        })?;
        let constant = match f_c {
            Some(f) => basis.displacement(solver, &vec![0.0; m], f)?,
            None => vec![0.0; n],
        };
        Ok(Maps { map, constant })
    }
}
