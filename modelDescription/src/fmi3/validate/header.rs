//! Rules on the root attributes, the interface elements, the default experiment and the
//! unit, type and log-category definitions (FMI 3.0 sections 2.4.1 to 2.4.5).

use std::collections::{HashMap, HashSet};

use super::{Report, Rule3};
use crate::fmi3::model::ModelDescription3;
use crate::validate::header::{default_experiment_problems, is_c_identifier};

pub(super) fn check(md: &ModelDescription3, r: &mut Report<'_>) {
    if !md.fmi_version.starts_with("3.") {
        r.general(
            Rule3::FmiVersion,
            format!(
                "fmiVersion is {:?}, expected \"3.0\" or a later 3.x",
                md.fmi_version
            ),
        );
    }
    if md.model_name.trim().is_empty() {
        r.general(Rule3::Header, "modelName is empty");
    }
    if md.instantiation_token.trim().is_empty() {
        r.general(Rule3::Header, "instantiationToken is empty");
    }
    let identifiers = [
        (
            "ModelExchange",
            md.model_exchange.as_ref().map(|i| &i.model_identifier),
        ),
        (
            "CoSimulation",
            md.co_simulation
                .as_ref()
                .map(|c| &c.common.model_identifier),
        ),
        (
            "ScheduledExecution",
            md.scheduled_execution.as_ref().map(|i| &i.model_identifier),
        ),
    ];
    if identifiers.iter().all(|(_, id)| id.is_none()) {
        r.general(
            Rule3::MissingInterface,
            "none of <ModelExchange>, <CoSimulation>, <ScheduledExecution> is present",
        );
    }
    for (element, id) in identifiers {
        if let Some(id) = id.filter(|id| !is_c_identifier(id)) {
            r.general(
                Rule3::ModelIdentifier,
                format!("<{element}> modelIdentifier {id:?} is not a C identifier (letters, digits, '_', not starting with a digit)"),
            );
        }
    }
    if let Some(d) = &md.default_experiment {
        for problem in default_experiment_problems(d) {
            r.general(Rule3::DefaultExperiment, problem);
        }
    }
    definitions(md, r);
}

/// Every name in `names` that is not the first of its kind.
fn repeated<'a>(names: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let mut seen = HashSet::new();
    names.into_iter().filter(|n| !seen.insert(*n)).collect()
}

fn definitions(md: &ModelDescription3, r: &mut Report<'_>) {
    for name in repeated(md.unit_definitions.iter().map(|u| u.name.as_str())) {
        r.general(
            Rule3::DuplicateDefinition,
            format!("unit {name:?} is defined more than once"),
        );
    }
    for u in &md.unit_definitions {
        for name in repeated(u.display_units.iter().map(|d| d.name.as_str())) {
            r.general(
                Rule3::DuplicateDefinition,
                format!("unit {:?} has display unit {name:?} more than once", u.name),
            );
        }
    }
    for name in repeated(md.type_definitions.iter().map(|t| t.name.as_str())) {
        r.general(
            Rule3::DuplicateDefinition,
            format!("type {name:?} is defined more than once"),
        );
    }
    for name in repeated(md.log_categories.iter().map(|c| c.name.as_str())) {
        r.general(
            Rule3::DuplicateDefinition,
            format!("log category {name:?} is defined more than once"),
        );
    }
    for t in &md.type_definitions {
        for name in repeated(t.items.iter().map(|(n, _, _)| n.as_str())) {
            r.general(
                Rule3::DuplicateDefinition,
                format!("enumeration {:?} has item {name:?} more than once", t.name),
            );
        }
        let mut values: HashMap<i64, &str> = HashMap::new();
        for (name, value, _) in &t.items {
            if let Some(first) = values.insert(*value, name) {
                r.general(
                    Rule3::DuplicateDefinition,
                    format!(
                        "enumeration {:?} gives items {first:?} and {name:?} the same value {value}",
                        t.name
                    ),
                );
            }
        }
        if let Some(problem) =
            super::variables::unit_problem(md, t.unit.as_deref(), t.display_unit.as_deref())
        {
            r.general(Rule3::Unit, format!("type {:?}: {problem}", t.name));
        }
        if let Some(problem) =
            super::variables::bounds_problem(t.ty, t.min.as_deref(), t.max.as_deref(), None)
        {
            r.general(Rule3::Bounds, format!("type {:?}: {problem}", t.name));
        }
    }
}
