//! The configuration both structural units take: the material, the wing-box layout, sizing
//! and mesh density ([`WingBoxConfig`], docs/design.md section 4; the shell unit meshes it, the
//! beam unit reduces it to section properties), the initial state ([`Start`]), and the
//! settings every unit's configuration has ([`Settings`]: the wing, the load grid, the wing
//! box, the time integration, the tangent channels) with their reference values and checks
//! ([`check_settings`]).
//!
//! A unit's configuration (`fmu_struct::model::StructConfig`, `fmu_beam::BeamConfig`) has
//! the fields of [`Settings`] under the same names, beside its own; [`unit_config!`](crate::unit_config) builds
//! one from a [`Settings`] and the unit's own fields (and fails to compile if a name differs).
//! Names: the time step is `dt` \[s\], the number of tangent channels `tangent_channels`
//! (0 to [`MAX_TANGENT_CHANNELS`]); errors name them so. Their FMI variables are `time_step`
//! and the Boolean `tangents` (3 channels or none), see `fmi::fmi_parameter_name` with the
//! feature `fmi`.

// `!(x > y)` comparisons deliberately reject NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::error::{ModelError, WingBoxError};
use wing::Wing;

/// Isotropic linear-elastic material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus E \[Pa\].
    pub e: f64,
    /// Poisson's ratio ν [-].
    pub nu: f64,
    /// Density ρ [kg/m³].
    pub rho: f64,
}

impl Material {
    /// Aluminium of the reference case (docs/design.md section 4): E 69 GPa, ν 0.33, ρ 2700 kg/m³.
    pub const ALUMINIUM: Material = Material {
        e: 69e9,
        nu: 0.33,
        rho: 2700.0,
    };
}

/// Structural layout, sizing and mesh density of the wing box (docs/design.md section 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingBoxConfig {
    /// Front spar position x_f [chord fraction] (`box.front_spar`).
    pub front_spar: f64,
    /// Rear spar position x_r [chord fraction] (`box.rear_spar`).
    pub rear_spar: f64,
    /// Number of ribs, evenly spaced from the root (y = 0) to the tip (y = b/2) (`box.ribs`).
    pub ribs: usize,
    /// Skin thickness \[m\] (`box.skin_thickness`).
    pub skin_thickness: f64,
    /// Spar web thickness \[m\] (`box.spar_thickness`).
    pub spar_thickness: f64,
    /// Rib thickness \[m\] (`box.rib_thickness`).
    pub rib_thickness: f64,
    /// Material of every part (`material.E`, `material.nu`, `material.rho`).
    pub material: Material,
    /// Chordwise cells between the spars (`mesh.chord_cells`).
    pub chord_cells: usize,
    /// Cells through the spar height (`mesh.height_cells`).
    pub height_cells: usize,
    /// Spanwise cells per rib bay (`mesh.bay_cells`).
    pub bay_cells: usize,
    /// Refinement factor multiplying all three cell counts (`mesh.refine`).
    pub refine: usize,
}

impl Default for WingBoxConfig {
    /// The reference box: spars at 0.15 c and 0.65 c, 9 ribs, skin 10 mm, spar webs and ribs
    /// 1 mm, aluminium; 10 x 4 x 8 cells giving 2152 quadrilaterals.
    fn default() -> Self {
        WingBoxConfig {
            front_spar: 0.15,
            rear_spar: 0.65,
            ribs: 9,
            skin_thickness: 0.010,
            spar_thickness: 0.001,
            rib_thickness: 0.001,
            material: Material::ALUMINIUM,
            chord_cells: 10,
            height_cells: 4,
            bay_cells: 8,
            refine: 1,
        }
    }
}

/// Largest mesh the mesher accepts (cells), a guard against a mistyped refinement.
pub const MAX_CELLS: usize = 2_000_000;

