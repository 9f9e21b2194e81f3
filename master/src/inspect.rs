//! What `master inspect` and `master validate` report about an FMU.

use crate::error::ImportError;
use crate::fmu::Fmu;
use crate::instance::InstanceOptions;
use model_description::VariableKind;
use std::fmt::Write;
use std::path::Path;

/// A human-readable summary of an FMU, in the spirit of `fmpy dump`: model information,
/// Co-Simulation capabilities, default experiment and the variable table.
pub fn describe(fmu: &Fmu) -> String {
    let md = fmu.description();
    let mut s = String::new();
    let (platform, version) = fmu.platform_and_version();
    let _ = writeln!(s, "Model Info\n");
    let _ = writeln!(s, "  FMU             {}", fmu.archive().display());
    let _ = writeln!(
        s,
        "  FMI Version     {} (binary reports {version:?}, platform {platform:?})",
        md.fmi_version
    );
    let _ = writeln!(s, "  Model Name      {}", md.model_name);
    let _ = writeln!(
        s,
        "  Description     {}",
        md.description.as_deref().unwrap_or("")
    );
    let _ = writeln!(s, "  GUID            {}", md.guid);
    let _ = writeln!(
        s,
        "  Generation Tool {}",
        md.generation_tool.as_deref().unwrap_or("")
    );
    let _ = writeln!(
        s,
        "  Author          {}",
        md.author.as_deref().unwrap_or("")
    );
    if let Some(cs) = &md.co_simulation {
        let _ = writeln!(s, "\nCo-Simulation ({})\n", cs.model_identifier);
        let flags = [
            ("needsExecutionTool", cs.needs_execution_tool),
            (
                "canHandleVariableCommunicationStepSize",
                cs.can_handle_variable_communication_step_size,
            ),
            ("canInterpolateInputs", cs.can_interpolate_inputs),
            ("canRunAsynchronuously", cs.can_run_asynchronuously),
            (
                "canBeInstantiatedOnlyOncePerProcess",
                cs.can_be_instantiated_only_once_per_process,
            ),
            (
                "canNotUseMemoryManagementFunctions",
                cs.can_not_use_memory_management_functions,
            ),
            ("canGetAndSetFMUstate", cs.can_get_and_set_fmu_state),
            ("canSerializeFMUstate", cs.can_serialize_fmu_state),
            (
                "providesDirectionalDerivative",
                cs.provides_directional_derivative,
            ),
        ];
        for (name, on) in flags {
            let _ = writeln!(s, "  {name:<40} {on}");
        }
        let _ = writeln!(
            s,
            "  {:<40} {}",
            "maxOutputDerivativeOrder", cs.max_output_derivative_order
        );
    }
    if let Some(de) = &md.default_experiment {
        let f = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_else(|| "-".into());
        let _ = writeln!(
            s,
            "\nDefault Experiment\n\n  start {} s, stop {} s, step {} s, tolerance {}",
            f(de.start_time),
            f(de.stop_time),
            f(de.step_size),
            f(de.tolerance)
        );
    }
    let _ = writeln!(
        s,
        "\nVariables ({} total, {} inputs, {} outputs, {} parameters)\n",
        md.model_variables.len(),
        md.inputs().count(),
        md.outputs().count(),
        md.parameters().count()
    );
    let _ = writeln!(
        s,
        "  {:<28} {:>5} {:<12} {:<11} {:<11} {:>12} {:<8} Description",
        "Name", "VR", "Causality", "Variability", "Type", "Start", "Unit"
    );
    for v in &md.model_variables {
        let start = match &v.kind {
            VariableKind::Real(a) => a.start.map(|x| x.to_string()),
            VariableKind::Integer(a) => a.start.map(|x| x.to_string()),
            VariableKind::Enumeration(a) => a.start.map(|x| x.to_string()),
            VariableKind::Boolean { start, .. } => start.map(|x| x.to_string()),
            VariableKind::String { start, .. } => start.as_ref().map(|x| format!("{x:?}")),
        };
        let _ = writeln!(
            s,
            "  {:<28} {:>5} {:<12} {:<11} {:<11} {:>12} {:<8} {}",
            v.name,
            v.value_reference,
            format!("{:?}", v.causality),
            format!("{:?}", v.variability),
            v.kind.element_name(),
            start.unwrap_or_default(),
            md.effective_unit(v).unwrap_or(""),
            v.description.as_deref().unwrap_or("")
        );
    }
    s
}

/// Result of `master validate`: the problems found, empty when the FMU passed.
#[derive(Debug, Default)]
pub struct Validation {
    /// Checks that passed, in words.
    pub passed: Vec<String>,
    /// Problems, each naming the file and the thing.
    pub problems: Vec<String>,
}

/// Validates an FMU: the archive (safe entries, sizes), the description (schema and the
/// standard's rules, Co-Simulation present), the binary (loads, exports all 34 functions,
/// reports version "2.0" and platform "default") and one instantiation with the GUID.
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
    match fmu.instantiate(
        "validate",
        &InstanceOptions {
            logging_on: false,
            print_warnings: false,
        },
    ) {
        Ok(_) => v.passed.push(format!(
            "fmi2Instantiate accepts the GUID {} and the resource URI",
            fmu.description().guid
        )),
        Err(e) => v.problems.push(e.to_string()),
    }
    v
}

/// Loads an FMU for inspection.
pub fn load(path: &Path) -> Result<Fmu, ImportError> {
    Fmu::load(path)
}
