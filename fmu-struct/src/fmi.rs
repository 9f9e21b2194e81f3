//! The FMI 2.0 Co-Simulation adapter of the structural unit: a thin layer that maps the
//! variable table (DESIGN.md section 3) onto [`StructConfig`] and [`StructModel`].
//!
//! Inputs: the panel loads `Fx[i,j]`, `Fy[i,j]`, `Fz[i,j]` [N] of the 6 x 24 load grid and,
//! with `tangents = true`, the tangent channels `tangent[k].Fx[i,j]`... (k = 1..3; the unit
//! does not know which parameter a channel follows: it propagates directions). Inputs set
//! before `fmi2DoStep(t, h)` are the loads at t + h (with a Gauss-Seidel master, the upstream
//! outputs at the end of the step), which Newmark's implicit step needs.
//!
//! Outputs: `tip_dz`, `strain_energy`, `kinetic_energy`, `root_bending_moment`, `mass`, the
//! load-point displacements `ux[i,j]`, `uy[i,j]`, `uz[i,j]` and the tangents
//! `tangent[k].tip_dz`, `tangent[k].strain_energy`, `tangent[k].kinetic_energy`,
//! `tangent[k].root_bending_moment`.

use crate::model::{Gravity, ModelError, PanelLoads, PointWeight, SolverKind, Start, StructConfig, StructModel, StructOutputs, DEFAULT_MODES, LPC_BOOMS};
use crate::wingbox::WingBoxConfig;
use crate::Material;
use fmi_export::{BooleanRef, Context, Description, IntegerRef, Kind, RealRef, StringRef, TableBuilder, Unit, UnitError, Values};
use wing::fmi::{tangent_prefix, PanelVars, WingParams, LOAD_GRID, TANGENT_PARAMETERS, unit_info};

/// Handles of the tangent inputs and outputs of one channel.
pub struct TangentVars {
    pub loads: PanelVars,
    pub tip_dz: RealRef,
    pub strain_energy: RealRef,
    pub kinetic_energy: RealRef,
    pub root_bending_moment: RealRef,
}

/// The structural interface (DESIGN.md section 3): the load inputs and the outputs that the
/// coupling and the UQ layer use. Any structural unit built on this crate declares exactly
/// these, so that it can replace `gust_struct` in a system file.
pub struct Interface {
    pub loads: PanelVars,
    pub tip_dz: RealRef,
    pub strain_energy: RealRef,
    pub kinetic_energy: RealRef,
    pub root_bending_moment: RealRef,
    pub mass: RealRef,
    pub displacements: PanelVars,
    pub tangent: Vec<TangentVars>,
}

impl Interface {
    /// Declares the inputs `Fx/Fy/Fz[i,j]`, `tangent[k].F*[i,j]` and the outputs `tip_dz`,
    /// `strain_energy`, `kinetic_energy`, `root_bending_moment`, `mass`, `ux/uy/uz[i,j]`,
    /// `tangent[k].tip_dz` ... on the 6 x 24 load grid.
    pub fn declare(t: &mut TableBuilder) -> Self {
        let (nc, ns) = LOAD_GRID;
        let loads = PanelVars::declare(t, "", ["Fx", "Fy", "Fz"], Kind::INPUT, "N", "Aerodynamic panel force", nc, ns);
        let tangent_inputs: Vec<PanelVars> = (0..3)
            .map(|k| {
                let what = format!("Tangent channel {} of the panel force (d/d{} upstream)", k + 1, TANGENT_PARAMETERS[k]);
                PanelVars::declare(t, &tangent_prefix(k), ["Fx", "Fy", "Fz"], Kind::INPUT, "N", &what, nc, ns)
            })
            .collect();
        let o = Kind::OUTPUT;
        let tip_dz = t.real("tip_dz", o, None, "m", "Mean vertical displacement of the tip-rib nodes");
        let strain_energy = t.real("strain_energy", o, None, "J", "Strain energy 1/2 u^T K u of the whole model");
        let kinetic_energy = t.real("kinetic_energy", o, None, "J", "Kinetic energy 1/2 v^T M v");
        let root_bending_moment = t.real("root_bending_moment", o, None, "N.m", "Root bending moment about the x axis");
        let mass = t.real("mass", o, None, "kg", "Mass of the wing box");
        let displacements = PanelVars::declare(t, "", ["ux", "uy", "uz"], o, "m", "Displacement of the load point", nc, ns);
        let tangent = tangent_inputs
            .into_iter()
            .enumerate()
            .map(|(k, loads)| {
                let pre = tangent_prefix(k);
                let what = format!("along tangent channel {}", k + 1);
                TangentVars {
                    loads,
                    tip_dz: t.real(&format!("{pre}tip_dz"), o, None, "m", &format!("Tangent of tip_dz {what}")),
                    strain_energy: t.real(&format!("{pre}strain_energy"), o, None, "J", &format!("Tangent of strain_energy {what}")),
                    kinetic_energy: t.real(&format!("{pre}kinetic_energy"), o, None, "J", &format!("Tangent of kinetic_energy {what}")),
                    root_bending_moment: t.real(&format!("{pre}root_bending_moment"), o, None, "N.m", &format!("Tangent of root_bending_moment {what}")),
                }
            })
            .collect();
        Interface { loads, tip_dz, strain_energy, kinetic_energy, root_bending_moment, mass, displacements, tangent }
    }

