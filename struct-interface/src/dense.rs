//! Dense fixed-size products of element matrices, shared by the units' elements: the
//! congruence Bᵀ A B, which the shell element forms at each Gauss point (K = Σ Bᵀ D B det J)
//! and the beam element for its rotation to the global frame (T_eᵀ k T_e).

// Index loops mirror the index notation of the products.
#![allow(clippy::needless_range_loop)]

/// `out += scale · Bᵀ (A B)` for A (M x M) and B (M x N): each entry of `out` accumulates
/// its terms in increasing order of the summation index; zero entries of A and of scale · B
/// are skipped (element matrices are sparse within their blocks).
pub fn add_congruence<const M: usize, const N: usize>(
    out: &mut [[f64; N]; N],
    a: &[[f64; M]; M],
    b: &[[f64; N]; M],
    scale: f64,
) {
    let mut ab = [[0.0; N]; M];
    for i in 0..M {
        for j in 0..M {
            if a[i][j] != 0.0 {
                for q in 0..N {
                    ab[i][q] += a[i][j] * b[j][q];
                }
            }
        }
    }
    for p in 0..N {
        for i in 0..M {
            let bp = b[i][p] * scale;
            if bp != 0.0 {
                for q in 0..N {
                    out[p][q] += bp * ab[i][q];
                }
            }
        }
    }
}
