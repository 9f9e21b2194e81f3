//! The FMI 2.0 Co-Simulation adapter of the structural unit (`modelIdentifier`
//! `gust_struct`): a thin layer that maps the variable table (docs/design.md section 3) onto
//! [`StructConfig`](crate::model::StructConfig) and [`StructModel`](crate::model::StructModel).
//!
//! The interface (load inputs, outputs, tangent channels), the parameters every structural
//! unit has (`wing.*`, `box.*`, `material.*`, `mesh.*`, the time integration, `tangents`) and
//! the FMU body are those of `struct_interface::fmi`, shared with the beam unit; this adapter
//! adds the shell's own parameters `modes`, `lumped_mass`, `vtk_dir`, `gravity`, `booms.*`,
//! `box.contour`, `load_path` and `skin_pressure_spill`.

use crate::model::{
    Gravity, LoadPath, PointWeight, SolverKind, StructConfig, StructModel, DEFAULT_MODES, LPC_BOOMS,
};
use crate::wingbox::Contour;
use fmi_export::{
    BooleanRef, IntegerRef, Kind, RealRef, StringRef, TableBuilder, UnitError, UnitInfo, Values,
};
use struct_interface::fmi::{count, refuse, Running, StructuralUnit};
use struct_interface::{unit_config, Settings};
use wing::fmi::unit_info;

/// Handles of the unit's own parameters (after those every structural unit has, before the
/// interface's variables).
pub struct Parameters {
    modes: IntegerRef,
    lumped_mass: BooleanRef,
    vtk_dir: StringRef,
    gravity: GravityVars,
    contour: StringRef,
    load_path: StringRef,
    spill: BooleanRef,
}

/// Handles of the `gravity` and `booms.*` parameters.
pub struct GravityVars {
    g: RealRef,
    masses: [RealRef; 2],
    stations: [RealRef; 2],
    chord_fraction: RealRef,
}

impl GravityVars {
    /// Declares `gravity` (0: off) and the two boom weights of the Lift-Plus-Cruise wing.
    pub fn declare(t: &mut TableBuilder) -> Self {
        let p = Kind::PARAMETER;
        let [inner, outer] = LPC_BOOMS;
        GravityVars {
            g: t.real("gravity", p, Some(0.0), "m/s2", "Gravity: self-weight of the box and the boom weights as constant downward loads (0: off; 9.80665 on Earth)"),
            masses: [
                t.real("booms.inner_mass", p, Some(inner.mass), "kg", "Weight of the inner lift-rotor boom pair (a load under gravity, not a mass)"),
                t.real("booms.outer_mass", p, Some(outer.mass), "kg", "Weight of the outer lift-rotor boom pair (a load under gravity, not a mass)"),
            ],
            stations: [
                t.real("booms.inner_y", p, Some(inner.y), "m", "Span station of the inner boom pair"),
                t.real("booms.outer_y", p, Some(outer.y), "m", "Span station of the outer boom pair"),
            ],
            chord_fraction: t.real("booms.chord_fraction", p, Some(inner.chord_fraction), "1", "Chordwise position of the booms' loads, fraction of the local chord"),
        }
    }

    /// Reads and checks the gravity parameters (the names in errors are the FMI names).
    pub fn read(&self, v: &Values, semi_span: f64) -> Result<Gravity, UnitError> {
        let bad = |name: &str, value: f64, reason: &str| {
            Err(UnitError::Parameter {
                name: name.into(),
                value: value.to_string(),
                reason: reason.into(),
            })
        };
        let g = v.get(self.g);
        if !(g.is_finite() && g >= 0.0) {
            return bad("gravity", g, "must be finite and >= 0 m/s2");
        }
        let chord_fraction = v.get(self.chord_fraction);
        if !(chord_fraction.is_finite() && (0.0..=1.0).contains(&chord_fraction)) {
            return bad(
                "booms.chord_fraction",
                chord_fraction,
                "must be a chord fraction in [0, 1]",
            );
        }
        let mut points = Vec::new();
        for (k, which) in ["inner", "outer"].iter().enumerate() {
            let (mass, y) = (v.get(self.masses[k]), v.get(self.stations[k]));
            if !(mass.is_finite() && mass >= 0.0) {
                return bad(
                    &format!("booms.{which}_mass"),
                    mass,
                    "must be finite and >= 0 kg",
                );
            }
            if !(y.is_finite() && (0.0..=semi_span).contains(&y)) {
                return bad(
                    &format!("booms.{which}_y"),
                    y,
                    "must lie on the span, 0 to wing.semi_span",
                );
            }
            points.push(PointWeight {
                mass,
                y,
                chord_fraction,
            });
        }
        Ok(Gravity { g, points })
    }
}

