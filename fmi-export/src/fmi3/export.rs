//! The `fmi3` symbols of the Co-Simulation functions this layer implements, expanded by
//! [`export_fmu!`](crate::export_fmu) inside its module (where `U` and `description` are
//! the unit type and its description).

/// Exports the implemented FMI 3.0 functions and the 3.0 description symbol. Used by
/// [`export_fmu!`](crate::export_fmu); not meant to be invoked on its own.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3 {
    () => {
        /// This unit's FMI 3.0 `modelDescription.xml`, NUL-terminated, owned by the library
        /// (null if describing the unit panicked).
        #[no_mangle]
        pub extern "C" fn gust_fmu_model_description_fmi3() -> *const c_char {
            std::panic::catch_unwind(|| description().fmi3().xml().as_ptr())
                .unwrap_or(std::ptr::null())
        }

        #[no_mangle]
        pub extern "C" fn fmi3GetVersion() -> *const c_char {
            fmi3::entry::get_version()
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetDebugLogging(
            c: Fmi3Instance,
            on: Fmi3Boolean,
            n: usize,
            cats: *const Fmi3String,
        ) -> c_int {
            fmi3::entry::set_debug_logging::<U>(c, on, n, cats)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            name: Fmi3String,
            token: Fmi3String,
            resources: Fmi3String,
            visible: Fmi3Boolean,
            logging_on: Fmi3Boolean,
            event_mode_used: Fmi3Boolean,
            early_return_allowed: Fmi3Boolean,
            _required: *const Fmi3ValueReference,
            _n_required: usize,
            env: Fmi3InstanceEnvironment,
            log_message: Option<Fmi3LogMessageCallback>,
            _intermediate_update: Fmi3UnusedCallback,
        ) -> Fmi3Instance {
            fmi3::entry::instantiate_co_simulation::<U>(
                description,
                name,
                token,
                resources,
                visible,
                logging_on,
                event_mode_used,
                early_return_allowed,
                env,
                log_message,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            name: Fmi3String,
            _token: Fmi3String,
            _resources: Fmi3String,
            _visible: Fmi3Boolean,
            _logging_on: Fmi3Boolean,
            env: Fmi3InstanceEnvironment,
            log_message: Option<Fmi3LogMessageCallback>,
        ) -> Fmi3Instance {
            fmi3::entry::refuse_instantiation("fmi3InstantiateModelExchange", name, env, log_message)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
            name: Fmi3String,
            _token: Fmi3String,
            _resources: Fmi3String,
            _visible: Fmi3Boolean,
            _logging_on: Fmi3Boolean,
            env: Fmi3InstanceEnvironment,
            log_message: Option<Fmi3LogMessageCallback>,
            _clock_update: Fmi3UnusedCallback,
            _lock: Fmi3UnusedCallback,
            _unlock: Fmi3UnusedCallback,
        ) -> Fmi3Instance {
            fmi3::entry::refuse_instantiation(
                "fmi3InstantiateScheduledExecution",
                name,
                env,
                log_message,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
            entry::free_instance::<U>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterInitializationMode(
            c: Fmi3Instance,
            tol_def: Fmi3Boolean,
            tol: f64,
            start: f64,
            stop_def: Fmi3Boolean,
            stop: f64,
        ) -> c_int {
            fmi3::entry::enter_initialization_mode::<U>(c, tol_def, tol, start, stop_def, stop)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(c: Fmi3Instance) -> c_int {
            entry::exit_initialization_mode::<U>(c, "fmi3ExitInitializationMode")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3Terminate(c: Fmi3Instance) -> c_int {
            entry::terminate::<U>(c, "fmi3Terminate")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3Reset(c: Fmi3Instance) -> c_int {
            entry::reset::<U>(c, "fmi3Reset")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3DoStep(
            c: Fmi3Instance,
            t: f64,
            h: f64,
            no_set_prior: Fmi3Boolean,
            event: *mut Fmi3Boolean,
            terminate: *mut Fmi3Boolean,
            early: *mut Fmi3Boolean,
            last: *mut f64,
        ) -> c_int {
            fmi3::entry::do_step::<U>(c, t, h, no_set_prior, event, terminate, early, last)
        }
        $crate::__export_fmi3!(@values fmi3GetFloat64, fmi3SetFloat64, get_float64, set_float64, Fmi3Float64);
        $crate::__export_fmi3!(@values fmi3GetInt32, fmi3SetInt32, get_int32, set_int32, Fmi3Int32);
        $crate::__export_fmi3!(@values fmi3GetBoolean, fmi3SetBoolean, get_boolean, set_boolean, Fmi3Boolean);
        $crate::__export_fmi3!(@values fmi3GetString, fmi3SetString, get_string, set_string, Fmi3String);
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetFMUState(c: Fmi3Instance, s: *mut Fmi3FmuState) -> c_int {
            $crate::fmu_state::get_fmu_state::<U>(c, s, "fmi3GetFMUState")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetFMUState(c: Fmi3Instance, s: Fmi3FmuState) -> c_int {
            $crate::fmu_state::set_fmu_state::<U>(c, s, "fmi3SetFMUState")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3FreeFMUState(c: Fmi3Instance, s: *mut Fmi3FmuState) -> c_int {
            $crate::fmu_state::free_fmu_state::<U>(c, s, "fmi3FreeFMUState")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
            c: Fmi3Instance,
            s: Fmi3FmuState,
            n: *mut usize,
        ) -> c_int {
            $crate::fmu_state::serialized_fmu_state_size::<U>(c, s, n, "fmi3SerializedFMUStateSize")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SerializeFMUState(
            c: Fmi3Instance,
            s: Fmi3FmuState,
            b: *mut Fmi3Byte,
            n: usize,
        ) -> c_int {
            $crate::fmu_state::serialize_fmu_state::<U>(c, s, b.cast(), n, "fmi3SerializeFMUState")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3DeserializeFMUState(
            c: Fmi3Instance,
            b: *const Fmi3Byte,
            n: usize,
            s: *mut Fmi3FmuState,
        ) -> c_int {
            $crate::fmu_state::deserialize_fmu_state::<U>(c, b.cast(), n, s, "fmi3DeserializeFMUState")
        }
        $crate::__export_fmi3_refused!();
    };
    (@values $get:ident, $set:ident, $rget:ident, $rset:ident, $ty:ty) => {
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *mut $ty,
            nv: usize,
        ) -> c_int {
            fmi3::entry::$rget::<U>(c, vr, nvr, v, nv)
        }
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *const $ty,
            nv: usize,
        ) -> c_int {
            fmi3::entry::$rset::<U>(c, vr, nvr, v, nv)
        }
    };
}
