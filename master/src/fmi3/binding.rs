//! The FMI 3.0 C API of one loaded shared library (FMI 3.0.2 sections 2.3 and 4.2): the
//! functions this master calls are resolved with `libloading` before the first call, so a
//! binary that lacks one is refused up front with the complete list of what is missing.
//!
//! An FMI 3.0 Co-Simulation FMU must export every common function and every Co-Simulation
//! function ([`CO_SIMULATION_FUNCTIONS`], 62 names: all of `fmi3Functions.h` but the Model
//! Exchange and Scheduled Execution ones); `master validate` checks that whole set, while
//! loading requires only the functions listed in [`Binding3`].

use fmi_export::fmi3::abi::{
    Fmi3Binary, Fmi3Boolean, Fmi3Byte, Fmi3FmuState, Fmi3Instance, Fmi3InstanceEnvironment,
    Fmi3LogMessageCallback, Fmi3String, Fmi3ValueReference, FUNCTIONS,
};
use std::ffi::{c_char, c_int, c_void};
use std::path::Path;

use crate::error::BindError;

/// The functions of `fmi3Functions.h` a Co-Simulation FMU does not need to export: those of
/// Model Exchange and Scheduled Execution only (FMI 3.0 sections 3.2 and 5.2).
const NOT_CO_SIMULATION: [&str; 13] = [
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateScheduledExecution",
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
    "fmi3ActivateModelPartition",
];

/// Every function an FMI 3.0 Co-Simulation FMU exports: the common functions and those of
/// Co-Simulation (FMI 3.0 sections 2.3 and 4.2).
pub fn co_simulation_functions() -> impl Iterator<Item = &'static str> {
    FUNCTIONS
        .iter()
        .copied()
        .filter(|f| !NOT_CO_SIMULATION.contains(f))
}

/// The names of [`co_simulation_functions`] that `library` does not export.
///
/// # Safety
/// As [`Binding3::load`]: loading the library runs its initialisers.
pub unsafe fn missing_functions(library: &Path) -> Result<Vec<String>, BindError> {
    // SAFETY: the caller trusts the binary's load-time initialisers (this function's contract).
    let lib =
        unsafe { libloading::Library::new(library) }.map_err(|e| BindError::Load(e.to_string()))?;
    Ok(co_simulation_functions()
        // SAFETY: only the symbol's presence is tested; the address is never used.
        .filter(|name| unsafe { lib.get::<*const ()>(name.as_bytes()) }.is_err())
        .map(str::to_string)
        .collect())
}

/// `fmi3GetVersion`.
pub type GetVersionFn = unsafe extern "C" fn() -> *const c_char;
/// `fmi3InstantiateCoSimulation(instanceName, instantiationToken, resourcePath, visible,
/// loggingOn, eventModeUsed, earlyReturnAllowed, requiredIntermediateVariables,
/// nRequiredIntermediateVariables, instanceEnvironment, logMessage, intermediateUpdate)`.
pub type InstantiateFn = unsafe extern "C" fn(
    Fmi3String,
    Fmi3String,
    Fmi3String,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    *const Fmi3ValueReference,
    usize,
    Fmi3InstanceEnvironment,
    Option<Fmi3LogMessageCallback>,
    *const c_void,
) -> Fmi3Instance;
/// `fmi3FreeInstance`.
pub type FreeInstanceFn = unsafe extern "C" fn(Fmi3Instance);
/// `fmi3SetDebugLogging(instance, loggingOn, nCategories, categories)`.
pub type SetDebugLoggingFn =
    unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, usize, *const Fmi3String) -> c_int;
/// `fmi3EnterInitializationMode(instance, toleranceDefined, tolerance, startTime,
/// stopTimeDefined, stopTime)`.
pub type EnterInitializationModeFn =
    unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, f64, f64, Fmi3Boolean, f64) -> c_int;