    /// Reads the loads and the first `tangents.len()` tangent channels, reusing the buffers.
    pub fn read_loads(&self, values: &Values, loads: &mut PanelLoads, tangents: &mut [PanelLoads]) {
        let read = |vars: &PanelVars, l: &mut PanelLoads| {
            let mut buf = [std::mem::take(&mut l.fx), std::mem::take(&mut l.fy), std::mem::take(&mut l.fz)];
            vars.read(values, &mut buf);
            let [fx, fy, fz] = buf;
            *l = PanelLoads { fx, fy, fz };
        };
        read(&self.loads, loads);
        for (tl, tv) in tangents.iter_mut().zip(&self.tangent) {
            read(&tv.loads, tl);
        }
    }

    /// Writes the outputs (and the tangents present in `o`).
    pub fn write_outputs(&self, values: &mut Values, o: &StructOutputs) {
        values.set(self.tip_dz, o.tip_dz);
        values.set(self.strain_energy, o.strain_energy);
        values.set(self.kinetic_energy, o.kinetic_energy);
        values.set(self.root_bending_moment, o.root_bending_moment);
        self.displacements.write(values, &o.ux, &o.uy, &o.uz);
        for (tv, t) in self.tangent.iter().zip(&o.tangents) {
            values.set(tv.tip_dz, t.tip_dz);
            values.set(tv.strain_energy, t.strain_energy);
            values.set(tv.kinetic_energy, t.kinetic_energy);
            values.set(tv.root_bending_moment, t.root_bending_moment);
        }
    }
}

/// Refuses a communication step `h` [s] at time `t` that is not the model's Newmark step
/// `dt` (the structural units integrate with a fixed step, factorised once).
fn check_time_step(t: f64, h: f64, dt: f64) -> Result<(), UnitError> {
    if (h - dt).abs() > 1e-9 * dt {
        return Err(UnitError::Step {
            time: t,
            reason: format!("communication step {h} s differs from the parameter time_step = {dt} s (set time_step to the communication step)"),
        });
    }
    Ok(())
}

/// What a structural FMU needs of its model (the shell wing box here, the box beam in
/// `fmu-beam`): loads in, [`StructOutputs`] out.
pub trait StructuralModel: Send + 'static {
    /// Sets the state at t = 0 under `loads` and the tangent loads.
    fn initialize(&mut self, loads: &PanelLoads, tangents: &[PanelLoads]) -> Result<(), String>;
    /// Advances one time step to the loads at its end.
    fn step(&mut self, loads: &PanelLoads, tangents: &[PanelLoads]) -> Result<(), String>;
    /// The outputs at the current time.
    fn outputs(&self) -> &StructOutputs;
    /// Mass of the structure [kg].
    fn mass(&self) -> f64;
    /// The fixed time step Δt [s].
    fn time_step(&self) -> f64;
}

