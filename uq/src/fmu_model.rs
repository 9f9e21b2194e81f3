//! One FMI 2.0 Co-Simulation FMU as a model, the `fmu:` spec:
//! `fmu:PATH:var=NAME[:var=NAME..]:out=NAME[:out=NAME..][:stop=T][:step=H]`. The FMU is
//! loaded in-process through [`master::Fmu`]; input `i` of the study sets real variable `var`
//! number `i` before initialisation, the QoIs are the real variables `out` at the stop time
//! (default: the FMU's DefaultExperiment). Use it with `study --isolate` for FMUs that may
//! crash.

use crate::dist::Input;
use crate::error::{ModelError, UqError};
use crate::model::{Evaluation, Model};
use std::path::Path;

/// One FMI 2.0 Co-Simulation FMU as a model (the `fmu:` spec, module documentation). Each run instantiates the FMU afresh, sets the inputs, initialises,
/// steps to the stop time with a fixed step and reads the outputs.
pub struct FmuModel {
    fmu: master::Fmu,
    spec: String,
    inputs: Vec<Input>,
    qois: Vec<String>,
    in_vrs: Vec<u32>,
    out_vrs: Vec<u32>,
    times: Vec<f64>,
}

impl FmuModel {
    /// Parses `PATH:var=..:out=..[:stop=T][:step=H]` and loads the FMU; input `i` of
    /// `inputs` drives `var` number `i`.
    pub fn from_spec(spec: &str, inputs: &[Input]) -> Result<FmuModel, UqError> {
        let full = format!("fmu:{spec}");
        let bad = |reason: &str| UqError::setting("--model", &full, reason);
        let (mut path, mut vars, mut outs, mut stop, mut step) =
            (Vec::new(), Vec::new(), Vec::new(), None, None);
        for part in spec.split(':') {
            let num = |v: &str, what: &str| {
                v.parse::<f64>()
                    .ok()
                    .filter(|t| t.is_finite() && *t > 0.0)
                    .ok_or_else(|| bad(&format!("{what} must be a positive number")))
            };
            if let Some(v) = part.strip_prefix("var=") {
                vars.push(v.to_string());
            } else if let Some(v) = part.strip_prefix("out=") {
                outs.push(v.to_string());
            } else if let Some(v) = part.strip_prefix("stop=") {
                stop = Some(num(v, "stop")?);
            } else if let Some(v) = part.strip_prefix("step=") {
                step = Some(num(v, "step")?);
            } else {
                path.push(part);
            }
        }
        let path = path.join(":");
        if path.is_empty() || vars.is_empty() || outs.is_empty() {
            return Err(bad(
                "expected fmu:PATH:var=NAME[:var=..]:out=NAME[:out=..][:stop=T][:step=H]",
            ));
        }
        if vars.len() != inputs.len() {
            return Err(bad(&format!(
                "{} var= given, the study file has {} inputs (one per var=, in order)",
                vars.len(),
                inputs.len()
            )));
        }
        let fmu = master::Fmu::load(Path::new(&path)).map_err(|e| bad(&e.to_string()))?;
        let md = fmu.description();
        let real_vr = |name: &str| -> Result<u32, UqError> {
            let v = md
                .model_variables
                .iter()
                .find(|v| v.name == name)
                .ok_or_else(|| bad(&format!("the FMU has no variable `{name}`")))?;
            if v.value_kind() != model_description::ValueKind::Real {
                return Err(bad(&format!("variable `{name}` is not a Real")));
            }
            Ok(v.value_reference)
        };
        let in_vrs = vars
            .iter()
            .map(|v| real_vr(v))
            .collect::<Result<Vec<_>, _>>()?;
        let out_vrs = outs
            .iter()
            .map(|v| real_vr(v))
            .collect::<Result<Vec<_>, _>>()?;
        let de = md.default_experiment.clone().unwrap_or_default();
        let stop = stop
            .or(de.stop_time)
            .ok_or_else(|| bad("no stop= and no DefaultExperiment stopTime"))?;
        let step = step
            .or(de.step_size)
            .ok_or_else(|| bad("no step= and no DefaultExperiment stepSize"))?;
        let times = master::cosim::communication_points(0.0, stop, step, true);
        let mut inputs = inputs.to_vec();
        for (i, v) in inputs.iter_mut().zip(&vars) {
            i.name = v.clone();
        }
        Ok(FmuModel {
            fmu,
            spec: full,
            inputs,
            qois: outs,
            in_vrs,
            out_vrs,
            times,
        })
    }

    fn run(&self, x: &[f64]) -> Result<Vec<f64>, master::FmiError> {
        let mut inst = self
            .fmu
            .instantiate("run", &master::InstanceOptions::default())?;
        let stop = *self.times.last().unwrap_or(&0.0);
        inst.setup_experiment(None, 0.0, Some(stop))?;
        inst.set_real(&self.in_vrs, x)?;
        inst.enter_initialization_mode()?;
        inst.exit_initialization_mode()?;
        for w in self.times.windows(2) {
            inst.do_step(w[0], w[1] - w[0])?;
        }
        let mut out = vec![0.0; self.out_vrs.len()];
        inst.get_real(&self.out_vrs, &mut out)?;
        inst.terminate()?;
        Ok(out)
    }
}

impl Model for FmuModel {
    fn inputs(&self) -> &[Input] {
        &self.inputs
    }
    fn qoi_names(&self) -> &[String] {
        &self.qois
    }
    fn provides_gradients(&self) -> bool {
        false
    }
    fn evaluate(&self, x: &[f64], want_gradient: bool) -> Result<Evaluation, ModelError> {
        if want_gradient {
            return Err(ModelError::NoGradients {
                model: self.spec.clone(),
            });
        }
        if x.len() != self.inputs.len() {
            return Err(ModelError::Dimension {
                model: self.spec.clone(),
                expected: self.inputs.len(),
                got: x.len(),
            });
        }
        let values = self.run(x).map_err(|e| ModelError::Command {
            command: self.spec.clone(),
            reason: e.to_string(),
        })?;
        Ok(Evaluation {
            values,
            gradients: None,
        })
    }
}
