//! One Co-Simulation slave: typed, safe wrappers over the instance lifecycle of FMI 2.0.2
//! section 4.2.4 (instantiate, setup, initialisation mode, get/set of the four base types by
//! value reference, `fmi2DoStep`, terminate, reset, free).
//!
//! Every status is checked: `fmi2OK` and `fmi2Warning` go on (a warning is logged);
//! `fmi2Discard`, `fmi2Error`, `fmi2Fatal` and `fmi2Pending` become an [`FmiError::Call`]
//! naming the component, the function, the time and the last messages the FMU logged.
//! After `fmi2Fatal` no function of any instance of that FMU is called again, not even
//! `fmi2FreeInstance` (FMI 2.0.2 section 2.1.3).
//!
//! The get/set functions take caller-owned buffers, so a stepping loop does not allocate
//! (strings excepted: their values are copied into the caller's `String`s).

use crate::error::FmiError;
use crate::fmu::Loaded;
use crate::log::{gust_master_logger, LogBook, LogMessage};
use fmi_export::abi::{
    Fmi2Boolean, Fmi2CallbackFunctions, Fmi2Component, Fmi2Status, Fmi2StatusKind, Fmi2String,
    FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_TRUE,
};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::atomic::Ordering;
use std::sync::Arc;

mod state;
pub use state::SavedState;

/// How many of the latest log messages an error quotes.
const QUOTED_MESSAGES: usize = 5;

/// Options of `fmi2Instantiate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InstanceOptions {
    /// `loggingOn`: ask the FMU for debug messages.
    pub logging_on: bool,
    /// Echo the FMU's warnings and errors to standard error as they arrive.
    pub print_warnings: bool,
}

impl Default for InstanceOptions {
    fn default() -> Self {
        InstanceOptions {
            logging_on: false,
            print_warnings: true,
        }
    }
}

/// The `allocateMemory` callback (FMI 2.0.2 section 2.1.5): the C library's `calloc`, zeroed
/// memory for `n` objects of `size` bytes, or null.
unsafe extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    extern "C" {
        fn calloc(n: usize, size: usize) -> *mut c_void;
    }
    // SAFETY: `calloc` is declared with its C signature and accepts any sizes (it returns
    // null when it cannot allocate, including on overflow of `n * size`).
    unsafe { calloc(n, size) }
}

/// The `freeMemory` callback (FMI 2.0.2 section 2.1.5): the C library's `free`.
unsafe extern "C" fn release(p: *mut c_void) {
    extern "C" {
        fn free(p: *mut c_void);
    }
    // SAFETY: `free` is declared with its C signature; the FMU passes null or a pointer it
    // obtained from `allocate` (calloc) and has not freed yet, as the standard requires.
    unsafe { free(p) }
}

/// How [`Instance::do_step`] ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// The step was taken: the instance is at `t + h`.
    Completed,
    /// The FMU ends the simulation: the step was not taken, the instance stays at `t`.
    Terminated,
}

/// A live FMU instance. Freed (`fmi2FreeInstance`) on drop.
pub struct Instance {
    fmu: Arc<Loaded>,
    component: Fmi2Component,
    name: String,
    /// Last communication point reached [s] (start time after setup).
    time: f64,
    booleans: Vec<Fmi2Boolean>,
    strings: Vec<Fmi2String>,
    // The FMU may keep pointers to these until fmi2FreeInstance: boxed, dropped after it.
    _callbacks: Box<Fmi2CallbackFunctions>,
    log: Box<LogBook>,
    /// FMU states handed out by [`Instance::save_state`] and not freed yet.
    saved: Vec<usize>,
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name)
            .field("fmu", &self.fmu.archive)
            .field("time", &self.time)
            .finish()
    }
}

// SAFETY: an FMI instance may be used from any thread as long as calls on it are not
// concurrent (FMI 2.0.2 section 2.1.5); `&mut self` on every call guarantees that.
unsafe impl Send for Instance {}

