//! The black-box model the UQ layer sees: named inputs in, named QoIs out,
//! optionally with gradients.
//!
//! A new simulator (for example the FMI co-simulation) is one more implementation of
//! [`Model`] in its own file; nothing else in the layer changes.

use crate::dist::Input;
use crate::error::ModelError;
use serde::{Deserialize, Serialize};

/// The result of one model run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// One value per QoI, in the order of [`Model::qoi_names`].
    pub values: Vec<f64>,
    /// Gradients `[qoi][input]` (unit of the QoI per unit of the input), when asked for
    /// and provided.
    pub gradients: Option<Vec<Vec<f64>>>,
}

/// A black-box model. Implementations must be thread-safe: the engine calls
/// [`Model::evaluate`] from several threads at once.
pub trait Model: Send + Sync {
    /// The uncertain inputs, with their distributions, in the order `evaluate` takes them.
    fn inputs(&self) -> &[Input];
    /// Names of the quantities of interest, in the order `evaluate` returns them.
    fn qoi_names(&self) -> &[String];
    /// Whether `evaluate(x, true)` returns gradients.
    fn provides_gradients(&self) -> bool;
    /// Runs the model at `x` (one value per input). With `want_gradient`, the returned
    /// [`Evaluation::gradients`] must be `Some([qoi][input])`.
    fn evaluate(&self, x: &[f64], want_gradient: bool) -> Result<Evaluation, ModelError>;
    /// The Gaussian copula coupling the inputs, when they are correlated (default: the
    /// inputs are independent). See [`crate::copula`].
    fn copula(&self) -> Option<&crate::copula::Nataf> {
        None
    }
}

/// Checks an evaluation's shape and finiteness; used by the engine on every run so a
/// model returning NaN or a wrong-length vector is recorded as a failed run.
pub fn check_evaluation(
    model_name: &str,
    n_inputs: usize,
    n_qoi: usize,
    x: &[f64],
    want_gradient: bool,
    e: &Evaluation,
) -> Result<(), ModelError> {
    let bad = |what: String, value: f64| ModelError::NonFinite {
        model: model_name.into(),
        what,
        value,
        x: x.to_vec(),
    };
    if e.values.len() != n_qoi {
        return Err(ModelError::Command {
            command: model_name.into(),
            reason: format!("returned {} QoI values, expected {n_qoi}", e.values.len()),
        });
    }
    for (q, v) in e.values.iter().enumerate() {
        if !v.is_finite() {
            return Err(bad(format!("QoI {q}"), *v));
        }
    }
    if want_gradient {
        let g = e
            .gradients
            .as_ref()
            .ok_or_else(|| ModelError::NoGradients {
                model: model_name.into(),
            })?;
        if g.len() != n_qoi || g.iter().any(|r| r.len() != n_inputs) {
            return Err(ModelError::Command {
                command: model_name.into(),
                reason: format!("gradient shape must be [{n_qoi}][{n_inputs}]"),
            });
        }
        for (q, row) in g.iter().enumerate() {
            for (i, v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(bad(format!("gradient d(QoI {q})/d(input {i})"), *v));
                }
            }
        }
    }
    Ok(())
}
