//! The load grid of the structural interface: per-panel forces [N] of the aerodynamic
//! lattice (DESIGN.md section 3; 6 x 24 panels in the FMI interface, `wing::fmi::LOAD_GRID`),
//! and their gathering into load-point vectors, checked, with the FMI variable named in errors.

use crate::config::MAX_TANGENT_CHANNELS;
use crate::error::ModelError;
use wing::panel_var;

/// Per-panel loads [N] of the load grid, index `i * ns + j` (DESIGN.md section 3).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PanelLoads {
    /// F_x per panel [N].
    pub fx: Vec<f64>,
    /// F_y per panel [N].
    pub fy: Vec<f64>,
    /// F_z per panel [N].
    pub fz: Vec<f64>,
}

impl PanelLoads {
    /// Zero loads on `n` panels.
    pub fn zeros(n: usize) -> Self {
        PanelLoads {
            fx: vec![0.0; n],
            fy: vec![0.0; n],
            fz: vec![0.0; n],
        }
    }

    /// Copies the loads of an `nc` x `ns` grid into `out`, 3 per load point (x, y, z of point
    /// `i * ns + j`), checking the lengths and that every value is finite; `what` prefixes the
    /// variable names in errors (e.g. `tangent 2 of `), reported with the time [s].
    pub fn gather<E>(
        &self,
        nc: usize,
        ns: usize,
        what: &str,
        time: f64,
        out: &mut [f64],
    ) -> Result<(), ModelError<E>> {
        let n_lp = nc * ns;
        for (c, (name, v)) in [("Fx", &self.fx), ("Fy", &self.fy), ("Fz", &self.fz)]
            .into_iter()
            .enumerate()
        {
            if v.len() != n_lp {
                return Err(ModelError::LoadLength {
                    what: format!("{what}{name}"),
                    expected: n_lp,
                    got: v.len(),
                });
            }
            for (p, &x) in v.iter().enumerate() {
                if !x.is_finite() {
                    let variable = format!("{what}{}", panel_var(name, p / ns, p % ns));
                    return Err(ModelError::NonFiniteLoad {
                        variable,
                        value: x,
                        time,
                    });
                }
                out[3 * p + c] = x;
            }
        }
        Ok(())
    }
}

/// Gathers the loads of one time [s] into load-point vectors (3 per point, [`PanelLoads::gather`]):
/// `loads` into `f` and tangent channel k into `df[k]`, after checking that there is one
/// tangent load set per channel (`df.len()`). Allocates nothing unless it fails.
pub fn gather_channels<E>(
    loads: &PanelLoads,
    tangents: &[PanelLoads],
    nc: usize,
    ns: usize,
    time: f64,
    f: &mut [f64],
    df: &mut [Vec<f64>],
) -> Result<(), ModelError<E>> {
    if tangents.len() != df.len() {
        return Err(ModelError::TangentCount {
            expected: df.len(),
            got: tangents.len(),
        });
    }
    loads.gather(nc, ns, "", time, f)?;
    const PREFIX: [&str; MAX_TANGENT_CHANNELS] =
        ["tangent 1 of ", "tangent 2 of ", "tangent 3 of "];
    for (k, (t, out)) in tangents.iter().zip(df.iter_mut()).enumerate() {
        t.gather(nc, ns, PREFIX[k.min(MAX_TANGENT_CHANNELS - 1)], time, out)?;
    }
    Ok(())
}