/// `fmi3ExitInitializationMode`, `fmi3Terminate`, `fmi3Reset`.
pub type InstanceFn = unsafe extern "C" fn(Fmi3Instance) -> c_int;
/// `fmi3Get<T>(instance, valueReferences, nValueReferences, values, nValues)`.
pub type GetFn<T> =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *mut T, usize) -> c_int;
/// `fmi3Set<T>(instance, valueReferences, nValueReferences, values, nValues)`.
pub type SetFn<T> =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3ValueReference, usize, *const T, usize) -> c_int;
/// `fmi3GetBinary(instance, valueReferences, nValueReferences, valueSizes, values, nValues)`.
pub type GetBinaryFn = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *mut usize,
    *mut Fmi3Binary,
    usize,
) -> c_int;
/// `fmi3SetBinary(instance, valueReferences, nValueReferences, valueSizes, values, nValues)`.
pub type SetBinaryFn = unsafe extern "C" fn(
    Fmi3Instance,
    *const Fmi3ValueReference,
    usize,
    *const usize,
    *const Fmi3Binary,
    usize,
) -> c_int;
/// `fmi3DoStep(instance, currentCommunicationPoint, communicationStepSize,
/// noSetFMUStatePriorToCurrentPoint, eventHandlingNeeded, terminateSimulation, earlyReturn,
/// lastSuccessfulTime)`.
pub type DoStepFn = unsafe extern "C" fn(
    Fmi3Instance,
    f64,
    f64,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut f64,
) -> c_int;
/// `fmi3GetFMUState`, `fmi3FreeFMUState`.
pub type StatePtrFn = unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> c_int;
/// `fmi3SetFMUState`.
pub type SetStateFn = unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState) -> c_int;
/// `fmi3SerializedFMUStateSize`.
pub type StateSizeFn = unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut usize) -> c_int;
/// `fmi3SerializeFMUState`.
pub type SerializeFn =
    unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut Fmi3Byte, usize) -> c_int;
/// `fmi3DeserializeFMUState`.
pub type DeserializeFn =
    unsafe extern "C" fn(Fmi3Instance, *const Fmi3Byte, usize, *mut Fmi3FmuState) -> c_int;

/// Declares [`Binding3`] and its loader from one list of (field, symbol, type).
macro_rules! binding3 {
    ($($field:ident: $sym:literal => $ty:ty,)*) => {
        /// The resolved functions this master calls. The `Library` is kept alive alongside,
        /// so the pointers stay valid.
        pub struct Binding3 {
            $(#[doc = concat!("`", $sym, "`.")] pub $field: $ty,)*
            /// The library itself (dropped last: fields drop in declaration order).
            _library: libloading::Library,
        }

        impl Binding3 {
            /// The symbols [`Binding3`] resolves.
            pub const SYMBOLS: &'static [&'static str] = &[$($sym),*];

            /// Loads `library` and resolves every function in [`Binding3::SYMBOLS`].
            ///
            /// # Safety
            /// Loading a shared library runs its initialisers: the binary must be trusted not
            /// to do harm at load time (an FMU is native code; there is no sandbox).
            pub unsafe fn load(library: &Path) -> Result<Binding3, BindError> {
                // SAFETY: the caller trusts the binary's load-time initialisers (this
                // function's contract); libloading keeps the library mapped while `lib` lives.
                let lib = unsafe { libloading::Library::new(library) }
                    .map_err(|e| BindError::Load(e.to_string()))?;
                let missing: Vec<String> = Self::SYMBOLS
                    .iter()
                    // SAFETY: only the symbol's presence is tested; the address is not used.
                    .filter(|name| unsafe { lib.get::<*const ()>(name.as_bytes()) }.is_err())
                    .map(|s| s.to_string())
                    .collect();
                if !missing.is_empty() {
                    return Err(BindError::Missing(missing));
                }
                // SAFETY: every symbol exists (checked above) and has the C signature of
                // fmi3FunctionTypes.h that the type of its field spells out; the library
                // moves into the binding, so the pointers stay valid as long as it.
                let binding = unsafe {
                    Binding3 {
                        $($field: *lib.get::<$ty>($sym.as_bytes()).map_err(|e| BindError::Load(e.to_string()))?,)*
                        _library: lib,
                    }
                };
                Ok(binding)
            }
        }
    };
}