impl WingBoxConfig {
    /// Refuses non-physical values with the parameter named.
    pub fn validate(&self) -> Result<(), WingBoxError> {
        let bad = |name, value: f64, why| Err(WingBoxError::Parameter { name, value, why });
        if !(self.front_spar.is_finite() && self.front_spar > 0.0 && self.front_spar < 1.0) {
            return bad(
                "box.front_spar",
                self.front_spar,
                "must be a chord fraction in (0, 1)",
            );
        }
        if !(self.rear_spar.is_finite() && self.rear_spar > self.front_spar && self.rear_spar < 1.0)
        {
            return bad(
                "box.rear_spar",
                self.rear_spar,
                "must be a chord fraction in (box.front_spar, 1)",
            );
        }
        if self.ribs < 2 {
            return bad("box.ribs", self.ribs as f64, "at least 2 (root and tip)");
        }
        for (name, h) in [
            ("box.skin_thickness", self.skin_thickness),
            ("box.spar_thickness", self.spar_thickness),
            ("box.rib_thickness", self.rib_thickness),
        ] {
            if !(h.is_finite() && h > 0.0 && h < 1.0) {
                return bad(name, h, "must be finite and in (0, 1) m");
            }
        }
        let m = self.material;
        if !(m.e.is_finite() && m.e > 0.0) {
            return bad("material.E", m.e, "must be finite and > 0 Pa");
        }
        if !(m.nu.is_finite() && m.nu > -1.0 && m.nu < 0.5) {
            return bad("material.nu", m.nu, "must be in (-1, 0.5)");
        }
        if !(m.rho.is_finite() && m.rho > 0.0) {
            return bad("material.rho", m.rho, "must be finite and > 0 kg/m^3");
        }
        for (name, n) in [
            ("mesh.chord_cells", self.chord_cells),
            ("mesh.height_cells", self.height_cells),
            ("mesh.bay_cells", self.bay_cells),
            ("mesh.refine", self.refine),
        ] {
            if n == 0 {
                return bad(name, 0.0, "must be at least 1");
            }
        }
        let (nx, nz, ny) = self.cells();
        let cells = nx
            .saturating_mul(ny)
            .saturating_mul(2)
            .saturating_add(nz.saturating_mul(ny).saturating_mul(2))
            .saturating_add(self.ribs.saturating_mul(nx).saturating_mul(nz));
        if cells > MAX_CELLS {
            return bad(
                "mesh.refine",
                self.refine as f64,
                "mesh would exceed 2 000 000 cells",
            );
        }
        Ok(())
    }

    /// Cell counts (nx chordwise, nz through the height, ny spanwise over the whole span)
    /// after refinement.
    pub fn cells(&self) -> (usize, usize, usize) {
        let r = self.refine;
        let nb = self.bay_cells.saturating_mul(r);
        (
            self.chord_cells.saturating_mul(r),
            self.height_cells.saturating_mul(r),
            nb.saturating_mul(self.ribs.saturating_sub(1)),
        )
    }
}

/// Initial state of the structure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Start {
    /// Static equilibrium under the t = 0 loads, u = K⁻¹ f₀, v = a = 0 (docs/design.md section 4).
    #[default]
    StaticEquilibrium,
    /// At rest, u = v = 0, with the consistent acceleration a₀ = M⁻¹ f₀.
    Rest,
}

/// How the load varies over a communication step inside the structural unit's substeps
/// (docs/design.md section 6, time integration).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LoadInterpolation {
    /// Linear in time between the load at the start of the step and the new one: substep i
    /// of m takes f(t) + (f(t + Δt) − f(t)) i/m (the last substep exactly f(t + Δt)).
    #[default]
    Linear,
    /// Every substep takes the new load f(t + Δt) (zero-order hold of the newest load).
    Hold,
}

