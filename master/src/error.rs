//! Typed errors of the master. Each names the file, and where it applies the component, the
//! variable, the FMI function and the simulation time.

use crate::archive::ArchiveError;
use std::path::PathBuf;

/// Why an FMU could not be imported.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The archive itself was refused (unsafe entry, too large, not a zip, I/O).
    #[error(transparent)]
    Archive(#[from] ArchiveError),
    /// Creating the extraction folder failed.
    #[error("{fmu}: cannot create a temporary folder to unpack it: {source}")]
    TempDir {
        /// The `.fmu` archive being imported.
        fmu: PathBuf,
        /// The I/O error of creating the folder.
        source: std::io::Error,
    },
    /// A file the standard requires is not in the archive.
    #[error("{fmu}: the archive has no `{entry}`{hint}")]
    MissingEntry {
        /// The `.fmu` archive being imported.
        fmu: PathBuf,
        /// Path of the missing entry inside the archive, e.g. `binaries/linux64/x.so`.
        entry: String,
        /// What the archive holds instead (starts with a space), or empty.
        hint: String,
    },
    /// `modelDescription.xml` cannot be read.
    #[error("{fmu}: modelDescription.xml: {why}")]
    Description {
        /// The `.fmu` archive being imported.
        fmu: PathBuf,
        /// The read or parse error, with its position where known.
        why: String,
    },
    /// `modelDescription.xml` breaks rules of the standard.
    #[error("{fmu}: modelDescription.xml breaks {} rule(s) of FMI {version}: {}", .violations.len(), .violations.join("; "))]
    Rules {
        /// The `.fmu` archive being imported.
        fmu: PathBuf,
        /// The FMI version whose rules were checked ("2.0" or "3.0").
        version: &'static str,
        /// One text per broken rule, naming the element or variable.
        violations: Vec<String>,
    },
    /// The FMU offers no Co-Simulation interface.
    #[error("{fmu}: modelDescription.xml has no <CoSimulation> element: this master runs Co-Simulation FMUs only")]
    NotCoSimulation {
        /// The `.fmu` archive being imported.
        fmu: PathBuf,
    },
    /// The FMU needs a feature of FMI 3.0 this master does not implement (clocks, event
    /// mode, scheduled execution).
    #[error("{fmu}: {why}")]
    Unsupported {
        /// The `.fmu` archive being imported.
        fmu: PathBuf,
        /// The feature, named, and where the FMU uses it.
        why: String,
    },
    /// The shared object could not be loaded.
    #[error("{fmu}: cannot load `{binary}`: {why}")]
    Load {
        /// The `.fmu` archive being imported.
        fmu: PathBuf,
        /// The shared object's path inside the archive (`binaries/<platform>/<id>.so`).
        binary: String,
        /// The dynamic loader's message.
        why: String,
    },
    /// The shared object lacks required FMI functions.
    #[error("{fmu}: `{binary}` does not export {} required FMI {version} function(s): {}", .symbols.len(), .symbols.join(", "))]
    MissingSymbols {
        /// The `.fmu` archive being imported.
        fmu: PathBuf,
        /// The FMI version of the FMU ("2.0" or "3.0").
        version: &'static str,
        /// The shared object's path inside the archive (`binaries/<platform>/<id>.so`).
        binary: String,
        /// The required `fmi2*` functions it does not export.
        symbols: Vec<String>,
    },
}

