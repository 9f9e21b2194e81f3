//! Rules on each variable and on the variables together: names, value references, the
//! independent variable, the causality x variability x initial tables, start values,
//! declared types, units, bounds, and the `derivative`, `previous` and `clocks` references
//! (FMI 3.0 section 2.4.7).

use std::collections::HashMap;

use super::{Report, Rule3};
use crate::fmi3::model::{ModelDescription3, Start3, Type3, Variable3};
use crate::fmi3::rules::{forbidden_reason3, initial_rule3, Causality3};
use crate::model::NamingConvention;
use crate::validate::names::check_structured_name;
use crate::variable::{Initial, Variability};
use crate::xml::text::{parse_double, parse_integer};
use crate::xml::writer::{initial_str, variability_str};

pub(super) fn check(md: &ModelDescription3, r: &mut Report<'_>) {
    let structured = md.variable_naming_convention == Some(NamingConvention::Structured);
    let mut names: HashMap<&str, usize> = HashMap::with_capacity(md.model_variables.len());
    let mut refs: HashMap<u32, &str> = HashMap::with_capacity(md.model_variables.len());
    let mut independent: Option<&str> = None;
    for (i, v) in md.model_variables.iter().enumerate() {
        if v.name.is_empty() {
            r.variable(
                v,
                Rule3::DuplicateName,
                format!("variable {} has an empty name", i + 1),
            );
        } else if let Some(&first) = names.get(v.name.as_str()) {
            r.variable(
                v,
                Rule3::DuplicateName,
                format!(
                    "the name is used again by variable {} (first by variable {})",
                    i + 1,
                    first + 1
                ),
            );
        } else {
            names.insert(&v.name, i);
        }
        if structured && !v.name.is_empty() {
            if let Err(why) = check_structured_name(&v.name) {
                r.variable(
                    v,
                    Rule3::VariableName,
                    format!("not a structured name (section 2.4.7.2): {why}"),
                );
            }
        } else if !structured && v.name.contains(['\r', '\n', '\t']) {
            r.variable(
                v,
                Rule3::VariableName,
                "a flat name must not contain carriage return, line feed or tab",
            );
        }
        if let Some(first) = refs.insert(v.value_reference, &v.name) {
            refs.insert(v.value_reference, first);
            r.variable(
                v,
                Rule3::DuplicateValueReference,
                format!("value reference {} is also that of `{first}` (value references are unique across all types)", v.value_reference),
            );
        }
        if v.causality == Causality3::Independent {
            if let Some(first) = independent {
                r.variable(v, Rule3::IndependentVariable, format!("a second independent variable (the first is `{first}`); there must be exactly one"));
            } else {
                independent = Some(&v.name);
            }
            if !v.ty.is_float() || v.start.is_some() || v.is_array() {
                r.variable(v, Rule3::IndependentVariable, format!(
                    "the independent variable must be a Float32 or Float64 scalar without start; it is {}{}{}",
                    v.ty.element_name(),
                    if v.is_array() { ", an array" } else { "" },
                    if v.start.is_some() { ", with a start value" } else { "" },
                ));
            }
        }
        table(v, r);
        references(v, r);
        per_type(md, v, r);
    }
    if independent.is_none() {
        r.general(Rule3::IndependentVariable, "no variable has causality=\"independent\"; FMI 3.0 requires exactly one (usually `time`)");
    }
}

