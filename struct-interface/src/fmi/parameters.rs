//! The FMI parameters every structural unit declares, those of [`Settings`]
//! ([`SettingsVars`]): the `wing.*` geometry (`wing::fmi::WingParams`), the wing-box layout
//! `box.*`, `material.*`, `mesh.*` ([`BoxVars`]), the time integration `rayleigh_alpha`,
//! `rayleigh_beta`, `start_at_rest`, `time_step` and `tangents`, with the reference values
//! (docs/design.md section 4) and the units' shared meanings.

use crate::config::{LoadInterpolation, Material, Settings, Start, Substeps, WingBoxConfig};
use fmi_export::{
    BooleanRef, IntegerRef, Kind, RealRef, StringRef, TableBuilder, UnitError, Values,
};
use wing::fmi::{WingParams, LOAD_GRID};

/// Handles of the `box.*`, `material.*` and `mesh.*` parameters (the fields of
/// [`WingBoxConfig`]), declared by both units: the beam reads `mesh.*` but does not use it,
/// so that a system file written for the shell unit loads unchanged.
pub struct BoxVars {
    front_spar: RealRef,
    rear_spar: RealRef,
    ribs: IntegerRef,
    skin_thickness: RealRef,
    spar_thickness: RealRef,
    rib_thickness: RealRef,
    e: RealRef,
    nu: RealRef,
    rho: RealRef,
    chord_cells: IntegerRef,
    height_cells: IntegerRef,
    bay_cells: IntegerRef,
    refine: IntegerRef,
}

/// An Integer parameter read as a count of at least `min`, refused with its name otherwise
/// (e.g. `box.ribs`, `modes`, `beam.elements`).
pub fn count(values: &Values, r: IntegerRef, name: &str, min: i32) -> Result<usize, UnitError> {
    let n = values.get_int(r);
    if n < min {
        return Err(UnitError::Parameter {
            name: name.into(),
            value: n.to_string(),
            reason: format!("must be at least {min}"),
        });
    }
    Ok(n as usize)
}

impl BoxVars {
    /// Declares the `box.*`, `material.*` and `mesh.*` parameters with the reference defaults.
    pub fn declare(t: &mut TableBuilder) -> Self {
        let d = WingBoxConfig::default();
        let p = Kind::PARAMETER;
        BoxVars {
            front_spar: t.real(
                "box.front_spar",
                p,
                Some(d.front_spar),
                "1",
                "Front spar position, fraction of the local chord",
            ),
            rear_spar: t.real(
                "box.rear_spar",
                p,
                Some(d.rear_spar),
                "1",
                "Rear spar position, fraction of the local chord",
            ),
            ribs: t.integer(
                "box.ribs",
                p,
                Some(d.ribs as i32),
                "Number of ribs, evenly spaced from root to tip",
            ),
            skin_thickness: t.real(
                "box.skin_thickness",
                p,
                Some(d.skin_thickness),
                "m",
                "Upper and lower skin thickness",
            ),
            spar_thickness: t.real(
                "box.spar_thickness",
                p,
                Some(d.spar_thickness),
                "m",
                "Spar web thickness",
            ),
            rib_thickness: t.real(
                "box.rib_thickness",
                p,
                Some(d.rib_thickness),
                "m",
                "Rib thickness",
            ),
            e: t.real("material.E", p, Some(d.material.e), "Pa", "Young's modulus"),
            nu: t.real(
                "material.nu",
                p,
                Some(d.material.nu),
                "1",
                "Poisson's ratio",
            ),
            rho: t.real("material.rho", p, Some(d.material.rho), "kg/m3", "Density"),
            chord_cells: t.integer(
                "mesh.chord_cells",
                p,
                Some(d.chord_cells as i32),
                "Shell cells chordwise between the spars",
            ),
            height_cells: t.integer(
                "mesh.height_cells",
                p,
                Some(d.height_cells as i32),
                "Shell cells through the spar height",
            ),
            bay_cells: t.integer(
                "mesh.bay_cells",
                p,
                Some(d.bay_cells as i32),
                "Shell cells spanwise per rib bay",
            ),
            refine: t.integer(
                "mesh.refine",
                p,
                Some(d.refine as i32),
                "Refinement factor multiplying all three cell counts",
            ),
        }
    }

