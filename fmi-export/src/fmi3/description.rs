//! The FMI 3.0 `modelDescription.xml` of a unit (FMI 3.0 section 2.4), written from the same
//! variable table as the 2.0 one: Co-Simulation only, structured names, the variables of
//! the [`Layout`] (arrays with their `<Dimension>`s), `<ModelStructure>` with every output
//! and every initial unknown, and the `instantiationToken` a hash of the description written
//! without it (as the 2.0 GUID, docs/design.md section 2).

use super::layout::{Layout, VariableKind, TYPE_NAMES};
use crate::table::unit_definition;
use crate::{guid_of, UnitInfo, VariableTable};
use model_description::xml_writer::{
    causality_str, initial_str, variability_str, write_unit_definition, Writer,
};
use model_description::{Causality, Initial, ScalarVariable, VariableKind as Kind2};

/// The description and its token: the XML with the token in it, and the token.
pub fn model_description(
    info: &UnitInfo,
    table: &VariableTable,
    layout: &Layout,
) -> (String, String) {
    let token = guid_of(&write(info, table, layout, None));
    (write(info, table, layout, Some(&token)), token)
}

/// The `start` attribute of a Float64, Int32 or Boolean scalar (None when it has none).
fn start_text(v: &ScalarVariable) -> Option<String> {
    match &v.kind {
        Kind2::Real(a) => a.start.map(model_description::xml_writer::format_double),
        Kind2::Integer(a) => a.start.map(|s| s.to_string()),
        Kind2::Enumeration(a) => a.start.map(|s| s.to_string()),
        Kind2::Boolean { start, .. } => start.map(|s| s.to_string()),
        Kind2::String { .. } => None,
    }
}

fn write(info: &UnitInfo, table: &VariableTable, layout: &Layout, token: Option<&str>) -> String {
    let mut w = Writer::new(4096 + 400 * layout.variables().len());
    let mut root = w.open("fmiModelDescription");
    root.str("fmiVersion", "3.0")
        .str("modelName", &info.model_name);
    if let Some(t) = token {
        root.str("instantiationToken", t);
    }
    root.str("description", &info.description)
        .str("author", &info.author)
        .str("version", &info.version)
        .str("license", "MIT OR Apache-2.0")
        .str(
            "generationTool",
            &format!("gust-uq fmi-export {}", env!("CARGO_PKG_VERSION")),
        )
        .str("variableNamingConvention", "structured")
        .start();
    w.open("CoSimulation")
        .str("modelIdentifier", &info.model_identifier)
        .flag("canHandleVariableCommunicationStepSize", !info.fixed_step)
        .flag("canGetAndSetFMUState", info.can_save_state)
        .flag("canSerializeFMUState", info.can_save_state)
        .empty();
    if !table.units().is_empty() {
        w.open("UnitDefinitions").start();
        for u in table.units() {
            write_unit_definition(&mut w, &unit_definition(u));
        }
        w.close("UnitDefinitions");
    }
    w.open("LogCategories").start();
    for (name, description) in crate::logging::CATEGORIES {
        w.open("Category")
            .str("name", name)
            .str("description", description)
            .empty();
    }
    w.close("LogCategories");
    if let Some((start, stop, step)) = info.default_experiment {
        w.open("DefaultExperiment")
            .f64("startTime", start)
            .f64("stopTime", stop)
            .f64("stepSize", step)
            .empty();
    }
    w.open("ModelVariables").start();
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for v in layout.variables() {
        let vr = v.value_reference;
        let VariableKind::Store {
            slot,
            first,
            dims,
            description,
        } = &v.kind
        else {
            w.open("Float64")
                .str("name", &v.name)
                .u32("valueReference", vr)
                .str("description", "Simulation time")
                .str("causality", "independent")
                .str("variability", "continuous")
                .empty();
            continue;
        };
        let Some(head) = layout.first_scalar(table, v) else {
            continue;
        };
        if head.causality == Causality::Output {
            outputs.push(vr);
        }
        if matches!(head.causality, Causality::CalculatedParameter)
            || (head.causality == Causality::Output
                && matches!(
                    head.effective_initial(),
                    Some(Initial::Approx | Initial::Calculated)
                ))
        {
            initial_unknowns.push(vr);
        }
        let elements: Vec<&ScalarVariable> = (0..v.len() as u32)
            .filter_map(|e| table.lookup(*slot, first + e))
            .collect();
        let mut t = w.open(TYPE_NAMES[*slot]);
        t.str("name", &v.name).u32("valueReference", vr);
        t.opt_str("description", description);
        t.str("causality", causality_str(head.causality))
            .str("variability", variability_str(head.variability));
        if let Some(i) = head.initial {
            t.str("initial", initial_str(i));
        }
        if let Kind2::Real(a) = &head.kind {
            t.opt_str("unit", &a.unit)
                .opt_f64("min", a.min)
                .opt_f64("max", a.max);
        }
        let starts: Option<Vec<String>> = elements.iter().map(|e| start_text(e)).collect();
        if let Some(s) = starts.filter(|s| !s.is_empty()) {
            t.str("start", &s.join(" "));
        }
        let string_starts: Vec<&str> = elements
            .iter()
            .filter_map(|e| match &e.kind {
                Kind2::String { start, .. } => start.as_deref(),
                _ => None,
            })
            .collect();
        if dims.is_empty() && string_starts.is_empty() {
            t.empty();
            continue;
        }
        t.start();
        for d in dims {
            w.open("Dimension").u32("start", *d as u32).empty();
        }
        for s in string_starts {
            w.open("Start").str("value", s).empty();
        }
        w.close(TYPE_NAMES[*slot]);
    }
    w.close("ModelVariables");
    if outputs.is_empty() && initial_unknowns.is_empty() {
        w.open("ModelStructure").empty();
    } else {
        w.open("ModelStructure").start();
        for vr in outputs {
            w.open("Output").u32("valueReference", vr).empty();
        }
        for vr in initial_unknowns {
            w.open("InitialUnknown").u32("valueReference", vr).empty();
        }
        w.close("ModelStructure");
    }
    w.close("fmiModelDescription");
    w.finish()
}
