//! The FMI 3.0 C ABI: platform types, the logging callback and the names of every function
//! an FMU exports (FMI 3.0 standard, section 2.2, headers `fmi3PlatformTypes.h` and
//! `fmi3FunctionTypes.h`). The status codes `fmi3OK` ... `fmi3Fatal` are 0 to 4, the same
//! numbers as [`Fmi2Status`](crate::abi::Fmi2Status) (which 3.0 lacks only `Pending` of),
//! so both layers share one status type.

use std::ffi::{c_char, c_int, c_void};

/// `fmi3Instance`: opaque instance handle.
pub type Fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's opaque pointer, passed back to its callbacks.
pub type Fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: opaque state snapshot.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference`: unique across all variables of an FMU, whatever their type.
pub type Fmi3ValueReference = u32;
/// `fmi3Float64`.
pub type Fmi3Float64 = f64;
/// `fmi3Float32`.
pub type Fmi3Float32 = f32;
/// `fmi3Int32`.
pub type Fmi3Int32 = i32;
/// `fmi3Boolean`: C99 `bool`, one byte; read as a byte (0 false, anything else true) so that
/// no value an importer passes is undefined behaviour on the Rust side.
pub type Fmi3Boolean = u8;
/// `fmi3String`.
pub type Fmi3String = *const c_char;
/// `fmi3Byte`.
pub type Fmi3Byte = u8;
/// `fmi3Binary`: pointer to the bytes of one Binary value.
pub type Fmi3Binary = *const u8;
/// `fmi3Clock`: C99 `bool`, read as a byte like [`Fmi3Boolean`].
pub type Fmi3Clock = u8;

/// `fmi3True`.
pub const FMI3_TRUE: Fmi3Boolean = 1;
/// `fmi3False`.
pub const FMI3_FALSE: Fmi3Boolean = 0;
/// `fmi3Version`.
pub const VERSION: &std::ffi::CStr = c"3.0";

/// `fmi3LogMessageCallback` (section 2.3.1): `(instanceEnvironment, status, category,
/// message)`; the message is plain text, not a format.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(
    env: Fmi3InstanceEnvironment,
    status: c_int,
    category: Fmi3String,
    message: Fmi3String,
);

/// A callback argument this layer never calls (`intermediateUpdate`, `clockUpdate`,
/// `lockPreemption`, `unlockPreemption`): taken as an untyped pointer of the same size.
pub type Fmi3UnusedCallback = *const c_void;

/// Name of the extra symbol every unit of this project exports: its FMI 3.0
/// `modelDescription.xml`, NUL-terminated, owned by the library.
pub const MODEL_DESCRIPTION_SYMBOL: &str = "gust_fmu_model_description_fmi3";

/// Every function of `fmi3Functions.h`: importers resolve them all, so an FMU exports them
/// all, whichever interface types it supports.
pub const FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];