impl StructuralModel for StructModel {
    fn initialize(&mut self, loads: &PanelLoads, tangents: &[PanelLoads]) -> Result<(), String> {
        StructModel::initialize(self, loads, tangents).map_err(|e| e.to_string())
    }
    fn step(&mut self, loads: &PanelLoads, tangents: &[PanelLoads]) -> Result<(), String> {
        StructModel::step(self, loads, tangents).map_err(|e| e.to_string())
    }
    fn outputs(&self) -> &StructOutputs {
        StructModel::outputs(self)
    }
    fn mass(&self) -> f64 {
        StructModel::mass(self)
    }
    fn time_step(&self) -> f64 {
        self.config().dt
    }
}

/// A running structural FMU: the model and its load buffers, stepped through [`Interface`].
pub struct Running<M> {
    pub model: M,
    loads: PanelLoads,
    tangent_loads: Vec<PanelLoads>,
}

impl<M: StructuralModel> Running<M> {
    /// Reads the t = 0 loads (and `channels` tangent channels), initialises `model`, writes
    /// the outputs and the mass; `what` names the structure in the log.
    pub fn start(io: &Interface, model: M, channels: usize, values: &mut Values, ctx: &Context, what: &str) -> Result<Self, UnitError> {
        let mut r = Running { model, loads: PanelLoads::default(), tangent_loads: vec![PanelLoads::default(); channels] };
        io.read_loads(values, &mut r.loads, &mut r.tangent_loads);
        r.model.initialize(&r.loads, &r.tangent_loads).map_err(UnitError::Other)?;
        values.set(io.mass, r.model.mass());
        ctx.logger.info(&format!("{what} mass {:.3} kg, initial tip_dz {:.6e} m", r.model.mass(), r.model.outputs().tip_dz));
        io.write_outputs(values, r.model.outputs());
        Ok(r)
    }

    /// One communication step from `t` to `t + h` [s] (h must be the model's time step).
    pub fn step(&mut self, io: &Interface, values: &mut Values, t: f64, h: f64) -> Result<(), UnitError> {
        check_time_step(t, h, self.model.time_step())?;
        io.read_loads(values, &mut self.loads, &mut self.tangent_loads);
        self.model.step(&self.loads, &self.tangent_loads).map_err(|reason| UnitError::Step { time: t, reason })?;
        io.write_outputs(values, self.model.outputs());
        Ok(())
    }
}

/// Handles of the `box.*`, `material.*` and `mesh.*` parameters.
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

