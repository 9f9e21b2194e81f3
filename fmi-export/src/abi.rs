//! The FMI 2.0 C ABI: platform types, status codes and the callback table
//! (FMI 2.0.2 standard, section 2.1.2-2.1.5, headers `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h`). Shared by the exporter (this crate) and the importer (`master`).

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: opaque instance handle.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's opaque environment pointer.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: opaque state snapshot.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean` (0 false, 1 true).
pub type Fmi2Boolean = c_int;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;
/// `fmi2TypesPlatform` for the standard header set.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
/// `fmi2Version`.
pub const VERSION: &std::ffi::CStr = c"2.0";

/// `fmi2Status` (section 2.1.3).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Fmi2Status {
    /// `fmi2OK`: the call succeeded.
    Ok = 0,
    /// `fmi2Warning`: the call succeeded, but something is not quite right (e.g. a value
    /// was clipped); the simulation can continue. The FMU logs why.
    Warning = 1,
    /// `fmi2Discard`: in Co-Simulation, the slave could not complete the communication
    /// step (or compute a requested value); the master may retry with a smaller step or
    /// stop. The instance stays usable.
    Discard = 2,
    /// `fmi2Error`: the call failed and the simulation cannot go on with this instance; it
    /// can only be reset or freed (or restored from a saved FMU state).
    Error = 3,
    /// `fmi2Fatal`: the model computations are irreparably corrupted, for all instances of
    /// the FMU; no further function of any of them may be called.
    Fatal = 4,
    /// `fmi2Pending`: an asynchronous `fmi2DoStep` is still running (Co-Simulation,
    /// `canRunAsynchronuously`); the slave calls `stepFinished` when done.
    Pending = 5,
}

impl Fmi2Status {
    /// Decodes a raw status from C; unknown codes are reported as `Fatal`.
    pub fn from_raw(raw: c_int) -> Self {
        match raw {
            0 => Self::Ok,
            1 => Self::Warning,
            2 => Self::Discard,
            3 => Self::Error,
            5 => Self::Pending,
            _ => Self::Fatal,
        }
    }

    /// The name the standard uses, e.g. `"fmi2Error"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ok => "fmi2OK",
            Self::Warning => "fmi2Warning",
            Self::Discard => "fmi2Discard",
            Self::Error => "fmi2Error",
            Self::Fatal => "fmi2Fatal",
            Self::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2Type` (section 2.1.5).
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type` value for Co-Simulation.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` (section 4.2.3).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi2StatusKind {
    /// `fmi2DoStepStatus`: asked with `fmi2GetStatus`, the status of the last
    /// (asynchronous) `fmi2DoStep` once it has finished, or `fmi2Pending`.
    DoStepStatus = 0,
    /// `fmi2PendingStatus`: asked with `fmi2GetStringStatus`, a text describing the
    /// progress of a pending `fmi2DoStep`.
    PendingStatus = 1,
    /// `fmi2LastSuccessfulTime`: asked with `fmi2GetRealStatus`, the end time \[s\] of the
    /// last communication step the slave completed (of use after `fmi2Discard`).
    LastSuccessfulTime = 2,
    /// `fmi2Terminated`: asked with `fmi2GetBooleanStatus`, whether the slave wants to end
    /// the simulation (e.g. it met a stop condition during the last step).
    Terminated = 3,
}

/// `fmi2CallbackLogger`: variadic; `message` is a printf format.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    env: Fmi2ComponentEnvironment,
    instance_name: Fmi2String,
    status: c_int,
    category: Fmi2String,
    message: Fmi2String,
    ...
);
/// `fmi2CallbackAllocateMemory`.
pub type Fmi2CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory`.
pub type Fmi2CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
/// `fmi2StepFinished`.
pub type Fmi2StepFinished = unsafe extern "C" fn(env: Fmi2ComponentEnvironment, status: c_int);

/// `fmi2CallbackFunctions` (section 2.1.5), laid out as the C struct.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// `logger`: the importer's message sink; the FMU passes `component_environment`, its
    /// instance name, the status, a log category and a printf-style message (this layer
    /// reports nothing when it is null).
    pub logger: Option<Fmi2CallbackLogger>,
    /// `allocateMemory`: the importer's `calloc`-like allocator (a zeroed array of `nobj`
    /// objects of `size` bytes, or null) for memory the FMU takes from the importer.
    pub allocate_memory: Option<Fmi2CallbackAllocateMemory>,
    /// `freeMemory`: releases memory obtained from `allocate_memory`.
    pub free_memory: Option<Fmi2CallbackFreeMemory>,
    /// `stepFinished`: optional; called by a slave that runs `fmi2DoStep` asynchronously
    /// when the step has finished.
    pub step_finished: Option<Fmi2StepFinished>,
    /// `componentEnvironment`: the importer's opaque pointer, passed back unchanged as the
    /// first argument of `logger` and `step_finished`.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// The 34 functions a Co-Simulation FMU exports: the common ones (section 2.1) and the
/// Co-Simulation ones (section 4.2).
pub const CO_SIMULATION_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Name of the extra symbol every unit of this project exports: returns its
/// `modelDescription.xml` as a NUL-terminated UTF-8 string owned by the library, so that the
/// packager writes exactly the description the binary was built from.
pub const MODEL_DESCRIPTION_SYMBOL: &str = "gust_fmu_model_description";
