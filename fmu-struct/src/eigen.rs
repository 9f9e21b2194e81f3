//! Lowest natural modes of K φ = ω² M φ by shift-invert Lanczos.
//!
//! The operator `(K − σM)⁻¹ M` on the free dofs is self-adjoint in the M inner product; its
//! largest eigenvalues θ give the eigenvalues `λ = ω² = σ + 1/θ` closest to the shift σ from
//! above. The Lanczos recursion in the M inner product with full (twice-applied, Gram-Schmidt)
//! reorthogonalisation follows Ericsson & Ruhe, Math. Comp. 35 (1980) 1251-1268, and
//! Grimes, Lewis & Simon, SIAM J. Matrix Anal. Appl. 15 (1994) 228-272; see also
//! \[FEP\] section 11.6. A Ritz pair is accepted when its residual bound `β_j |s_ji|` is below
//! 10⁻¹⁰ θ_i. One sparse Cholesky factorisation of K − σM serves all iterations.
//!
//! Limitation: in exact arithmetic a single-vector Lanczos sees one vector per repeated
//! eigenvalue; in floating point, full reorthogonalisation lets round-off bring the other
//! copies in (the test `double_eigenvalues_of_a_square_plate_are_both_found` checks this on
//! a symmetric plate), but this is not guaranteed for every start vector. The wing box has
//! simple eigenvalues.

#![warn(missing_docs)]
// Index loops mirror the textbook index notation; `!(x > y)` comparisons deliberately
// reject NaN as well.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::{SparseColMat, Triplet};
use faer::MatMut;
use nalgebra::{DMatrix, SymmetricEigen};
use struct_interface::SparseCholesky;
use struct_interface::StructError;
use struct_interface::{sparse_matvec, Assembled, DofMap};

/// Natural modes, sorted by increasing frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Circular frequencies ω [rad/s] (0 for a numerically negative eigenvalue).
    pub omega: Vec<f64>,
    /// Eigenvalues ω² [rad²/s²] as computed (may be slightly negative for rigid-body modes).
    pub omega_squared: Vec<f64>,
    /// Mode shapes, full length (zero on fixed dofs), mass-normalised: φᵀ M φ = 1.
    pub shapes: Vec<Vec<f64>>,
}

impl Modes {
    /// Frequencies f = ω / 2π \[Hz\].
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect()
    }
}

/// The shift-invert operator: `op(x, Mx_out, opx_out)`.
type Operator<'a> = dyn FnMut(&[f64], &mut Vec<f64>, &mut Vec<f64>) + 'a;

/// Relative residual tolerance for accepting a Ritz pair.
const TOL: f64 = 1e-10;

/// Largest accepted relative residual ‖K φ − ω² M φ‖ / ‖K φ‖ of a returned mode.
const RESIDUAL_CHECK: f64 = 1e-6;