/// The structural FMU: the shared FMU body over the shell model.
pub type StructUnit = Running<StructModel>;

impl StructuralUnit for StructModel {
    type Parameters = Parameters;

    const STRUCTURE: &'static str = "wing box";

    fn declare(t: &mut TableBuilder) -> (UnitInfo, Parameters) {
        let p = Kind::PARAMETER;
        let parameters = Parameters {
            modes: t.integer("modes", p, Some(0), &format!("0: full shell model (reference); m > 0: m lowest modes with static correction (e.g. {DEFAULT_MODES})")),
            lumped_mass: t.boolean("lumped_mass", p, Some(false), "Lumped instead of consistent mass"),
            vtk_dir: t.string("vtk_dir", p, Some(""), "Folder for a VTK time series of the deformed box (empty: none)"),
            gravity: GravityVars::declare(t),
            contour: t.string("box.contour", p, Some("box"), "Shell coverage: 'box' (skins between the spars) or 'full' (skins over the whole section contour, ribs across the whole section)"),
            load_path: t.string("load_path", p, Some("rbe3"), "Load path: 'rbe3' (RBE3 map to the box stations) or 'skin_pressure' (F_z as a pressure on the skin under each panel, along the normals; needs box.contour = full)"),
            spill: t.boolean("skin_pressure_spill", p, Some(true), "With load_path = skin_pressure: integrate the nodal traction field also over the spar and rib cells touching the skin (the companion script's spill)"),
        };
        let info = unit_info("GustStruct", "gust_struct", "MITC4 Reissner-Mindlin shell wing box (skins, two spars, ribs; clamped root) with Newmark average-acceleration dynamics; RBE3-style load mapping from the 6 x 24 load grid");
        (info, parameters)
    }

    fn build(v: &Parameters, values: &Values, settings: Settings) -> Result<Self, UnitError> {
        let modes = count(values, v.modes, "modes", 0)?;
        let vtk = values.get_str(v.vtk_dir).trim().to_string();
        let gravity = v.gravity.read(values, settings.wing.planform.semi_span)?;
        let bad = |name: &str, value: &str, reason: &str| UnitError::Parameter {
            name: name.into(),
            value: value.into(),
            reason: reason.into(),
        };
        let c = values.get_str(v.contour);
        let contour =
            Contour::parse(c).ok_or_else(|| bad("box.contour", c, "must be 'box' or 'full'"))?;
        let l = values.get_str(v.load_path);
        let load_path = LoadPath::parse(l, values.get_bool(v.spill))
            .ok_or_else(|| bad("load_path", l, "must be 'rbe3' or 'skin_pressure'"))?;
        let cfg = unit_config!(
            StructConfig,
            settings,
            solver: if modes == 0 { SolverKind::Full } else { SolverKind::Modal { modes } },
            vtk_dir: (!vtk.is_empty()).then(|| vtk.into()),
            lumped_mass: values.get_bool(v.lumped_mass),
            gravity,
            contour,
            load_path,
        );
        StructModel::new(cfg).map_err(refuse)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::StructuralModel;

    #[test]
    fn contour_and_load_path_parameters_reach_the_model() {
        let mut t = TableBuilder::new();
        let (_, p) = <StructModel as StructuralUnit>::declare(&mut t);
        let table = t.finish();
        let mut values = table.start_values();
        // Defaults: the box on RBE3.
        let m = StructModel::build(&p, &values, Settings::default()).unwrap();
        assert_eq!(
            (m.config().contour, m.config().load_path),
            (Contour::Box, LoadPath::Rbe3)
        );
        values.set_str(p.contour, "full");
        values.set_str(p.load_path, "skin_pressure");
        let m = StructModel::build(&p, &values, Settings::default()).unwrap();
        assert_eq!(
            (m.config().contour, m.config().load_path),
            (Contour::Full, LoadPath::SkinPressure { spill: true })
        );
        assert!(m.mass() > 500.0);
        values.set_bool(p.spill, false);
        let m = StructModel::build(&p, &values, Settings::default()).unwrap();
        assert_eq!(
            m.config().load_path,
            LoadPath::SkinPressure { spill: false }
        );
        // Refused values name the parameter; the skin pressure on the box has no skin under
        // the front and rear panels.
        values.set_str(p.contour, "wide");
        let e = StructModel::build(&p, &values, Settings::default()).unwrap_err();
        assert!(matches!(e, UnitError::Parameter { ref name, .. } if name == "box.contour"));
        values.set_str(p.contour, "box");
        assert!(StructModel::build(&p, &values, Settings::default()).is_err());
        values.set_str(p.load_path, "pressure");
        let e = StructModel::build(&p, &values, Settings::default()).unwrap_err();
        assert!(matches!(e, UnitError::Parameter { ref name, .. } if name == "load_path"));
    }
}
