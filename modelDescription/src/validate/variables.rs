//! Rules on each `ScalarVariable` and on the variables together: names, the causality x
//! variability x initial table, start values, types, units, bounds, the `derivative`
//! attribute and aliases (FMI 2.0.4 sections 2.2.7 and 2.2.9).

use std::collections::HashMap;

use super::names::check_structured_name;
use super::{Report, Rule};
use crate::model::{
    ModelDescription, NamingConvention, SimpleType, SimpleTypeKind, UnitDefinition,
};
use crate::structure::index_into;
use crate::variable::*;
use crate::xml::writer::{causality_str, initial_str, variability_str};

/// Definitions looked up while checking variables.
struct Context<'a> {
    md: &'a ModelDescription,
    units: HashMap<&'a str, &'a UnitDefinition>,
    types: HashMap<&'a str, &'a SimpleType>,
}

pub(super) fn check(md: &ModelDescription, r: &mut Report) {
    let cx = Context {
        md,
        units: md
            .unit_definitions
            .iter()
            .map(|u| (u.name.as_str(), u))
            .collect(),
        types: md
            .type_definitions
            .iter()
            .map(|t| (t.name.as_str(), t))
            .collect(),
    };
    let structured = md.variable_naming_convention == Some(NamingConvention::Structured);
    let mut first_index: HashMap<&str, usize> = HashMap::with_capacity(md.model_variables.len());
    let mut independent: Option<&str> = None;
    for (i, v) in md.model_variables.iter().enumerate() {
        if v.name.is_empty() {
            r.variable(
                &v.name,
                Rule::EmptyName,
                format!("the variable at index {} has an empty name", i + 1),
            );
        } else if let Some(first) = first_index.insert(v.name.as_str(), i) {
            first_index.insert(v.name.as_str(), first);
            r.variable(
                &v.name,
                Rule::DuplicateName,
                format!(
                    "the name is used again at index {} (first at index {})",
                    i + 1,
                    first + 1
                ),
            );
        }
        if structured && !v.name.is_empty() {
            if let Err(why) = check_structured_name(&v.name) {
                r.variable(
                    &v.name,
                    Rule::StructuredName,
                    format!("not a structured name (FMI 2.0 section 2.2.9): {why}"),
                );
            }
        } else if !structured && v.name.contains(['\r', '\n', '\t']) {
            r.variable(&v.name, Rule::FlatName, "a flat name must not contain carriage return, line feed or tab (FMI 2.0 section 2.2.9)");
        }
        if v.causality == Causality::Independent {
            if let Some(first) = independent {
                r.variable(
                    &v.name,
                    Rule::IndependentVariable,
                    format!("a second independent variable (the first is `{first}`)"),
                );
            } else {
                independent = Some(&v.name);
            }
        }
        table(v, r);
        cx.kind(i, v, r);
    }
    aliases(md, r);
}

/// The causality x variability x initial table and the start-value rules of section 2.2.7.
fn table(v: &ScalarVariable, r: &mut Report) {
    let (c, var) = (causality_str(v.causality), variability_str(v.variability));
    if v.causality == Causality::Independent {
        if !matches!(v.kind, VariableKind::Real(_)) {
            r.variable(
                &v.name,
                Rule::IndependentVariable,
                format!(
                    "the independent variable must be Real, not {}",
                    v.kind.element_name()
                ),
            );
        }
        if v.kind.has_start() {
            r.variable(
                &v.name,
                Rule::StartForbidden,
                "the independent variable must not have a start value",
            );
        }
    }
    if v.variability == Variability::Continuous && !matches!(v.kind, VariableKind::Real(_)) {
        r.variable(
            &v.name,
            Rule::ContinuousNotReal,
            format!(
                "{} variables cannot be continuous (variability defaults to continuous when absent: give \"discrete\", \"fixed\", \"tunable\" or \"constant\")",
                v.kind.element_name()
            ),
        );
    }
    let Some(rule) = initial_rule(v.causality, v.variability) else {
        let why = forbidden_reason(v.causality, v.variability).unwrap_or("forbidden");
        r.variable(
            &v.name,
            Rule::CausalityVariability,
            format!("causality=\"{c}\" with variability=\"{var}\" is not allowed: {why}"),
        );
        return;
    };
    // Start rules use the explicit initial when it is allowed, else the default, so that one
    // wrong `initial` gives one violation.
    let mut effective = v.effective_initial();
    if let Some(initial) = v.initial {
        if !rule.allowed.contains(&initial) {
            effective = rule.default;
            let allowed = if rule.allowed.is_empty() {
                "initial must be absent".to_string()
            } else {
                let names: Vec<&str> = rule.allowed.iter().map(|&i| initial_str(i)).collect();
                format!("allowed: {}", names.join(", "))
            };
            r.variable(
                &v.name,
                Rule::InitialNotAllowed,
                format!("initial=\"{}\" is not allowed with causality=\"{c}\", variability=\"{var}\" (case ({}); {allowed})", initial_str(initial), rule.case),
            );
        }
    }
    let has_start = v.kind.has_start();
    let required = matches!(effective, Some(Initial::Exact | Initial::Approx))
        || v.causality == Causality::Input
        || v.variability == Variability::Constant;
    if !has_start && required {
        let why = match (v.causality, v.variability) {
            (Causality::Input, _) => "an input".to_string(),
            (_, Variability::Constant) => "a constant".to_string(),
            _ => format!(
                "initial is {}",
                initial_str(effective.unwrap_or(Initial::Exact))
            ),
        };
        r.variable(
            &v.name,
            Rule::StartRequired,
            format!("a start value is required ({why})"),
        );
    }
    if has_start && effective == Some(Initial::Calculated) {
        let how = if v.initial.is_some() {
            "initial=\"calculated\""
        } else {
            "initial defaults to calculated here"
        };
        r.variable(
            &v.name,
            Rule::StartForbidden,
            format!(
                "a start value is not allowed ({how}; causality=\"{c}\", variability=\"{var}\")"
            ),
        );
    }
}