/// Deterministic pseudo-random start vector (xorshift64*), entries in (−1, 1).
fn start_vector(n: usize, seed: u64) -> Vec<f64> {
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..n)
        .map(|_| {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            let r = x.wrapping_mul(0x2545_F491_4F6C_DD1D);
            (r >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The `m` lowest modes of the constrained structure, from shift-invert Lanczos with shift
/// `shift` = σ [rad²/s²]. σ must lie below the lowest eigenvalue (0 for a supported
/// structure; a small negative value such as −1 for a free-free one), otherwise K − σM is
/// indefinite and [`StructError::Singular`] is returned.
pub fn lowest_modes(
    asm: &Assembled,
    dofs: &DofMap,
    m: usize,
    shift: f64,
) -> Result<Modes, StructError> {
    if !shift.is_finite() {
        return Err(StructError::InvalidParameter {
            name: "shift",
            value: shift,
            reason: "must be finite",
        });
    }
    let nf = dofs.free_count();
    if m == 0 || m > nf {
        return Err(StructError::InvalidParameter {
            name: "number of modes m",
            value: m as f64,
            reason: "must be between 1 and the number of free dofs",
        });
    }
    let kff = dofs.reduce_matrix(&asm.k)?;
    let mff = dofs.reduce_matrix(&asm.m)?;
    let shifted = if shift == 0.0 {
        kff.clone()
    } else {
        combine(&kff, &mff, -shift)?
    };
    let chol =
        SparseCholesky::factorize(&shifted, "shifted stiffness K - shift*M", dofs.free_dofs())?;
    let mut mem = MemBuffer::new(chol.solve_scratch(1));
    // op(x) = (K − σM)⁻¹ M x; returns (op x, M x).
    let mut apply = |x: &[f64], mx: &mut Vec<f64>, out: &mut Vec<f64>| {
        sparse_matvec(&mff, x, mx);
        out.copy_from_slice(mx);
        chol.solve_with_stack(
            MatMut::from_column_major_slice_mut(out, nf, 1),
            MemStack::new(&mut mem),
        );
    };

    let max_steps = nf.min((4 * m + 60).max(2 * m + 20)).max(m);
    let max_total = nf.min(40 * m + 400);
    let mut q: Vec<Vec<f64>> = Vec::new();
    let mut mq: Vec<Vec<f64>> = Vec::new();
    let mut alpha: Vec<f64> = Vec::new();
    let mut beta: Vec<f64> = Vec::new(); // beta[j] couples q_j and q_{j+1}
    let mut mx = vec![0.0; nf];
    let mut w = vec![0.0; nf];
    let mut seed = 1u64;
    let mut limit = max_steps;
    let mut result: Option<(Vec<f64>, DMatrix<f64>)> = None;

    // Start (or restart after an invariant subspace) from a purified random vector.
    let new_start = |q: &Vec<Vec<f64>>,
                     mq: &Vec<Vec<f64>>,
                     seed: &mut u64,
                     apply: &mut Operator|
     -> Option<(Vec<f64>, Vec<f64>)> {
        for _ in 0..5 {
            let x = start_vector(nf, *seed);
            *seed += 1;
            let mut r = vec![0.0; nf];
            let mut tmp = vec![0.0; nf];
            apply(&x, &mut tmp, &mut r);
            for _ in 0..2 {
                for (qi, mqi) in q.iter().zip(mq) {
                    let c = dot(mqi, &r);
                    r.iter_mut().zip(qi).for_each(|(a, b)| *a -= c * b);
                }
            }
            let mut mr = vec![0.0; nf];
            sparse_matvec(&mff, &r, &mut mr);
            let nrm = dot(&r, &mr).sqrt();
            if nrm > 0.0 && nrm.is_finite() {
                r.iter_mut().for_each(|v| *v /= nrm);
                mr.iter_mut().for_each(|v| *v /= nrm);
                return Some((r, mr));
            }
        }
        None
    };

    let (q0, mq0) = new_start(&q, &mq, &mut seed, &mut apply).ok_or_else(|| {
        StructError::EigenNotConverged("could not build a start vector (M = 0?)".into())
    })?;
    q.push(q0);
    mq.push(mq0);
    loop {
        let j = q.len() - 1;
        // w = op q_j, then three-term recursion plus full reorthogonalisation.
        let qj = q[j].clone();
        apply(&qj, &mut mx, &mut w);
        let a_j = dot(&mq[j], &w);
        alpha.push(a_j);
        for _ in 0..2 {
            for (qi, mqi) in q.iter().zip(&mq) {
                let c = dot(mqi, &w);
                w.iter_mut().zip(qi).for_each(|(a, b)| *a -= c * b);
            }
        }
        sparse_matvec(&mff, &w, &mut mx);
        let b_j = dot(&w, &mx).max(0.0).sqrt();
        let steps = alpha.len();
        let breakdown = !(b_j > 1e-14 * a_j.abs().max(f64::MIN_POSITIVE));
        // Check convergence periodically and at breakdown / limits.
        if steps >= m && (steps.is_multiple_of(5) || breakdown || steps >= limit || steps >= nf) {
            let t = tridiagonal(&alpha, &beta);
            let eig = SymmetricEigen::new(t);
            let mut order: Vec<usize> = (0..steps).collect();
            order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
            let b_res = if breakdown { 0.0 } else { b_j };
            let converged = order[..m].iter().all(|&i| {
                let th = eig.eigenvalues[i];
                th > 0.0 && (b_res * eig.eigenvectors[(steps - 1, i)]).abs() <= TOL * th
            });
            if converged || steps >= nf {
                let thetas: Vec<f64> = order[..m].iter().map(|&i| eig.eigenvalues[i]).collect();
                let mut s = DMatrix::zeros(steps, m);
                for (c, &i) in order[..m].iter().enumerate() {
                    s.set_column(c, &eig.eigenvectors.column(i));
                }
                result = Some((thetas, s));
                break;
            }
            if steps >= limit {
                if limit >= max_total {
                    break;
                }
                limit = (limit * 2).min(max_total);
            }
        }
        if breakdown {
            // Invariant subspace found: continue from a fresh vector orthogonal to it.
            beta.push(0.0);
            match new_start(&q, &mq, &mut seed, &mut apply) {
                Some((qn, mqn)) => {
                    q.push(qn);
                    mq.push(mqn);
                }
                None => break,
            }
        } else {
            beta.push(b_j);
            w.iter_mut().for_each(|v| *v /= b_j);
            mx.iter_mut().for_each(|v| *v /= b_j);
            q.push(w.clone());
            mq.push(mx.clone());
        }
    }
    let (thetas, s) = result.ok_or_else(|| {
        StructError::EigenNotConverged(format!(
            "{m} modes not converged after {} Lanczos steps (shift {shift})",
            alpha.len()
        ))
    })?;
    let steps = s.nrows();
    let mut omega_squared = Vec::with_capacity(m);
    let mut shapes = Vec::with_capacity(m);
    for (c, &th) in thetas.iter().enumerate() {
        let mut x = vec![0.0; nf];
        for i in 0..steps {
            let sc = s[(i, c)];
            x.iter_mut().zip(&q[i]).for_each(|(a, b)| *a += sc * b);
        }
        sparse_matvec(&mff, &x, &mut mx);
        let nrm = dot(&x, &mx).sqrt();
        x.iter_mut().for_each(|v| *v /= nrm);
        let lambda = shift + 1.0 / th;
        // Explicit check of the Ritz pair: ‖K φ − λ M φ‖ ≤ RESIDUAL_CHECK ‖K φ‖ (free dofs).
        let mut kx = vec![0.0; nf];
        sparse_matvec(&kff, &x, &mut kx);
        sparse_matvec(&mff, &x, &mut mx);
        let num = kx
            .iter()
            .zip(&mx)
            .map(|(k, m)| (k - lambda * m).powi(2))
            .sum::<f64>()
            .sqrt();
        let den = kx
            .iter()
            .map(|k| k * k)
            .sum::<f64>()
            .sqrt()
            .max(f64::MIN_POSITIVE);
        if !(num <= RESIDUAL_CHECK * den) {
            return Err(StructError::EigenNotConverged(format!(
                "mode {} (omega^2 = {lambda:e}) has relative residual {:e} after {steps} Lanczos steps",
                c + 1,
                num / den
            )));
        }
        omega_squared.push(lambda);
        shapes.push(dofs.expand(&x)?);
    }
    let omega = omega_squared.iter().map(|&l| l.max(0.0).sqrt()).collect();
    Ok(Modes {
        omega,
        omega_squared,
        shapes,
    })
}

/// Symmetric tridiagonal matrix with diagonal `alpha` and off-diagonal `beta`.
fn tridiagonal(alpha: &[f64], beta: &[f64]) -> DMatrix<f64> {
    let n = alpha.len();
    let mut t = DMatrix::zeros(n, n);
    for i in 0..n {
        t[(i, i)] = alpha[i];
        if i + 1 < n {
            t[(i, i + 1)] = beta[i];
            t[(i + 1, i)] = beta[i];
        }
    }
    t
}

/// A + c B (same dimensions).
fn combine(
    a: &SparseColMat<usize, f64>,
    b: &SparseColMat<usize, f64>,
    c: f64,
) -> Result<SparseColMat<usize, f64>, StructError> {
    let mut trip = Vec::with_capacity(a.compute_nnz() + b.compute_nnz());
    for (mat, f) in [(a.as_ref(), 1.0), (b.as_ref(), c)] {
        for j in 0..mat.ncols() {
            for (i, &v) in mat.row_idx_of_col(j).zip(mat.val_of_col(j)) {
                trip.push(Triplet::new(i, j, f * v));
            }
        }
    }
    SparseColMat::try_new_from_triplets(a.nrows(), a.ncols(), &trip).map_err(|e| {
        StructError::Sparse {
            context: "K - shift*M",
            message: format!("{e:?}"),
        }
    })
}
