//! The energy quadratic forms of the full model: ½ uᵀKu, ½ vᵀMv and their tangents
//! uᵀK du, vᵀM dv, evaluated in one pass over the strict lower triangles of K and M.

use super::MAX_TANGENT_CHANNELS;
use struct_interface::Assembled;

/// ½ uᵀKu and ½ vᵀMv and their tangents in one pass over the strict lower triangles of the
/// symmetric K and M (union pattern), halving the memory traffic of two full-storage products:
/// xᵀAx = Σ_d a_dd x_d² + 2 Σ_{i>j} a_ij x_i x_j.
#[derive(Debug, Clone)]
pub struct EnergyForms {
    col_ptr: Vec<usize>,
    row: Vec<u32>,
    k: Vec<f64>,
    m: Vec<f64>,
    k_diag: Vec<f64>,
    m_diag: Vec<f64>,
}

/// Energies of one state and their tangents (see [`EnergyForms::evaluate`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Energies {
    /// ½ uᵀKu \[J\].
    pub strain: f64,
    /// ½ vᵀMv \[J\].
    pub kinetic: f64,
    /// uᵀK du_k \[J\] per tangent.
    pub strain_tangent: Vec<f64>,
    /// vᵀM dv_k \[J\] per tangent.
    pub kinetic_tangent: Vec<f64>,
}

impl EnergyForms {
    /// Splits K and M (symmetric, full storage) into diagonals and strict lower triangles.
    pub fn new(asm: &Assembled) -> Self {
        let n = asm.k.ncols();
        let (k, m) = (asm.k.as_ref(), asm.m.as_ref());
        let mut out = EnergyForms {
            col_ptr: vec![0],
            row: Vec::new(),
            k: Vec::new(),
            m: Vec::new(),
            k_diag: vec![0.0; n],
            m_diag: vec![0.0; n],
        };
        let mut col: Vec<(usize, f64, f64)> = Vec::new();
        for j in 0..n {
            col.clear();
            for (i, &v) in k.row_idx_of_col(j).zip(k.val_of_col(j)) {
                if i == j {
                    out.k_diag[j] += v;
                } else if i > j {
                    col.push((i, v, 0.0));
                }
            }
            for (i, &v) in m.row_idx_of_col(j).zip(m.val_of_col(j)) {
                if i == j {
                    out.m_diag[j] += v;
                } else if i > j {
                    col.push((i, 0.0, v));
                }
            }
            col.sort_by_key(|e| e.0);
            let mut e = 0;
            while e < col.len() {
                let (i, mut kv, mut mv) = col[e];
                e += 1;
                while e < col.len() && col[e].0 == i {
                    kv += col[e].1;
                    mv += col[e].2;
                    e += 1;
                }
                out.row.push(i as u32);
                out.k.push(kv);
                out.m.push(mv);
            }
            out.col_ptr.push(out.row.len());
        }
        out
    }

    /// ½ uᵀKu, ½ vᵀMv and, for each tangent state (du_k, dv_k), uᵀK du_k and vᵀM dv_k, with
    /// `du[k]`, `dv[k]` full-length vectors. One pass over the stored entries serves the
    /// state and all its tangents (at most [`MAX_TANGENT_CHANNELS`]; extra ones are ignored).
    pub fn evaluate(&self, u: &[f64], v: &[f64], du: &[&[f64]], dv: &[&[f64]], out: &mut Energies) {
        let nt = du.len().min(dv.len()).min(MAX_TANGENT_CHANNELS);
        out.strain_tangent.resize(nt, 0.0);
        out.kinetic_tangent.resize(nt, 0.0);
        let mut dse = [0.0; MAX_TANGENT_CHANNELS];
        let mut dke = [0.0; MAX_TANGENT_CHANNELS];
        let (se, ke) = match nt {
            0 => self.pass::<0>(u, v, du, dv, &mut dse, &mut dke),
            1 => self.pass::<1>(u, v, du, dv, &mut dse, &mut dke),
            2 => self.pass::<2>(u, v, du, dv, &mut dse, &mut dke),
            _ => self.pass::<MAX_TANGENT_CHANNELS>(u, v, du, dv, &mut dse, &mut dke),
        };
        out.strain = se;
        out.kinetic = ke;
        out.strain_tangent.copy_from_slice(&dse[..nt]);
        out.kinetic_tangent.copy_from_slice(&dke[..nt]);
    }

    /// The pass of [`EnergyForms::evaluate`] for `NT` tangents (unrolled at compile time):
    /// returns (½ uᵀKu, ½ vᵀMv) and accumulates uᵀK du_t, vᵀM dv_t into `dse[t]`, `dke[t]`.
    /// Per tangent the sums run in the same order as for the state alone.
    #[inline(always)]
    fn pass<const NT: usize>(
        &self,
        u: &[f64],
        v: &[f64],
        du: &[&[f64]],
        dv: &[&[f64]],
        dse: &mut [f64; MAX_TANGENT_CHANNELS],
        dke: &mut [f64; MAX_TANGENT_CHANNELS],
    ) -> (f64, f64) {
        let du: [&[f64]; NT] = std::array::from_fn(|t| du[t]);
        let dv: [&[f64]; NT] = std::array::from_fn(|t| dv[t]);
        let (mut se, mut ke) = (0.0, 0.0);
        for j in 0..self.k_diag.len() {
            let range = self.col_ptr[j]..self.col_ptr[j + 1];
            let rows = &self.row[range.clone()];
            let (kc, mc) = (&self.k[range.clone()], &self.m[range]);
            let (mut ku, mut mv) = (0.0, 0.0);
            let (mut kdu, mut mdv) = ([0.0; NT], [0.0; NT]);
            for e in 0..rows.len() {
                let i = rows[e] as usize;
                let (ke_, me_) = (kc[e], mc[e]);
                ku += ke_ * u[i];
                mv += me_ * v[i];
                for t in 0..NT {
                    kdu[t] += ke_ * du[t][i];
                    mdv[t] += me_ * dv[t][i];
                }
            }
            let (uj, vj) = (u[j], v[j]);
            se += 0.5 * self.k_diag[j] * uj * uj + ku * uj;
            ke += 0.5 * self.m_diag[j] * vj * vj + mv * vj;
            for t in 0..NT {
                let (dut, dvt) = (du[t][j], dv[t][j]);
                dse[t] += self.k_diag[j] * uj * dut + ku * dut + kdu[t] * uj;
                dke[t] += self.m_diag[j] * vj * dvt + mv * dvt + mdv[t] * vj;
            }
        }
        (se, ke)
    }
}