impl LoadInterpolation {
    /// Reads the FMI parameter `load_interpolation`: `linear` or `hold`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "linear" => Some(LoadInterpolation::Linear),
            "hold" => Some(LoadInterpolation::Hold),
            _ => None,
        }
    }

    /// The FMI parameter value.
    pub fn name(self) -> &'static str {
        match self {
            LoadInterpolation::Linear => "linear",
            LoadInterpolation::Hold => "hold",
        }
    }

    /// The load of substep `i` (1-based) of `m` between `f0` and `f1` (the last substep
    /// takes `f1` bit for bit, so one substep is the plain step).
    #[inline]
    pub fn at(self, i: usize, m: usize, f0: f64, f1: f64) -> f64 {
        match self {
            _ if i >= m => f1,
            LoadInterpolation::Hold => f1,
            LoadInterpolation::Linear => f0 + (f1 - f0) * (i as f64 / m as f64),
        }
    }
}

/// Newmark substeps inside each communication step: `count` steps of Δt/`count` under the
/// load interpolated as `loads` says (FMI `substeps`, `load_interpolation`). One substep
/// (the default) is the plain step Δt, whatever the interpolation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Substeps {
    /// Substeps per communication step (1 to [`MAX_SUBSTEPS`]).
    pub count: usize,
    /// The load over the step.
    pub loads: LoadInterpolation,
}

impl Default for Substeps {
    fn default() -> Self {
        Substeps {
            count: 1,
            loads: LoadInterpolation::Linear,
        }
    }
}

/// Largest number of substeps accepted.
pub const MAX_SUBSTEPS: usize = 1000;

/// Largest number of tangent channels accepted (docs/design.md section 3 uses 3).
pub const MAX_TANGENT_CHANNELS: usize = 3;

/// Checks the settings every structural unit's configuration has: the load grid `nc` x `ns`
/// (at least one panel each way), the time step `dt` \[s\] (finite, > 0), the Rayleigh
/// coefficients `rayleigh_alpha` [1/s] and `rayleigh_beta` \[s\] (finite, ≥ 0) and
/// `tangent_channels` (0 to [`MAX_TANGENT_CHANNELS`]); an error names the setting.
pub fn check_settings<E>(
    nc: usize,
    ns: usize,
    dt: f64,
    substeps: Substeps,
    rayleigh_alpha: f64,
    rayleigh_beta: f64,
    tangent_channels: usize,
) -> Result<(), ModelError<E>> {
    let bad = |name, value: f64, why| Err(ModelError::Parameter { name, value, why });
    if !(1..=MAX_SUBSTEPS).contains(&substeps.count) {
        return bad("substeps", substeps.count as f64, "must be 1 to 1000");
    }
    if nc == 0 {
        return bad("nc", 0.0, "must be at least 1");
    }
    if ns == 0 {
        return bad("ns", 0.0, "must be at least 1");
    }
    if !(dt.is_finite() && dt > 0.0) {
        return bad("dt", dt, "must be finite and > 0 s");
    }
    if !(rayleigh_alpha.is_finite() && rayleigh_alpha >= 0.0) {
        return bad(
            "rayleigh_alpha",
            rayleigh_alpha,
            "must be finite and >= 0 1/s",
        );
    }
    if !(rayleigh_beta.is_finite() && rayleigh_beta >= 0.0) {
        return bad("rayleigh_beta", rayleigh_beta, "must be finite and >= 0 s");
    }
    if tangent_channels > MAX_TANGENT_CHANNELS {
        return bad(
            "tangent_channels",
            tangent_channels as f64,
            "must be 0 to 3",
        );
    }
    Ok(())
}

/// Refuses a KS weight `ks_rho` \[1/m\] (`Settings::ks_rho`) that is negative or not finite.
pub fn check_ks_rho<E>(ks_rho: f64) -> Result<(), ModelError<E>> {
    if !(ks_rho.is_finite() && ks_rho >= 0.0) {
        return Err(ModelError::Parameter {
            name: "ks_rho",
            value: ks_rho,
            why: "must be finite and >= 0 1/m (0: off)",
        });
    }
    Ok(())
}