impl Context<'_> {
    /// Type-element rules: declared type, units, bounds, finiteness, `derivative`.
    fn kind(&self, i: usize, v: &ScalarVariable, r: &mut Report) {
        let declared = match v.kind.declared_type() {
            None => None,
            Some(name) => match self.types.get(name) {
                None => {
                    r.variable(
                        &v.name,
                        Rule::UnknownDeclaredType,
                        format!("declaredType {name:?} is not in TypeDefinitions"),
                    );
                    None
                }
                Some(t) if t.kind.element_name() != v.kind.element_name() => {
                    r.variable(
                        &v.name,
                        Rule::DeclaredTypeMismatch,
                        format!(
                            "declaredType {name:?} is a {} type, but the variable is {}",
                            t.kind.element_name(),
                            v.kind.element_name()
                        ),
                    );
                    None
                }
                Some(t) => Some(&t.kind),
            },
        };
        match &v.kind {
            VariableKind::Real(a) => self.real(i, v, a, declared, r),
            VariableKind::Integer(a) => {
                let (tmin, tmax) = match declared {
                    Some(SimpleTypeKind::Integer { min, max, .. }) => (*min, *max),
                    _ => (None, None),
                };
                bounds(v, a.min.or(tmin), a.max.or(tmax), a.start, r);
            }
            VariableKind::Enumeration(a) => {
                if let Some(SimpleTypeKind::Enumeration { items, .. }) = declared {
                    for (what, value) in [("start", a.start), ("min", a.min), ("max", a.max)] {
                        if let Some(x) = value.filter(|x| !items.iter().any(|it| it.value == *x)) {
                            r.variable(
                                &v.name,
                                Rule::EnumerationValue,
                                format!(
                                    "{what} {x} is not the value of an item of enumeration {:?}",
                                    a.declared_type
                                ),
                            );
                        }
                    }
                }
                bounds(v, a.min, a.max, a.start, r);
            }
            VariableKind::Boolean { .. } | VariableKind::String { .. } => {}
        }
    }

    fn real(
        &self,
        i: usize,
        v: &ScalarVariable,
        a: &RealAttributes,
        declared: Option<&SimpleTypeKind>,
        r: &mut Report,
    ) {
        let (mut tmin, mut tmax, mut tunit) = (None, None, None);
        if let Some(SimpleTypeKind::Real { min, max, unit, .. }) = declared {
            (tmin, tmax, tunit) = (*min, *max, unit.as_deref());
        }
        if let Some(u) = a.unit.as_deref() {
            if !self.units.contains_key(u) {
                r.variable(
                    &v.name,
                    Rule::UndeclaredUnit,
                    format!("unit {u:?} is not declared in UnitDefinitions"),
                );
            }
        }
        let unit = a.unit.as_deref().or(tunit);
        if let Some(d) = a.display_unit.as_deref() {
            let ok = unit
                .and_then(|u| self.units.get(u))
                .is_some_and(|u| u.display_units.iter().any(|x| x.name == d));
            if !ok {
                let of = match unit {
                    Some(u) => format!("is not a DisplayUnit of its unit {u:?}"),
                    None => "needs a unit, and the variable has none".to_string(),
                };
                r.variable(
                    &v.name,
                    Rule::UndeclaredDisplayUnit,
                    format!("displayUnit {d:?} {of}"),
                );
            }
        }
        for (what, x) in [
            ("start", a.start),
            ("min", a.min),
            ("max", a.max),
            ("nominal", a.nominal),
        ] {
            if x.is_some_and(f64::is_nan) {
                r.variable(&v.name, Rule::NonFiniteValue, format!("{what} is NaN"));
            } else if matches!(what, "start" | "nominal") && x.is_some_and(f64::is_infinite) {
                r.variable(&v.name, Rule::NonFiniteValue, format!("{what} is infinite"));
            }
        }
        bounds(v, a.min.or(tmin), a.max.or(tmax), a.start, r);
        if let Some(d) = a.derivative {
            let vars = &self.md.model_variables;
            match index_into(vars, d) {
                None => r.variable(
                    &v.name,
                    Rule::DerivativeAttribute,
                    format!("derivative={d} is outside 1..={}", vars.len()),
                ),
                Some(j) if j == i => r.variable(
                    &v.name,
                    Rule::DerivativeAttribute,
                    format!("derivative={d} points at the variable itself"),
                ),
                Some(j) if !matches!(vars[j].kind, VariableKind::Real(_)) => r.variable(
                    &v.name,
                    Rule::DerivativeAttribute,
                    format!(
                        "derivative={d} points at `{}`, which is {}, not Real",
                        vars[j].name,
                        vars[j].kind.element_name()
                    ),
                ),
                Some(_) => {}
            }
        }
    }
}

