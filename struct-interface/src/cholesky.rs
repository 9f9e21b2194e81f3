//! Sparse Cholesky factorisation and the linear static solver K u = f.
//!
//! The free-free block of a symmetric positive-definite matrix is factorised as
//! `P A Pᵀ = L Lᵀ` (faer's supernodal sparse Cholesky with approximate-minimum-degree
//! ordering; Davis, *Direct Methods for Sparse Linear Systems*, SIAM 2006, chapters 4 and 7).
//! The ordering is AMD on the node graph with the dofs of a node kept together
//! (`node_block_ordering`; node of dof d = d / 6, the numbering of both units). The factorisation runs on one thread (`Par::Seq`), so results are bit-reproducible.
//!
//! Singularity check: a structure with a mechanism gives, in floating point, either a
//! non-positive pivot or a pivot that is round-off small compared with the diagonal of the
//! matrix. Both are reported as [`StructError::Singular`] naming the dof; the relative
//! threshold is [`PIVOT_TOLERANCE`].

// Index loops mirror the textbook index notation; `!(x > y)` comparisons deliberately
// reject NaN as well.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use crate::error::StructError;
use crate::sparse::DofMap;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, supernodal::SupernodalLltRef, CholeskySymbolicParams, LltRef,
    SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMat, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

/// Smallest accepted ratio `L_ii² / A_ii` of a Cholesky pivot to its diagonal entry
/// (dimensionless). Round-off-level pivots (mechanisms) fall far below; legitimate thin-shell
/// models in double precision stay well above.
pub const PIVOT_TOLERANCE: f64 = 1e-12;

/// Sparse LLᵀ factorisation of a symmetric positive-definite matrix (reduced numbering).
#[derive(Debug)]
pub struct SparseCholesky {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    min_pivot_ratio: f64,
}