/// The causality x variability table (section 2.4.7.4) and the `initial` and start-value
/// rules (section 2.4.7.5).
fn table(v: &Variable3, r: &mut Report<'_>) {
    let variability = v.effective_variability();
    let c = v.causality.as_str();
    if variability == Variability::Continuous && !v.ty.is_float() {
        r.variable(
            v,
            Rule3::CausalityVariability,
            format!(
                "a {} variable cannot be continuous (only Float32 and Float64 can)",
                v.ty.element_name()
            ),
        );
    }
    if v.ty == Type3::Clock {
        if v.start.is_some() {
            r.variable(v, Rule3::StartForbidden, "a Clock has no start value");
        }
        return;
    }
    let Some(rule) = initial_rule3(v.causality, variability) else {
        let why = forbidden_reason3(v.causality, variability).unwrap_or_default();
        r.variable(
            v,
            Rule3::CausalityVariability,
            format!(
                "causality=\"{c}\" with variability=\"{}\" is not allowed: {why}",
                variability_str(variability)
            ),
        );
        return;
    };
    if let Some(i) = v.initial.filter(|i| !rule.allowed.contains(i)) {
        let allowed: Vec<&str> = rule.allowed.iter().map(|a| initial_str(*a)).collect();
        let allowed = if allowed.is_empty() {
            "no initial attribute".to_string()
        } else {
            allowed.join(" or ")
        };
        r.variable(v, Rule3::InitialNotAllowed, format!(
            "initial=\"{}\" is not allowed with causality=\"{c}\" and variability=\"{}\" (case ({}) allows {allowed})",
            initial_str(i), variability_str(variability), rule.case
        ));
    }
    let initial = v.initial.or(rule.default);
    let required = matches!(initial, Some(Initial::Exact | Initial::Approx))
        || matches!(
            v.causality,
            Causality3::Input | Causality3::StructuralParameter
        );
    if required && v.start.is_none() {
        let why = match (v.causality, initial) {
            (Causality3::Input | Causality3::StructuralParameter, _) => {
                format!("causality=\"{c}\"")
            }
            (_, Some(i)) => format!("initial=\"{}\"", initial_str(i)),
            _ => unreachable!("required without a reason"),
        };
        r.variable(
            v,
            Rule3::StartRequired,
            format!("{why} requires a start value"),
        );
    }
    if v.start.is_some()
        && v.causality != Causality3::Independent
        && initial == Some(Initial::Calculated)
    {
        r.variable(
            v,
            Rule3::StartForbidden,
            "initial=\"calculated\" forbids a start value",
        );
    }
    if v.causality == Causality3::StructuralParameter && v.is_array() {
        r.variable(
            v,
            Rule3::StructuralParameter,
            "a structural parameter must not have <Dimension> elements",
        );
    }
    if !v.is_array() && v.start.as_ref().is_some_and(|s| s.len() != 1) {
        r.variable(
            v,
            Rule3::StartCount,
            format!(
                "a scalar has one start value; this one has {}",
                v.start.as_ref().map_or(0, Start3::len)
            ),
        );
    }
}

/// `derivative`, `previous` and `clocks` name existing variables of the right type.
fn references(v: &Variable3, r: &mut Report<'_>) {
    if let Some(d) = v.derivative {
        match r.get(d) {
            None => r.variable(
                v,
                Rule3::Derivative,
                format!("derivative={d} is not the value reference of any variable"),
            ),
            Some(t) if t.value_reference == v.value_reference => r.variable(
                v,
                Rule3::Derivative,
                format!("derivative={d} is the variable itself"),
            ),
            Some(t) if !t.ty.is_float() => r.variable(
                v,
                Rule3::Derivative,
                format!(
                    "derivative={d} is `{}`, a {}, not a float",
                    t.name,
                    t.ty.element_name()
                ),
            ),
            Some(_) => {}
        }
    }
    if let Some(p) = v.previous {
        match r.get(p) {
            None => r.variable(
                v,
                Rule3::Previous,
                format!("previous={p} is not the value reference of any variable"),
            ),
            Some(t) if t.value_reference == v.value_reference => r.variable(
                v,
                Rule3::Previous,
                format!("previous={p} is the variable itself"),
            ),
            Some(t) if t.ty != v.ty => r.variable(
                v,
                Rule3::Previous,
                format!(
                    "previous={p} is `{}`, a {}, not a {} like this variable",
                    t.name,
                    t.ty.element_name(),
                    v.ty.element_name()
                ),
            ),
            Some(_) => {}
        }
    }
    for &c in &v.clocks {
        match r.get(c) {
            None => r.variable(
                v,
                Rule3::Clocks,
                format!("clocks lists {c}, which is not the value reference of any variable"),
            ),
            Some(t) if t.ty != Type3::Clock => r.variable(
                v,
                Rule3::Clocks,
                format!(
                    "clocks lists {c}, which is `{}`, a {}, not a Clock",
                    t.name,
                    t.ty.element_name()
                ),
            ),
            Some(_) => {}
        }
    }
}

