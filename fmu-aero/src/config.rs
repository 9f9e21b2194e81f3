//! Run configuration of the aerodynamic unit and its validation (docs/design.md sections 4, 11).

use crate::AeroError;

/// Shape of the vertical gust.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GustProfile {
    /// 1-minus-cosine gust of docs/design.md section 5:
    /// `Vg(τ) = ½ Vp (1 − cos(2π (τ − T0) V_inf / l_g))` for `T0 < τ < T0 + l_g / V_inf`.
    #[default]
    OneMinusCosine,
    /// Sharp-edged gust: `Vg(τ) = Vp` for `τ > T0`, else 0 (the Küssner problem).
    Step,
}

/// How the peak velocity Vp scales the 1-cos profile (FMI parameter `gust_convention`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GustConvention {
    /// The paper's equation (its section 2.2): Vg = ½ Vp (1 − cos(·)), whose largest value
    /// is Vp (`gust_convention = "paper"`).
    #[default]
    Paper,
    /// The companion script's form: Vg = Vp (1 − cos(·)), whose largest value is 2 Vp
    /// (`gust_convention = "script"`).
    Script,
}

impl GustConvention {
    /// Reads the FMI parameter value `paper` or `script`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "paper" => Some(GustConvention::Paper),
            "script" => Some(GustConvention::Script),
            _ => None,
        }
    }

    /// Amplitude of the cosine term per unit Vp: ½ (paper) or 1 (script) [-].
    pub fn amplitude(self) -> f64 {
        match self {
            GustConvention::Paper => 0.5,
            GustConvention::Script => 1.0,
        }
    }
}

/// How the gust reaches the collocation points (FMI parameter `gust_penetration`,
/// docs/design.md section 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum GustPenetration {
    /// Frozen in the air and convected with V_inf: a point at x sees
    /// V_g(t − (x − x_LE,root)/V_inf) (the default, the only choice of the response kernel).
    #[default]
    Convected,
    /// One vertical velocity at every point, the root leading edge's V_g(t) (the companion
    /// script's gust, docs/design.md section 5).
    Uniform,
}

impl GustPenetration {
    /// Reads the FMI parameter value `convected` or `uniform`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "convected" => Some(GustPenetration::Convected),
            "uniform" => Some(GustPenetration::Uniform),
            _ => None,
        }
    }
}

/// Which aerodynamic model the unit solves (FMI parameter `aerodynamics`, docs/design.md
/// section 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Aerodynamics {
    /// The unsteady vortex lattice with its shed wake (time marching or the response kernel).
    #[default]
    Unsteady,
    /// The steady lattice solved for the instantaneous onset flow at every time, no wake
    /// memory and no ∂Γ/∂t ([`crate::QuasiSteadySolver`]).
    QuasiSteady,
}

impl Aerodynamics {
    /// Reads the FMI parameter value `unsteady` or `quasi-steady`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "unsteady" => Some(Aerodynamics::Unsteady),
            "quasi-steady" => Some(Aerodynamics::QuasiSteady),
            _ => None,
        }
    }
}

/// The gust: profile, convention, length, peak, onset and penetration (FMI parameters
/// `gust_convention`, `gust_length`, `gust_peak`, `gust_onset`, `gust_penetration`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GustConfig {
    /// Shape of the gust: 1-cos (the only one the FMU offers) or the sharp-edged step.
    pub profile: GustProfile,
    /// Amplitude convention of the 1-cos profile.
    pub convention: GustConvention,
    /// Gust length l_g \[m\] (the full wavelength of the 1-cos; unused by [`GustProfile::Step`]).
    pub length: f64,
    /// Peak vertical velocity Vp [m/s], positive up.
    pub peak: f64,
    /// Time T0 \[s\] at which the gust front reaches the root leading edge.
    pub onset: f64,
    /// Convected with the flow (the default) or uniform over the wing.
    pub penetration: GustPenetration,
}