/// Handles of every variable of the unit.
pub struct Vars {
    wing: WingParams,
    wing_box: BoxVars,
    rayleigh_alpha: RealRef,
    rayleigh_beta: RealRef,
    start_at_rest: BooleanRef,
    time_step: RealRef,
    modes: IntegerRef,
    tangents: BooleanRef,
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

/// The structural FMU: the model and its load buffers.
pub struct StructUnit {
    run: Running<StructModel>,
}

fn refuse(e: ModelError) -> UnitError {
    match e {
        ModelError::Parameter { name, value, why } => UnitError::Parameter { name: name.into(), value: value.to_string(), reason: why.into() },
        other => UnitError::Other(other.to_string()),
    }
}

fn count(values: &Values, r: IntegerRef, name: &str, min: i32) -> Result<usize, UnitError> {
    let n = values.get_int(r);
    if n < min {
        return Err(UnitError::Parameter { name: name.into(), value: n.to_string(), reason: format!("must be at least {min}") });
    }
    Ok(n as usize)
}

impl BoxVars {
    /// Declares the `box.*`, `material.*` and `mesh.*` parameters with the reference defaults.
    pub fn declare(t: &mut TableBuilder) -> Self {
        let d = WingBoxConfig::default();
        let p = Kind::PARAMETER;
        BoxVars {
            front_spar: t.real("box.front_spar", p, Some(d.front_spar), "1", "Front spar position, fraction of the local chord"),
            rear_spar: t.real("box.rear_spar", p, Some(d.rear_spar), "1", "Rear spar position, fraction of the local chord"),
            ribs: t.integer("box.ribs", p, Some(d.ribs as i32), "Number of ribs, evenly spaced from root to tip"),
            skin_thickness: t.real("box.skin_thickness", p, Some(d.skin_thickness), "m", "Upper and lower skin thickness"),
            spar_thickness: t.real("box.spar_thickness", p, Some(d.spar_thickness), "m", "Spar web thickness"),
            rib_thickness: t.real("box.rib_thickness", p, Some(d.rib_thickness), "m", "Rib thickness"),
            e: t.real("material.E", p, Some(d.material.e), "Pa", "Young's modulus"),
            nu: t.real("material.nu", p, Some(d.material.nu), "1", "Poisson's ratio"),
            rho: t.real("material.rho", p, Some(d.material.rho), "kg/m3", "Density"),
            chord_cells: t.integer("mesh.chord_cells", p, Some(d.chord_cells as i32), "Shell cells chordwise between the spars"),
            height_cells: t.integer("mesh.height_cells", p, Some(d.height_cells as i32), "Shell cells through the spar height"),
            bay_cells: t.integer("mesh.bay_cells", p, Some(d.bay_cells as i32), "Shell cells spanwise per rib bay"),
            refine: t.integer("mesh.refine", p, Some(d.refine as i32), "Refinement factor multiplying all three cell counts"),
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
            material: Material { e: v.get(self.e), nu: v.get(self.nu), rho: v.get(self.rho) },
            chord_cells: count(v, self.chord_cells, "mesh.chord_cells", 1)?,
            height_cells: count(v, self.height_cells, "mesh.height_cells", 1)?,
            bay_cells: count(v, self.bay_cells, "mesh.bay_cells", 1)?,
            refine: count(v, self.refine, "mesh.refine", 1)?,
        })
    }
}

impl Unit for StructUnit {
    type Vars = Vars;

    fn describe() -> Description<Vars> {
        let d = StructConfig::default();
        let p = Kind::PARAMETER;
        let mut t = TableBuilder::new();
        let wing = WingParams::declare(&mut t);
        let wing_box = BoxVars::declare(&mut t);
        let rayleigh_alpha = t.real("rayleigh_alpha", p, Some(d.rayleigh_alpha), "1/s", "Rayleigh damping C = alpha M + beta K: mass coefficient");
        let rayleigh_beta = t.real("rayleigh_beta", p, Some(d.rayleigh_beta), "s", "Rayleigh damping: stiffness coefficient");
        let start_at_rest = t.boolean("start_at_rest", p, Some(false), "Start at rest instead of in static equilibrium under the t = 0 loads");
        let time_step = t.real("time_step", p, Some(d.dt), "s", "Newmark time step; must equal the communication step");
        let modes = t.integer("modes", p, Some(0), &format!("0: full shell model (reference); m > 0: m lowest modes with static correction (e.g. {DEFAULT_MODES})"));
        let tangents = t.boolean("tangents", p, Some(false), "Propagate the three tangent channels of the loads");
        let lumped_mass = t.boolean("lumped_mass", p, Some(false), "Lumped instead of consistent mass");
        let vtk_dir = t.string("vtk_dir", p, Some(""), "Folder for a VTK time series of the deformed box (empty: none)");
        let gravity = GravityVars::declare(&mut t);
        let io = Interface::declare(&mut t);
        let vars = Vars { wing, wing_box, rayleigh_alpha, rayleigh_beta, start_at_rest, time_step, modes, tangents, lumped_mass, vtk_dir, gravity, io };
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
        let channels = if values.get_bool(v.tangents) { 3 } else { 0 };
        let wing = v.wing.read(values)?;
        let gravity = v.gravity.read(values, wing.planform.semi_span)?;
        let cfg = StructConfig {
            wing,
            nc,
            ns,
            wing_box: v.wing_box.read(values)?,
            rayleigh_alpha: values.get(v.rayleigh_alpha),
            rayleigh_beta: values.get(v.rayleigh_beta),
            start: if values.get_bool(v.start_at_rest) { Start::Rest } else { Start::StaticEquilibrium },
            dt: values.get(v.time_step),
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
