//! Trajectories at the communication points and the study's quantities of interest
//! (DESIGN.md section 4): maximum tip displacement and average strain energy, and their
//! gradients (the tangent at the arg-max step; the same average of the tangents).

use crate::setup::Averaging;

/// Histories at the communication points t_k = k Δt.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectories {
    /// t_k [s].
    pub time: Vec<f64>,
    /// Gust velocity at the root leading edge [m/s].
    pub gust_velocity: Vec<f64>,
    /// Aerodynamic lift of the half wing [N].
    pub lift: Vec<f64>,
    /// Mean vertical displacement of the tip rib [m].
    pub tip_dz: Vec<f64>,
    /// Strain energy [J].
    pub strain_energy: Vec<f64>,
    /// Kinetic energy [J].
    pub kinetic_energy: Vec<f64>,
    /// Work term Σ_p F_p · u_p of the current loads on the load-point displacements [J]
    /// (so that SE + KE − this is the total energy of the structure under constant loads).
    pub load_work: Vec<f64>,
    /// With tangents: d tip_dz / d p_k at each step, k = 0..3 (V_inf, l_g, Vp).
    pub tip_dz_tangent: Vec<[f64; 3]>,
    /// With tangents: d strain_energy / d p_k at each step.
    pub strain_energy_tangent: Vec<[f64; 3]>,
}

/// The two QoIs and, with tangents, their gradients w.r.t. (V_inf, l_g, Vp).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Qois {
    /// max_k tip_dz(t_k) [m].
    pub max_tip_dz: f64,
    /// Average of strain_energy(t_k) [J] ([`Averaging`]).
    pub avg_strain_energy: f64,
    /// Communication point of the maximum [s].
    pub time_of_max: f64,
    /// Gradient of `max_tip_dz`: the tangent at the arg-max step.
    pub max_tip_dz_gradient: Option<[f64; 3]>,
    /// Gradient of `avg_strain_energy`: the same average of the tangents.
    pub avg_strain_energy_gradient: Option<[f64; 3]>,
}

impl Trajectories {
    /// Reduces the histories to the QoIs (first maximum on ties), averaging the strain
    /// energy as `averaging` says.
    pub fn qois(&self, averaging: Averaging) -> Qois {
        let mut arg = 0;
        for (k, &v) in self.tip_dz.iter().enumerate() {
            if v > self.tip_dz[arg] {
                arg = k;
            }
        }
        let points = self.strain_energy.len().max(1);
        let n = match averaging {
            Averaging::Mean => points,
            Averaging::StepAverage => (points - 1).max(1),
        } as f64;
        let mean = self.strain_energy.iter().sum::<f64>() / n;
        let has_tangents = !self.tip_dz_tangent.is_empty();
        let mean_tangent = has_tangents.then(|| {
            let mut g = [0.0; 3];
            for t in &self.strain_energy_tangent {
                for k in 0..3 {
                    g[k] += t[k] / n;
                }
            }
            g
        });
        Qois {
            max_tip_dz: self.tip_dz.get(arg).copied().unwrap_or(f64::NAN),
            avg_strain_energy: mean,
            time_of_max: self.time.get(arg).copied().unwrap_or(f64::NAN),
            max_tip_dz_gradient: has_tangents.then(|| self.tip_dz_tangent[arg]),
            avg_strain_energy_gradient: mean_tangent,
        }
    }
}