impl Default for GustConfig {
    /// The nominal gust of docs/design.md section 4: 1-cos, l_g = 6 m, Vp = 10 m/s, T0 = 0.05 s.
    fn default() -> Self {
        GustConfig {
            profile: GustProfile::OneMinusCosine,
            convention: GustConvention::Paper,
            length: 6.0,
            peak: 10.0,
            onset: 0.05,
            penetration: GustPenetration::Convected,
        }
    }
}

/// State of the wing and its wake at t = 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Start {
    /// Converged steady solution with a wake of the same finite length (`wake_rows` rows,
    /// all carrying the steady trailing-edge circulation): the exact fixed point of the
    /// marching scheme without gust (docs/design.md section 5, time marching).
    #[default]
    SteadyWake,
    /// Impulsive start: the wing is set in motion at t = 0 with no wake (Wagner problem).
    Impulsive,
}

/// Which trailing-edge circulation a wake row carries (docs/design.md section 5, time
/// marching).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Shedding {
    /// Katz & Plotkin (section 13.8): row k carries the trailing-edge circulation of step
    /// n − 1 − k, the newest row that of the previous step. Its spanwise vortices sit half a
    /// row behind where the circulation was shed: first order in the step.
    #[default]
    Lagged,
    /// Row k carries the mean of the trailing-edge circulations of steps n − k and
    /// n − 1 − k, the circulation shed at the row's middle (midpoint rule of the continuous
    /// sheet): second order. The newest row involves the current step, so the bound system
    /// becomes A + ½ C₀ P.
    Midpoint,
}

/// The difference quotient of ∂Γ/∂t in the unsteady Bernoulli equation (docs/design.md
/// section 5, loads).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Rate {
    /// Backward difference (Γ(n) − Γ(n−1))/Δt (Katz & Plotkin eq. 13.37): first order.
    #[default]
    Backward,
    /// Second-order backward difference (3Γ(n) − 4Γ(n−1) + Γ(n−2))/(2Δt) (BDF2).
    Bdf2,
}

/// How the ring normals of the boundary condition are computed (docs/design.md section 5,
/// lattice).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Normals {
    /// From the ring diagonals (Katz & Plotkin eq. 12.24): the mean slope of the ring, first
    /// order in the chordwise panel length on a cambered section.
    #[default]
    RingDiagonals,
    /// The exact normal of the camber surface at the collocation point
    /// ([`wing::Wing::camber_normal`]).
    CamberSlope,
}

/// The numerical scheme of the vortex lattice: what a wake row carries, the rate term of the
/// loads, the normals. [`Scheme::default`] is Katz & Plotkin's first-order scheme;
/// [`Scheme::SECOND_ORDER`] is second order in the step and uses the camber-surface normals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Scheme {
    /// Wake shedding.
    pub shedding: Shedding,
    /// ∂Γ/∂t in the loads.
    pub rate: Rate,
    /// Normals of the boundary condition.
    pub normals: Normals,
}

impl Scheme {
    /// Katz & Plotkin's scheme (the default): lagged shedding, backward rate, ring normals.
    pub const KATZ_PLOTKIN: Scheme = Scheme {
        shedding: Shedding::Lagged,
        rate: Rate::Backward,
        normals: Normals::RingDiagonals,
    };
    /// Midpoint shedding, BDF2 rate and camber-surface normals.
    pub const SECOND_ORDER: Scheme = Scheme {
        shedding: Shedding::Midpoint,
        rate: Rate::Bdf2,
        normals: Normals::CamberSlope,
    };

    /// Reads the FMI parameter `scheme`: `katz-plotkin` or `second-order`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "katz-plotkin" => Some(Scheme::KATZ_PLOTKIN),
            "second-order" => Some(Scheme::SECOND_ORDER),
            _ => None,
        }
    }

    /// The FMI parameter value of a preset, `None` for a mixed scheme.
    pub fn name(&self) -> Option<&'static str> {
        match *self {
            Scheme::KATZ_PLOTKIN => Some("katz-plotkin"),
            Scheme::SECOND_ORDER => Some("second-order"),
            _ => None,
        }
    }
}

