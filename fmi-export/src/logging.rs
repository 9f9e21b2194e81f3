//! Messages to the importer through the `fmi2CallbackLogger` (FMI 2.0.2 section 2.1.5) or
//! the `fmi3LogMessageCallback` (FMI 3.0 section 2.3.1).

use crate::abi::{Fmi2CallbackFunctions, Fmi2Status};
use crate::fmi3::abi::{Fmi3InstanceEnvironment, Fmi3LogMessageCallback};
use std::ffi::{c_int, CString};

/// Log categories every unit declares, with their descriptions.
pub const CATEGORIES: [(&str, &str); 5] = [
    (
        "logStatusWarning",
        "Warnings: the computation goes on, but something is off",
    ),
    (
        "logStatusDiscard",
        "Discarded steps: the step was not taken (the model ends the simulation, or cannot complete it)",
    ),
    (
        "logStatusError",
        "Errors: the call failed; the reason and the variable or time are named",
    ),
    (
        "logStatusFatal",
        "Fatal errors: the instance cannot be used any more",
    ),
    (
        "logAll",
        "Everything, including progress messages of the unit",
    ),
];

/// The logger of one instance: the importer's callback, its environment and the instance
/// name, plus the categories switched on by `fmi2SetDebugLogging`.
#[derive(Clone)]
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    /// Debug logging on (all categories, or those in `enabled`).
    pub logging_on: bool,
    /// Categories enabled by name; empty means all.
    pub enabled: Vec<String>,
}

/// Where messages go: the FMI 2.0 callback table or the FMI 3.0 callback and environment.
#[derive(Clone, Copy)]
enum Sink {
    None,
    Fmi2(Fmi2CallbackFunctions),
    Fmi3(Fmi3LogMessageCallback, Fmi3InstanceEnvironment),
}

// SAFETY: the callback table (or the FMI 3.0 callback) is plain function pointers and an
// opaque environment pointer that the importer hands over for use from whichever thread calls
// the instance (FMI 2.0.2 section 2.1.5, FMI 3.0 section 2.3.1); we never dereference the
// environment ourselves.
unsafe impl Send for Logger {}
// SAFETY: shared use only reads the logger: `log` copies the function pointers and passes the
// environment pointer on to the importer's callback, which FMI 2.0.2 section 2.1.5 and FMI 3.0
// section 2.3.1 let any thread that calls the instance invoke; no interior mutability is
// involved.
unsafe impl Sync for Logger {}

impl Logger {
    /// A logger for `instance_name`; `callbacks` may be absent (nothing is reported then).
    pub fn new(
        callbacks: Option<Fmi2CallbackFunctions>,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Self::with_sink(
            callbacks.map_or(Sink::None, Sink::Fmi2),
            instance_name,
            logging_on,
        )
    }

    /// A logger for `instance_name` reporting through the FMI 3.0 `logMessage` callback
    /// with the importer's `instanceEnvironment` (FMI 3.0 section 2.3.1); `callback` may be
    /// absent (nothing is reported then).
    pub fn fmi3(
        callback: Option<Fmi3LogMessageCallback>,
        environment: Fmi3InstanceEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let sink = callback.map_or(Sink::None, |cb| Sink::Fmi3(cb, environment));
        Self::with_sink(sink, instance_name, logging_on)
    }

    fn with_sink(sink: Sink, instance_name: &str, logging_on: bool) -> Self {
        let instance_name = CString::new(instance_name.replace('\0', "?")).unwrap_or_default();
        Logger {
            sink,
            instance_name,
            logging_on,
            enabled: Vec::new(),
        }
    }

    /// The instance name this logger reports under.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    fn category_on(&self, category: &str) -> bool {
        self.logging_on
            && (self.enabled.is_empty()
                || self.enabled.iter().any(|c| c == category || c == "logAll"))
    }

    /// Sends `message` with `status`. Warnings and worse always go out (an importer needs
    /// the reason of a failed call); informational messages only with debug logging on.
    pub fn log(&self, status: Fmi2Status, message: &str) {
        let category = match status {
            Fmi2Status::Warning => "logStatusWarning",
            Fmi2Status::Discard => "logStatusDiscard",
            Fmi2Status::Error => "logStatusError",
            Fmi2Status::Fatal => "logStatusFatal",
            _ => "logAll",
        };
        if status == Fmi2Status::Ok && !self.category_on(category) {
            return;
        }
        let cat = CString::new(category).unwrap_or_default();
        let msg = CString::new(message.replace('\0', "?")).unwrap_or_default();
        match self.sink {
            Sink::None => {}
            Sink::Fmi2(cb) => {
                let Some(logger) = cb.logger else { return };
                // SAFETY: `logger` is the importer's printf-style callback; we pass "%s" as
                // the format and our text as its only argument, so no '%' in the text is
                // interpreted.
                unsafe {
                    logger(
                        cb.component_environment,
                        self.instance_name.as_ptr(),
                        status as c_int,
                        cat.as_ptr(),
                        c"%s".as_ptr(),
                        msg.as_ptr(),
                    );
                }
            }
            Sink::Fmi3(logger, environment) => {
                // SAFETY: `logger` is the importer's `fmi3LogMessageCallback`, callable until
                // the instance is freed (FMI 3.0 section 2.3.1); the message is a plain
                // NUL-terminated string (no format), `fmi3Status` codes equal ours.
                unsafe { logger(environment, status as c_int, cat.as_ptr(), msg.as_ptr()) };
            }
        }
    }

    /// Informational message (only with debug logging on).
    pub fn info(&self, message: &str) {
        self.log(Fmi2Status::Ok, message);
    }

    /// Sends `message` as `fmi2Warning` (category `logStatusWarning`), whether or not debug
    /// logging is on.
    pub fn warn(&self, message: &str) {
        self.log(Fmi2Status::Warning, message);
    }
}