/// The declared type, units, bounds and Binary sizes.
fn per_type(md: &ModelDescription3, v: &Variable3, r: &mut Report<'_>) {
    let declared = v
        .declared_type
        .as_deref()
        .map(|name| (name, md.type_definitions.iter().find(|t| t.name == name)));
    let declared = match declared {
        Some((name, None)) => {
            r.variable(
                v,
                Rule3::DeclaredType,
                format!("declaredType {name:?} is not defined in TypeDefinitions"),
            );
            None
        }
        Some((name, Some(t))) if t.ty != v.ty => {
            r.variable(
                v,
                Rule3::DeclaredType,
                format!(
                    "declaredType {name:?} is a {}Type, but the variable is a {}",
                    t.ty.element_name(),
                    v.ty.element_name()
                ),
            );
            None
        }
        Some((_, t)) => t,
        None => None,
    };
    if v.unit.is_some() || v.display_unit.is_some() {
        if let Some(problem) = unit_problem(md, md.effective_unit(v), v.display_unit.as_deref()) {
            r.variable(v, Rule3::Unit, problem);
        }
    }
    let min = v.min.as_deref().or(declared.and_then(|t| t.min.as_deref()));
    let max = v.max.as_deref().or(declared.and_then(|t| t.max.as_deref()));
    if let Some(problem) = bounds_problem(v.ty, min, max, v.start.as_ref()) {
        r.variable(v, Rule3::Bounds, problem);
    }
    if let (Some(Start3::Binary(values)), Some(limit)) = (&v.start, v.max_size) {
        if let Some(long) = values.iter().find(|b| b.len() as u64 > limit) {
            r.variable(
                v,
                Rule3::BinaryStart,
                format!(
                    "a start value has {} bytes, more than maxSize={limit}",
                    long.len()
                ),
            );
        }
    }
}

/// What is wrong with a unit and display unit (section 2.4.2), if anything.
pub(super) fn unit_problem(
    md: &ModelDescription3,
    unit: Option<&str>,
    display_unit: Option<&str>,
) -> Option<String> {
    let declared = unit.and_then(|u| md.unit_definitions.iter().find(|d| d.name == u));
    if let (Some(u), None) = (unit, declared) {
        return Some(format!("unit {u:?} is not declared in UnitDefinitions"));
    }
    let d = display_unit?;
    match declared {
        Some(u) if u.display_units.iter().any(|x| x.name == d) => None,
        Some(u) => Some(format!(
            "displayUnit {d:?} is not a DisplayUnit of unit {:?}",
            u.name
        )),
        None => Some(format!("displayUnit {d:?} needs a unit, and there is none")),
    }
}

/// A number of a numeric type, for comparing bounds: floats as `f64`, integers exactly.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
enum Number {
    Float(f64),
    Integer(i128),
}

fn number(ty: Type3, s: &str) -> Option<Number> {
    if ty.is_float() {
        parse_double(s).map(Number::Float)
    } else {
        parse_integer(s).map(Number::Integer)
    }
}

/// `min <= max` and `min <= start <= max` for each start value, where all are numeric
/// (section 2.4.7.5); NaN bounds are refused.
pub(super) fn bounds_problem(
    ty: Type3,
    min: Option<&str>,
    max: Option<&str>,
    start: Option<&Start3>,
) -> Option<String> {
    if !(ty.is_float() || ty.is_integer() || ty == Type3::Enumeration) {
        return None;
    }
    let (lo, hi) = (
        min.and_then(|s| number(ty, s)),
        max.and_then(|s| number(ty, s)),
    );
    for (what, b) in [("min", lo), ("max", hi)] {
        if matches!(b, Some(Number::Float(x)) if x.is_nan()) {
            return Some(format!("{what} is NaN"));
        }
    }
    if let (Some(l), Some(h)) = (lo, hi) {
        if l > h {
            return Some(format!(
                "min {} is greater than max {}",
                min.unwrap_or_default(),
                max.unwrap_or_default()
            ));
        }
    }
    let starts: Vec<Number> = match start {
        Some(Start3::Float(v)) => v.iter().map(|x| Number::Float(*x)).collect(),
        Some(Start3::Integer(v)) => v.iter().map(|x| Number::Integer(*x)).collect(),
        _ => Vec::new(),
    };
    for s in starts {
        let shown = match s {
            Number::Float(x) => format!("{x:?}"),
            Number::Integer(x) => x.to_string(),
        };
        if matches!(s, Number::Float(x) if x.is_nan()) {
            return Some("a start value is NaN".into());
        }
        if lo.is_some_and(|l| s < l) {
            return Some(format!(
                "start {shown} is below min {}",
                min.unwrap_or_default()
            ));
        }
        if hi.is_some_and(|h| s > h) {
            return Some(format!(
                "start {shown} is above max {}",
                max.unwrap_or_default()
            ));
        }
    }
    None
}
