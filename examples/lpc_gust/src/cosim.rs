//! The FMI path: the packaged units stepped by the co-simulation master from the case's SSP
//! system file, with the flight point and the options applied as `component.variable`
//! settings. The system (and every FMU in it) is loaded once; each run instantiates afresh.

use crate::{CaseError, CaseOptions, CaseResult, FlightPoint, Histories};
use master::{Plan, RunOptions, Setting, System};
use std::path::Path;

/// A loaded system file ready to run flight points.
pub struct CoSimCase {
    system: System,
    opts: CaseOptions,
    /// The option settings (`struct.modes`, mesh, steps), applied to every run.
    settings: Vec<Setting>,
    record: Vec<String>,
}

const SCALARS: [&str; 6] = [
    "aero.gust_velocity",
    "aero.lift",
    "struct.tip_dz",
    "struct.strain_energy",
    "struct.kinetic_energy",
    "struct.ks_displacement",
];

impl CoSimCase {
    /// Loads `system_file` (e.g. `examples/lpc_gust/system.ssd`, or `system_gradients.ssd`
    /// for tangents) for runs with `opts`.
    pub fn load(system_file: &Path, opts: &CaseOptions) -> Result<Self, CaseError> {
        let system = System::load(system_file).map_err(|e| CaseError::Master(e.to_string()))?;
        let mut texts = opts.setup.settings();
        texts.extend([
            format!("struct.time_step={}", opts.step),
            format!("struct.modes={}", opts.modes),
            format!("struct.mesh.refine={}", opts.mesh_refine),
        ]);
        texts.extend(opts.numerics.settings());
        if let Some((c, h, b)) = opts.mesh_cells {
            texts.extend([
                format!("struct.mesh.chord_cells={c}"),
                format!("struct.mesh.height_cells={h}"),
                format!("struct.mesh.bay_cells={b}"),
            ]);
        }
        if opts.tangents {
            texts.extend([
                "aero.tangents=true".to_string(),
                "struct.tangents=true".to_string(),
            ]);
        }
        let settings = texts
            .iter()
            .map(|t| {
                system
                    .parse_setting(t)
                    .map_err(|e| CaseError::Master(e.to_string()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut record: Vec<String> = SCALARS.iter().map(|s| s.to_string()).collect();
        if opts.tangents {
            for k in 1..=3 {
                record.push(format!("struct.tangent[{k}].tip_dz"));
                record.push(format!("struct.tangent[{k}].strain_energy"));
            }
        }
        Ok(CoSimCase {
            system,
            opts: opts.clone(),
            settings,
            record,
        })
    }

    /// The system file as the master loaded it: FMUs imported, connections checked.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// The master's plan of a run with these options.
    pub fn plan(&self) -> Result<Plan<'_>, CaseError> {
        let run = RunOptions {
            stop: Some(self.opts.stop_time),
            step: Some(self.opts.step),
            settings: self.settings.clone(),
            record: Some(self.record.clone()),
            ..RunOptions::default()
        };
        Plan::new(&self.system, &run).map_err(|e| CaseError::Master(e.to_string()))
    }

    /// Settings of a flight point.
    pub fn point_settings(&self, point: FlightPoint) -> Result<Vec<Setting>, CaseError> {
        [
            ("V_inf", point.v_inf),
            ("gust_length", point.gust_length),
            ("gust_peak", point.gust_peak),
        ]
        .iter()
        .map(|(n, v)| {
            self.system
                .parse_setting(&format!("aero.{n}={v:?}"))
                .map_err(|e| CaseError::Master(e.to_string()))
        })
        .collect::<Result<Vec<_>, _>>()
    }

    /// Runs `point` through the master with a ready `plan`.
    pub fn run_with_plan(
        &self,
        plan: &Plan<'_>,
        point: FlightPoint,
    ) -> Result<CaseResult, CaseError> {
        let extra = self.point_settings(point)?;
        let (t, _stats) = plan
            .run_with(&extra, &mut |_, _| {})
            .map_err(|e| CaseError::Master(e.to_string()))?;
        let col = |n: &str| -> Result<Vec<f64>, CaseError> {
            t.real(n)
                .map(<[f64]>::to_vec)
                .ok_or_else(|| CaseError::Master(format!("{n} was not recorded")))
        };
        let mut traj = Histories {
            time: t.time.clone(),
            gust_velocity: col(SCALARS[0])?,
            lift: col(SCALARS[1])?,
            tip_dz: col(SCALARS[2])?,
            strain_energy: col(SCALARS[3])?,
            kinetic_energy: col(SCALARS[4])?,
            ks_displacement: col(SCALARS[5])?,
            ..Histories::default()
        };
        if self.opts.tangents {
            let tip: Vec<Vec<f64>> = (1..=3)
                .map(|k| col(&format!("struct.tangent[{k}].tip_dz")))
                .collect::<Result<_, _>>()?;
            let se: Vec<Vec<f64>> = (1..=3)
                .map(|k| col(&format!("struct.tangent[{k}].strain_energy")))
                .collect::<Result<_, _>>()?;
            traj.tip_dz_tangent = (0..traj.time.len())
                .map(|i| [tip[0][i], tip[1][i], tip[2][i]])
                .collect();
            traj.strain_energy_tangent = (0..traj.time.len())
                .map(|i| [se[0][i], se[1][i], se[2][i]])
                .collect();
        }
        let qois = traj.qois(self.opts.setup.averaging);
        Ok(CaseResult {
            trajectories: traj,
            qois,
        })
    }

    /// Runs `point` through the master.
    pub fn run(&self, point: FlightPoint) -> Result<CaseResult, CaseError> {
        let plan = self.plan()?;
        self.run_with_plan(&plan, point)
    }
}
