//! The co-simulation as a black-box model: an SSP system run by the `master` library, with
//! the study's inputs set as `component.variable` parameters and the QoIs reduced from the
//! recorded output histories (docs/design.md sections 4, 8).
//!
//! Gradients come from the units' tangent channels: a second system file connects them and
//! switches them on, and each QoI names, per input, the output that carries its tangent. The
//! gradient of `max:v` is the tangent at the arg-max communication point; of `mean:v` (and
//! `step_average:v`) the same average of the tangents; of `min:v` the tangent at the
//! arg-min; of `last:v` the last one ([`Reduction::tangent`]).
//!
//! The system files and every FMU are loaded once; each run instantiates afresh, so the
//! model is safe to evaluate from many threads.

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

pub use post::Reduction;
#[cfg(feature = "cosim")]
pub use run::CosimModel;

/// One QoI of a co-simulation model.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CosimQoi {
    /// Name (as in the study's `qois`).
    pub name: String,
    /// Reduction over time.
    pub reduction: Reduction,
    /// The recorded output, `component.variable`.
    pub variable: String,
    /// Per study input, the output carrying d(variable)/d(input) (tangent channels);
    /// empty when the QoI has no gradient.
    #[serde(default)]
    pub tangents: Vec<String>,
}

/// The `[cosim]` table of a study file.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CosimSpec {
    /// System file (`.ssd`/`.ssp`) of value runs, relative to the working folder.
    pub system: PathBuf,
    /// System file with the tangent channels connected and switched on (for GUDR).
    #[serde(default)]
    pub gradient_system: Option<PathBuf>,
    /// Per study input (same order), the parameter it sets, `component.variable`.
    pub parameters: Vec<String>,
    /// The QoIs, in the study's order.
    pub qois: Vec<CosimQoi>,
    /// Further settings applied to every run, `component.variable=value`.
    #[serde(default)]
    pub settings: Vec<String>,
    /// End time \[s\]; default: the system's DefaultExperiment.
    #[serde(default)]
    pub stop_time: Option<f64>,
    /// Communication step \[s\]; default: the system's.
    #[serde(default)]
    pub step: Option<f64>,
}

impl CosimSpec {
    /// The paper case (`examples/lpc_gust/paper`) with the modal structural model of 400
    /// modes: after the start at rest under the full load its QoIs agree with the full
    /// shell model within 6.1e-5 at the nominal point and the eight corners of the input box
    /// (`cargo run --release -p lpc-gust --example modal_vs_full`), at a sixth of its cost.
    /// The average strain energy is the companion script's step average. The `[cosim]`
    /// table of [`crate::cases::PAPER_STUDY`].
    pub fn paper() -> Self {
        Self::of_case(
            crate::cases::PAPER_STUDY,
            "examples/lpc_gust/paper/study.toml",
        )
    }

    /// The baseline case (`examples/lpc_gust`), with the modal structural model (20 modes,
    /// QoIs within 1e-6 of the full model after its static start) so that the ground
    /// truth's thousands of runs take minutes. The `[cosim]` table of
    /// [`crate::cases::BASELINE_STUDY`].
    pub fn lpc_gust() -> Self {
        Self::of_case(crate::cases::BASELINE_STUDY, "examples/lpc_gust/study.toml")
    }

    /// The `[cosim]` table of a case's study file.
    fn of_case(study_toml: &str, file: &str) -> Self {
        /// A study file seen only for its `[cosim]` table.
        #[derive(Deserialize)]
        struct CosimOf {
            cosim: CosimSpec,
        }
        toml::from_str::<CosimOf>(study_toml)
            .unwrap_or_else(|e| panic!("{file} has a valid [cosim] table (tested): {e}"))
            .cosim
    }
}

/// The model: the systems loaded once, a fresh instance of every FMU per run.
#[cfg(feature = "cosim")]
mod run {
    use super::CosimSpec;
    use crate::dist::Input;
    use crate::error::{ModelError, UqError};
    use crate::model::{Evaluation, Model};
    use master::{Plan, RunOptions, Setting, System};
    use std::path::Path;

    /// A loaded system with its fixed settings and recorded outputs.
    struct Loaded {
        system: System,
        settings: Vec<Setting>,
        record: Vec<String>,
    }

    /// The co-simulation model.
    pub struct CosimModel {
        spec: CosimSpec,
        inputs: Vec<Input>,
        qoi_names: Vec<String>,
        values: Loaded,
        gradients: Option<Loaded>,
    }

    fn load(path: &Path, spec: &CosimSpec, with_tangents: bool) -> Result<Loaded, UqError> {
        let err = |reason: String| UqError::Cosim {
            system: path.to_path_buf(),
            reason,
        };
        let system = System::load(path).map_err(|e| err(e.to_string()))?;
        let settings = spec
            .settings
            .iter()
            .map(|s| system.parse_setting(s).map_err(|e| err(e.to_string())))
            .collect::<Result<Vec<_>, _>>()?;
        for p in &spec.parameters {
            // Checks the name and type now rather than at the first run.
            system
                .parse_setting(&format!("{p}=1"))
                .map_err(|e| err(e.to_string()))?;
        }
        let mut record: Vec<String> = spec.qois.iter().map(|q| q.variable.clone()).collect();
        if with_tangents {
            record.extend(spec.qois.iter().flat_map(|q| q.tangents.iter().cloned()));
        }
        record.dedup();
        Ok(Loaded {
            system,
            settings,
            record,
        })
    }

