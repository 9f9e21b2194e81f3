//! The coupling without FMI: the aerodynamic solver and the structural model called directly,
//! in the same Gauss-Seidel order the master uses (aero steps t → t + Δt, its loads at
//! t + Δt go to the structure, which then steps t → t + Δt).

use crate::{AeroStep, CaseError, CaseOptions, CaseResult, FlightPoint, Histories};
use fmu_aero::{AeroConfig, AeroSolver, KernelSolver, KernelSpec, Loads};
use fmu_struct::model::{
    Gravity, LoadPath, PanelLoads, SolverKind, Start, StructConfig, StructModel, StructuralModel,
    LPC_BOOMS,
};
use fmu_struct::wingbox::Contour;

fn section(opts: &CaseOptions) -> Result<wing::Section, CaseError> {
    wing::Section::parse(&opts.setup.section).map_err(|e| CaseError::Options(e.to_string()))
}

/// The aerodynamic configuration of `point` under `opts`.
pub fn aero_config(point: FlightPoint, opts: &CaseOptions) -> Result<AeroConfig, CaseError> {
    let mut cfg = AeroConfig::reference();
    let s = &opts.setup;
    if s.quasi_steady || s.uniform_gust || s.section_table {
        // The aerodynamic unit composes these from its FMI parameters (fmu_aero::fmi); this
        // path runs the unsteady lattice only.
        return Err(CaseError::Options(
            "the in-process path runs the unsteady lattice with the convected gust and its own loads: run quasi-steady aerodynamics, the uniform gust or the section table through the master (CoSimCase)".into(),
        ));
    }
    cfg.wing.airfoil = section(opts)?;
    cfg.alpha_deg = s.alpha_deg;
    cfg.gust.onset = s.gust_onset;
    cfg.gust.convention = s.gust_convention;
    cfg.dynamic_pressure_speed = s.dynamic_pressure_speed;
    let n = &opts.numerics;
    cfg.nc *= n.refine.0;
    cfg.ns *= n.refine.1;
    cfg.scheme = n.scheme;
    cfg.v_inf = point.v_inf;
    cfg.gust.length = point.gust_length;
    cfg.gust.peak = point.gust_peak;
    cfg.tangents = opts.tangents;
    match n.aero {
        AeroStep::Fixed { dt, rows } => {
            cfg.dt = dt;
            cfg.wake_rows = rows;
        }
        AeroStep::Convected { row_length, rows } => {
            cfg.row_length = Some(row_length);
            cfg.wake_rows = rows;
        }
    }
    Ok(cfg)
}

/// The structural configuration under `opts`.
pub fn struct_config(opts: &CaseOptions) -> Result<StructConfig, CaseError> {
    let mut cfg = StructConfig {
        dt: opts.step,
        substeps: opts.numerics.substeps,
        tangent_channels: if opts.tangents { 3 } else { 0 },
        ..StructConfig::default()
    };
    let s = &opts.setup;
    cfg.wing.airfoil = section(opts)?;
    cfg.start = if s.start_at_rest {
        Start::Rest
    } else {
        Start::StaticEquilibrium
    };
    cfg.wing_box.rib_thickness = s.rib_thickness;
    if s.full_contour {
        cfg.contour = Contour::Full;
    }
    if s.skin_pressure {
        cfg.load_path = LoadPath::SkinPressure { spill: true };
    }
    if s.ks_max_displacement {
        cfg.ks_rho = post::KS_RHO;
    }
    cfg.gravity = Gravity {
        g: s.gravity,
        points: LPC_BOOMS.to_vec(),
    };
    cfg.solver = if opts.modes == 0 {
        SolverKind::Full
    } else {
        SolverKind::Modal { modes: opts.modes }
    };
    cfg.wing_box.refine = opts.mesh_refine;
    if let Some((c, h, b)) = opts.mesh_cells {
        cfg.wing_box.chord_cells = c;
        cfg.wing_box.height_cells = h;
        cfg.wing_box.bay_cells = b;
    }
    Ok(cfg)
}

/// The loads of the aerodynamic solver on the load grid (summed onto it from a refined
/// lattice, as the aerodynamic unit does; `refine` (1, 1) for loads already on the grid).
fn panel_loads(l: &Loads, refine: (usize, usize)) -> PanelLoads {
    if refine == (1, 1) {
        return PanelLoads {
            fx: l.fx.clone(),
            fy: l.fy.clone(),
            fz: l.fz.clone(),
        };
    }
    let (nc, ns) = wing::fmi::LOAD_GRID;
    let mut c = Loads::default();
    fmu_aero::fmi::coarsen(l, refine, nc, ns, &mut c);
    PanelLoads {
        fx: c.fx,
        fy: c.fy,
        fz: c.fz,
    }
}

