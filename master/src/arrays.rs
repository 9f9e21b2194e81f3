//! Array connectors (docs/design.md section 7.1, an extension where SSP 1.0 is silent): a
//! connector name that is not a variable of the component but the base name of a complete
//! array of structured scalar names — `Fz` for `Fz[1,1]` ... `Fz[6,24]` — stands for the
//! whole array, element by element in row-major order. The same rule covers an FMI 3.0
//! array variable (whose elements the scalar view names this way, [`crate::fmi3::view`])
//! and the scalars of an FMI 2.0 unit named with the structured convention (FMI 2.0.4
//! section 2.2.9), so a 3.0 array output can drive the matching 2.0 scalar inputs.

use model_description::ModelDescription;

/// The elements of the array `base` in `md`: the indices of its variables in
/// `md.model_variables`, row-major, and its shape. `None` when `base` is no array: no
/// variable is named `base[...]`, the indices are not positive integers of one rank, or
/// they do not fill the whole box `1..=n_1 x ... x 1..=n_r`.
pub fn array_elements(md: &ModelDescription, base: &str) -> Option<(Vec<usize>, Vec<u64>)> {
    let mut found: Vec<(Vec<u64>, usize)> = Vec::new();
    for (i, v) in md.model_variables.iter().enumerate() {
        let Some(rest) = v.name.strip_prefix(base) else {
            continue;
        };
        let Some(inner) = rest.strip_prefix('[').and_then(|r| r.strip_suffix(']')) else {
            continue;
        };
        let idx: Option<Vec<u64>> = inner
            .split(',')
            .map(|t| t.trim().parse::<u64>().ok().filter(|&x| x >= 1))
            .collect();
        found.push((idx?, i));
    }
    let rank = found.first()?.0.len();
    if found.iter().any(|(idx, _)| idx.len() != rank) {
        return None;
    }
    let shape: Vec<u64> = (0..rank)
        .map(|d| found.iter().map(|(idx, _)| idx[d]).max().unwrap_or(0))
        .collect();
    let total = shape.iter().try_fold(1u64, |a, &n| a.checked_mul(n))?;
    if total != found.len() as u64 {
        return None;
    }
    found.sort();
    if found.windows(2).any(|w| w[0].0 == w[1].0) {
        return None;
    }
    Some((found.into_iter().map(|(_, i)| i).collect(), shape))
}

/// `6 x 24`, or `scalar` for an empty shape.
pub fn shape_text(shape: &[u64]) -> String {
    if shape.is_empty() {
        "scalar".into()
    } else {
        shape
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(" x ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::{RealAttributes, ScalarVariable, VariableKind};

    fn md(names: &[&str]) -> ModelDescription {
        ModelDescription {
            model_variables: names
                .iter()
                .enumerate()
                .map(|(i, n)| {
                    ScalarVariable::new(*n, i as u32, VariableKind::Real(RealAttributes::default()))
                })
                .collect(),
            ..Default::default()
        }
    }

    #[test]
    fn a_complete_grid_is_an_array_in_row_major_order() {
        let m = md(&["F[2,1]", "F[1,2]", "x", "F[1,1]", "F[2,2]", "Fx[1,1]"]);
        let (idx, shape) = array_elements(&m, "F").unwrap();
        assert_eq!(shape, vec![2, 2]);
        let names: Vec<&str> = idx
            .iter()
            .map(|&i| m.model_variables[i].name.as_str())
            .collect();
        assert_eq!(names, ["F[1,1]", "F[1,2]", "F[2,1]", "F[2,2]"]);
        assert_eq!(shape_text(&shape), "2 x 2");
    }

    #[test]
    fn holes_mixed_ranks_and_zero_indices_are_no_array() {
        assert!(array_elements(&md(&["F[1,1]", "F[2,2]"]), "F").is_none());
        assert!(array_elements(&md(&["F[1]", "F[1,1]"]), "F").is_none());
        assert!(array_elements(&md(&["F[0]"]), "F").is_none());
        assert!(array_elements(&md(&["G[1]"]), "F").is_none());
        assert_eq!(
            array_elements(&md(&["tangent[1].F[1]", "tangent[1].F[2]"]), "tangent[1].F")
                .map(|(_, s)| s),
            Some(vec![2])
        );
    }
}
