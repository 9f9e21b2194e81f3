//! Sobol' low-discrepancy sequence (Sobol' 1967; Bratley & Fox 1988, ACM TOMS 659) with
//! the Joe & Kuo (2008) direction numbers `new-joe-kuo-6.21201` for the first 21
//! dimensions, in Gray-code order (Antonov & Saleev 1979), and linear matrix scrambling
//! plus a digital shift (Matoušek 1998, "On the L2-discrepancy for anchored boxes"),
//! the scrambling scipy's `qmc.Sobol` uses.

use crate::error::UqError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Bits of precision of the generated points.
const BITS: usize = 32;

/// Joe–Kuo primitive polynomials (with leading and trailing 1) and initial direction
/// numbers m₁…m_s for dimensions 2…21 (dimension 1 is the van der Corput sequence).
const JOE_KUO: [(u32, &[u32]); 20] = [
    (3, &[1]),
    (7, &[1, 3]),
    (11, &[1, 3, 1]),
    (13, &[1, 1, 1]),
    (19, &[1, 1, 3, 3]),
    (25, &[1, 3, 5, 13]),
    (37, &[1, 1, 5, 5, 17]),
    (41, &[1, 1, 5, 5, 5]),
    (47, &[1, 1, 7, 11, 19]),
    (55, &[1, 1, 5, 1, 1]),
    (59, &[1, 1, 1, 3, 11]),
    (61, &[1, 3, 5, 5, 31]),
    (67, &[1, 3, 3, 9, 7, 49]),
    (91, &[1, 1, 1, 15, 21, 21]),
    (97, &[1, 3, 1, 13, 27, 49]),
    (103, &[1, 1, 1, 15, 7, 5]),
    (109, &[1, 3, 1, 15, 13, 25]),
    (115, &[1, 1, 5, 5, 19, 61]),
    (131, &[1, 3, 7, 11, 23, 15, 103]),
    (137, &[1, 3, 7, 13, 13, 15, 69]),
];

/// Largest supported dimension.
pub const MAX_DIM: usize = JOE_KUO.len() + 1;

/// Direction numbers v_{j,k} (k = 0…31) of dimension j as 32-bit integers, bit 31 − r
/// holding row r of the generator matrix column k (Bratley & Fox 1988, eq. 2.3).
fn direction_numbers(dim: usize) -> Vec<[u32; BITS]> {
    let mut out = Vec::with_capacity(dim);
    for j in 0..dim {
        let mut m = [0u64; BITS];
        if j == 0 {
            m = [1; BITS];
        } else {
            let (poly, init) = JOE_KUO[j - 1];
            let s = (32 - poly.leading_zeros() - 1) as usize;
            for (k, &mk) in init.iter().enumerate() {
                m[k] = mk as u64;
            }
            // m_k = 2^s m_{k−s} ⊕ m_{k−s} ⊕ ⊕_{i=1}^{s−1} 2^i a_i m_{k−i}, a_i = bit s−i of poly.
            for k in s..BITS {
                let mut v = (m[k - s] << s) ^ m[k - s];
                for i in 1..s {
                    if (poly >> (s - i)) & 1 == 1 {
                        v ^= m[k - i] << i;
                    }
                }
                m[k] = v;
            }
        }
        let mut v = [0u32; BITS];
        for k in 0..BITS {
            v[k] = (m[k] << (BITS - 1 - k)) as u32;
        }
        out.push(v);
    }
    out
}

/// A (possibly scrambled) Sobol' sequence generator.
#[derive(Clone, Debug)]
pub struct Sobol {
    directions: Vec<[u32; BITS]>,
    shift: Vec<u32>,
    state: Vec<u32>,
    index: u64,
}

impl Sobol {
    /// The unscrambled sequence in `dim` dimensions; its first point is the origin.
    pub fn new(dim: usize) -> Result<Self, UqError> {
        if dim == 0 || dim > MAX_DIM {
            return Err(UqError::setting(
                "Sobol dimension",
                dim,
                &format!("supported: 1..={MAX_DIM}"),
            ));
        }
        Ok(Sobol {
            directions: direction_numbers(dim),
            shift: vec![0; dim],
            state: vec![0; dim],
            index: 0,
        })
    }

    /// The linear-matrix-scrambled, digitally shifted sequence seeded by `seed`
    /// (Matoušek 1998): each generator matrix C_j is replaced by L_j C_j with L_j a random
    /// unit lower-triangular binary matrix, and every point is XOR-ed with a random shift.
    pub fn scrambled(dim: usize, seed: u64) -> Result<Self, UqError> {
        let mut s = Sobol::new(dim)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for j in 0..dim {
            // Row r of L (r = 0 is the most significant bit): ones on the diagonal, random
            // bits left of it. Applying L to a column c: bit r of L c = ⊕_{t ≤ r} L[r][t] c_t.
            let rows: Vec<u32> = (0..BITS)
                .map(|r| {
                    let diag = 1u32 << (BITS - 1 - r);
                    diag | (rng.random::<u32>() & !(diag | (diag - 1)))
                })
                .collect();
            for k in 0..BITS {
                let c = s.directions[j][k];
                let mut out = 0u32;
                for (r, row) in rows.iter().enumerate() {
                    if (row & c).count_ones() % 2 == 1 {
                        out |= 1 << (BITS - 1 - r);
                    }
                }
                s.directions[j][k] = out;
            }
            s.shift[j] = rng.random::<u32>();
        }
        s.state = s.shift.clone();
        Ok(s)
    }

    /// The next point in [0, 1)^d.
    pub fn next_point(&mut self) -> Vec<f64> {
        let p: Vec<f64> = self
            .state
            .iter()
            .map(|&s| s as f64 / 4294967296.0)
            .collect();
        // Gray-code update: flip the column of the lowest zero bit of the index.
        let c = (!self.index).trailing_zeros() as usize;
        if c < BITS {
            for (st, dir) in self.state.iter_mut().zip(&self.directions) {
                *st ^= dir[c];
            }
        }
        self.index += 1;
        p
    }

    /// The next `n` points.
    pub fn take(&mut self, n: usize) -> Vec<Vec<f64>> {
        (0..n).map(|_| self.next_point()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first points of the unscrambled 3-d sequence, as tabulated by Joe & Kuo.
    #[test]
    fn unscrambled_points_are_the_classic_ones() {
        let mut s = Sobol::new(3).unwrap();
        let p = s.take(4);
        assert_eq!(p[0], vec![0.0, 0.0, 0.0]);
        assert_eq!(p[1], vec![0.5, 0.5, 0.5]);
        assert_eq!(p[2], vec![0.75, 0.25, 0.25]);
        assert_eq!(p[3], vec![0.25, 0.75, 0.75]);
    }

    /// Every scrambled 2^m prefix is still a (0, m, 1)-net in each coordinate: exactly one
    /// point in each interval [k/2^m, (k+1)/2^m).
    #[test]
    fn scrambled_prefix_is_stratified() {
        let mut s = Sobol::scrambled(10, 7).unwrap();
        let p = s.take(256);
        for j in 0..10 {
            let mut seen = vec![false; 256];
            for x in &p {
                let k = (x[j] * 256.0) as usize;
                assert!(!seen[k], "dim {j} interval {k} hit twice");
                seen[k] = true;
            }
        }
        let mut other = Sobol::scrambled(10, 8).unwrap();
        assert_ne!(other.take(3), p[..3].to_vec());
    }
}
