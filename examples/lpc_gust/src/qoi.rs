//! The histories of a coupled run at the communication points and the study's quantities
//! of interest (docs/design.md section 4): maximum tip displacement and average strain
//! energy, and their gradients (the tangent at the arg-max step; the same average of the
//! tangents).

use post::Reduction;

/// Histories at the communication points t_k = k Δt.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Histories {
    /// t_k \[s\].
    pub time: Vec<f64>,
    /// Gust velocity at the root leading edge [m/s].
    pub gust_velocity: Vec<f64>,
    /// Aerodynamic lift of the half wing \[N\].
    pub lift: Vec<f64>,
    /// Mean vertical displacement of the tip rib \[m\].
    pub tip_dz: Vec<f64>,
    /// KS aggregate of |u| over every degree of freedom (`struct.ks_displacement`, 0 when the
    /// unit's `ks_rho` is 0) \[m\].
    pub ks_displacement: Vec<f64>,
    /// Strain energy \[J\].
    pub strain_energy: Vec<f64>,
    /// Kinetic energy \[J\].
    pub kinetic_energy: Vec<f64>,
    /// Work term Σ_p F_p · u_p of the current loads on the load-point displacements \[J\]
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
    /// max_k tip_dz(t_k) \[m\].
    pub max_tip_dz: f64,
    /// Average of strain_energy(t_k) \[J\] (mean or step average, as the setup says).
    pub avg_strain_energy: f64,
    /// Communication point of the maximum \[s\].
    pub time_of_max: f64,
    /// The companion script's maximum displacement: the KS aggregate (ρ = 300) of the
    /// per-time aggregates over every degree of freedom ([`Reduction::Ks`]) \[m\]; `None`
    /// when the run did not compute them.
    pub ks_max_displacement: Option<f64>,
    /// Gradient of `max_tip_dz`: the tangent at the arg-max step.
    pub max_tip_dz_gradient: Option<[f64; 3]>,
    /// Gradient of `avg_strain_energy`: the same average of the tangents.
    pub avg_strain_energy_gradient: Option<[f64; 3]>,
}

impl Histories {
    /// Reduces the histories to the QoIs (first maximum on ties), averaging the strain
    /// energy with `averaging` (mean or step average; [`post::Reduction`]).
    pub fn qois(&self, averaging: Reduction) -> Qois {
        let (max_tip_dz, arg) = Reduction::Max
            .apply(&self.tip_dz)
            .unwrap_or((f64::NAN, None));
        let avg_strain_energy = averaging
            .apply(&self.strain_energy)
            .map_or(f64::NAN, |(v, _)| v);
        let ks_max_displacement = match self.ks_displacement.first() {
            Some(v) if *v > 0.0 => Reduction::Ks.apply(&self.ks_displacement).map(|(v, _)| v),
            _ => None,
        };
        let has_tangents = !self.tip_dz_tangent.is_empty();
        let tangent = |hist: &[[f64; 3]], at: Option<usize>, r: Reduction| {
            [0, 1, 2].map(|k| {
                r.tangent(&hist.iter().map(|t| t[k]).collect::<Vec<_>>(), at)
                    .unwrap_or(f64::NAN)
            })
        };
        Qois {
            max_tip_dz,
            avg_strain_energy,
            ks_max_displacement,
            time_of_max: arg
                .and_then(|k| self.time.get(k).copied())
                .unwrap_or(f64::NAN),
            max_tip_dz_gradient: has_tangents
                .then(|| tangent(&self.tip_dz_tangent, arg, Reduction::Max)),
            avg_strain_energy_gradient: has_tangents
                .then(|| tangent(&self.strain_energy_tangent, None, averaging)),
        }
    }
}
