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

/// The gust: profile, convention, length, peak and onset (FMI parameters `gust_convention`,
/// `gust_length`, `gust_peak`, `gust_onset`).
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
    /// Internal time step Δt \[s\]; one wake row of length V_inf Δt is shed per step.
    pub dt: f64,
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
            wake_rows: 200,
            start: Start::SteadyWake,
            tangents: false,
        }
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
        if self.nc == 0 {
            return bad("nc", 0.0, "must be at least 1");
        }
        if self.ns == 0 {
            return bad("ns", 0.0, "must be at least 1");
        }
        if self.wake_rows == 0 {
            return bad("wake_rows", 0.0, "must be at least 1");
        }
        let n = self.nc.saturating_mul(self.ns);
        if n.saturating_mul(self.ns).saturating_mul(self.wake_rows) > MAX_WAKE_COEFFICIENTS {
            return bad(
                "wake_rows",
                self.wake_rows as f64,
                "too many wake influence coefficients (nc*ns*ns*wake_rows > 1.5e8)",
            );
        }
        self.wing.validate()?;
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
