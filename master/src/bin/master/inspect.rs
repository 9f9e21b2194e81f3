//! What `master inspect` shows of an FMU: the summary of its description (model
//! information, Co-Simulation capabilities, default experiment, the variable table), the
//! import's warnings and the rules a refused description breaks. The formatting lives here,
//! in the binary; the library gives the facts ([`master::Fmu`], [`master::fmu::read_text`]).

use master::archive::{self, ExtractLimits};
use master::arrays;
use master::error::ImportError;
use master::fmi3::view::View;
use master::fmu::Fmu;
use master::hex::hex;
use model_description::fmi3::{ModelDescription3, Start3};
use model_description::xml_writer::{causality_str, variability_str};
use model_description::{DefaultExperiment, ModelDescription, VariableKind};
use std::fmt::Write;
use std::path::Path;

/// Where a summary's facts come from: the archive, and what the loaded binary reports
/// (`None` when the binary was not loaded, as for a description that breaks the rules).
struct Source<'a> {
    archive: &'a Path,
    /// `(platform, version)` as the binary reports them.
    binary: Option<(String, String)>,
}

/// What `master inspect` shows: the summary, the warnings of the import and, for an FMU
/// whose description breaks rules of the standard, one problem per broken rule (the summary
/// then comes from the description alone; the binary is not loaded).
#[derive(Debug, Default)]
pub struct Inspection {
    /// The summary of [`describe`].
    pub summary: String,
    /// Accepted, but worth saying (duplicate archive entries with identical contents).
    pub warnings: Vec<String>,
    /// The broken rules, each naming the archive and the variable or element.
    pub problems: Vec<String>,
}

/// Inspects the FMU at `path`: as [`describe`] after a successful import; when the import
/// refuses the description for breaking rules of the standard, the summary of the
/// description as written and the broken rules as problems. Other import errors (not an
/// archive, unreadable XML, a missing binary) are returned as they are.
pub fn inspect(path: &Path) -> Result<Inspection, ImportError> {
    match Fmu::load(path) {
        Ok(fmu) => Ok(Inspection {
            summary: describe(&fmu),
            warnings: fmu.warnings().to_vec(),
            problems: Vec::new(),
        }),
        Err(ImportError::Rules {
            fmu,
            version,
            violations,
        }) => {
            let (summary, warnings) = describe_unchecked(path)?;
            let problems = violations
                .iter()
                .map(|v| {
                    format!(
                        "{}: modelDescription.xml breaks a rule of FMI {version}: {v}",
                        fmu.display()
                    )
                })
                .collect();
            Ok(Inspection {
                summary,
                warnings,
                problems,
            })
        }
        Err(e) => Err(e),
    }
}

/// The summary of an FMU's description as written, without checking it against the rules
/// nor loading the binary; with the archive's warnings.
fn describe_unchecked(path: &Path) -> Result<(String, Vec<String>), ImportError> {
    let dir = tempfile::Builder::new()
        .prefix("gust-fmu-")
        .tempdir()
        .map_err(|source| ImportError::TempDir {
            fmu: path.into(),
            source,
        })?;
    let warnings =
        archive::extract_reporting(path, dir.path(), &ExtractLimits::default())?.warnings;
    let xml = master::fmu::read_text(path, dir.path())?;
    let unreadable = |why: String| ImportError::Description {
        fmu: path.into(),
        why,
    };
    let version =
        model_description::sniff_fmi_version(&xml).map_err(|e| unreadable(e.to_string()))?;
    let src = Source {
        archive: path,
        binary: None,
    };
    let summary = if version.starts_with("3.") {
        let md3 = ModelDescription3::from_xml(&xml).map_err(|e| unreadable(e.to_string()))?;
        let scalars = View::new(md3.clone())
            .ok()
            .map(|(view, _)| view.model_variables.len());
        describe3(&src, &md3, scalars)
    } else {
        let md = ModelDescription::from_xml(&xml).map_err(|e| unreadable(e.to_string()))?;
        describe2(&src, &md)
    };
    Ok((summary, warnings))
}

/// A human-readable summary of an FMU, in the spirit of `fmpy dump`: model information,
/// Co-Simulation capabilities, default experiment and the variable table.
pub fn describe(fmu: &Fmu) -> String {
    let src = Source {
        archive: fmu.archive(),
        binary: Some(fmu.platform_and_version()),
    };
    match fmu.description3() {
        Some(md3) => describe3(&src, md3, Some(fmu.description().model_variables.len())),
        None => describe2(&src, fmu.description()),
    }
}

/// The FMI 2.0 summary of [`describe`].
fn describe2(src: &Source<'_>, md: &ModelDescription) -> String {
    let mut s = String::new();
    info(
        &mut s,
        src,
        &md.fmi_version,
        &[
            ("Model Name", md.model_name.clone()),
            ("Description", md.description.clone().unwrap_or_default()),
            ("GUID", md.guid.clone()),
            (
                "Generation Tool",
                md.generation_tool.clone().unwrap_or_default(),
            ),
            ("Author", md.author.clone().unwrap_or_default()),
        ],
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
        experiment(&mut s, de);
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
            causality_str(v.causality),
            variability_str(v.variability),
            v.kind.element_name(),
            start.unwrap_or_default(),
            md.effective_unit(v).unwrap_or(""),
            v.description.as_deref().unwrap_or("")
        );
    }
    s
}

