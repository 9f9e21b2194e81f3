//! The FMI 2.0 Co-Simulation adapter of the box-beam unit (`modelIdentifier` `gust_beam`).
//!
//! The variables are those of the shell unit `gust_struct`, declared by the same code, that
//! of the structural interface (`struct_interface::fmi`, whose FMU body `Running` this unit
//! is): the load inputs, outputs and tangent channels by `Interface`, and the `wing.*`,
//! `box.*`, `material.*`, `mesh.*`, `rayleigh_alpha`, `rayleigh_beta`, `start_at_rest`,
//! `time_step` and `tangents` parameters by `SettingsVars`, with the shell unit's meanings
//! and defaults. The beam ignores `mesh.*` (declared so that a system file written for the
//! shell unit loads unchanged; still range-checked); its discretisation is its own parameter
//! `beam.elements` (Integer, default 40). The shell-only options `modes`, `lumped_mass`,
//! `vtk_dir`, `gravity` and `booms.*` are not declared.

use crate::model::{BeamConfig, BeamModel, DEFAULT_ELEMENTS};
use fmi_export::{IntegerRef, Kind, TableBuilder, UnitError, UnitInfo, Values};
use struct_interface::fmi::{count, refuse, Running, StructuralUnit};
use struct_interface::{unit_config, Settings};
use wing::fmi::unit_info;

/// The box-beam FMU: the shared FMU body over the beam model.
pub type BeamUnit = Running<BeamModel>;

impl StructuralUnit for BeamModel {
    /// `beam.elements`.
    type Parameters = IntegerRef;

    const STRUCTURE: &'static str = "box beam";

    fn declare(t: &mut TableBuilder) -> (UnitInfo, IntegerRef) {
        let elements = t.integer(
            "beam.elements",
            Kind::PARAMETER,
            Some(DEFAULT_ELEMENTS as i32),
            "Timoshenko beam elements from root to tip (the beam ignores mesh.*)",
        );
        let info = unit_info("GustBeam", "gust_beam", "Thin-walled box beam of the wing box (Timoshenko elements on the shear-centre axis, clamped root) with Newmark average-acceleration dynamics; the interface of gust_struct");
        (info, elements)
    }

    fn build(
        elements: &IntegerRef,
        values: &Values,
        settings: Settings,
    ) -> Result<Self, UnitError> {
        let elements = count(values, *elements, "beam.elements", 1)?;
        BeamModel::new(unit_config!(BeamConfig, settings, elements)).map_err(refuse)
    }
}
