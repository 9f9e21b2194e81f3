//! Rules on the root attributes, the interface elements, the default experiment and the
//! unit, type and log-category definitions (FMI 2.0.4 sections 2.2.1 to 2.2.5).

use std::collections::{HashMap, HashSet};

use super::{Report, Rule};
use crate::model::{DefaultExperiment, ModelDescription, SimpleTypeKind};

pub(super) fn check(md: &ModelDescription, r: &mut Report) {
    if md.fmi_version != "2.0" {
        r.general(
            Rule::FmiVersion,
            format!("fmiVersion is {:?}, expected \"2.0\"", md.fmi_version),
        );
    }
    if md.model_name.trim().is_empty() {
        r.general(Rule::Header, "modelName is empty");
    }
    if md.guid.trim().is_empty() {
        r.general(Rule::Header, "guid is empty");
    }
    if md.model_exchange.is_none() && md.co_simulation.is_none() {
        r.general(
            Rule::MissingInterface,
            "neither <ModelExchange> nor <CoSimulation> is present",
        );
    }
    let identifiers = [
        (
            "ModelExchange",
            md.model_exchange
                .as_ref()
                .map(|m| m.model_identifier.as_str()),
        ),
        (
            "CoSimulation",
            md.co_simulation
                .as_ref()
                .map(|c| c.model_identifier.as_str()),
        ),
    ];
    for (element, id) in identifiers {
        if let Some(id) = id {
            if !is_c_identifier(id) {
                r.general(
                    Rule::ModelIdentifier,
                    format!("<{element}> modelIdentifier {id:?} is not a C identifier (letters, digits, '_', not starting with a digit)"),
                );
            }
        }
    }
    default_experiment(md, r);
    definitions(md, r);
}

/// Whether `s` is a C identifier: letters, digits and `_`, not starting with a digit.
pub(crate) fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c == '_' || c.is_ascii_alphabetic())
        && chars.all(|c| c == '_' || c.is_ascii_alphanumeric())
}

fn default_experiment(md: &ModelDescription, r: &mut Report) {
    if let Some(d) = &md.default_experiment {
        for problem in default_experiment_problems(d) {
            r.general(Rule::DefaultExperiment, problem);
        }
    }
}

/// What is wrong with a `DefaultExperiment` (the same rules in FMI 2.0 section 2.2.5 and
/// FMI 3.0 section 2.4.5): non-finite values, startTime not below stopTime, a tolerance or
/// stepSize that is not positive.
pub(crate) fn default_experiment_problems(d: &DefaultExperiment) -> Vec<String> {
    let mut problems = Vec::new();
    for (name, value) in [
        ("startTime", d.start_time),
        ("stopTime", d.stop_time),
        ("tolerance", d.tolerance),
        ("stepSize", d.step_size),
    ] {
        if value.is_some_and(|v| !v.is_finite()) {
            problems.push(format!("DefaultExperiment {name} is not finite"));
        }
    }
    if let (Some(start), Some(stop)) = (d.start_time, d.stop_time) {
        if start >= stop {
            problems.push(format!(
                "DefaultExperiment startTime {start:?} is not below stopTime {stop:?}"
            ));
        }
    }
    if let Some(tol) = d.tolerance.filter(|t| *t <= 0.0) {
        problems.push(format!(
            "DefaultExperiment tolerance {tol:?} is not positive"
        ));
    }
    if let Some(step) = d.step_size.filter(|s| *s <= 0.0) {
        problems.push(format!(
            "DefaultExperiment stepSize {step:?} is not positive"
        ));
    }
    problems
}