binding3! {
    get_version: "fmi3GetVersion" => GetVersionFn,
    instantiate_co_simulation: "fmi3InstantiateCoSimulation" => InstantiateFn,
    free_instance: "fmi3FreeInstance" => FreeInstanceFn,
    set_debug_logging: "fmi3SetDebugLogging" => SetDebugLoggingFn,
    enter_initialization_mode: "fmi3EnterInitializationMode" => EnterInitializationModeFn,
    exit_initialization_mode: "fmi3ExitInitializationMode" => InstanceFn,
    terminate: "fmi3Terminate" => InstanceFn,
    reset: "fmi3Reset" => InstanceFn,
    do_step: "fmi3DoStep" => DoStepFn,
    get_float32: "fmi3GetFloat32" => GetFn<f32>,
    get_float64: "fmi3GetFloat64" => GetFn<f64>,
    get_int8: "fmi3GetInt8" => GetFn<i8>,
    get_uint8: "fmi3GetUInt8" => GetFn<u8>,
    get_int16: "fmi3GetInt16" => GetFn<i16>,
    get_uint16: "fmi3GetUInt16" => GetFn<u16>,
    get_int32: "fmi3GetInt32" => GetFn<i32>,
    get_uint32: "fmi3GetUInt32" => GetFn<u32>,
    get_int64: "fmi3GetInt64" => GetFn<i64>,
    get_uint64: "fmi3GetUInt64" => GetFn<u64>,
    get_boolean: "fmi3GetBoolean" => GetFn<Fmi3Boolean>,
    get_string: "fmi3GetString" => GetFn<Fmi3String>,
    get_binary: "fmi3GetBinary" => GetBinaryFn,
    set_float32: "fmi3SetFloat32" => SetFn<f32>,
    set_float64: "fmi3SetFloat64" => SetFn<f64>,
    set_int8: "fmi3SetInt8" => SetFn<i8>,
    set_uint8: "fmi3SetUInt8" => SetFn<u8>,
    set_int16: "fmi3SetInt16" => SetFn<i16>,
    set_uint16: "fmi3SetUInt16" => SetFn<u16>,
    set_int32: "fmi3SetInt32" => SetFn<i32>,
    set_uint32: "fmi3SetUInt32" => SetFn<u32>,
    set_int64: "fmi3SetInt64" => SetFn<i64>,
    set_uint64: "fmi3SetUInt64" => SetFn<u64>,
    set_boolean: "fmi3SetBoolean" => SetFn<Fmi3Boolean>,
    set_string: "fmi3SetString" => SetFn<Fmi3String>,
    set_binary: "fmi3SetBinary" => SetBinaryFn,
    get_fmu_state: "fmi3GetFMUState" => StatePtrFn,
    set_fmu_state: "fmi3SetFMUState" => SetStateFn,
    free_fmu_state: "fmi3FreeFMUState" => StatePtrFn,
    serialized_fmu_state_size: "fmi3SerializedFMUStateSize" => StateSizeFn,
    serialize_fmu_state: "fmi3SerializeFMUState" => SerializeFn,
    deserialize_fmu_state: "fmi3DeserializeFMUState" => DeserializeFn,
}

impl Binding3 {
    /// `fmi3GetVersion()` as text.
    pub fn version(&self) -> String {
        // SAFETY: returns a static NUL-terminated string of the library (or null, handled).
        let p = unsafe { (self.get_version)() };
        if p.is_null() {
            return String::new();
        }
        // SAFETY: non-null, NUL-terminated and static (FMI 3.0 section 2.3.2).
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_string_lossy()
            .into_owned()
    }
}
