//! The [`export_fmu!`](crate::export_fmu) macro: the 34 `fmi2` symbols of a Co-Simulation FMU
//! and the 75 `fmi3` ones ([`crate::fmi3`]).

/// Exports the FMI 2.0 Co-Simulation C API for a [`Unit`](crate::Unit) type, plus the symbol
/// [`MODEL_DESCRIPTION_SYMBOL`](crate::abi::MODEL_DESCRIPTION_SYMBOL) that returns the
/// unit's `modelDescription.xml`, and the FMI 3.0 Co-Simulation C API with its description
/// symbol ([`fmi3::abi::MODEL_DESCRIPTION_SYMBOL`](crate::fmi3::abi::MODEL_DESCRIPTION_SYMBOL)),
/// so that one library serves both archives. Invoke it once, at the root of the unit's
/// `cdylib` crate.
#[macro_export]
macro_rules! export_fmu {
    ($unit:ty) => {
        #[doc(hidden)]
        pub mod __fmi2_exports {
            use super::*;
            use std::ffi::{c_char, c_int};
            use $crate::abi::*;
            use $crate::entry;
            use $crate::fmi3;
            use $crate::fmi3::abi::*;
            type U = $unit;

            static DESCRIPTION: std::sync::OnceLock<
                $crate::Description<<U as $crate::Unit>::Vars>,
            > = std::sync::OnceLock::new();

            fn description() -> &'static $crate::Description<<U as $crate::Unit>::Vars> {
                DESCRIPTION.get_or_init(<U as $crate::Unit>::describe)
            }

            /// This unit's `modelDescription.xml`, NUL-terminated, owned by the library (null if
            /// describing the unit panicked).
            #[no_mangle]
            pub extern "C" fn gust_fmu_model_description() -> *const c_char {
                std::panic::catch_unwind(|| description().xml().as_ptr())
                    .unwrap_or(std::ptr::null())
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                entry::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                entry::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                on: Fmi2Boolean,
                n: usize,
                cats: *const Fmi2String,
            ) -> c_int {
                entry::set_debug_logging::<U>(c, on, n, cats)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String,
                ty: c_int,
                guid: Fmi2String,
                res: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                entry::instantiate::<U>(
                    description,
                    name,
                    ty,
                    guid,
                    res,
                    functions,
                    visible,
                    logging_on,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                entry::free_instance::<U>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tol_def: Fmi2Boolean,
                tol: f64,
                start: f64,
                stop_def: Fmi2Boolean,
                stop: f64,
            ) -> c_int {
                entry::setup_experiment::<U>(c, tol_def, tol, start, stop_def, stop)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> c_int {
                entry::enter_initialization_mode::<U>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> c_int {
                entry::exit_initialization_mode::<U>(c, "fmi2ExitInitializationMode")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> c_int {
                entry::terminate::<U>(c, "fmi2Terminate")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> c_int {
                entry::reset::<U>(c, "fmi2Reset")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Real,
            ) -> c_int {
                entry::get_real::<U>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Integer,
            ) -> c_int {
                entry::get_integer::<U>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Boolean,
            ) -> c_int {
                entry::get_boolean::<U>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2String,
            ) -> c_int {
                entry::get_string::<U>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Real,
            ) -> c_int {
                entry::set_real::<U>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Integer,
            ) -> c_int {
                entry::set_integer::<U>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Boolean,
            ) -> c_int {
                entry::set_boolean::<U>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2String,
            ) -> c_int {
                entry::set_string::<U>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> c_int {
                $crate::fmu_state::get_fmu_state::<U>(c, s, "fmi2GetFMUstate")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, s: Fmi2FmuState) -> c_int {
                $crate::fmu_state::set_fmu_state::<U>(c, s, "fmi2SetFMUstate")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> c_int {
                $crate::fmu_state::free_fmu_state::<U>(c, s, "fmi2FreeFMUstate")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                n: *mut usize,
            ) -> c_int {
                $crate::fmu_state::serialized_fmu_state_size::<U>(
                    c,
                    s,
                    n,
                    "fmi2SerializedFMUstateSize",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                b: *mut Fmi2Byte,
                n: usize,
            ) -> c_int {
                $crate::fmu_state::serialize_fmu_state::<U>(c, s, b, n, "fmi2SerializeFMUstate")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                b: *const Fmi2Byte,
                n: usize,
                s: *mut Fmi2FmuState,
            ) -> c_int {
                $crate::fmu_state::deserialize_fmu_state::<U>(c, b, n, s, "fmi2DeSerializeFMUstate")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                _u: *const Fmi2ValueReference,
                _nu: usize,
                _z: *const Fmi2ValueReference,
                _nz: usize,
                _dv: *const Fmi2Real,
                _dz: *mut Fmi2Real,
            ) -> c_int {
                entry::unsupported::<U>(
                    c,
                    "fmi2GetDirectionalDerivative",
                    "providesDirectionalDerivative=\"false\"; use the tangent channels",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _o: *const Fmi2Integer,
                _v: *const Fmi2Real,
            ) -> c_int {
                entry::unsupported::<U>(
                    c,
                    "fmi2SetRealInputDerivatives",
                    "canInterpolateInputs=\"false\"",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _o: *const Fmi2Integer,
                _v: *mut Fmi2Real,
            ) -> c_int {
                entry::unsupported::<U>(
                    c,
                    "fmi2GetRealOutputDerivatives",
                    "maxOutputDerivativeOrder=\"0\"",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: f64,
                h: f64,
                no_set_prior: Fmi2Boolean,
            ) -> c_int {
                entry::do_step::<U>(c, t, h, no_set_prior)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> c_int {
                entry::unsupported::<U>(c, "fmi2CancelStep", "canRunAsynchronuously=\"false\"")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                _k: c_int,
                _v: *mut c_int,
            ) -> c_int {
                entry::get_status_discard::<U>(c, "fmi2GetStatus")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                k: c_int,
                v: *mut Fmi2Real,
            ) -> c_int {
                entry::get_real_status::<U>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                _k: c_int,
                _v: *mut Fmi2Integer,
            ) -> c_int {
                entry::get_status_discard::<U>(c, "fmi2GetIntegerStatus")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                k: c_int,
                v: *mut Fmi2Boolean,
            ) -> c_int {
                entry::get_boolean_status::<U>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                _k: c_int,
                _v: *mut Fmi2String,
            ) -> c_int {
                entry::get_status_discard::<U>(c, "fmi2GetStringStatus")
            }

            $crate::__export_fmi3!();
        }
    };
}
