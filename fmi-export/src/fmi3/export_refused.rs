//! The `fmi3` symbols of the functions this layer refuses, each with a logged reason and
//! `fmi3Error`: Model Exchange, Scheduled Execution, event mode, clocks, configuration
//! mode, derivatives and dependencies, and the get/set functions of types no variable has.
//! They are exported all the same: importers resolve every function of `fmi3Functions.h`.

/// Exports the refused FMI 3.0 functions. Used by [`export_fmu!`](crate::export_fmu) (via
/// the implemented ones); not meant to be invoked on its own.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_refused {
    () => {
        $crate::__export_fmi3_refused!(@refuse "hasEventMode=\"false\"";
            fmi3EnterEventMode();
            fmi3EvaluateDiscreteStates();
            fmi3UpdateDiscreteStates(*mut Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean, *mut f64);
            fmi3EnterStepMode();
        );
        $crate::__export_fmi3_refused!(@refuse "this is a Co-Simulation FMU only (no Model Exchange, no Scheduled Execution)";
            fmi3EnterContinuousTimeMode();
            fmi3CompletedIntegratorStep(Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean);
            fmi3SetTime(f64);
            fmi3SetContinuousStates(*const f64, usize);
            fmi3GetContinuousStateDerivatives(*mut f64, usize);
            fmi3GetEventIndicators(*mut f64, usize);
            fmi3GetContinuousStates(*mut f64, usize);
            fmi3GetNominalsOfContinuousStates(*mut f64, usize);
            fmi3GetNumberOfEventIndicators(*mut usize);
            fmi3GetNumberOfContinuousStates(*mut usize);
            fmi3ActivateModelPartition(Fmi3ValueReference, f64);
        );
        $crate::__export_fmi3_refused!(@refuse "no clocks";
            fmi3GetIntervalDecimal(*const Fmi3ValueReference, usize, *mut f64, *mut c_int);
            fmi3GetIntervalFraction(*const Fmi3ValueReference, usize, *mut u64, *mut u64, *mut c_int);
            fmi3GetShiftDecimal(*const Fmi3ValueReference, usize, *mut f64);
            fmi3GetShiftFraction(*const Fmi3ValueReference, usize, *mut u64, *mut u64);
            fmi3SetIntervalDecimal(*const Fmi3ValueReference, usize, *const f64);
            fmi3SetIntervalFraction(*const Fmi3ValueReference, usize, *const u64, *const u64);
            fmi3SetShiftDecimal(*const Fmi3ValueReference, usize, *const f64);
            fmi3SetShiftFraction(*const Fmi3ValueReference, usize, *const u64, *const u64);
        );
        $crate::__export_fmi3_refused!(@refuse "no structural parameters";
            fmi3EnterConfigurationMode();
            fmi3ExitConfigurationMode();
        );
        $crate::__export_fmi3_refused!(@refuse "providesDirectionalDerivatives=\"false\", providesAdjointDerivatives=\"false\"; use the tangent channels";
            fmi3GetDirectionalDerivative(*const Fmi3ValueReference, usize, *const Fmi3ValueReference, usize, *const f64, usize, *mut f64, usize);
            fmi3GetAdjointDerivative(*const Fmi3ValueReference, usize, *const Fmi3ValueReference, usize, *const f64, usize, *mut f64, usize);
        );
        $crate::__export_fmi3_refused!(@refuse "providesPerElementDependencies=\"false\" (every output depends on every input)";
            fmi3GetNumberOfVariableDependencies(Fmi3ValueReference, *mut usize);
            fmi3GetVariableDependencies(Fmi3ValueReference, *mut usize, *mut Fmi3ValueReference, *mut usize, *mut c_int, usize);
        );
        $crate::__export_fmi3_refused!(@refuse "maxOutputDerivativeOrder=\"0\"";
            fmi3GetOutputDerivatives(*const Fmi3ValueReference, usize, *const i32, *mut f64, usize);
        );
        $crate::__export_fmi3_refused!(@type "Float32", f32, fmi3GetFloat32, fmi3SetFloat32);
        $crate::__export_fmi3_refused!(@type "Int8", i8, fmi3GetInt8, fmi3SetInt8);
        $crate::__export_fmi3_refused!(@type "UInt8", u8, fmi3GetUInt8, fmi3SetUInt8);
        $crate::__export_fmi3_refused!(@type "Int16", i16, fmi3GetInt16, fmi3SetInt16);
        $crate::__export_fmi3_refused!(@type "UInt16", u16, fmi3GetUInt16, fmi3SetUInt16);
        $crate::__export_fmi3_refused!(@type "UInt32", u32, fmi3GetUInt32, fmi3SetUInt32);
        $crate::__export_fmi3_refused!(@type "Int64", i64, fmi3GetInt64, fmi3SetInt64);
        $crate::__export_fmi3_refused!(@type "UInt64", u64, fmi3GetUInt64, fmi3SetUInt64);
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetBinary(
            c: Fmi3Instance,
            _vr: *const Fmi3ValueReference,
            nvr: usize,
            _sizes: *mut usize,
            _v: *mut Fmi3Binary,
            _nv: usize,
        ) -> c_int {
            fmi3::entry::no_such_type::<U>(c, "fmi3GetBinary", "Binary", nvr)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetBinary(
            c: Fmi3Instance,
            _vr: *const Fmi3ValueReference,
            nvr: usize,
            _sizes: *const usize,
            _v: *const Fmi3Binary,
            _nv: usize,
        ) -> c_int {
            fmi3::entry::no_such_type::<U>(c, "fmi3SetBinary", "Binary", nvr)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetClock(
            c: Fmi3Instance,
            _vr: *const Fmi3ValueReference,
            nvr: usize,
            _v: *mut Fmi3Clock,
        ) -> c_int {
            fmi3::entry::no_such_type::<U>(c, "fmi3GetClock", "Clock", nvr)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetClock(
            c: Fmi3Instance,
            _vr: *const Fmi3ValueReference,
            nvr: usize,
            _v: *const Fmi3Clock,
        ) -> c_int {
            fmi3::entry::no_such_type::<U>(c, "fmi3SetClock", "Clock", nvr)
        }
    };
    (@refuse $why:literal; $($name:ident($($arg:ty),*);)+) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: Fmi3Instance, $(_: $arg),*) -> c_int {
                entry::unsupported::<U>(c, stringify!($name), $why)
            }
        )+
    };
    (@type $ty:literal, $t:ty, $get:ident, $set:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            c: Fmi3Instance,
            _vr: *const Fmi3ValueReference,
            nvr: usize,
            _v: *mut $t,
            _nv: usize,
        ) -> c_int {
            fmi3::entry::no_such_type::<U>(c, stringify!($get), $ty, nvr)
        }
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            c: Fmi3Instance,
            _vr: *const Fmi3ValueReference,
            nvr: usize,
            _v: *const $t,
            _nv: usize,
        ) -> c_int {
            fmi3::entry::no_such_type::<U>(c, stringify!($set), $ty, nvr)
        }
    };
}