/// The settings every structural unit's configuration has, under the same field names
/// (module docs); [`Settings::default`] is the reference case.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Wing geometry shared with the aerodynamic unit (`wing.*`).
    pub wing: Wing,
    /// Chordwise panels of the load grid (`nc`).
    pub nc: usize,
    /// Spanwise panels of the load grid (`ns`).
    pub ns: usize,
    /// Wing-box layout, sizing and mesh (`box.*`, `material.*`, `mesh.*`; the beam ignores
    /// `mesh.*`).
    pub wing_box: WingBoxConfig,
    /// Rayleigh mass coefficient α [1/s] (`rayleigh_alpha`).
    pub rayleigh_alpha: f64,
    /// Rayleigh stiffness coefficient β \[s\] (`rayleigh_beta`).
    pub rayleigh_beta: f64,
    /// Initial state (FMI `start_at_rest`).
    pub start: Start,
    /// Time step Δt \[s\] (FMI `time_step`, the communication step).
    pub dt: f64,
    /// Newmark substeps inside each step (FMI `substeps`, `load_interpolation`).
    pub substeps: Substeps,
    /// Number of tangent channels, 0 (off) to 3 (FMI `tangents`: 0 or 3).
    pub tangent_channels: usize,
    /// Weight ρ \[1/m\] of the output `ks_displacement` (the KS aggregate of every degree
    /// of freedom, [`crate::aggregate`]; FMI `ks_rho`), 0 for off.
    pub ks_rho: f64,
}

impl Default for Settings {
    /// The reference case of docs/design.md section 4: the reference wing and box, the 6 x 24 load
    /// grid, undamped, static-equilibrium start, Δt = 0.01 s, no tangents.
    fn default() -> Self {
        Settings {
            wing: Wing::default(),
            nc: 6,
            ns: 24,
            wing_box: WingBoxConfig::default(),
            rayleigh_alpha: 0.0,
            rayleigh_beta: 0.0,
            start: Start::StaticEquilibrium,
            dt: 0.01,
            substeps: Substeps::default(),
            tangent_channels: 0,
            ks_rho: 0.0,
        }
    }
}

/// A unit's configuration from [`Settings`] and the unit's own fields: `unit_config!(Type,
/// settings, own_field: value, ...)` is `Type { wing: settings.wing, nc: settings.nc, ...,
/// own_field: value, ... }` with every field of [`Settings`] taken from `settings`.
///
/// ```
/// use struct_interface::{unit_config, Settings, Start, WingBoxConfig};
///
/// struct MyConfig {
///     wing: wing::Wing,
///     nc: usize,
///     ns: usize,
///     wing_box: WingBoxConfig,
///     rayleigh_alpha: f64,
///     rayleigh_beta: f64,
///     start: Start,
///     dt: f64,
///     substeps: struct_interface::Substeps,
///     tangent_channels: usize,
///     ks_rho: f64,
///     elements: usize,
/// }
///
/// let cfg = unit_config!(MyConfig, Settings::default(), elements: 40);
/// assert_eq!((cfg.nc, cfg.ns, cfg.dt, cfg.elements), (6, 24, 0.01, 40));
/// ```
#[macro_export]
macro_rules! unit_config {
    ($config:ident, $settings:expr, $($own:tt)*) => {{
        let s: $crate::config::Settings = $settings;
        $config {
            wing: s.wing,
            nc: s.nc,
            ns: s.ns,
            wing_box: s.wing_box,
            rayleigh_alpha: s.rayleigh_alpha,
            rayleigh_beta: s.rayleigh_beta,
            start: s.start,
            dt: s.dt,
            substeps: s.substeps,
            tangent_channels: s.tangent_channels,
            ks_rho: s.ks_rho,
            $($own)*
        }
    }};
}
