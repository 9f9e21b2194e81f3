//! The contract of a structural model: what an FMU (the generic body `fmi::Running` with the
//! feature `fmi`) or an in-process coupling needs of it. Loads in, [`StructOutputs`] out.

use crate::error::ModelError;
use crate::loads::PanelLoads;
use crate::outputs::StructOutputs;

/// A structural model of the wing (the shell wing box of `fmu-struct`, the box beam of
/// `fmu-beam`): one instance per simulation.
///
/// Call [`StructuralModel::initialize`] with the t = 0 loads, then [`StructuralModel::step`]
/// with the loads at t + Δt each step (the units integrate with Newmark's implicit average
/// acceleration: a step needs the end-of-step load), and read [`StructuralModel::outputs`].
/// The tangent loads come one set per tangent channel of the model's configuration.
pub trait StructuralModel: Send + 'static {
    /// The failures of this unit's own model, beside the shared [`ModelError`] variants.
    type Failure: std::error::Error + Send + Sync + 'static;

    /// Sets the state at t = 0 under `loads` (and the tangent states under `tangents`, one
    /// per channel) according to the configured start, and computes the outputs.
    fn initialize(
        &mut self,
        loads: &PanelLoads,
        tangents: &[PanelLoads],
    ) -> Result<(), ModelError<Self::Failure>>;

    /// Advances one time step Δt to the loads at t + Δt (and their tangents).
    fn step(
        &mut self,
        loads_next: &PanelLoads,
        tangents_next: &[PanelLoads],
    ) -> Result<(), ModelError<Self::Failure>>;

    /// The outputs at the current time (zeros before [`StructuralModel::initialize`]); their
    /// `tangents` have one entry per tangent channel of the configuration.
    fn outputs(&self) -> &StructOutputs;

    /// Total structural mass \[kg\].
    fn mass(&self) -> f64;

    /// The fixed time step Δt \[s\] (the configuration's `dt`).
    fn time_step(&self) -> f64;
}
