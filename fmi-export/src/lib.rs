//! Generic FMI 2.0 and FMI 3.0 Co-Simulation export layer (docs/design.md section 2).
//!
//! A unit implements the small [`Unit`] trait over plain Rust types: it declares its
//! variables once in a [`TableBuilder`], builds its model from the parameter and input values
//! in [`Unit::initialize`], and advances in [`Unit::do_step`]. The [`export_fmu!`] macro,
//! invoked once in the unit's `cdylib`, exports all 34 `fmi2` functions of a Co-Simulation FMU
//! and all 75 `fmi3` functions ([`fmi3`]) over that trait, so one library serves an FMI 2.0
//! and an FMI 3.0 archive. The layer owns the value store, the FMI state machine, the checks on
//! every pointer, length, value reference and instance handle, and the logging; every entry
//! point catches panics, so none unwinds into the importer.
//!
//! The variable table is the single source of truth: the binary's value references, the
//! `modelDescription.xml` the packager writes (read back from the binary through
//! [`abi::MODEL_DESCRIPTION_SYMBOL`]) and the GUID (a hash of that XML) all come from it, and
//! so do the FMI 3.0 description and its instantiation token.

pub mod abi;
pub mod dependencies;
pub mod entry;
mod export;
pub mod fmi3;
pub mod fmu_state;
mod guard;
mod instance;
pub mod logging;
pub mod resource;
pub mod state;
mod table;

pub use instance::Context;
pub use logging::Logger;
pub use model_description;
pub use table::{
    guid_of, ArrayGroup, BooleanRef, Handle, IntegerRef, Kind, RealRef, StringRef, TableBuilder,
    UnitInfo, Values, VariableTable,
};

use std::ffi::CString;

