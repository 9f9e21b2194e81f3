//! Rules on array variables (FMI 3.0 sections 2.4.7.3 and 2.4.7.4): what a
//! `<Dimension valueReference>` may reference, and how many start values an array has.

use super::{Report, Rule3};
use crate::fmi3::model::{Dimension, ModelDescription3, Start3, Type3};
use crate::fmi3::rules::Causality3;
use crate::variable::Variability;

pub(super) fn check(md: &ModelDescription3, r: &mut Report<'_>) {
    for v in md.model_variables.iter().filter(|v| v.is_array()) {
        for (k, d) in v.dimensions.iter().enumerate() {
            if let Dimension::ValueReference(vr) = *d {
                if let Some(problem) = size_variable_problem(r, vr) {
                    r.variable(
                        v,
                        Rule3::ArrayDimension,
                        format!("dimension {} of the array: {problem}", k + 1),
                    );
                }
            }
        }
        let (Some(start), Some(shape)) = (&v.start, md.shape(v)) else {
            continue;
        };
        let elements = shape
            .iter()
            .try_fold(1u64, |n, &d| n.checked_mul(d))
            .map_or_else(|| "more than 2^64".to_string(), |n| n.to_string());
        if start.len() != 1 && start.len().to_string() != elements {
            r.variable(
                v,
                Rule3::StartCount,
                format!(
                    "the array of shape {shape:?} has {elements} elements, but {} start values (give 1 for all elements or one per element)",
                    start.len()
                ),
            );
        }
    }
}

/// Why the variable with value reference `vr` cannot hold the size of a dimension, if it
/// cannot: it must exist, be a UInt64 scalar, a constant or a fixed or tunable structural
/// parameter, with one start value (larger than 0 for a structural parameter).
fn size_variable_problem(r: &Report<'_>, vr: u32) -> Option<String> {
    let Some(t) = r.get(vr) else {
        return Some(format!(
            "valueReference={vr} is not the value reference of any variable"
        ));
    };
    let named = |what: String| Some(format!("valueReference={vr} is `{}`, {what}", t.name));
    if t.ty != Type3::UInt64 {
        return named(format!(
            "a {}; a dimension's size is a UInt64",
            t.ty.element_name()
        ));
    }
    let variability = t.effective_variability();
    let structural = t.causality == Causality3::StructuralParameter
        && matches!(variability, Variability::Fixed | Variability::Tunable);
    if !structural && variability != Variability::Constant {
        return named(format!(
            "with causality=\"{}\"; a dimension's size is a structural parameter or a constant",
            t.causality.as_str()
        ));
    }
    if t.is_array() {
        return named("an array; a dimension's size is a scalar".into());
    }
    match &t.start {
        Some(Start3::Integer(v)) if v.len() == 1 => {
            (structural && v[0] == 0).then(|| {
                format!(
                    "valueReference={vr} is `{}`, a structural parameter with start 0; a structural parameter used as a size must start above 0",
                    t.name
                )
            })
        }
        _ => named("without a single start value".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi3::model::Variable3;

    #[test]
    fn a_constant_and_a_structural_parameter_are_sizes_a_parameter_is_not() {
        let size = |c: Causality3, v: Option<Variability>, start: i128| {
            let mut s = Variable3::new("n", 7, Type3::UInt64);
            s.causality = c;
            s.variability = v;
            s.start = Some(Start3::Integer(vec![start]));
            s
        };
        let cases = [
            (
                size(Causality3::Local, Some(Variability::Constant), 3),
                true,
            ),
            (size(Causality3::StructuralParameter, None, 3), true),
            (size(Causality3::StructuralParameter, None, 0), false),
            (
                size(Causality3::Parameter, Some(Variability::Fixed), 3),
                false,
            ),
        ];
        for (var, ok) in cases {
            let r = Report {
                violations: Vec::new(),
                by_ref: [(7, &var)].into_iter().collect(),
            };
            assert_eq!(size_variable_problem(&r, 7).is_none(), ok, "{var:?}");
            assert!(size_variable_problem(&r, 8)
                .unwrap()
                .contains("valueReference=8"));
        }
    }
}