/// The aerodynamic solver of a run: the time march, or the response kernel (from the
/// process's memory or the disk cache, `fmu_aero::kernel::shared`).
enum Aero {
    Marching(Box<AeroSolver>),
    Kernel(Box<KernelSolver>),
}

impl Aero {
    fn new(cfg: AeroConfig, kernel: bool) -> Result<Self, CaseError> {
        if !kernel {
            return Ok(Aero::Marching(Box::new(AeroSolver::new(cfg)?)));
        }
        let spec = KernelSpec::of(&cfg, wing::fmi::LOAD_GRID)?;
        let (k, _) = fmu_aero::kernel::shared(&spec, &unit_cache::Cache::from_env())?;
        Ok(Aero::Kernel(Box::new(KernelSolver::new(cfg, k)?)))
    }

    /// The refinement its loads are summed from onto the load grid.
    fn refine(&self) -> (usize, usize) {
        let (nc, ns) = wing::fmi::LOAD_GRID;
        match self {
            Aero::Marching(s) => (s.config().nc / nc, s.config().ns / ns),
            Aero::Kernel(_) => (1, 1),
        }
    }

    fn loads(&self) -> &Loads {
        match self {
            Aero::Marching(s) => s.loads(),
            Aero::Kernel(s) => s.loads(),
        }
    }

    fn tangent(&self, k: usize) -> Option<&Loads> {
        match self {
            Aero::Marching(s) => s.tangent(k),
            Aero::Kernel(s) => s.tangent(k),
        }
    }

    /// One communication step from `t` to `t + h` \[s\], as the unit takes it from the master:
    /// the march advances by h, the kernel evaluates at t + h.
    fn step(&mut self, t: f64, h: f64) -> Result<(), CaseError> {
        match self {
            Aero::Marching(s) => s.advance(h),
            Aero::Kernel(s) => s.advance_to(t + h),
        }
        .map_err(CaseError::from)
    }
}

/// Runs the coupled case for `point` with both solvers in-process.
pub fn run_in_process(point: FlightPoint, opts: &CaseOptions) -> Result<CaseResult, CaseError> {
    let steps = (opts.stop_time / opts.step).round();
    if !(steps >= 1.0 && (steps * opts.step - opts.stop_time).abs() < 1e-9 * opts.stop_time) {
        return Err(CaseError::Options(format!(
            "stop time {} s is not a whole number of steps {} s",
            opts.stop_time, opts.step
        )));
    }
    let mut aero = Aero::new(aero_config(point, opts)?, opts.numerics.kernel)?;
    let mut structure = StructModel::new(struct_config(opts)?)?;
    let ntan = if opts.tangents { 3 } else { 0 };
    let r = aero.refine();
    let tangent_loads = |a: &Aero| -> Vec<PanelLoads> {
        (0..ntan)
            .filter_map(|k| a.tangent(k))
            .map(|l| panel_loads(l, r))
            .collect()
    };
    structure.initialize(&panel_loads(aero.loads(), r), &tangent_loads(&aero))?;
    let mut traj = Histories::default();
    let mut record = |a: &Aero, s: &StructModel, t: f64| {
        let o = s.outputs();
        let l = a.loads();
        traj.time.push(t);
        traj.gust_velocity.push(l.gust_velocity_root_le);
        traj.lift.push(l.lift);
        traj.tip_dz.push(o.tip_dz);
        traj.ks_displacement.push(o.ks_displacement);
        traj.strain_energy.push(o.strain_energy);
        traj.kinetic_energy.push(o.kinetic_energy);
        let g = panel_loads(l, r);
        let work: f64 = (0..g.fz.len())
            .map(|p| g.fx[p] * o.ux[p] + g.fy[p] * o.uy[p] + g.fz[p] * o.uz[p])
            .sum();
        traj.load_work.push(work);
        if ntan > 0 {
            traj.tip_dz_tangent
                .push([0, 1, 2].map(|k| o.tangents[k].tip_dz));
            traj.strain_energy_tangent
                .push([0, 1, 2].map(|k| o.tangents[k].strain_energy));
        }
    };
    record(&aero, &structure, 0.0);
    // The master's communication points and steps (t_n = n h computed, h_n = t_(n+1) − t_n).
    let times = master::cosim::communication_points(0.0, opts.stop_time, opts.step, false);
    for k in 1..=steps as usize {
        aero.step(times[k - 1], times[k] - times[k - 1])?;
        structure.step(&panel_loads(aero.loads(), r), &tangent_loads(&aero))?;
        record(&aero, &structure, k as f64 * opts.step);
    }
    let qois = traj.qois(opts.setup.averaging);
    Ok(CaseResult {
        trajectories: traj,
        qois,
    })
}