impl SparseCholesky {
    /// Factorises `a` (square, symmetric, full or lower storage; only the lower triangle is
    /// read). `name` labels the matrix in errors; `model_dof[i]` is the model dof of row i
    /// (for error messages; pass `&[]` if unknown).
    pub fn factorize(
        a: &SparseColMat<usize, f64>,
        name: &'static str,
        model_dof: &[usize],
    ) -> Result<Self, StructError> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(StructError::DimensionMismatch {
                what: name,
                expected: n,
                got: a.ncols(),
            });
        }
        let sparse_err = |e: String| StructError::Sparse {
            context: name,
            message: e,
        };
        let node_perm =
            node_block_ordering(a, model_dof).map_err(|e| sparse_err(format!("{e:?}")))?;
        let ordering = match &node_perm {
            Some((fwd, inv)) => SymmetricOrdering::Custom(PermRef::new_checked(fwd, inv, n)),
            None => SymmetricOrdering::Amd,
        };
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            ordering,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .map_err(|e| sparse_err(format!("{e:?}")))?;
        let mut values = vec![0.0; symbolic.len_val()];
        let par = Par::Seq;
        let mut mem = MemBuffer::try_new(
            symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()),
        )
        .map_err(|e| sparse_err(format!("{e:?}")))?;
        // Diagonal of A (model order) for the pivot check.
        let mut diag = vec![0.0; n];
        let ar = a.as_ref();
        for j in 0..n {
            for (i, &v) in ar.row_idx_of_col(j).zip(ar.val_of_col(j)) {
                if i == j {
                    diag[j] = v;
                }
            }
        }
        let fwd: Vec<usize> = match symbolic.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        let singular = |pivot: usize, ratio: f64| {
            let free_dof = fwd.get(pivot).copied().unwrap_or(pivot);
            StructError::Singular {
                matrix: name,
                pivot,
                free_dof,
                model_dof: model_dof.get(free_dof).copied().unwrap_or(free_dof),
                ratio,
            }
        };
        let res = symbolic.factorize_numeric_llt::<f64>(
            &mut values,
            ar,
            Side::Lower,
            LltRegularization::default(),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        );
        match res {
            Ok(_) => {}
            Err(LltError::NonPositivePivot { index }) => {
                return Err(singular(index, 0.0));
            }
        }
        // Pivot check on the diagonal of L (supernodal storage: the leading square block).
        let mut min_ratio = f64::INFINITY;
        let mut min_at = 0;
        if let SymbolicCholeskyRaw::Supernodal(sn) = symbolic.raw() {
            let l = SupernodalLltRef::new(sn, &values);
            for s in 0..sn.n_supernodes() {
                let node = l.supernode(s);
                let start = node.start();
                let val = node.val();
                for j in 0..val.ncols() {
                    let p = start + j;
                    let ljj = val[(j, j)];
                    let ratio = ljj * ljj / diag[fwd[p]];
                    if !(ratio >= min_ratio) {
                        min_ratio = ratio;
                        min_at = p;
                    }
                }
            }
        }
        if n > 0 && !(min_ratio > PIVOT_TOLERANCE) {
            return Err(singular(min_at, min_ratio));
        }
        Ok(SparseCholesky {
            symbolic,
            values,
            min_pivot_ratio: min_ratio,
        })
    }

    /// Order n of the factorised matrix (reduced numbering): the length of the vectors it
    /// solves for.
    pub fn dim(&self) -> usize {
        self.symbolic.nrows()
    }

    /// Smallest pivot ratio `L_ii² / A_ii` found (a cheap conditioning indicator, ≤ 1).
    pub fn min_pivot_ratio(&self) -> f64 {
        self.min_pivot_ratio
    }

    /// Number of stored entries of L (fill-in indicator).
    pub fn factor_nnz(&self) -> usize {
        self.values.len()
    }

    /// Scratch needed by [`SparseCholesky::solve_with_stack`] for `ncols` right-hand sides.
    pub fn solve_scratch(&self, ncols: usize) -> StackReq {
        self.symbolic.solve_in_place_scratch::<f64>(ncols, Par::Seq)
    }

    /// Solves A X = B in place (`rhs`: dim × k, column major) using caller-provided scratch
    /// of at least [`SparseCholesky::solve_scratch`]`(k)`; allocation-free.
    pub fn solve_with_stack(&self, rhs: MatMut<'_, f64>, stack: &mut MemStack) {
        LltRef::<'_, usize, f64>::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            Par::Seq,
            stack,
        );
    }

    /// Solves A x = b in place for one vector (allocates its scratch).
    pub fn solve_vec(&self, b: &mut [f64]) {
        let mut mem = MemBuffer::new(self.solve_scratch(1));
        let n = b.len();
        self.solve_with_stack(
            MatMut::from_column_major_slice_mut(b, n, 1),
            MemStack::new(&mut mem),
        );
    }
}

/// Fill-reducing ordering by approximate minimum degree (Amestoy, Davis & Duff, SIAM J.
/// Matrix Anal. Appl. 17 (1996) 886-905) on the *node* graph, expanded to the dofs of each
/// node kept together: the 6×6 nodal blocks of a shell model then form supernodes, and the
/// ordering is cheaper and usually gives less fill than AMD on the scalar graph.
/// Returns `None` (use scalar AMD) if the dof → node map is not given.
#[allow(clippy::type_complexity)]
fn node_block_ordering(
    a: &SparseColMat<usize, f64>,
    model_dof: &[usize],
) -> Result<Option<(Vec<usize>, Vec<usize>)>, faer::sparse::FaerError> {
    let n = a.nrows();
    if model_dof.len() != n || n == 0 {
        return Ok(None);
    }
    // Compact node ids in order of first appearance, and the dofs of each node.
    let max_node = model_dof.iter().map(|d| d / 6).max().unwrap_or(0);
    let mut id = vec![usize::MAX; max_node + 1];
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut node_of = vec![0; n];
    for (i, &d) in model_dof.iter().enumerate() {
        let nd = d / 6;
        if id[nd] == usize::MAX {
            id[nd] = groups.len();
            groups.push(Vec::new());
        }
        groups[id[nd]].push(i);
        node_of[i] = id[nd];
    }
    let nn = groups.len();
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); nn];
    let ar = a.as_ref();
    for j in 0..n {
        for i in ar.row_idx_of_col(j) {
            adj[node_of[j]].push(node_of[i]);
            adj[node_of[i]].push(node_of[j]);
        }
    }
    let mut col_ptr = Vec::with_capacity(nn + 1);
    let mut row_idx = Vec::new();
    col_ptr.push(0);
    for (c, list) in adj.iter_mut().enumerate() {
        list.push(c);
        list.sort_unstable();
        list.dedup();
        row_idx.extend_from_slice(list);
        col_ptr.push(row_idx.len());
    }
    let graph = SymbolicSparseColMatRef::new_checked(nn, nn, &col_ptr, None, &row_idx);
    let mut perm = vec![0usize; nn];
    let mut perm_inv = vec![0usize; nn];
    let mut mem = MemBuffer::try_new(amd::order_scratch::<usize>(nn, row_idx.len()))?;
    amd::order(
        &mut perm,
        &mut perm_inv,
        graph,
        amd::Control::default(),
        MemStack::new(&mut mem),
    )?;
    let mut fwd = Vec::with_capacity(n);
    for &node in &perm {
        fwd.extend_from_slice(&groups[node]);
    }
    let mut inv = vec![0; n];
    for (p, &i) in fwd.iter().enumerate() {
        inv[i] = p;
    }
    Ok(Some((fwd, inv)))
}

