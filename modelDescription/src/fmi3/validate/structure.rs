//! Rules on `ModelStructure` (FMI 3.0 section 2.4.8): every entry references an existing
//! variable of the right kind, `Output` lists exactly the outputs, and the dependencies
//! reference existing variables.

use std::collections::HashSet;

use super::{Report, Rule3};
use crate::fmi3::model::{ModelDescription3, Type3, Unknown3, Variable3};
use crate::fmi3::rules::Causality3;

pub(super) fn check(md: &ModelDescription3, r: &mut Report<'_>) {
    let ms = &md.model_structure;
    let lists: [(&str, &[Unknown3]); 5] = [
        ("Output", &ms.outputs),
        (
            "ContinuousStateDerivative",
            &ms.continuous_state_derivatives,
        ),
        ("ClockedState", &ms.clocked_states),
        ("InitialUnknown", &ms.initial_unknowns),
        ("EventIndicator", &ms.event_indicators),
    ];
    for (list, unknowns) in lists {
        let mut seen = HashSet::new();
        for u in unknowns {
            let vr = u.value_reference;
            let Some(v) = r.get(vr) else {
                r.general(
                    Rule3::ModelStructure,
                    format!("<{list} valueReference=\"{vr}\"> references no variable"),
                );
                continue;
            };
            if !seen.insert(vr) {
                r.variable(
                    v,
                    Rule3::ModelStructure,
                    format!("listed more than once as <{list}>"),
                );
            }
            if let Some(problem) = kind_problem(list, v) {
                r.variable(v, Rule3::ModelStructure, format!("as <{list}>: {problem}"));
            }
            dependencies(list, v, u, r);
        }
    }
    let listed: HashSet<u32> = ms.outputs.iter().map(|u| u.value_reference).collect();
    for v in &md.model_variables {
        if v.causality == Causality3::Output && !listed.contains(&v.value_reference) {
            r.variable(
                v,
                Rule3::ModelStructure,
                "an output that ModelStructure does not list as <Output>",
            );
        }
    }
}

/// Why `v` cannot be an entry of `list`, if it cannot.
fn kind_problem(list: &str, v: &Variable3) -> Option<&'static str> {
    match list {
        "Output" if v.causality != Causality3::Output => {
            Some("only variables with causality=\"output\" are outputs")
        }
        "ContinuousStateDerivative" if !v.ty.is_float() => {
            Some("a state derivative is a Float32 or Float64")
        }
        "ContinuousStateDerivative" if v.derivative.is_none() => {
            Some("a state derivative needs the `derivative` attribute naming its state")
        }
        "ClockedState" if v.previous.is_none() || v.clocks.is_empty() => {
            Some("a clocked state needs the `previous` and `clocks` attributes")
        }
        "EventIndicator" if !v.ty.is_float() => Some("an event indicator is a Float32 or Float64"),
        "InitialUnknown" if matches!(v.causality, Causality3::Input | Causality3::Parameter | Causality3::StructuralParameter | Causality3::Independent) => {
            Some("inputs, parameters and the independent variable are known at initialization, not unknowns")
        }
        _ if v.ty == Type3::Clock && list != "Output" => Some("a Clock is not a state, unknown or event indicator"),
        _ => None,
    }
}

/// `dependencies` name existing variables; `dependenciesKind` has one entry per
/// dependency and only with `dependencies`.
fn dependencies(list: &str, v: &Variable3, u: &Unknown3, r: &mut Report<'_>) {
    for &d in u.dependencies.iter().flatten() {
        if r.get(d).is_none() {
            r.variable(
                v,
                Rule3::Dependencies,
                format!("as <{list}>: dependency {d} is not the value reference of any variable"),
            );
        }
    }
    match (&u.dependencies, &u.dependencies_kind) {
        (None, Some(_)) => r.variable(
            v,
            Rule3::Dependencies,
            format!("as <{list}>: dependenciesKind without dependencies"),
        ),
        (Some(d), Some(k)) if d.len() != k.len() => r.variable(
            v,
            Rule3::Dependencies,
            format!(
                "as <{list}>: {} dependencies but {} dependenciesKind entries",
                d.len(),
                k.len()
            ),
        ),
        _ => {}
    }
}
