//! `master validate`: the archive, the description, the binary and one instantiation of an
//! FMU checked, each check reported as passed or as a problem.

use crate::fmi3::binding::{co_simulation_functions, missing_functions};
use crate::fmu::Fmu;
use crate::instance::InstanceOptions;
use std::path::Path;

/// Result of `master validate`: the problems found, empty when the FMU passed.
#[derive(Debug, Default)]
pub struct Validation {
    /// Checks that passed, in words.
    pub passed: Vec<String>,
    /// Problems, each naming the file and the thing.
    pub problems: Vec<String>,
    /// Accepted, but worth saying (duplicate archive entries with identical contents).
    pub warnings: Vec<String>,
}

/// Validates an FMU: the archive (safe entries, sizes), the description (schema and the
/// standard's rules of its FMI version, Co-Simulation present), the binary (FMI 2.0: loads,
/// exports all 34 functions, reports version "2.0" and platform "default"; FMI 3.0: loads,
/// exports every common and Co-Simulation function, reports a 3.x version) and one
/// instantiation with the GUID or instantiation token.
pub fn validate(path: &Path) -> Validation {
    let mut v = Validation::default();
    let fmu = match Fmu::load(path) {
        Ok(f) => f,
        Err(e) => {
            v.problems.push(e.to_string());
            return v;
        }
    };
    v.passed.push(
        "archive: every entry is a relative path inside the FMU, within the size limits".into(),
    );
    v.warnings.extend(fmu.warnings().iter().cloned());
    if fmu.fmi_version() == "3.0" {
        validate3(&fmu, &mut v);
        return v;
    }
    v.passed.push(
        "modelDescription.xml: well-formed, follows the FMI 2.0 rules, has <CoSimulation>".into(),
    );
    v.passed.push(format!(
        "binaries/{}/{}.so: loads and exports all 34 FMI 2.0 Co-Simulation functions",
        crate::fmu::PLATFORM,
        fmu.model_identifier()
    ));
    let (platform, version) = fmu.platform_and_version();
    if version != "2.0" {
        v.problems.push(format!(
            "{}: fmi2GetVersion() returns {version:?}, expected \"2.0\"",
            path.display()
        ));
    }
    if platform != "default" {
        v.problems.push(format!(
            "{}: fmi2GetTypesPlatform() returns {platform:?}, expected \"default\"",
            path.display()
        ));
    }
    instantiates(
        &fmu,
        &mut v,
        format!(
            "fmi2Instantiate accepts the GUID {} and the resource URI",
            fmu.description().guid
        ),
    );
    v
}

/// The instantiation check of both versions: `accepted` when the FMU instantiates, else
/// the failure as a problem.
fn instantiates(fmu: &Fmu, v: &mut Validation, accepted: String) {
    let options = InstanceOptions {
        logging_on: false,
        print_warnings: false,
    };
    match fmu.instantiate("validate", &options) {
        Ok(_) => v.passed.push(accepted),
        Err(e) => v.problems.push(e.to_string()),
    }
}

/// The FMI 3.0 checks of [`validate`] after a successful import.
fn validate3(fmu: &Fmu, v: &mut Validation) {
    let path = fmu.archive();
    v.passed.push(
        "modelDescription.xml: well-formed, follows the FMI 3.0 rules (dimensions, array start \
         values, causality/variability/initial), has <CoSimulation>, no clocks"
            .into(),
    );
    let binary = format!(
        "binaries/{}/{}.so",
        crate::fmu::PLATFORM3,
        fmu.model_identifier()
    );
    // SAFETY: the same library is already loaded by the import (its initialisers have run).
    match unsafe { missing_functions(&fmu.unpacked().join(&binary)) } {
        Ok(missing) if missing.is_empty() => v.passed.push(format!(
            "{binary}: loads and exports all {} FMI 3.0 common and Co-Simulation functions",
            co_simulation_functions().count()
        )),
        Ok(missing) => v.problems.push(format!(
            "{}: {binary} does not export {} FMI 3.0 function(s) every Co-Simulation FMU must: {}",
            path.display(),
            missing.len(),
            missing.join(", ")
        )),
        Err(e) => v
            .problems
            .push(format!("{}: {binary}: {e}", path.display())),
    }
    let (_, version) = fmu.platform_and_version();
    if !version.starts_with("3.") {
        v.problems.push(format!(
            "{}: fmi3GetVersion() returns {version:?}, expected \"3.0\"",
            path.display()
        ));
    }
    instantiates(
        fmu,
        v,
        format!(
            "fmi3InstantiateCoSimulation accepts the instantiationToken {} and the resource path",
            fmu.description().guid
        ),
    );
}