fn check_finite(what: &'static str, v: &[f64]) -> Result<(), StructError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(StructError::NonFinite {
            what,
            index,
            value: v[index],
        }),
        None => Ok(()),
    }
}

/// Linear static solver: factorises the free-free block of K once, then solves K u = f
/// for any number of load vectors.
#[derive(Debug)]
pub struct StaticSolver {
    dofs: DofMap,
    chol: SparseCholesky,
}

impl StaticSolver {
    /// Factorises K_ff. `k_full` is the unconstrained n_dof × n_dof stiffness (e.g.
    /// [`crate::sparse::Assembled::k`]). Errors: [`StructError::Singular`] for a mechanism
    /// (e.g. no supports), naming the first bad dof.
    pub fn new(k_full: &SparseColMat<usize, f64>, dofs: &DofMap) -> Result<Self, StructError> {
        let kff = dofs.reduce_matrix(k_full)?;
        let chol = SparseCholesky::factorize(&kff, "stiffness K_ff", dofs.free_dofs())?;
        Ok(StaticSolver {
            dofs: dofs.clone(),
            chol,
        })
    }

    /// The constraint map used.
    pub fn dofs(&self) -> &DofMap {
        &self.dofs
    }

    /// The factorisation of K_ff.
    pub fn factor(&self) -> &SparseCholesky {
        &self.chol
    }

    /// Displacements u [m, rad] (full length, zero on fixed dofs) for the full-length load
    /// vector f [N, N·m]; loads on fixed dofs are reactions and ignored.
    pub fn solve(&self, f_full: &[f64]) -> Result<Vec<f64>, StructError> {
        check_finite("StaticSolver::solve load", f_full)?;
        let mut r = self.dofs.reduce(f_full)?;
        self.chol.solve_vec(&mut r);
        self.dofs.expand(&r)
    }

    /// Solves several load cases at once: `f` holds `ncols` full-length load vectors one after
    /// another (column major, n_dof × ncols); on return it holds the displacements.
    pub fn solve_in_place(&self, f: &mut [f64], ncols: usize) -> Result<(), StructError> {
        let n = self.dofs.dof_count();
        let nf = self.dofs.free_count();
        if f.len() != n * ncols {
            return Err(StructError::DimensionMismatch {
                what: "StaticSolver::solve_in_place loads",
                expected: n * ncols,
                got: f.len(),
            });
        }
        check_finite("StaticSolver::solve_in_place loads", f)?;
        let mut red = vec![0.0; nf * ncols];
        for c in 0..ncols {
            self.dofs
                .reduce_into(&f[c * n..(c + 1) * n], &mut red[c * nf..(c + 1) * nf])?;
        }
        let mut mem = MemBuffer::new(self.chol.solve_scratch(ncols));
        self.chol.solve_with_stack(
            MatMut::from_column_major_slice_mut(&mut red, nf, ncols),
            MemStack::new(&mut mem),
        );
        for c in 0..ncols {
            self.dofs
                .expand_into(&red[c * nf..(c + 1) * nf], &mut f[c * n..(c + 1) * n])?;
        }
        Ok(())
    }
}