    /// Reads and range-checks the box parameters.
    pub fn read(&self, v: &Values) -> Result<WingBoxConfig, UnitError> {
        Ok(WingBoxConfig {
            front_spar: v.get(self.front_spar),
            rear_spar: v.get(self.rear_spar),
            ribs: count(v, self.ribs, "box.ribs", 2)?,
            skin_thickness: v.get(self.skin_thickness),
            spar_thickness: v.get(self.spar_thickness),
            rib_thickness: v.get(self.rib_thickness),
            material: Material {
                e: v.get(self.e),
                nu: v.get(self.nu),
                rho: v.get(self.rho),
            },
            chord_cells: count(v, self.chord_cells, "mesh.chord_cells", 1)?,
            height_cells: count(v, self.height_cells, "mesh.height_cells", 1)?,
            bay_cells: count(v, self.bay_cells, "mesh.bay_cells", 1)?,
            refine: count(v, self.refine, "mesh.refine", 1)?,
        })
    }
}

/// Handles of the FMI parameters of [`Settings`], in the order they are declared: the
/// `wing.*` geometry, the wing box ([`BoxVars`]), `rayleigh_alpha`, `rayleigh_beta`,
/// `start_at_rest`, `time_step` and `tangents` (the load grid is the interface's
/// `wing::fmi::LOAD_GRID`, not a parameter).
pub struct SettingsVars {
    wing: WingParams,
    wing_box: BoxVars,
    rayleigh_alpha: RealRef,
    rayleigh_beta: RealRef,
    start_at_rest: BooleanRef,
    time_step: RealRef,
    substeps: IntegerRef,
    load_interpolation: StringRef,
    tangents: BooleanRef,
    ks_rho: RealRef,
}

impl SettingsVars {
    /// Declares the parameters with the reference values of [`Settings::default`].
    pub fn declare(t: &mut TableBuilder) -> Self {
        let d = Settings::default();
        let p = Kind::PARAMETER;
        SettingsVars {
            wing: WingParams::declare(t),
            wing_box: BoxVars::declare(t),
            rayleigh_alpha: t.real(
                "rayleigh_alpha",
                p,
                Some(d.rayleigh_alpha),
                "1/s",
                "Rayleigh damping C = alpha M + beta K: mass coefficient",
            ),
            rayleigh_beta: t.real(
                "rayleigh_beta",
                p,
                Some(d.rayleigh_beta),
                "s",
                "Rayleigh damping: stiffness coefficient",
            ),
            start_at_rest: t.boolean(
                "start_at_rest",
                p,
                Some(false),
                "Start at rest instead of in static equilibrium under the t = 0 loads",
            ),
            time_step: t.real(
                "time_step",
                p,
                Some(d.dt),
                "s",
                "Time step; must equal the communication step (Newmark takes `substeps` steps inside it)",
            ),
            substeps: t.integer(
                "substeps",
                p,
                Some(d.substeps.count as i32),
                "Newmark substeps inside each communication step (1 to 1000)",
            ),
            load_interpolation: t.string(
                "load_interpolation",
                p,
                Some(d.substeps.loads.name()),
                "Load over the substeps of a step: 'linear' between the loads at t and t + dt, or 'hold' (the load at t + dt)",
            ),
            tangents: t.boolean(
                "tangents",
                p,
                Some(false),
                "Propagate the three tangent channels of the loads",
            ),
            ks_rho: t.real(
                "ks_rho",
                p,
                Some(d.ks_rho),
                "1/m",
                "Weight of the output ks_displacement, the KS aggregate of |u| over every degree of freedom (the companion script's 300); 0: off",
            ),
        }
    }

    /// Reads the settings on the load grid `wing::fmi::LOAD_GRID`: the wing and the counts of
    /// the wing box are checked here, the rest by the unit's configuration
    /// ([`crate::config::check_settings`]); `tangents` gives 3 channels or none.
    pub fn read(&self, v: &Values) -> Result<Settings, UnitError> {
        let (nc, ns) = LOAD_GRID;
        Ok(Settings {
            wing: self.wing.read(v)?,
            nc,
            ns,
            wing_box: self.wing_box.read(v)?,
            rayleigh_alpha: v.get(self.rayleigh_alpha),
            rayleigh_beta: v.get(self.rayleigh_beta),
            start: if v.get_bool(self.start_at_rest) {
                Start::Rest
            } else {
                Start::StaticEquilibrium
            },
            dt: v.get(self.time_step),
            substeps: Substeps {
                count: count(v, self.substeps, "substeps", 1)?,
                loads: {
                    let s = v.get_str(self.load_interpolation);
                    LoadInterpolation::parse(s).ok_or_else(|| UnitError::Parameter {
                        name: "load_interpolation".into(),
                        value: s.into(),
                        reason: "must be 'linear' or 'hold'".into(),
                    })?
                },
            },
            tangent_channels: if v.get_bool(self.tangents) { 3 } else { 0 },
            ks_rho: v.get(self.ks_rho),
        })
    }
}
