//! The discretisation of a run (docs/design.md sections 5, 6 and docs/paper-case.md,
//! "Convergence"): the vortex lattice and its scheme, the aerodynamic step, the solver that
//! evaluates it, and the structural substeps. A [`Numerics`] is applied like a
//! [`crate::Setup`]: as FMI settings on a system file ([`Numerics::settings`]) and as solver
//! configurations in-process ([`crate::inprocess`]).

use fmu_aero::Scheme;
use struct_interface::{LoadInterpolation, Substeps};

/// The aerodynamic time discretisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AeroStep {
    /// A fixed internal step `dt` \[s\] (wake rows V_inf·dt long), `rows` wake rows.
    Fixed {
        /// Internal step \[s\].
        dt: f64,
        /// Wake rows.
        rows: usize,
    },
    /// The convected frame: wake rows of `row_length` \[m\], internal step row_length/V_inf,
    /// `rows` wake rows (the response kernel's length).
    Convected {
        /// Wake row length \[m\].
        row_length: f64,
        /// Wake rows.
        rows: usize,
    },
}

/// How a run is discretised, beside the structure's mesh (`CaseOptions::mesh_*`) and the
/// communication step (`CaseOptions::step`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Numerics {
    /// Lattice refinement of the 6 x 24 load grid, (chordwise, spanwise).
    pub refine: (usize, usize),
    /// The aerodynamic step.
    pub aero: AeroStep,
    /// The vortex-lattice scheme.
    pub scheme: Scheme,
    /// Evaluate the aerodynamics by its response kernel (needs the convected frame) instead
    /// of marching.
    pub kernel: bool,
    /// Structural Newmark substeps per communication step.
    pub substeps: Substeps,
}

impl Numerics {
    /// This project's first discretisation (the baseline case's, and the paper case's until
    /// the convergence study): the 6 x 24 lattice, Katz & Plotkin's scheme marched at a
    /// fixed 0.005 s with 200 wake rows, the structure stepped at the communication step.
    pub fn baseline() -> Self {
        Numerics {
            refine: (1, 1),
            aero: AeroStep::Fixed {
                dt: 0.005,
                rows: 200,
            },
            scheme: Scheme::KATZ_PLOTKIN,
            kernel: false,
            substeps: Substeps::default(),
        }
    }

    /// [`Numerics::baseline`] with another fixed aerodynamic step and wake.
    pub fn fixed_step(dt: f64, rows: usize) -> Self {
        Numerics {
            aero: AeroStep::Fixed { dt, rows },
            ..Numerics::baseline()
        }
    }

    /// The discretisation of the paper case's study (docs/paper-case.md, "Convergence"):
    /// the second-order scheme on a 24 x 48 lattice in the convected frame with rows of
    /// 1/32 m (2048 rows, 64 m of wake: 1 s of travel at the box's 60 m/s), evaluated by
    /// its response kernel, and 4 structural substeps with the load interpolated linearly.
    /// The convergence study measures what it leaves (the chordwise error dominates).
    pub fn paper() -> Self {
        Numerics {
            refine: (4, 2),
            aero: AeroStep::Convected {
                row_length: 0.03125,
                rows: 2048,
            },
            scheme: Scheme::SECOND_ORDER,
            kernel: true,
            substeps: Substeps {
                count: 4,
                loads: LoadInterpolation::Linear,
            },
        }
    }

    /// The discretisation of the script case (docs/paper-case.md, "The script case"): the
    /// 6 x 24 load grid as the lattice (the companion script's is 40 x 1, coarser still),
    /// marched at a fixed 0.005 s with 200 wake rows, which the quasi-steady solver needs
    /// (the response kernel runs only the unsteady lattice; a quasi-steady step is exact at
    /// any step), and the paper case's 4 structural substeps per communication step.
    pub fn script() -> Self {
        Numerics {
            substeps: Numerics::paper().substeps,
            ..Numerics::baseline()
        }
    }

    /// The aerodynamic unit's parameters of this discretisation: (name, SSP type, value).
    pub fn aero_parameters(&self) -> Vec<(&'static str, &'static str, String)> {
        let (rc, rs) = self.refine;
        let mut v = vec![
            ("lattice.refine", "Integer", rs.to_string()),
            ("lattice.refine_chord", "Integer", rc.to_string()),
            (
                "scheme",
                "String",
                self.scheme.name().expect("a preset scheme").to_string(),
            ),
            (
                "solver",
                "String",
                if self.kernel { "kernel" } else { "marching" }.to_string(),
            ),
        ];
        match self.aero {
            AeroStep::Fixed { dt, rows } => v.extend([
                ("time_step", "Real", format!("{dt:?}")),
                ("wake_rows", "Integer", rows.to_string()),
                ("wake_row_length", "Real", "0.0".to_string()),
            ]),
            AeroStep::Convected { row_length, rows } => v.extend([
                ("wake_row_length", "Real", format!("{row_length:?}")),
                ("wake_rows", "Integer", rows.to_string()),
            ]),
        }
        v
    }

    /// The structural unit's parameters of this discretisation: (name, SSP type, value).
    pub fn struct_parameters(&self) -> Vec<(&'static str, &'static str, String)> {
        vec![
            ("substeps", "Integer", self.substeps.count.to_string()),
            (
                "load_interpolation",
                "String",
                self.substeps.loads.name().to_string(),
            ),
        ]
    }

    /// Every parameter of the discretisation as `component.variable=value` settings.
    pub fn settings(&self) -> Vec<String> {
        let with = |c: &str, p: Vec<(&str, &str, String)>| {
            p.into_iter()
                .map(|(n, _, v)| format!("{c}.{n}={v}"))
                .collect::<Vec<_>>()
        };
        let mut v = with("aero", self.aero_parameters());
        v.extend(with("struct", self.struct_parameters()));
        v
    }
}
