//! The FMI 2.0 Co-Simulation adapter of the box-beam unit (`modelIdentifier` `gust_beam`).
//!
//! The variables are those of the shell unit `gust_struct`, declared by the same code, that
//! of the structural interface (`struct_interface::fmi`): the load inputs, outputs and tangent
//! channels by `Interface`, the `box.*`, `material.*` and `mesh.*` parameters by `BoxVars`,
//! `rayleigh_alpha`, `rayleigh_beta`, `start_at_rest`, `time_step` by `DynamicsVars` and
//! `tangents` by `TangentsVar`, with the shell unit's meanings and defaults, and the `wing.*`
//! parameters by [`wing::fmi::WingParams`]. The beam ignores `mesh.*` (declared so that a
//! system file written for the shell unit loads unchanged; still range-checked); its
//! discretisation is its own parameter `beam.elements` (Integer, default 40). The shell-only
//! options `modes`, `lumped_mass`, `vtk_dir`, `gravity` and `booms.*` are not declared.

use crate::model::{BeamConfig, BeamModel, DEFAULT_ELEMENTS};
use fmi_export::{Context, Description, IntegerRef, Kind, TableBuilder, Unit, UnitError, Values};
use struct_interface::fmi::{refuse, BoxVars, DynamicsVars, Interface, Running, TangentsVar};
use wing::fmi::{unit_info, WingParams, LOAD_GRID};

/// Handles of every variable of the unit.
pub struct Vars {
    wing: WingParams,
    wing_box: BoxVars,
    elements: IntegerRef,
    dynamics: DynamicsVars,
    tangents: TangentsVar,
    io: Interface,
}

/// The box-beam FMU: the running model.
pub struct BeamUnit {
    run: Running<BeamModel>,
}

impl Unit for BeamUnit {
    type Vars = Vars;

    fn describe() -> Description<Vars> {
        let d = BeamConfig::default();
        let mut t = TableBuilder::new();
        let wing = WingParams::declare(&mut t);
        let wing_box = BoxVars::declare(&mut t);
        let elements = t.integer("beam.elements", Kind::PARAMETER, Some(DEFAULT_ELEMENTS as i32), "Timoshenko beam elements from root to tip (the beam ignores mesh.*)");
        let dynamics = DynamicsVars::declare(&mut t, (d.rayleigh_alpha, d.rayleigh_beta), d.dt);
        let tangents = TangentsVar::declare(&mut t);
        let io = Interface::declare(&mut t);
        let vars = Vars { wing, wing_box, elements, dynamics, tangents, io };
        let info = unit_info("GustBeam", "gust_beam", "Thin-walled box beam of the wing box (Timoshenko elements on the shear-centre axis, clamped root) with Newmark average-acceleration dynamics; the interface of gust_struct");
        Description::new(info, t.finish(), vars)
    }

    fn initialize(v: &Vars, values: &mut Values, ctx: &Context) -> Result<Self, UnitError> {
        let (nc, ns) = LOAD_GRID;
        let elements = values.get_int(v.elements);
        if elements < 1 {
            return Err(UnitError::Parameter { name: "beam.elements".into(), value: elements.to_string(), reason: "must be 1 to 500".into() });
        }
        let channels = v.tangents.channels(values);
        let d = v.dynamics.read(values);
        let cfg = BeamConfig {
            wing: v.wing.read(values)?,
            nc,
            ns,
            wing_box: v.wing_box.read(values)?,
            elements: elements as usize,
            rayleigh_alpha: d.rayleigh_alpha,
            rayleigh_beta: d.rayleigh_beta,
            start: d.start,
            dt: d.dt,
            tangent_channels: channels,
        };
        let model = BeamModel::new(cfg).map_err(refuse)?;
        Ok(BeamUnit { run: Running::start(&v.io, model, channels, values, ctx, "box beam")? })
    }

    fn do_step(&mut self, v: &Vars, values: &mut Values, t: f64, h: f64, _ctx: &Context) -> Result<(), UnitError> {
        self.run.step(&v.io, values, t, h)
    }
}
