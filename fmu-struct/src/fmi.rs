//! The FMI 2.0 Co-Simulation adapter of the structural unit (`modelIdentifier`
//! `gust_struct`): a thin layer that maps the variable table (DESIGN.md section 3) onto
//! [`StructConfig`] and [`StructModel`].
//!
//! The interface (load inputs, outputs, tangent channels), the `box.*`, `material.*`,
//! `mesh.*` parameters, the time-integration parameters and the FMU body are those of
//! `struct_interface::fmi`, shared with the beam unit; this adapter adds the shell's own
//! parameters `modes`, `lumped_mass`, `vtk_dir`, `gravity` and `booms.*`.

use crate::model::{Gravity, PointWeight, SolverKind, StructConfig, StructModel, DEFAULT_MODES, LPC_BOOMS};
use fmi_export::{BooleanRef, Context, Description, IntegerRef, Kind, RealRef, StringRef, TableBuilder, Unit, UnitError, Values};
use struct_interface::fmi::{refuse, BoxVars, DynamicsVars, Interface, Running, TangentsVar};
use wing::fmi::{unit_info, WingParams, LOAD_GRID};

/// Handles of every variable of the unit.
pub struct Vars {
    wing: WingParams,
    wing_box: BoxVars,
    dynamics: DynamicsVars,
    modes: IntegerRef,
    tangents: TangentsVar,
    lumped_mass: BooleanRef,
    vtk_dir: StringRef,
    gravity: GravityVars,
    io: Interface,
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
        let bad = |name: &str, value: f64, reason: &str| Err(UnitError::Parameter { name: name.into(), value: value.to_string(), reason: reason.into() });
        let g = v.get(self.g);
        if !(g.is_finite() && g >= 0.0) {
            return bad("gravity", g, "must be finite and >= 0 m/s2");
        }
        let chord_fraction = v.get(self.chord_fraction);
        if !(chord_fraction.is_finite() && (0.0..=1.0).contains(&chord_fraction)) {
            return bad("booms.chord_fraction", chord_fraction, "must be a chord fraction in [0, 1]");
        }
        let mut points = Vec::new();
        for (k, which) in ["inner", "outer"].iter().enumerate() {
            let (mass, y) = (v.get(self.masses[k]), v.get(self.stations[k]));
            if !(mass.is_finite() && mass >= 0.0) {
                return bad(&format!("booms.{which}_mass"), mass, "must be finite and >= 0 kg");
            }
            if !(y.is_finite() && (0.0..=semi_span).contains(&y)) {
                return bad(&format!("booms.{which}_y"), y, "must lie on the span, 0 to wing.semi_span");
            }
            points.push(PointWeight { mass, y, chord_fraction });
        }
        Ok(Gravity { g, points })
    }
}

/// The structural FMU: the running model.
pub struct StructUnit {
    run: Running<StructModel>,
}

impl Unit for StructUnit {
    type Vars = Vars;

    fn describe() -> Description<Vars> {
        let d = StructConfig::default();
        let p = Kind::PARAMETER;
        let mut t = TableBuilder::new();
        let wing = WingParams::declare(&mut t);
        let wing_box = BoxVars::declare(&mut t);
        let dynamics = DynamicsVars::declare(&mut t, (d.rayleigh_alpha, d.rayleigh_beta), d.dt);
        let modes = t.integer("modes", p, Some(0), &format!("0: full shell model (reference); m > 0: m lowest modes with static correction (e.g. {DEFAULT_MODES})"));
        let tangents = TangentsVar::declare(&mut t);
        let lumped_mass = t.boolean("lumped_mass", p, Some(false), "Lumped instead of consistent mass");
        let vtk_dir = t.string("vtk_dir", p, Some(""), "Folder for a VTK time series of the deformed box (empty: none)");
        let gravity = GravityVars::declare(&mut t);
        let io = Interface::declare(&mut t);
        let vars = Vars { wing, wing_box, dynamics, modes, tangents, lumped_mass, vtk_dir, gravity, io };
        let info = unit_info("GustStruct", "gust_struct", "MITC4 Reissner-Mindlin shell wing box (skins, two spars, ribs; clamped root) with Newmark average-acceleration dynamics; RBE3-style load mapping from the 6 x 24 load grid");
        Description::new(info, t.finish(), vars)
    }

    fn initialize(v: &Vars, values: &mut Values, ctx: &Context) -> Result<Self, UnitError> {
        let (nc, ns) = LOAD_GRID;
        let modes = values.get_int(v.modes);
        if modes < 0 {
            return Err(UnitError::Parameter { name: "modes".into(), value: modes.to_string(), reason: "must be 0 (full model) or a mode count".into() });
        }
        let vtk = values.get_str(v.vtk_dir).trim().to_string();
        let channels = v.tangents.channels(values);
        let wing = v.wing.read(values)?;
        let gravity = v.gravity.read(values, wing.planform.semi_span)?;
        let d = v.dynamics.read(values);
        let cfg = StructConfig {
            wing,
            nc,
            ns,
            wing_box: v.wing_box.read(values)?,
            rayleigh_alpha: d.rayleigh_alpha,
            rayleigh_beta: d.rayleigh_beta,
            start: d.start,
            dt: d.dt,
            solver: if modes == 0 { SolverKind::Full } else { SolverKind::Modal { modes: modes as usize } },
            tangent_channels: channels,
            vtk_dir: (!vtk.is_empty()).then(|| vtk.into()),
            lumped_mass: values.get_bool(v.lumped_mass),
            gravity,
        };
        let model = StructModel::new(cfg).map_err(refuse)?;
        Ok(StructUnit { run: Running::start(&v.io, model, channels, values, ctx, "wing box")? })
    }

    fn do_step(&mut self, v: &Vars, values: &mut Values, t: f64, h: f64, _ctx: &Context) -> Result<(), UnitError> {
        self.run.step(&v.io, values, t, h)
    }
}