fn definitions(md: &ModelDescription, r: &mut Report) {
    let mut units = HashSet::new();
    for u in &md.unit_definitions {
        if !units.insert(u.name.as_str()) {
            r.general(
                Rule::DuplicateDefinition,
                format!("unit {:?} is defined more than once", u.name),
            );
        }
        let mut displays = HashSet::new();
        for d in &u.display_units {
            if !displays.insert(d.name.as_str()) {
                r.general(
                    Rule::DuplicateDefinition,
                    format!(
                        "unit {:?} has display unit {:?} more than once",
                        u.name, d.name
                    ),
                );
            }
        }
    }
    let variable_names: HashSet<&str> =
        md.model_variables.iter().map(|v| v.name.as_str()).collect();
    let mut types = HashSet::new();
    for t in &md.type_definitions {
        if !types.insert(t.name.as_str()) {
            r.general(
                Rule::DuplicateDefinition,
                format!("simple type {:?} is defined more than once", t.name),
            );
        }
        if variable_names.contains(t.name.as_str()) {
            r.general(
                Rule::DuplicateDefinition,
                format!("simple type {:?} has the name of a variable", t.name),
            );
        }
        match &t.kind {
            SimpleTypeKind::Real {
                unit,
                display_unit,
                min,
                max,
                nominal,
                ..
            } => {
                type_units(md, r, &t.name, unit.as_deref(), display_unit.as_deref());
                if [*min, *max, *nominal].iter().flatten().any(|v| v.is_nan())
                    || nominal.is_some_and(f64::is_infinite)
                {
                    r.general(
                        Rule::NonFiniteValue,
                        format!(
                            "simple type {:?} has a NaN min/max/nominal or an infinite nominal",
                            t.name
                        ),
                    );
                }
                if let (Some(lo), Some(hi)) = (min, max) {
                    if lo > hi {
                        r.general(
                            Rule::MinGreaterThanMax,
                            format!("simple type {:?} has min {lo:?} > max {hi:?}", t.name),
                        );
                    }
                }
            }
            SimpleTypeKind::Integer {
                min: Some(lo),
                max: Some(hi),
                ..
            } if lo > hi => {
                r.general(
                    Rule::MinGreaterThanMax,
                    format!("simple type {:?} has min {lo} > max {hi}", t.name),
                );
            }
            SimpleTypeKind::Enumeration { items, .. } => {
                let mut names = HashSet::new();
                let mut values: HashMap<i32, &str> = HashMap::new();
                for item in items {
                    if !names.insert(item.name.as_str()) {
                        r.general(
                            Rule::DuplicateDefinition,
                            format!(
                                "enumeration {:?} has item {:?} more than once",
                                t.name, item.name
                            ),
                        );
                    }
                    if let Some(first) = values.insert(item.value, item.name.as_str()) {
                        r.general(
                            Rule::DuplicateDefinition,
                            format!(
                                "enumeration {:?} gives items {:?} and {:?} the same value {}",
                                t.name, first, item.name, item.value
                            ),
                        );
                    }
                }
            }
            _ => {}
        }
    }
    let mut categories = HashSet::new();
    for c in &md.log_categories {
        if !categories.insert(c.name.as_str()) {
            r.general(
                Rule::DuplicateDefinition,
                format!("log category {:?} is defined more than once", c.name),
            );
        }
    }
}

/// The unit and display unit of a simple type must be declared.
fn type_units(
    md: &ModelDescription,
    r: &mut Report,
    type_name: &str,
    unit: Option<&str>,
    display_unit: Option<&str>,
) {
    let declared = unit.and_then(|u| md.unit_definition(u));
    if let (Some(u), None) = (unit, declared) {
        r.general(
            Rule::UndeclaredUnit,
            format!("simple type {type_name:?} uses unit {u:?}, which is not in UnitDefinitions"),
        );
    }
    if let Some(d) = display_unit {
        let ok = declared.is_some_and(|u| u.display_units.iter().any(|x| x.name == d));
        if !ok {
            r.general(
                Rule::UndeclaredDisplayUnit,
                format!("simple type {type_name:?} uses display unit {d:?}, which is not a DisplayUnit of its unit {unit:?}"),
            );
        }
    }
}