    impl CosimModel {
        /// Loads the system file(s) of `spec` for a study with `inputs` and `qois`.
        pub fn new(
            spec: CosimSpec,
            inputs: Vec<Input>,
            qois: Vec<String>,
        ) -> Result<Self, UqError> {
            if spec.parameters.len() != inputs.len() {
                return Err(UqError::Cosim {
                    system: spec.system.clone(),
                    reason: format!(
                        "[cosim] parameters lists {} variables for {} study inputs",
                        spec.parameters.len(),
                        inputs.len()
                    ),
                });
            }
            let names: Vec<&String> = spec.qois.iter().map(|q| &q.name).collect();
            if names.len() != qois.len() || names.iter().zip(&qois).any(|(a, b)| *a != b) {
                return Err(UqError::Cosim {
                    system: spec.system.clone(),
                    reason: format!("[cosim] qois {names:?} differ from the study's qois {qois:?}"),
                });
            }
            if let Some(q) = spec
                .qois
                .iter()
                .find(|q| spec.gradient_system.is_some() && q.tangents.len() != inputs.len())
            {
                return Err(UqError::Cosim {
                    system: spec.system.clone(),
                    reason: format!(
                        "[cosim] QoI `{}` names {} tangents for {} inputs",
                        q.name,
                        q.tangents.len(),
                        inputs.len()
                    ),
                });
            }
            let values = load(&spec.system, &spec, false)?;
            let gradients = spec
                .gradient_system
                .as_ref()
                .map(|g| load(g, &spec, true))
                .transpose()?;
            Ok(CosimModel {
                spec,
                inputs,
                qoi_names: qois,
                values,
                gradients,
            })
        }

        fn run(
            &self,
            loaded: &Loaded,
            x: &[f64],
            tangents: bool,
        ) -> Result<Evaluation, ModelError> {
            let fail = |reason: String| ModelError::Command {
                command: format!("cosim {}", self.spec.system.display()),
                reason,
            };
            let options = RunOptions {
                stop: self.spec.stop_time,
                step: self.spec.step,
                settings: loaded.settings.clone(),
                record: Some(loaded.record.clone()),
                ..RunOptions::default()
            };
            let plan = Plan::new(&loaded.system, &options).map_err(|e| fail(e.to_string()))?;
            let extra = self
                .spec
                .parameters
                .iter()
                .zip(x)
                .map(|(p, v)| {
                    loaded
                        .system
                        .parse_setting(&format!("{p}={v:?}"))
                        .map_err(|e| fail(e.to_string()))
                })
                .collect::<Result<Vec<_>, _>>()?;
            let (traj, _) = plan
                .run_with(&extra, &mut |_, _| {})
                .map_err(|e| fail(e.to_string()))?;
            let column = |n: &str| {
                traj.real(n)
                    .ok_or_else(|| fail(format!("`{n}` was not recorded (is it a Real output?)")))
            };
            let mut values = Vec::with_capacity(self.spec.qois.len());
            let mut gradients = Vec::with_capacity(self.spec.qois.len());
            for q in &self.spec.qois {
                let h = column(&q.variable)?;
                let (value, at) = q
                    .reduction
                    .apply(h)
                    .ok_or_else(|| fail(format!("`{}` has no samples", q.variable)))?;
                values.push(value);
                if tangents {
                    let g = q
                        .tangents
                        .iter()
                        .map(|t| {
                            let d = column(t)?;
                            q.reduction.tangent(d, at).ok_or_else(|| {
                                fail(format!("`{t}` has no sample at the QoI's point"))
                            })
                        })
                        .collect::<Result<Vec<f64>, ModelError>>()?;
                    gradients.push(g);
                }
            }
            Ok(Evaluation {
                values,
                gradients: tangents.then_some(gradients),
            })
        }
    }

    impl Model for CosimModel {
        fn inputs(&self) -> &[Input] {
            &self.inputs
        }

        fn qoi_names(&self) -> &[String] {
            &self.qoi_names
        }

        fn provides_gradients(&self) -> bool {
            self.gradients.is_some()
        }

        fn evaluate(&self, x: &[f64], want_gradient: bool) -> Result<Evaluation, ModelError> {
            if x.len() != self.inputs.len() {
                return Err(ModelError::Dimension {
                    model: "cosim".into(),
                    expected: self.inputs.len(),
                    got: x.len(),
                });
            }
            match (&self.gradients, want_gradient) {
                (Some(g), true) => self.run(g, x, true),
                (None, true) => Err(ModelError::NoGradients {
                    model: format!("cosim {}", self.spec.system.display()),
                }),
                _ => self.run(&self.values, x, false),
            }
        }
    }
}