/// The "Model Info" block: the archive, the FMI version (with what the binary reports) and
/// `rows`, keys aligned.
fn info(s: &mut String, src: &Source<'_>, fmi_version: &str, rows: &[(&str, String)]) {
    let w = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0).max(11) + 1;
    let _ = writeln!(s, "Model Info\n");
    let _ = writeln!(s, "  {:<w$}{}", "FMU", src.archive.display());
    let binary = match &src.binary {
        Some((platform, version)) => format!("binary reports {version:?}, platform {platform:?}"),
        None => "binary not loaded: the description breaks the rules".into(),
    };
    let _ = writeln!(s, "  {:<w$}{fmi_version} ({binary})", "FMI Version");
    for (k, v) in rows {
        let _ = writeln!(s, "  {k:<w$}{v}");
    }
}

/// The "Default Experiment" block.
fn experiment(s: &mut String, de: &DefaultExperiment) {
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

/// The FMI 3.0 summary: model information, Co-Simulation capabilities, default experiment
/// and the variable table with each variable's type, shape and start values.
/// `scalars`: how many scalar variables the master sees (`None` when the description's
/// scalar view cannot be built).
fn describe3(src: &Source<'_>, md: &ModelDescription3, scalars: Option<usize>) -> String {
    let mut s = String::new();
    info(
        &mut s,
        src,
        &md.fmi_version,
        &[
            ("Model Name", md.model_name.clone()),
            ("Description", md.description.clone().unwrap_or_default()),
            ("instantiationToken", md.instantiation_token.clone()),
            (
                "Generation Tool",
                md.generation_tool.clone().unwrap_or_default(),
            ),
        ],
    );
    if let Some(cs) = &md.co_simulation {
        let _ = writeln!(s, "\nCo-Simulation ({})\n", cs.common.model_identifier);
        let flags = [
            ("needsExecutionTool", cs.common.needs_execution_tool),
            (
                "canBeInstantiatedOnlyOncePerProcess",
                cs.common.can_be_instantiated_only_once_per_process,
            ),
            ("canGetAndSetFMUState", cs.common.can_get_and_set_fmu_state),
            ("canSerializeFMUState", cs.common.can_serialize_fmu_state),
            (
                "canHandleVariableCommunicationStepSize",
                cs.can_handle_variable_communication_step_size,
            ),
            (
                "providesIntermediateUpdate",
                cs.provides_intermediate_update,
            ),
            (
                "mightReturnEarlyFromDoStep",
                cs.might_return_early_from_do_step,
            ),
            ("hasEventMode", cs.has_event_mode),
        ];
        for (name, on) in flags {
            let _ = writeln!(s, "  {name:<40} {on}");
        }
        if let Some(h) = cs.fixed_internal_step_size {
            let _ = writeln!(s, "  {:<40} {h} s", "fixedInternalStepSize");
        }
    }
    if let Some(de) = &md.default_experiment {
        experiment(&mut s, de);
    }
    let arrays = md.model_variables.iter().filter(|v| v.is_array()).count();
    let _ = writeln!(
        s,
        "\nVariables ({} total, {arrays} arrays; the master sees {} scalars)\n",
        md.model_variables.len(),
        scalars.map_or_else(|| "?".to_string(), |n| n.to_string())
    );
    let _ = writeln!(
        s,
        "  {:<28} {:>5} {:<20} {:<11} {:<11} {:<9} {:>12} {:<8} Description",
        "Name", "VR", "Causality", "Variability", "Type", "Shape", "Start", "Unit"
    );
    for v in &md.model_variables {
        let shape = md
            .shape(v)
            .map(|d| arrays::shape_text(&d))
            .unwrap_or_else(|| "?".into());
        let start = v.start.as_ref().map(start_text).unwrap_or_default();
        let _ = writeln!(
            s,
            "  {:<28} {:>5} {:<20} {:<11} {:<11} {:<9} {:>12} {:<8} {}",
            v.name,
            v.value_reference,
            v.causality.as_str(),
            variability_str(v.effective_variability()),
            v.ty.element_name(),
            shape,
            start,
            md.effective_unit(v).unwrap_or(""),
            v.description.as_deref().unwrap_or("")
        );
    }
    s
}

/// Start values as text: the first three and how many in all.
fn start_text(s: &Start3) -> String {
    let items: Vec<String> = match s {
        Start3::Float(v) => v.iter().map(f64::to_string).collect(),
        Start3::Integer(v) => v.iter().map(i128::to_string).collect(),
        Start3::Boolean(v) => v.iter().map(bool::to_string).collect(),
        Start3::String(v) => v.iter().map(|x| format!("{x:?}")).collect(),
        Start3::Binary(v) => v.iter().map(|b| format!("0x{}", hex(b))).collect(),
    };
    if items.len() > 3 {
        format!("{} ... ({})", items[..3].join(" "), items.len())
    } else {
        items.join(" ")
    }
}