/// Everything a run of [`crate::AeroSolver`] needs. Units SI.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroConfig {
    /// Wing geometry (planform, section), shared with the structural unit.
    pub wing: wing::Wing,
    /// Chordwise panel count (uniform spacing).
    pub nc: usize,
    /// Spanwise panel count of the half wing (cosine-clustered toward the tip).
    pub ns: usize,
    /// Free-stream speed V_inf [m/s] (tangent lane 0).
    pub v_inf: f64,
    /// Angle of attack α \[deg\] of the free stream in the wing frame, positive nose up
    /// (free stream direction (cos α, 0, sin α)).
    pub alpha_deg: f64,
    /// Air density ρ [kg/m³].
    pub rho: f64,
    /// Speed V_q [m/s] whose dynamic pressure ½ ρ V_q² turns the lattice's pressure
    /// coefficients into loads; `None` uses V_inf (the physical convention). With `Some(V_q)`
    /// every load is the V_inf solution scaled by (V_q / V_inf)², the companion script's
    /// convention of a pressure coefficient applied at the cruise speed (FMI parameter
    /// `dynamic_pressure_speed`, 0 meaning V_inf).
    pub dynamic_pressure_speed: Option<f64>,
    /// The gust (length: tangent lane 1, peak: tangent lane 2).
    pub gust: GustConfig,
    /// Internal time step Δt \[s\]; one wake row of length V_inf Δt is shed per step. Unused
    /// when `row_length` is given.
    pub dt: f64,
    /// Convected-frame discretisation: the wake row length Δ \[m\] is fixed and the internal
    /// step is Δ / V_inf, so the lattice, its wake and their influence do not depend on
    /// V_inf; the gust is sampled at the root leading edge on that grid and interpolated to
    /// the collocation points (docs/design.md section 5). `None`: the fixed step `dt`.
    pub row_length: Option<f64>,
    /// The numerical scheme (default: Katz & Plotkin's).
    pub scheme: Scheme,
    /// Number of wake rows kept (the frozen wake is `wake_rows · V_inf · dt` long).
    pub wake_rows: usize,
    /// Circulation and wake at t = 0 (the FMU always starts from [`Start::SteadyWake`]).
    pub start: Start,
    /// Compute the tangents with respect to (V_inf, gust_length, gust_peak).
    pub tangents: bool,
}

/// Largest number of wake influence coefficients (nc·ns · ns · wake_rows) accepted, so that a
/// typo in a parameter cannot exhaust memory (1.5e8 coefficients = 1.2 GB).
pub const MAX_WAKE_COEFFICIENTS: usize = 150_000_000;

/// Largest number of wake rows accepted by any solver (2²⁰: a wake of a million rows is a
/// typo, not a discretisation; the kernel's own size is bounded by `MAX_KERNEL_VALUES`).
pub const MAX_WAKE_ROWS: usize = 1 << 20;

impl AeroConfig {
    /// The reference case of docs/design.md section 4: Lift-Plus-Cruise wing, 6 x 24 lattice,
    /// V_inf 50 m/s, α 0°, ρ 1.225 kg/m³, nominal 1-cos gust; internal step 0.005 s (wake
    /// rows 0.25 m long, near the 0.35 m chordwise panel of the 2.12 m root chord) and 200
    /// wake rows, so that the wake covers the whole 1 s run.
    pub fn reference() -> Self {
        AeroConfig {
            wing: wing::Wing::default(),
            nc: 6,
            ns: 24,
            v_inf: 50.0,
            alpha_deg: 0.0,
            rho: 1.225,
            dynamic_pressure_speed: None,
            gust: GustConfig::default(),
            dt: 0.005,
            row_length: None,
            scheme: Scheme::KATZ_PLOTKIN,
            wake_rows: 200,
            start: Start::SteadyWake,
            tangents: false,
        }
    }

    /// The internal time step \[s\]: `dt`, or Δ / V_inf in the convected frame.
    pub fn step(&self) -> f64 {
        match self.row_length {
            Some(d) => d / self.v_inf,
            None => self.dt,
        }
    }

    /// The wake row length Δ \[m\]: V_inf dt, or the given one in the convected frame.
    pub fn row_length(&self) -> f64 {
        self.row_length.unwrap_or(self.v_inf * self.dt)
    }

