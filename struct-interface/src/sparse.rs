//! Sparse matrices of a structure: the assembled K and M ([`Assembled`]), the products the
//! units evaluate on them (y = A x, xᵀ A y), and the split of the dofs into fixed and free
//! ones ([`DofMap`]) with the reduction of vectors and matrices to the free dofs.
//!
//! Dof numbering of both units: node n carries dofs `6 n + d`, d = u_x, u_y, u_z, θ_x, θ_y,
//! θ_z in the global frame [m, rad].

// Index loops mirror the textbook index notation.
#![allow(clippy::needless_range_loop)]

use crate::error::StructError;
use faer::sparse::{SparseColMat, Triplet};

/// The assembled, unconstrained global matrices of a structure (both full storage,
/// symmetric), on all its dofs; supports are applied with a [`DofMap`].
#[derive(Debug, Clone)]
pub struct Assembled {
    /// Stiffness K [N/m, N, N·m], n_dof × n_dof.
    pub k: SparseColMat<usize, f64>,
    /// Mass M [kg, kg·m, kg·m²], n_dof × n_dof.
    pub m: SparseColMat<usize, f64>,
}

impl Assembled {
    /// Number of dofs (6 per node in both units).
    pub fn dof_count(&self) -> usize {
        self.k.nrows()
    }
}

/// y = A x for a sparse column matrix (full storage) [units of A times x]. `y` is overwritten.
pub fn sparse_matvec(a: &SparseColMat<usize, f64>, x: &[f64], y: &mut [f64]) {
    y.iter_mut().for_each(|v| *v = 0.0);
    let a = a.as_ref();
    for j in 0..a.ncols() {
        let xj = x[j];
        if xj == 0.0 {
            continue;
        }
        for (i, v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            y[i] += v * xj;
        }
    }
}

/// xᵀ A y for a sparse matrix (full storage).
pub fn sparse_quadratic(a: &SparseColMat<usize, f64>, x: &[f64], y: &[f64]) -> f64 {
    let a = a.as_ref();
    let mut s = 0.0;
    for j in 0..a.ncols() {
        let yj = y[j];
        if yj == 0.0 {
            continue;
        }
        let mut col = 0.0;
        for (i, v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            col += v * x[i];
        }
        s += col * yj;
    }
    s
}

/// Split of the model dofs into fixed (zero displacement) and free ones.
///
/// Free dofs keep their model order; reduced vectors hold the free dofs only.
#[derive(Debug, Clone, PartialEq)]
pub struct DofMap {
    n_dof: usize,
    free: Vec<usize>,
    /// Model dof → position in the reduced vector, or `usize::MAX` if fixed.
    to_free: Vec<usize>,
}

impl DofMap {
    /// Builds the map for `n_dof` model dofs of which `fixed` (any order, duplicates allowed)
    /// are held at zero. Errors if a fixed dof is out of range.
    pub fn new(n_dof: usize, fixed: &[usize]) -> Result<Self, StructError> {
        let mut is_fixed = vec![false; n_dof];
        for &d in fixed {
            if d >= n_dof {
                return Err(StructError::DofOutOfRange {
                    dof: d,
                    n_dof,
                    context: "DofMap::new fixed dofs",
                });
            }
            is_fixed[d] = true;
        }
        let mut free = Vec::with_capacity(n_dof);
        let mut to_free = vec![usize::MAX; n_dof];
        for d in 0..n_dof {
            if !is_fixed[d] {
                to_free[d] = free.len();
                free.push(d);
            }
        }
        Ok(DofMap {
            n_dof,
            free,
            to_free,
        })
    }

    /// Number of model dofs.
    pub fn dof_count(&self) -> usize {
        self.n_dof
    }

    /// Number of free dofs (size of reduced vectors and matrices).
    pub fn free_count(&self) -> usize {
        self.free.len()
    }

    /// The free model dofs, ascending.
    pub fn free_dofs(&self) -> &[usize] {
        &self.free
    }

    /// Position of model dof `d` in reduced vectors, `None` if fixed or out of range.
    pub fn free_index(&self, d: usize) -> Option<usize> {
        self.to_free.get(d).copied().filter(|&i| i != usize::MAX)
    }

    fn check_len(
        &self,
        what: &'static str,
        expected: usize,
        got: usize,
    ) -> Result<(), StructError> {
        if expected != got {
            return Err(StructError::DimensionMismatch {
                what,
                expected,
                got,
            });
        }
        Ok(())
    }

    /// Free entries of a full-length vector.
    pub fn reduce(&self, full: &[f64]) -> Result<Vec<f64>, StructError> {
        let mut r = vec![0.0; self.free.len()];
        self.reduce_into(full, &mut r)?;
        Ok(r)
    }

    /// Free entries of `full` written into `reduced` (no allocation).
    pub fn reduce_into(&self, full: &[f64], reduced: &mut [f64]) -> Result<(), StructError> {
        self.check_len("DofMap::reduce full vector", self.n_dof, full.len())?;
        self.check_len(
            "DofMap::reduce reduced vector",
            self.free.len(),
            reduced.len(),
        )?;
        for (r, &d) in reduced.iter_mut().zip(&self.free) {
            *r = full[d];
        }
        Ok(())
    }

    /// Full-length vector from the free entries, zeros on fixed dofs.
    pub fn expand(&self, reduced: &[f64]) -> Result<Vec<f64>, StructError> {
        let mut f = vec![0.0; self.n_dof];
        self.expand_into(reduced, &mut f)?;
        Ok(f)
    }

    /// Writes the free entries into `full` and zeros on the fixed dofs (no allocation).
    pub fn expand_into(&self, reduced: &[f64], full: &mut [f64]) -> Result<(), StructError> {
        self.check_len(
            "DofMap::expand reduced vector",
            self.free.len(),
            reduced.len(),
        )?;
        self.check_len("DofMap::expand full vector", self.n_dof, full.len())?;
        full.iter_mut().for_each(|v| *v = 0.0);
        for (&r, &d) in reduced.iter().zip(&self.free) {
            full[d] = r;
        }
        Ok(())
    }

    /// Free-free block of a full n_dof × n_dof matrix.
    pub fn reduce_matrix(
        &self,
        a: &SparseColMat<usize, f64>,
    ) -> Result<SparseColMat<usize, f64>, StructError> {
        self.check_len("DofMap::reduce_matrix rows", self.n_dof, a.nrows())?;
        self.check_len("DofMap::reduce_matrix columns", self.n_dof, a.ncols())?;
        let a = a.as_ref();
        let mut trip = Vec::with_capacity(a.compute_nnz());
        for (jr, &j) in self.free.iter().enumerate() {
            for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                let ir = self.to_free[i];
                if ir != usize::MAX {
                    trip.push(Triplet::new(ir, jr, v));
                }
            }
        }
        let nf = self.free.len();
        SparseColMat::try_new_from_triplets(nf, nf, &trip).map_err(|e| StructError::Sparse {
            context: "DofMap::reduce_matrix",
            message: format!("{e:?}"),
        })
    }
}
