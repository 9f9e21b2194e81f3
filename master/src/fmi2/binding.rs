//! The FMI 2.0 Co-Simulation C API of one loaded shared library (FMI 2.0.2 sections 2.1
//! and 4.2): every one of the 34 functions is resolved with `libloading` before the first
//! call, so a binary that lacks one is refused up front with the complete list of what is
//! missing, instead of failing halfway through a run.

use crate::error::BindError;
use fmi_export::abi::{
    Fmi2Boolean, Fmi2Byte, Fmi2CallbackFunctions, Fmi2Component, Fmi2FmuState, Fmi2Integer,
    Fmi2Real, Fmi2String, Fmi2ValueReference, CO_SIMULATION_FUNCTIONS,
};
use std::ffi::{c_char, c_int};
use std::path::Path;

/// `fmi2GetTypesPlatform`, `fmi2GetVersion`.
pub type GetTextFn = unsafe extern "C" fn() -> *const c_char;
/// `fmi2Instantiate`.
pub type InstantiateFn = unsafe extern "C" fn(
    Fmi2String,
    c_int,
    Fmi2String,
    Fmi2String,
    *const Fmi2CallbackFunctions,
    Fmi2Boolean,
    Fmi2Boolean,
) -> Fmi2Component;
/// `fmi2FreeInstance`.
pub type FreeInstanceFn = unsafe extern "C" fn(Fmi2Component);
/// `fmi2SetDebugLogging`.
pub type SetDebugLoggingFn =
    unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> c_int;
/// `fmi2SetupExperiment`.
pub type SetupExperimentFn = unsafe extern "C" fn(
    Fmi2Component,
    Fmi2Boolean,
    Fmi2Real,
    Fmi2Real,
    Fmi2Boolean,
    Fmi2Real,
) -> c_int;
/// `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`, `fmi2Terminate`, `fmi2Reset`.
pub type ComponentFn = unsafe extern "C" fn(Fmi2Component) -> c_int;
/// `fmi2Get<T>`.
pub type GetFn<T> =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut T) -> c_int;
/// `fmi2Set<T>`.
pub type SetFn<T> =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const T) -> c_int;
/// `fmi2DoStep`.
pub type DoStepFn = unsafe extern "C" fn(Fmi2Component, Fmi2Real, Fmi2Real, Fmi2Boolean) -> c_int;
/// `fmi2Get<T>Status(c, kind, value)`.
pub type GetStatusFn<T> = unsafe extern "C" fn(Fmi2Component, c_int, *mut T) -> c_int;
/// `fmi2GetFMUstate`, `fmi2FreeFMUstate`.
pub type StatePtrFn = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> c_int;
/// `fmi2SetFMUstate`.
pub type SetStateFn = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> c_int;
/// `fmi2SerializedFMUstateSize`.
pub type StateSizeFn = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> c_int;
/// `fmi2SerializeFMUstate`.
pub type SerializeFn =
    unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> c_int;
/// `fmi2DeSerializeFMUstate`.
pub type DeserializeFn =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2Byte, usize, *mut Fmi2FmuState) -> c_int;

/// The resolved functions. The `Library` is kept alive alongside, so the pointers stay valid.
pub struct Binding2 {
    /// `fmi2GetTypesPlatform`.
    pub get_types_platform: GetTextFn,
    /// `fmi2GetVersion`.
    pub get_version: GetTextFn,
    /// `fmi2Instantiate`.
    pub instantiate: InstantiateFn,
    /// `fmi2FreeInstance`.
    pub free_instance: FreeInstanceFn,
    /// `fmi2SetDebugLogging`.
    pub set_debug_logging: SetDebugLoggingFn,
    /// `fmi2SetupExperiment`.
    pub setup_experiment: SetupExperimentFn,
    /// `fmi2EnterInitializationMode`.
    pub enter_initialization_mode: ComponentFn,
    /// `fmi2ExitInitializationMode`.
    pub exit_initialization_mode: ComponentFn,
    /// `fmi2Terminate`.
    pub terminate: ComponentFn,
    /// `fmi2Reset`.
    pub reset: ComponentFn,
    /// `fmi2GetReal`.
    pub get_real: GetFn<Fmi2Real>,
    /// `fmi2GetInteger`.
    pub get_integer: GetFn<Fmi2Integer>,
    /// `fmi2GetBoolean`.
    pub get_boolean: GetFn<Fmi2Boolean>,
    /// `fmi2GetString`.
    pub get_string: GetFn<Fmi2String>,
    /// `fmi2SetReal`.
    pub set_real: SetFn<Fmi2Real>,
    /// `fmi2SetInteger`.
    pub set_integer: SetFn<Fmi2Integer>,
    /// `fmi2SetBoolean`.
    pub set_boolean: SetFn<Fmi2Boolean>,
    /// `fmi2SetString`.
    pub set_string: SetFn<Fmi2String>,
    /// `fmi2DoStep`.
    pub do_step: DoStepFn,
    /// `fmi2GetRealStatus`.
    pub get_real_status: GetStatusFn<Fmi2Real>,
    /// `fmi2GetBooleanStatus`.
    pub get_boolean_status: GetStatusFn<Fmi2Boolean>,
    /// `fmi2GetFMUstate`.
    pub get_fmu_state: StatePtrFn,
    /// `fmi2SetFMUstate`.
    pub set_fmu_state: SetStateFn,
    /// `fmi2FreeFMUstate`.
    pub free_fmu_state: StatePtrFn,
    /// `fmi2SerializedFMUstateSize`.
    pub serialized_fmu_state_size: StateSizeFn,
    /// `fmi2SerializeFMUstate`.
    pub serialize_fmu_state: SerializeFn,
    /// `fmi2DeSerializeFMUstate`.
    pub deserialize_fmu_state: DeserializeFn,
    /// The library itself (dropped last: fields drop in declaration order).
    _library: libloading::Library,
}

