//! The models a study runs, by the spec of `gust-uq study --model SPEC`:
//!
//! * `analytic:NAME[@delay_ms=N]` — a test function with known risk measures
//!   ([`crate::analytic`]);
//! * `command:CMD` — any simulator, one process per run, JSON in and out
//!   ([`crate::command`]); inputs, QoIs and gradient support from the study file;
//! * `cosim` or `cosim:SYSTEM.ssd` — the co-simulation of the study file's `[cosim]` table
//!   ([`crate::cosim`], feature `cosim`);
//! * `fmu:PATH:var=..:out=..` — one FMU ([`crate::fmu_model`], feature `cosim`).
//!
//! A new kind of model is one more arm of [`model_from_spec`] plus its [`Model`].

use crate::error::UqError;
use crate::model::Model;
use crate::study::Study;
use crate::RiskMeasures;

/// A built model and, when known, its exact risk measures (one per QoI).
pub type BuiltModel = (Box<dyn Model>, Option<Vec<RiskMeasures>>);

/// What `--model` accepts, for error messages.
pub const SPECS: &str =
    "analytic:NAME, command:\"CMD\", cosim, cosim:SYSTEM.ssd or fmu:PATH:var=..:out=..";

/// Builds the model of `spec` for `study` (module docs), with its exact risk measures when
/// known.
pub fn model_from_spec(spec: &str, study: &Study) -> Result<BuiltModel, UqError> {
    if let Some(name) = spec.strip_prefix("analytic:") {
        let a = crate::analytic::AnalyticModel::from_spec(name)?;
        let exact = a.exact().map(|r| vec![r]);
        return Ok((Box::new(a), exact));
    }
    if let Some(cmd) = spec.strip_prefix("command:") {
        if study.inputs.is_empty() || study.qois.is_empty() {
            return Err(UqError::setting(
                "--model",
                spec,
                "a command: model takes its inputs and QoIs from the study file; it has none",
            ));
        }
        return Ok((
            Box::new(crate::command::CommandModel::new(
                cmd,
                study.inputs.clone(),
                study.qois.clone(),
                study.gradients,
            )),
            None,
        ));
    }
    fmi_model(spec, study)
}

#[cfg(feature = "cosim")]
fn fmi_model(spec: &str, study: &Study) -> Result<BuiltModel, UqError> {
    if spec == "cosim" || spec.starts_with("cosim:") {
        let mut c = study.cosim.clone().ok_or_else(|| {
            UqError::setting("--model", spec, "needs a [cosim] table in the study file")
        })?;
        if let Some(path) = spec.strip_prefix("cosim:") {
            c.system = path.into();
        }
        return Ok((
            Box::new(crate::cosim::CosimModel::new(
                c,
                study.inputs.clone(),
                study.qois.clone(),
            )?),
            None,
        ));
    }
    if let Some(rest) = spec.strip_prefix("fmu:") {
        return Ok((
            Box::new(crate::fmu_model::FmuModel::from_spec(rest, &study.inputs)?),
            None,
        ));
    }
    Err(UqError::setting(
        "--model",
        spec,
        &format!("expected {SPECS}"),
    ))
}

#[cfg(not(feature = "cosim"))]
fn fmi_model(spec: &str, _study: &Study) -> Result<BuiltModel, UqError> {
    let why = if spec.starts_with("cosim") || spec.starts_with("fmu:") {
        "needs the `cosim` feature of gust-uq"
    } else {
        "expected analytic:NAME or command:\"CMD\""
    };
    Err(UqError::setting("--model", spec, why))
}
