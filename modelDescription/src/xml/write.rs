//! Writing `modelDescription.xml`: UTF-8, two-space indentation, elements in the order of
//! the FMI 2.0 schema, attribute names as the standard spells them. Optional attributes
//! are written only when set, boolean flags only when true, reals in their shortest
//! round-trip form. One pass, linear in the output.

use crate::model::*;
use crate::structure::{DependencyKind, Unknown};
use crate::variable::*;
use crate::xml::writer::{
    causality_str, initial_str, variability_str, write_unit_definition as unit_definition, Tag,
    Writer,
};

/// Writes a complete model description.
pub(crate) fn write(md: &ModelDescription) -> String {
    let mut w = Writer::new(256 + 320 * md.model_variables.len());
    let mut root = w.open("fmiModelDescription");
    root.str("fmiVersion", &md.fmi_version)
        .str("modelName", &md.model_name)
        .str("guid", &md.guid)
        .opt_str("description", &md.description)
        .opt_str("author", &md.author)
        .opt_str("version", &md.version)
        .opt_str("copyright", &md.copyright)
        .opt_str("license", &md.license)
        .opt_str("generationTool", &md.generation_tool)
        .opt_str("generationDateAndTime", &md.generation_date_and_time);
    if let Some(c) = md.variable_naming_convention {
        root.str("variableNamingConvention", naming_convention_str(c));
    }
    root.opt_u32("numberOfEventIndicators", md.number_of_event_indicators);
    root.start();

    if let Some(me) = &md.model_exchange {
        let mut t = w.open("ModelExchange");
        t.str("modelIdentifier", &me.model_identifier)
            .flag("needsExecutionTool", me.needs_execution_tool)
            .flag(
                "completedIntegratorStepNotNeeded",
                me.completed_integrator_step_not_needed,
            )
            .flag(
                "canBeInstantiatedOnlyOncePerProcess",
                me.can_be_instantiated_only_once_per_process,
            )
            .flag(
                "canNotUseMemoryManagementFunctions",
                me.can_not_use_memory_management_functions,
            )
            .flag("canGetAndSetFMUstate", me.can_get_and_set_fmu_state)
            .flag("canSerializeFMUstate", me.can_serialize_fmu_state)
            .flag(
                "providesDirectionalDerivative",
                me.provides_directional_derivative,
            );
        source_files(t, "ModelExchange", &me.source_files);
    }
    if let Some(cs) = &md.co_simulation {
        let mut t = w.open("CoSimulation");
        t.str("modelIdentifier", &cs.model_identifier)
            .flag("needsExecutionTool", cs.needs_execution_tool)
            .flag(
                "canHandleVariableCommunicationStepSize",
                cs.can_handle_variable_communication_step_size,
            )
            .flag("canInterpolateInputs", cs.can_interpolate_inputs);
        if cs.max_output_derivative_order != 0 {
            t.u32("maxOutputDerivativeOrder", cs.max_output_derivative_order);
        }
        t.flag("canRunAsynchronuously", cs.can_run_asynchronuously)
            .flag(
                "canBeInstantiatedOnlyOncePerProcess",
                cs.can_be_instantiated_only_once_per_process,
            )
            .flag(
                "canNotUseMemoryManagementFunctions",
                cs.can_not_use_memory_management_functions,
            )
            .flag("canGetAndSetFMUstate", cs.can_get_and_set_fmu_state)
            .flag("canSerializeFMUstate", cs.can_serialize_fmu_state)
            .flag(
                "providesDirectionalDerivative",
                cs.provides_directional_derivative,
            );
        source_files(t, "CoSimulation", &cs.source_files);
    }

    if !md.unit_definitions.is_empty() {
        w.open("UnitDefinitions").start();
        for unit in &md.unit_definitions {
            unit_definition(&mut w, unit);
        }
        w.close("UnitDefinitions");
    }
    if !md.type_definitions.is_empty() {
        w.open("TypeDefinitions").start();
        for t in &md.type_definitions {
            simple_type(&mut w, t);
        }
        w.close("TypeDefinitions");
    }
    if !md.log_categories.is_empty() {
        w.open("LogCategories").start();
        for c in &md.log_categories {
            w.open("Category")
                .str("name", &c.name)
                .opt_str("description", &c.description)
                .empty();
        }
        w.close("LogCategories");
    }
    if let Some(d) = &md.default_experiment {
        w.open("DefaultExperiment")
            .opt_f64("startTime", d.start_time)
            .opt_f64("stopTime", d.stop_time)
            .opt_f64("tolerance", d.tolerance)
            .opt_f64("stepSize", d.step_size)
            .empty();
    }

    if md.model_variables.is_empty() {
        w.open("ModelVariables").empty();
    } else {
        w.open("ModelVariables").start();
        for (i, v) in md.model_variables.iter().enumerate() {
            w.comment(&format!("Index {}", i + 1));
            scalar_variable(&mut w, v);
        }
        w.close("ModelVariables");
    }

    let ms = &md.model_structure;
    if ms.outputs.is_empty() && ms.derivatives.is_empty() && ms.initial_unknowns.is_empty() {
        w.open("ModelStructure").empty();
    } else {
        w.open("ModelStructure").start();
        for (name, list) in [
            ("Outputs", &ms.outputs),
            ("Derivatives", &ms.derivatives),
            ("InitialUnknowns", &ms.initial_unknowns),
        ] {
            if !list.is_empty() {
                w.open(name).start();
                for u in list {
                    unknown(&mut w, u);
                }
                w.close(name);
            }
        }
        w.close("ModelStructure");
    }
    w.close("fmiModelDescription");
    w.finish()
}