impl Instance {
    pub(crate) fn new(
        fmu: Arc<Loaded>,
        name: &str,
        options: &InstanceOptions,
    ) -> Result<Instance, FmiError> {
        let refused = |why: String| FmiError::Refused {
            instance: name.to_string(),
            fmu: fmu.fmu_path(),
            function: "fmi2Instantiate",
            why,
        };
        if fmu.fatal.load(Ordering::SeqCst) {
            return Err(refused(
                "an instance of this FMU returned fmi2Fatal; no further call is allowed".into(),
            ));
        }
        let once = fmu
            .description
            .co_simulation
            .as_ref()
            .is_some_and(|cs| cs.can_be_instantiated_only_once_per_process);
        if once && fmu.live.load(Ordering::SeqCst) > 0 {
            return Err(refused(
                "canBeInstantiatedOnlyOncePerProcess=\"true\" and an instance is already live"
                    .into(),
            ));
        }
        let c_name = CString::new(name)
            .map_err(|_| refused("the instance name contains a NUL byte".into()))?;
        let guid = CString::new(fmu.description.guid.as_str())
            .map_err(|_| refused("the GUID contains a NUL byte".into()))?;
        let uri = CString::new(fmu.resource_uri.as_str())
            .map_err(|_| refused("the resource URI contains a NUL byte".into()))?;
        let log = LogBook::new(options.print_warnings);
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: Some(gust_master_logger),
            allocate_memory: Some(allocate),
            free_memory: Some(release),
            step_finished: None,
            component_environment: &*log as *const LogBook as *mut c_void,
        });
        let logging = if options.logging_on {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        };
        // SAFETY: all strings are NUL-terminated and outlive the call; `callbacks` and the log
        // book it points to live until after fmi2FreeInstance (fields of the instance).
        let component = unsafe {
            (fmu.binding.instantiate)(
                c_name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                uri.as_ptr(),
                &*callbacks,
                FMI2_FALSE,
                logging,
            )
        };
        if component.is_null() {
            return Err(FmiError::Instantiate {
                instance: name.to_string(),
                fmu: fmu.fmu_path(),
                guid: fmu.description.guid.clone(),
                messages: log.last_texts(QUOTED_MESSAGES),
            });
        }
        fmu.live.fetch_add(1, Ordering::SeqCst);
        Ok(Instance {
            fmu,
            component,
            name: name.to_string(),
            time: 0.0,
            booleans: Vec::new(),
            strings: Vec::new(),
            _callbacks: callbacks,
            log,
            saved: Vec::new(),
        })
    }

    /// The name given to `fmi2Instantiate` (the component's name in the system), which every
    /// error and log message of the instance carries.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The last communication point reached \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The messages the FMU logged (the latest [`crate::log::KEPT_MESSAGES`]).
    pub fn messages(&self) -> Vec<LogMessage> {
        self.log.messages()
    }

    fn check(&self, function: &'static str, raw: c_int) -> Result<(), FmiError> {
        let status = Fmi2Status::from_raw(raw);
        match status {
            Fmi2Status::Ok | Fmi2Status::Warning => Ok(()),
            _ => {
                if status == Fmi2Status::Fatal {
                    self.fmu.set_fatal();
                }
                Err(FmiError::Call {
                    instance: self.name.clone(),
                    fmu: self.fmu.fmu_path(),
                    function,
                    status,
                    time: self.time,
                    messages: self.log.last_texts(QUOTED_MESSAGES),
                })
            }
        }
    }

    fn guard(&self, function: &'static str) -> Result<(), FmiError> {
        if self.fmu.fatal.load(Ordering::SeqCst) {
            return Err(self.refused(
                function,
                "an instance of this FMU returned fmi2Fatal; no further call is allowed".into(),
            ));
        }
        Ok(())
    }

    fn refused(&self, function: &'static str, why: String) -> FmiError {
        FmiError::Refused {
            instance: self.name.clone(),
            fmu: self.fmu.fmu_path(),
            function,
            why,
        }
    }

    fn lengths(&self, function: &'static str, vrs: usize, values: usize) -> Result<(), FmiError> {
        self.guard(function)?;
        if vrs != values {
            return Err(self.refused(
                function,
                format!("{vrs} value references but {values} values"),
            ));
        }
        Ok(())
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), FmiError> {
        self.guard("fmi2SetDebugLogging")?;
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap_or_default())
            .collect();
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let on = if on { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `ptrs` holds `ptrs.len()` NUL-terminated strings that outlive the call.
        let raw = unsafe {
            (self.fmu.binding.set_debug_logging)(self.component, on, ptrs.len(), ptrs.as_ptr())
        };
        self.check("fmi2SetDebugLogging", raw)
    }

    /// `fmi2SetupExperiment(tolerance, start, stop)` (times in seconds).
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), FmiError> {
        self.guard("fmi2SetupExperiment")?;
        self.time = start;
        let b = |x: bool| if x { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // the other arguments are plain values.
        let raw = unsafe {
            (self.fmu.binding.setup_experiment)(
                self.component,
                b(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                b(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", raw)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<(), FmiError> {
        self.guard("fmi2EnterInitializationMode")?;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // the call takes no other argument.
        let raw = unsafe { (self.fmu.binding.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", raw)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<(), FmiError> {
        self.guard("fmi2ExitInitializationMode")?;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // the call takes no other argument.
        let raw = unsafe { (self.fmu.binding.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", raw)
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`: advances from `t` to
    /// `t + h` \[s\], or reports that the FMU ends the simulation at `t`: `fmi2Discard` with
    /// `fmi2GetBooleanStatus(fmi2Terminated)` true (FMI 2.0.2 section 4.2.3). Any other
    /// `fmi2Discard` is an error ([`FmiError::Discarded`]: this master does not retry
    /// steps), and so is `fmi2Pending` ([`FmiError::Pending`]).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, FmiError> {
        self.guard("fmi2DoStep")?;
        self.time = t;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // the other arguments are plain values.
        let raw = unsafe { (self.fmu.binding.do_step)(self.component, t, h, FMI2_TRUE) };
        match Fmi2Status::from_raw(raw) {
            Fmi2Status::Discard => {
                let asks = self.terminated_status();
                if matches!(asks, Ok(true)) {
                    return Ok(StepOutcome::Terminated);
                }
                Err(FmiError::Discarded {
                    instance: self.name.clone(),
                    fmu: self.fmu.fmu_path(),
                    time: t,
                    terminated: match asks {
                        Ok(_) => "false".into(),
                        Err(e) => format!("not available ({e})"),
                    },
                    messages: self.log.last_texts(QUOTED_MESSAGES),
                })
            }
            Fmi2Status::Pending => Err(FmiError::Pending {
                instance: self.name.clone(),
                fmu: self.fmu.fmu_path(),
                time: t,
            }),
            _ => {
                self.check("fmi2DoStep", raw)?;
                self.time = t + h;
                Ok(StepOutcome::Completed)
            }
        }
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: whether the FMU asks to end the simulation.
    pub fn terminated_status(&mut self) -> Result<bool, FmiError> {
        self.guard("fmi2GetBooleanStatus")?;
        let mut value = FMI2_FALSE;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `value` is a local the FMU writes one fmi2Boolean to during the call.
        let raw = unsafe {
            (self.fmu.binding.get_boolean_status)(
                self.component,
                Fmi2StatusKind::Terminated as c_int,
                &mut value,
            )
        };
        self.check("fmi2GetBooleanStatus", raw)?;
        Ok(value != FMI2_FALSE)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<(), FmiError> {
        self.guard("fmi2Terminate")?;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // the call takes no other argument.
        let raw = unsafe { (self.fmu.binding.terminate)(self.component) };
        self.check("fmi2Terminate", raw)
    }

    /// `fmi2Reset`: back to the state right after instantiation.
    pub fn reset(&mut self) -> Result<(), FmiError> {
        self.guard("fmi2Reset")?;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // the call takes no other argument.
        let raw = unsafe { (self.fmu.binding.reset)(self.component) };
        self.time = 0.0;
        self.check("fmi2Reset", raw)
    }

    /// `fmi2GetReal`: `out[k]` receives the value of `vrs[k]`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        self.lengths("fmi2GetReal", vrs.len(), out.len())?;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `vrs` and `out` both hold vrs.len() elements (checked by `lengths`).
        let raw = unsafe {
            (self.fmu.binding.get_real)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        self.check("fmi2GetReal", raw)
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError> {
        self.lengths("fmi2SetReal", vrs.len(), values.len())?;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `vrs` and `values` both hold vrs.len() elements (checked by `lengths`).
        let raw = unsafe {
            (self.fmu.binding.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", raw)
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmiError> {
        self.lengths("fmi2GetInteger", vrs.len(), out.len())?;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `vrs` and `out` both hold vrs.len() elements (checked by `lengths`).
        let raw = unsafe {
            (self.fmu.binding.get_integer)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
            )
        };
        self.check("fmi2GetInteger", raw)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmiError> {
        self.lengths("fmi2SetInteger", vrs.len(), values.len())?;
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `vrs` and `values` both hold vrs.len() elements (checked by `lengths`).
        let raw = unsafe {
            (self.fmu.binding.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetInteger", raw)
    }

    /// `fmi2GetBoolean` (any non-zero `fmi2Boolean` is true).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), FmiError> {
        self.lengths("fmi2GetBoolean", vrs.len(), out.len())?;
        self.booleans.clear();
        self.booleans.resize(vrs.len(), FMI2_FALSE);
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `vrs` and `self.booleans` (resized above) both hold vrs.len() elements.
        let raw = unsafe {
            (self.fmu.binding.get_boolean)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                self.booleans.as_mut_ptr(),
            )
        };
        self.check("fmi2GetBoolean", raw)?;
        for (o, &b) in out.iter_mut().zip(&self.booleans) {
            *o = b != FMI2_FALSE;
        }
        Ok(())
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), FmiError> {
        self.lengths("fmi2SetBoolean", vrs.len(), values.len())?;
        self.booleans.clear();
        self.booleans.extend(
            values
                .iter()
                .map(|&b| if b { FMI2_TRUE } else { FMI2_FALSE }),
        );
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `self.booleans` was filled from `values`, so it holds vrs.len() elements like `vrs`.
        let raw = unsafe {
            (self.fmu.binding.set_boolean)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                self.booleans.as_ptr(),
            )
        };
        self.check("fmi2SetBoolean", raw)
    }

    /// `fmi2GetString`: each text is copied into `out[k]` (reusing its capacity) before the
    /// FMU may invalidate it.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<(), FmiError> {
        self.lengths("fmi2GetString", vrs.len(), out.len())?;
        self.strings.clear();
        self.strings.resize(vrs.len(), std::ptr::null());
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `vrs` and `self.strings` (resized above) both hold vrs.len() elements.
        let raw = unsafe {
            (self.fmu.binding.get_string)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                self.strings.as_mut_ptr(),
            )
        };
        self.check("fmi2GetString", raw)?;
        for (k, (o, &p)) in out.iter_mut().zip(&self.strings).enumerate() {
            if p.is_null() {
                return Err(self.refused(
                    "fmi2GetString",
                    format!(
                        "the FMU returned a null string for value reference {}",
                        vrs[k]
                    ),
                ));
            }
            o.clear();
            // SAFETY: a NUL-terminated string the FMU keeps valid until its next call.
            o.push_str(&unsafe { CStr::from_ptr(p) }.to_string_lossy());
        }
        Ok(())
    }

    /// `fmi2SetString`.
    pub fn set_string<S: AsRef<str>>(&mut self, vrs: &[u32], values: &[S]) -> Result<(), FmiError> {
        self.lengths("fmi2SetString", vrs.len(), values.len())?;
        let mut owned = Vec::with_capacity(values.len());
        for v in values {
            owned.push(CString::new(v.as_ref()).map_err(|_| {
                self.refused(
                    "fmi2SetString",
                    format!("value {:?} contains a NUL byte", v.as_ref()),
                )
            })?);
        }
        let ptrs: Vec<Fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `ptrs` holds vrs.len() NUL-terminated strings owned by `owned`, alive for the call.
        let raw = unsafe {
            (self.fmu.binding.set_string)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        };
        self.check("fmi2SetString", raw)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        self.fmu.live.fetch_sub(1, Ordering::SeqCst);
        if self.fmu.fatal.load(Ordering::SeqCst) {
            // FMI 2.0.2 section 2.1.3: after fmi2Fatal no function may be called (the
            // instance's memory is leaked deliberately).
            return;
        }
        self.free_saved_states();
        // SAFETY: `component` came from fmi2Instantiate and is freed exactly once.
        unsafe { (self.fmu.binding.free_instance)(self.component) };
    }
}
