//! The load grid of the structural interface: per-panel forces \[N\] of the aerodynamic
//! lattice (docs/design.md section 3; 6 x 24 panels in the FMI interface, `wing::fmi::LOAD_GRID`),
//! their gathering into load-point vectors, checked, with the FMI variable named in errors,
//! and the load vectors a model keeps ([`LoadVectors`]).

use crate::config::MAX_TANGENT_CHANNELS;
use crate::error::ModelError;
use wing::panel_var;

/// Per-panel loads \[N\] of the load grid, index `i * ns + j` (docs/design.md section 3).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PanelLoads {
    /// F_x per panel \[N\].
    pub fx: Vec<f64>,
    /// F_y per panel \[N\].
    pub fy: Vec<f64>,
    /// F_z per panel \[N\].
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
    /// variable names in errors (e.g. `tangent 2 of `), reported with the time \[s\].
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

/// The load vectors of one time as a structural model keeps them (sized once, reused every
/// step): the panel loads gathered at the load points, 3 per point ([`PanelLoads::gather`]),
/// and mapped to the model's dofs by the unit's load map, for the physical loads and for
/// each tangent channel.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadVectors {
    /// Physical loads at the load points \[N\], 3 per point.
    pub f_lp: Vec<f64>,
    /// Tangent loads at the load points [N per unit of the channel's parameter], per channel.
    pub df_lp: Vec<Vec<f64>>,
    /// Physical nodal loads [N, N·m], full length.
    pub f_full: Vec<f64>,
    /// Tangent nodal loads, full length, per channel.
    pub df_full: Vec<Vec<f64>>,
}

impl LoadVectors {
    /// Zero loads for `n_points` load points, `n_dof` model dofs and `channels` tangent
    /// channels.
    pub fn zeros(n_points: usize, n_dof: usize, channels: usize) -> Self {
        LoadVectors {
            f_lp: vec![0.0; 3 * n_points],
            df_lp: vec![vec![0.0; 3 * n_points]; channels],
            f_full: vec![0.0; n_dof],
            df_full: vec![vec![0.0; n_dof]; channels],
        }
    }

    /// Gathers the loads at `time` \[s\] of an `nc` x `ns` grid at the load points: `loads` into
    /// [`LoadVectors::f_lp`] and tangent channel k into [`LoadVectors::df_lp`]`[k]`, after
    /// checking that there is one tangent load set per channel. Allocates nothing unless it
    /// fails.
    pub fn gather<E>(
        &mut self,
        loads: &PanelLoads,
        tangents: &[PanelLoads],
        nc: usize,
        ns: usize,
        time: f64,
    ) -> Result<(), ModelError<E>> {
        if tangents.len() != self.df_lp.len() {
            return Err(ModelError::TangentCount {
                expected: self.df_lp.len(),
                got: tangents.len(),
            });
        }
        loads.gather(nc, ns, "", time, &mut self.f_lp)?;
        const PREFIX: [&str; MAX_TANGENT_CHANNELS] =
            ["tangent 1 of ", "tangent 2 of ", "tangent 3 of "];
        for (k, (t, out)) in tangents.iter().zip(self.df_lp.iter_mut()).enumerate() {
            t.gather(nc, ns, PREFIX[k.min(MAX_TANGENT_CHANNELS - 1)], time, out)?;
        }
        Ok(())
    }

    /// Maps the load-point vectors to the nodal ones, physical and per channel, with the
    /// unit's load map `map(f_lp, f_full)` (which overwrites `f_full`).
    pub fn spread(&mut self, mut map: impl FnMut(&[f64], &mut [f64])) {
        map(&self.f_lp, &mut self.f_full);
        for (f, out) in self.df_lp.iter().zip(self.df_full.iter_mut()) {
            map(f, out);
        }
    }
}