impl Binding2 {
    /// Loads `library` and resolves all 34 Co-Simulation functions.
    ///
    /// # Safety
    /// Loading a shared library runs its initialisers: the binary must be trusted not to do
    /// harm at load time (an FMU is native code; there is no sandbox).
    pub unsafe fn load(library: &Path) -> Result<Binding2, BindError> {
        // SAFETY: the caller trusts the binary's load-time initialisers (this function's
        // contract); libloading keeps the library mapped while `lib` lives.
        let lib = unsafe { libloading::Library::new(library) }
            .map_err(|e| BindError::Load(e.to_string()))?;
        let missing: Vec<String> = CO_SIMULATION_FUNCTIONS
            .iter()
            // SAFETY: only the symbol's presence is tested; the address, typed as a plain
            // pointer, is neither dereferenced nor called.
            .filter(|name| unsafe { lib.get::<*const ()>(name.as_bytes()) }.is_err())
            .map(|s| s.to_string())
            .collect();
        if !missing.is_empty() {
            return Err(BindError::Missing(missing));
        }
        /// The symbol `name` of `lib` as a `T`.
        ///
        /// # Safety
        /// `name` must be exported by `lib` and `T` must be the function pointer type of its
        /// C signature; the pointer is valid only while `lib` stays loaded.
        unsafe fn sym<T: Copy>(lib: &libloading::Library, name: &str) -> T {
            // SAFETY: `T` is the symbol's type, by this function's contract.
            *unsafe { lib.get::<T>(name.as_bytes()) }.expect("checked above")
        }
        // SAFETY: every symbol exists (checked above) and has the C signature the FMI 2.0
        // headers give it (fmi2FunctionTypes.h), which the type alias of its field spells out;
        // the library is moved into the binding, so the pointers stay valid as long as it.
        let binding = unsafe {
            Binding2 {
                get_types_platform: sym(&lib, "fmi2GetTypesPlatform"),
                get_version: sym(&lib, "fmi2GetVersion"),
                instantiate: sym(&lib, "fmi2Instantiate"),
                free_instance: sym(&lib, "fmi2FreeInstance"),
                set_debug_logging: sym(&lib, "fmi2SetDebugLogging"),
                setup_experiment: sym(&lib, "fmi2SetupExperiment"),
                enter_initialization_mode: sym(&lib, "fmi2EnterInitializationMode"),
                exit_initialization_mode: sym(&lib, "fmi2ExitInitializationMode"),
                terminate: sym(&lib, "fmi2Terminate"),
                reset: sym(&lib, "fmi2Reset"),
                get_real: sym(&lib, "fmi2GetReal"),
                get_integer: sym(&lib, "fmi2GetInteger"),
                get_boolean: sym(&lib, "fmi2GetBoolean"),
                get_string: sym(&lib, "fmi2GetString"),
                set_real: sym(&lib, "fmi2SetReal"),
                set_integer: sym(&lib, "fmi2SetInteger"),
                set_boolean: sym(&lib, "fmi2SetBoolean"),
                set_string: sym(&lib, "fmi2SetString"),
                do_step: sym(&lib, "fmi2DoStep"),
                get_real_status: sym(&lib, "fmi2GetRealStatus"),
                get_boolean_status: sym(&lib, "fmi2GetBooleanStatus"),
                get_fmu_state: sym(&lib, "fmi2GetFMUstate"),
                set_fmu_state: sym(&lib, "fmi2SetFMUstate"),
                free_fmu_state: sym(&lib, "fmi2FreeFMUstate"),
                serialized_fmu_state_size: sym(&lib, "fmi2SerializedFMUstateSize"),
                serialize_fmu_state: sym(&lib, "fmi2SerializeFMUstate"),
                deserialize_fmu_state: sym(&lib, "fmi2DeSerializeFMUstate"),
                _library: lib,
            }
        };
        Ok(binding)
    }

    /// `fmi2GetTypesPlatform()` and `fmi2GetVersion()` as text.
    pub fn platform_and_version(&self) -> (String, String) {
        let text = |f: GetTextFn| {
            // SAFETY: both return a static NUL-terminated string (or null, handled).
            let p = unsafe { f() };
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: `p` is non-null and, per FMI 2.0.2 section 2.1.4, points to a static
                // NUL-terminated string of the library.
                unsafe { std::ffi::CStr::from_ptr(p) }
                    .to_string_lossy()
                    .into_owned()
            }
        };
        (text(self.get_types_platform), text(self.get_version))
    }
}