fn source_files(mut tag: Tag<'_>, name: &'static str, files: &[String]) {
    if files.is_empty() {
        tag.empty();
        return;
    }
    tag.start();
    let w = tag.writer();
    w.open("SourceFiles").start();
    for f in files {
        w.open("File").str("name", f).empty();
    }
    w.close("SourceFiles");
    w.close(name);
}

fn simple_type(w: &mut Writer, t: &SimpleType) {
    w.open("SimpleType")
        .str("name", &t.name)
        .opt_str("description", &t.description)
        .start();
    match &t.kind {
        SimpleTypeKind::Real {
            quantity,
            unit,
            display_unit,
            relative_quantity,
            min,
            max,
            nominal,
            unbounded,
        } => {
            w.open("Real")
                .opt_str("quantity", quantity)
                .opt_str("unit", unit)
                .opt_str("displayUnit", display_unit)
                .flag("relativeQuantity", *relative_quantity)
                .opt_f64("min", *min)
                .opt_f64("max", *max)
                .opt_f64("nominal", *nominal)
                .flag("unbounded", *unbounded)
                .empty();
        }
        SimpleTypeKind::Integer { quantity, min, max } => {
            w.open("Integer")
                .opt_str("quantity", quantity)
                .opt_i32("min", *min)
                .opt_i32("max", *max)
                .empty();
        }
        SimpleTypeKind::Boolean => w.open("Boolean").empty(),
        SimpleTypeKind::String => w.open("String").empty(),
        SimpleTypeKind::Enumeration { quantity, items } => {
            w.open("Enumeration").opt_str("quantity", quantity).start();
            for item in items {
                w.open("Item")
                    .str("name", &item.name)
                    .i32("value", item.value)
                    .opt_str("description", &item.description)
                    .empty();
            }
            w.close("Enumeration");
        }
    }
    w.close("SimpleType");
}

fn scalar_variable(w: &mut Writer, v: &ScalarVariable) {
    let mut t = w.open("ScalarVariable");
    t.str("name", &v.name)
        .u32("valueReference", v.value_reference)
        .opt_str("description", &v.description)
        .str("causality", causality_str(v.causality))
        .str("variability", variability_str(v.variability));
    if let Some(i) = v.initial {
        t.str("initial", initial_str(i));
    }
    if let Some(b) = v.can_handle_multiple_set_per_time_instant {
        t.bool("canHandleMultipleSetPerTimeInstant", b);
    }
    t.start();
    match &v.kind {
        VariableKind::Real(a) => {
            w.open("Real")
                .opt_str("declaredType", &a.declared_type)
                .opt_str("quantity", &a.quantity)
                .opt_str("unit", &a.unit)
                .opt_str("displayUnit", &a.display_unit)
                .flag("relativeQuantity", a.relative_quantity)
                .opt_f64("min", a.min)
                .opt_f64("max", a.max)
                .opt_f64("nominal", a.nominal)
                .flag("unbounded", a.unbounded)
                .opt_f64("start", a.start)
                .opt_u32("derivative", a.derivative)
                .flag("reinit", a.reinit)
                .empty();
        }
        VariableKind::Integer(a) => {
            w.open("Integer")
                .opt_str("declaredType", &a.declared_type)
                .opt_str("quantity", &a.quantity)
                .opt_i32("min", a.min)
                .opt_i32("max", a.max)
                .opt_i32("start", a.start)
                .empty();
        }
        VariableKind::Boolean {
            declared_type,
            start,
        } => {
            let mut t = w.open("Boolean");
            t.opt_str("declaredType", declared_type);
            if let Some(s) = start {
                t.bool("start", *s);
            }
            t.empty();
        }
        VariableKind::String {
            declared_type,
            start,
        } => {
            w.open("String")
                .opt_str("declaredType", declared_type)
                .opt_str("start", start)
                .empty();
        }
        VariableKind::Enumeration(a) => {
            w.open("Enumeration")
                .str("declaredType", &a.declared_type)
                .opt_str("quantity", &a.quantity)
                .opt_i32("min", a.min)
                .opt_i32("max", a.max)
                .opt_i32("start", a.start)
                .empty();
        }
    }
    w.close("ScalarVariable");
}

fn unknown(w: &mut Writer, u: &Unknown) {
    let mut t = w.open("Unknown");
    t.u32("index", u.index);
    if let Some(deps) = &u.dependencies {
        let list: Vec<String> = deps.iter().map(u32::to_string).collect();
        t.str("dependencies", &list.join(" "));
    }
    if let Some(kinds) = &u.dependencies_kind {
        let list: Vec<&str> = kinds.iter().map(|&k| dependency_kind_str(k)).collect();
        t.str("dependenciesKind", &list.join(" "));
    }
    t.empty();
}

fn naming_convention_str(c: NamingConvention) -> &'static str {
    match c {
        NamingConvention::Flat => "flat",
        NamingConvention::Structured => "structured",
    }
}

fn dependency_kind_str(k: DependencyKind) -> &'static str {
    match k {
        DependencyKind::Dependent => "dependent",
        DependencyKind::Constant => "constant",
        DependencyKind::Fixed => "fixed",
        DependencyKind::Tunable => "tunable",
        DependencyKind::Discrete => "discrete",
    }
}