    /// Refuses non-physical input with the FMI name of the parameter.
    pub fn validate(&self) -> Result<(), AeroError> {
        let bad = |name: &'static str, value: f64, why: &'static str| {
            Err(AeroError::Parameter { name, value, why })
        };
        if !(self.v_inf.is_finite() && self.v_inf > 0.0) {
            return bad("V_inf", self.v_inf, "must be finite and > 0 m/s");
        }
        if !(self.alpha_deg.is_finite() && self.alpha_deg.abs() <= 30.0) {
            return bad(
                "alpha_deg",
                self.alpha_deg,
                "must be finite and within [-30, 30] deg (attached flow)",
            );
        }
        if !(self.rho.is_finite() && self.rho > 0.0) {
            return bad("rho", self.rho, "must be finite and > 0 kg/m3");
        }
        if let Some(vq) = self.dynamic_pressure_speed {
            if !(vq.is_finite() && vq > 0.0) {
                return bad(
                    "dynamic_pressure_speed",
                    vq,
                    "must be finite and > 0 m/s (0 in the FMU means V_inf)",
                );
            }
        }
        if !(self.gust.length.is_finite() && self.gust.length > 0.0) {
            return bad("gust_length", self.gust.length, "must be finite and > 0 m");
        }
        if !self.gust.peak.is_finite() {
            return bad("gust_peak", self.gust.peak, "must be finite");
        }
        if !(self.gust.onset.is_finite() && self.gust.onset >= 0.0) {
            return bad(
                "gust_onset",
                self.gust.onset,
                "must be finite and >= 0 s (the run starts gust-free)",
            );
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return bad("dt", self.dt, "must be finite and > 0 s");
        }
        if let Some(d) = self.row_length {
            if !(d.is_finite() && d > 0.0) {
                return bad("wake_row_length", d, "must be finite and > 0 m");
            }
        }

        if self.nc == 0 {
            return bad("nc", 0.0, "must be at least 1");
        }
        if self.ns == 0 {
            return bad("ns", 0.0, "must be at least 1");
        }
        if self.wake_rows == 0 {
            return bad("wake_rows", 0.0, "must be at least 1");
        }
        if self.wake_rows > MAX_WAKE_ROWS {
            return bad(
                "wake_rows",
                self.wake_rows as f64,
                "must be at most 1048576 (2^20)",
            );
        }
        self.wing.validate()?;
        Ok(())
    }

    /// Refuses what the time-marching solver cannot do on top of [`AeroConfig::validate`]:
    /// more stored wake coefficients than [`MAX_WAKE_COEFFICIENTS`]; tangents other than
    /// with Katz & Plotkin's time scheme on a fixed step.
    pub fn validate_for_marching(&self) -> Result<(), AeroError> {
        self.validate()?;
        let n = self.nc.saturating_mul(self.ns);
        if n.saturating_mul(self.ns).saturating_mul(self.wake_rows) > MAX_WAKE_COEFFICIENTS {
            return Err(AeroError::Parameter {
                name: "wake_rows",
                value: self.wake_rows as f64,
                why: "too many wake influence coefficients for the time-marching solver (nc*ns*ns*wake_rows > 1.5e8; the kernel solver stores none)",
            });
        }
        if self.tangents
            && (self.scheme.shedding != Shedding::Lagged
                || self.scheme.rate != Rate::Backward
                || self.row_length.is_some())
        {
            return Err(AeroError::Parameter {
                name: "tangents",
                value: 1.0,
                why: "tangents of the time-marching solver need Katz & Plotkin's scheme on a fixed time step (the kernel solver has tangents for every scheme)",
            });
        }
        Ok(())
    }

    /// Free-stream direction d = (cos α, 0, sin α) in the wing frame [-].
    pub fn stream_direction(&self) -> [f64; 3] {
        let a = self.alpha_deg.to_radians();
        [a.cos(), 0.0, a.sin()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_is_valid() {
        AeroConfig::reference().validate().unwrap();
    }
}