/// `min <= max` and `min <= start <= max`, with the declared type's bounds as defaults.
fn bounds<T: PartialOrd + std::fmt::Debug + Copy>(
    v: &ScalarVariable,
    min: Option<T>,
    max: Option<T>,
    start: Option<T>,
    r: &mut Report,
) {
    if let (Some(lo), Some(hi)) = (min, max) {
        if lo > hi {
            r.variable(
                &v.name,
                Rule::MinGreaterThanMax,
                format!("min {lo:?} > max {hi:?}"),
            );
        }
    }
    if let Some(s) = start {
        if let Some(lo) = min.filter(|lo| s < *lo) {
            r.variable(
                &v.name,
                Rule::StartOutOfBounds,
                format!("start {s:?} < min {lo:?}"),
            );
        }
        if let Some(hi) = max.filter(|hi| s > *hi) {
            r.variable(
                &v.name,
                Rule::StartOutOfBounds,
                format!("start {s:?} > max {hi:?}"),
            );
        }
    }
}

/// Variables of one base type sharing a value reference are aliases (FMI 2.0.4 section
/// 2.2.7, `valueReference`). Flagged: more than one of them set by the environment
/// (causality input or parameter), or a constant aliased with a non-constant.
fn aliases(md: &ModelDescription, r: &mut Report) {
    let mut sets: HashMap<(ValueKind, u32), Vec<usize>> =
        HashMap::with_capacity(md.model_variables.len());
    for (i, v) in md.model_variables.iter().enumerate() {
        sets.entry((v.value_kind(), v.value_reference))
            .or_default()
            .push(i);
    }
    let mut shared: Vec<&Vec<usize>> = sets.values().filter(|s| s.len() > 1).collect();
    shared.sort_by_key(|s| s[0]);
    for set in shared {
        let vars: Vec<&ScalarVariable> = set.iter().map(|&i| &md.model_variables[i]).collect();
        let kind = vars[0].value_kind();
        let vr = vars[0].value_reference;
        let settable: Vec<&ScalarVariable> = vars
            .iter()
            .copied()
            .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
            .collect();
        for v in settable.iter().skip(1) {
            r.variable(
                &v.name,
                Rule::ValueReferenceAlias,
                format!(
                    "{kind:?} valueReference {vr} is shared with `{}`; both are set by the environment ({} and {}), so they cannot be aliases",
                    settable[0].name,
                    causality_str(settable[0].causality),
                    causality_str(v.causality)
                ),
            );
        }
        let constant = vars.iter().find(|v| v.variability == Variability::Constant);
        if let Some(c) = constant {
            for v in vars
                .iter()
                .filter(|v| v.variability != Variability::Constant)
            {
                r.variable(
                    &v.name,
                    Rule::ValueReferenceAlias,
                    format!("{kind:?} valueReference {vr} is shared with the constant `{}`, but this variable is {}", c.name, variability_str(v.variability)),
                );
            }
        }
    }
}