/// Why a unit refused a call. The layer logs it through the importer's logger, with the
/// instance name and the FMI function, and returns `fmi2Error` / `fmi3Error` (except for
/// [`UnitError::Terminate`] and [`UnitError::Discard`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// A parameter value that the model cannot use.
    #[error("parameter `{name}` = {value}: {reason}")]
    Parameter {
        /// The parameter's variable name, as in the model description.
        name: String,
        /// The refused value, as text.
        value: String,
        /// Why the model cannot use it.
        reason: String,
    },
    /// An input value that the model cannot use at time `time` \[s\].
    #[error("input `{name}` = {value} at t = {time} s: {reason}")]
    Input {
        /// The input's variable name, as in the model description.
        name: String,
        /// The refused value, as text.
        value: String,
        /// Simulation time at which the value was seen \[s\].
        time: f64,
        /// Why the model cannot use it.
        reason: String,
    },
    /// A failure while stepping from `time` \[s\].
    #[error("step from t = {time} s failed: {reason}")]
    Step {
        /// Start of the failed communication step \[s\].
        time: f64,
        /// What went wrong.
        reason: String,
    },
    /// The model asks to end the simulation at `time` [s]: the step's start `t` (the step is
    /// not taken) or a time in (t, t + h] where the model stopped inside the step, its
    /// outputs written for that time. `fmi2DoStep` returns `fmi2Discard`,
    /// `fmi2GetBooleanStatus(fmi2Terminated)` answers true and
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)` answers `time` (FMI 2.0.2 section
    /// 4.2.3), so the importer ends the run there; `fmi3DoStep` returns `fmi3OK` with
    /// `terminateSimulation` = true and `lastSuccessfulTime` = `time` (FMI 3.0 section
    /// 4.2.1). A time outside [t, t + h] counts as `t`.
    #[error("the model ends the simulation at t = {time} s: {reason}")]
    Terminate {
        /// Where the model stopped: the step's start, or a time inside the step [s].
        time: f64,
        /// Why it ends (the model's stop condition), in words.
        reason: String,
    },
    /// The step from `time` [s] could not be completed but the model is intact and still at
    /// `time`: `fmi2DoStep` returns `fmi2Discard` and `fmi2Terminated` answers false;
    /// `fmi3DoStep` returns `fmi3Discard` with `lastSuccessfulTime` = `time`.
    #[error("step from t = {time} s discarded: {reason}")]
    Discard {
        /// Start of the discarded communication step [s].
        time: f64,
        /// Why the step was not completed.
        reason: String,
    },
    /// Anything else, in words.
    #[error("{0}")]
    Other(String),
}

/// A co-simulation unit: the model behind one FMU.
pub trait Unit: Sized + Send + 'static {
    /// The unit's handles into the value store (one field per variable or variable group).
    type Vars: Send + Sync + 'static;

    /// Declares the unit: its information, variables and handles. Called once per process.
    fn describe() -> Description<Self::Vars>;

    /// Builds the model from the parameters and inputs in `values` and writes the outputs at
    /// the start time. Called when initialisation mode first needs outputs, and again if a
    /// parameter or input changed since; must refuse non-physical parameters with a reason.
    fn initialize(vars: &Self::Vars, values: &mut Values, ctx: &Context)
        -> Result<Self, UnitError>;

    /// Advances from `t` to `t + h` \[s\]. The inputs in `values` are the latest ones set by
    /// the importer (with a Gauss-Seidel master: the upstream outputs at `t + h`); the unit
    /// writes its outputs at `t + h`.
    fn do_step(
        &mut self,
        vars: &Self::Vars,
        values: &mut Values,
        t: f64,
        h: f64,
        ctx: &Context,
    ) -> Result<(), UnitError>;

    /// The unit's dynamic state, everything [`Unit::do_step`] changes beyond the value store
    /// (for example with [`state::encode`]). Called by `fmi2GetFMUstate` when the unit
    /// declares [`UnitInfo::can_save_state`]; the default refuses.
    fn save_state(&self) -> Result<Vec<u8>, UnitError> {
        Err(UnitError::Other(
            "this unit cannot save its state (canGetAndSetFMUstate=\"false\")".into(),
        ))
    }

    /// Puts back a state from [`Unit::save_state`] into a unit built (by
    /// [`Unit::initialize`]) from the same parameter and input values as the one that saved
    /// it; must refuse bytes of another shape with a reason instead of panicking.
    fn restore_state(&mut self, _vars: &Self::Vars, _state: &[u8]) -> Result<(), UnitError> {
        Err(UnitError::Other(
            "this unit cannot restore a state (canGetAndSetFMUstate=\"false\")".into(),
        ))
    }

    /// Called by `fmi2Terminate`.
    fn terminate(
        &mut self,
        _vars: &Self::Vars,
        _values: &mut Values,
        _ctx: &Context,
    ) -> Result<(), UnitError> {
        Ok(())
    }
}

/// A unit's declaration, with the model description and GUID derived from it.
pub struct Description<V> {
    /// The unit's model-level information (names, version, default experiment).
    pub info: UnitInfo,
    /// The unit's variables, in declaration order.
    pub table: VariableTable,
    /// The unit's handles into the value store, returned by the table builder.
    pub vars: V,
    model_description: model_description::ModelDescription,
    xml: CString,
    fmi3: fmi3::Fmi3Description,
}

impl<V> Description<V> {
    /// Derives the model description (and so the GUID) from the table.
    pub fn new(info: UnitInfo, table: VariableTable, vars: V) -> Self {
        let model_description = table.model_description(&info);
        let xml = CString::new(model_description.to_xml()).expect("XML has no NUL byte");
        let fmi3 = fmi3::Fmi3Description::new(&info, &table);
        Description {
            fmi3,
            info,
            table,
            vars,
            model_description,
            xml,
        }
    }

    /// The model description the binary implements.
    pub fn model_description(&self) -> &model_description::ModelDescription {
        &self.model_description
    }

    /// The GUID `fmi2Instantiate` must be given: a hash of the description's XML, so it
    /// changes with any change to the variables (docs/design.md section 2).
    pub fn guid(&self) -> &str {
        &self.model_description.guid
    }

    /// `modelDescription.xml` as a C string.
    pub fn xml(&self) -> &std::ffi::CStr {
        &self.xml
    }

    /// The FMI 3.0 variables, description and instantiation token, from the same table.
    pub fn fmi3(&self) -> &fmi3::Fmi3Description {
        &self.fmi3
    }
}
