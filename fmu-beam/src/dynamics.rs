//! The dense matrices of the beam and their natural modes. The beam's time integration (the
//! static start, Newmark average acceleration with Rayleigh damping, the factorisations made
//! once) is that of the structural interface, `struct_interface::newmark`, on the sparse
//! copies of these matrices ([`to_sparse`]), the same integrator as the shell unit's.
//!
//! Modes: K φ = ω² M φ by the Cholesky factor L of M (M = L Lᵀ): the symmetric standard
//! problem L⁻¹ K L⁻ᵀ y = ω² y, φ = L⁻ᵀ y (Bathe, *Finite Element Procedures*, 1996, section
//! 10.2.5). The dense [`Cholesky`] (faer's dense LLᵀ) serves the modes and small tests.

// Index loops mirror the component notation of the substitutions.
#![allow(clippy::needless_range_loop)]

use crate::error::{BeamError, BeamFailure};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};

/// Matrix-vector product y = A x on dense storage (`y` overwritten).
pub fn matvec(a: &Mat<f64>, x: &[f64], y: &mut [f64]) {
    y.iter_mut().for_each(|v| *v = 0.0);
    for (j, &xj) in x.iter().enumerate() {
        if xj != 0.0 {
            let col = a.col(j);
            for (i, yi) in y.iter_mut().enumerate() {
                *yi += col[i] * xj;
            }
        }
    }
}

/// xᵀ A y.
pub fn quadratic(a: &Mat<f64>, x: &[f64], y: &[f64]) -> f64 {
    let mut s = 0.0;
    for (j, &yj) in y.iter().enumerate() {
        if yj != 0.0 {
            let col = a.col(j);
            s += yj
                * x.iter()
                    .enumerate()
                    .map(|(i, &xi)| xi * col[i])
                    .sum::<f64>();
        }
    }
    s
}

/// A Cholesky factor A = L Lᵀ of a symmetric positive definite matrix (faer's dense LLᵀ),
/// applied by column-oriented forward and back substitution (allocation-free, sequential).
#[derive(Debug, Clone)]
pub struct Cholesky {
    l: Mat<f64>,
}

impl Cholesky {
    /// Factorises `a`; `what` names the matrix in the error.
    pub fn new(a: &Mat<f64>, what: &'static str) -> Result<Self, BeamError> {
        let llt = a
            .llt(Side::Lower)
            .map_err(|_| BeamFailure::NotPositiveDefinite { what })?;
        Ok(Cholesky {
            l: llt.L().to_owned(),
        })
    }

    /// The lower factor L.
    pub fn factor(&self) -> &Mat<f64> {
        &self.l
    }

    /// Solves A x = b in place: L z = b, then Lᵀ x = z.
    pub fn solve(&self, b: &mut [f64]) {
        let n = b.len();
        for j in 0..n {
            let col = self.l.col(j);
            b[j] /= col[j];
            let bj = b[j];
            for i in j + 1..n {
                b[i] -= col[i] * bj;
            }
        }
        for i in (0..n).rev() {
            let col = self.l.col(i);
            let s: f64 = (i + 1..n).map(|j| col[j] * b[j]).sum();
            b[i] = (b[i] - s) / col[i];
        }
    }
}

/// Sparse copy of a dense matrix (entries exactly zero dropped).
pub fn to_sparse(a: &Mat<f64>) -> SparseColMat<usize, f64> {
    let mut t = Vec::new();
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if a[(i, j)] != 0.0 {
                t.push(Triplet::new(i, j, a[(i, j)]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(a.nrows(), a.ncols(), &t)
        .expect("indices within the matrix")
}

/// Natural modes of K_ff φ = ω² M_ff φ, increasing ω.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Circular frequencies ω [rad/s].
    pub omega: Vec<f64>,
    /// Mass-normalised shapes φᵀ M φ = 1 on the free dofs.
    pub shapes: Vec<Vec<f64>>,
}

/// All modes of (K, M) on the free dofs (module docs).
pub fn modes(k: &Mat<f64>, m: &Mat<f64>) -> Result<Modes, BeamError> {
    let n = k.nrows();
    let chol = Cholesky::new(m, "mass M_ff")?;
    let l = chol.factor();
    // X = L⁻¹ K (forward substitution per column), A = L⁻¹ Xᵀ = L⁻¹ K L⁻ᵀ (K symmetric).
    let forward = |b: &Mat<f64>| {
        let mut x = b.clone();
        for c in 0..n {
            for i in 0..n {
                let mut s = x[(i, c)];
                for j in 0..i {
                    s -= l[(i, j)] * x[(j, c)];
                }
                x[(i, c)] = s / l[(i, i)];
            }
        }
        x
    };
    let x = forward(k);
    let a = forward(&x.transpose().to_owned());
    let a = Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let eig = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| BeamFailure::Eigen { n })?;
    let (s, u) = (eig.S(), eig.U());
    let mut omega = Vec::with_capacity(n);
    let mut shapes = Vec::with_capacity(n);
    for c in 0..n {
        omega.push(s[c].max(0.0).sqrt());
        // φ = L⁻ᵀ y: back substitution with Lᵀ.
        let mut phi: Vec<f64> = (0..n).map(|i| u[(i, c)]).collect();
        for i in (0..n).rev() {
            let mut v = phi[i];
            for j in i + 1..n {
                v -= l[(j, i)] * phi[j];
            }
            phi[i] = v / l[(i, i)];
        }
        shapes.push(phi);
    }
    Ok(Modes { omega, shapes })
}