/// A failed call into an FMU: which instance, which function, at what time, what it said.
#[derive(Debug, Clone, thiserror::Error)]
pub enum FmiError {
    /// A function returned `fmi2Discard`, `fmi2Error`, `fmi2Fatal` (or `fmi2Pending`, which a
    /// synchronous master cannot use).
    #[error("component `{instance}` ({fmu}): {function} returned {} at t = {time} s{}", status_name(.function, *.status), quote(.messages))]
    Call {
        /// The component's instance name.
        instance: String,
        /// The `.fmu` archive the component was imported from.
        fmu: PathBuf,
        /// The FMI function called, e.g. `fmi2DoStep`.
        function: &'static str,
        /// The status it returned (FMI 2.0.2 section 2.1.3).
        status: fmi_export::abi::Fmi2Status,
        /// The instance's current communication point \[s\].
        time: f64,
        /// The last messages the FMU logged for this instance, oldest first.
        messages: Vec<String>,
    },
    /// `fmi2DoStep` returned `fmi2Discard` without asking to end the simulation.
    #[error("component `{instance}` ({fmu}): fmi2DoStep returned fmi2Discard at t = {time} s and fmi2GetBooleanStatus(fmi2Terminated) is {terminated}: the FMU neither completed the step nor ends the run (this master does not retry steps){}", quote(.messages))]
    Discarded {
        /// The component's instance name.
        instance: String,
        /// The `.fmu` archive the component was imported from.
        fmu: PathBuf,
        /// Start of the discarded step \[s\].
        time: f64,
        /// What `fmi2GetBooleanStatus(fmi2Terminated)` answered (`false`, or why it failed).
        terminated: String,
        /// The last messages the FMU logged for this instance, oldest first.
        messages: Vec<String>,
    },
    /// `fmi2DoStep` returned `fmi2Pending`: the FMU steps asynchronously.
    #[error("component `{instance}` ({fmu}): fmi2DoStep returned fmi2Pending at t = {time} s: asynchronous steps (canRunAsynchronuously) are not supported by this master")]
    Pending {
        /// The component's instance name.
        instance: String,
        /// The `.fmu` archive the component was imported from.
        fmu: PathBuf,
        /// Start of the step \[s\].
        time: f64,
    },
    /// `fmi2Instantiate` returned null.
    #[error("component `{instance}` ({fmu}): {function} failed ({} {guid}){}", if .function.starts_with("fmi3") { "instantiationToken" } else { "GUID" }, quote(.messages))]
    Instantiate {
        /// The function that returned null (`fmi2Instantiate`, `fmi3InstantiateCoSimulation`).
        function: &'static str,
        /// The instance name asked for.
        instance: String,
        /// The `.fmu` archive the component is imported from.
        fmu: PathBuf,
        /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) passed, from the FMU's model
        /// description.
        guid: String,
        /// The last messages the FMU logged during the call, oldest first.
        messages: Vec<String>,
    },
    /// The master refused to make a call (bad argument, a previous fatal error, ...).
    #[error("component `{instance}` ({fmu}): {function}: {why}")]
    Refused {
        /// The component's instance name.
        instance: String,
        /// The `.fmu` archive the component was imported from.
        fmu: PathBuf,
        /// The FMI function the master did not call.
        function: &'static str,
        /// Why the call was refused.
        why: String,
    },
}

/// The standard's name of `status` in the FMI version of `function` (`fmi3Error` for an
/// `fmi3*` function; the codes are the same numbers in both versions).
fn status_name(function: &str, status: fmi_export::abi::Fmi2Status) -> String {
    let name = status.name();
    if function.starts_with("fmi3") {
        name.replacen("fmi2", "fmi3", 1)
    } else {
        name.to_string()
    }
}

fn quote(messages: &[String]) -> String {
    if messages.is_empty() {
        " (the FMU logged nothing)".to_string()
    } else {
        format!(
            "; the FMU logged: {}",
            messages
                .iter()
                .map(|m| format!("\"{m}\""))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

/// Why a binary could not be bound (FMI 2.0 or 3.0, [`crate::fmi2::binding`] and
/// [`crate::fmi3::binding`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BindError {
    /// `dlopen` failed (wrong architecture, missing dependency, not a shared object...).
    #[error("cannot be loaded: {0}")]
    Load(String),
    /// These required functions are not exported.
    #[error("does not export {}", .0.join(", "))]
    Missing(Vec<String>),
}
