//! Comparing the declared units of two connected Real variables (FMI 2.0.2 section 2.2.2).
//!
//! A unit is a name plus, optionally, its definition in SI base units:
//! `value_SI = factor * value + offset`, with the dimension kg^a m^b s^c A^d K^e mol^f cd^g
//! rad^h. Two units agree when their names are equal, or when both are defined and have the
//! same exponents, factor and offset (e.g. `N.m` and `J`). Equal exponents with a different
//! factor or offset (`m` and `mm`, `K` and `degC`) need a conversion the master does not make,
//! so they are a mismatch, as are different dimensions. A variable without a declared unit
//! has an unknown unit and is not checked.

use model_description::{BaseUnit, ModelDescription};

/// The eight SI exponents of a base unit.
fn exponents(b: &BaseUnit) -> [i32; 8] {
    [b.kg, b.m, b.s, b.a, b.k, b.mol, b.cd, b.rad]
}

/// `kg^1 m^2 s^-2` style text of a dimension.
pub fn dimension_text(b: &BaseUnit) -> String {
    let names = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
    let parts: Vec<String> = exponents(b)
        .iter()
        .zip(names)
        .filter(|(e, _)| **e != 0)
        .map(|(e, n)| format!("{n}^{e}"))
        .collect();
    let dim = if parts.is_empty() {
        "1".to_string()
    } else {
        parts.join(" ")
    };
    if b.factor != 1.0 || b.offset != 0.0 {
        format!("{dim} (factor {}, offset {})", b.factor, b.offset)
    } else {
        dim
    }
}

/// Checks that unit `a` declared in `md_a` and unit `b` declared in `md_b` are the same unit.
/// Returns why not.
pub fn same_unit(
    md_a: &ModelDescription,
    a: Option<&str>,
    md_b: &ModelDescription,
    b: Option<&str>,
) -> Result<(), String> {
    let (Some(a), Some(b)) = (a, b) else {
        return Ok(());
    };
    if a == b {
        return Ok(());
    }
    let base_a = md_a.unit_definition(a).and_then(|u| u.base_unit.as_ref());
    let base_b = md_b.unit_definition(b).and_then(|u| u.base_unit.as_ref());
    match (base_a, base_b) {
        (Some(x), Some(y)) => {
            if exponents(x) != exponents(y) {
                Err(format!(
                    "`{a}` is {} but `{b}` is {}: different dimensions",
                    dimension_text(x),
                    dimension_text(y)
                ))
            } else if x.factor != y.factor || x.offset != y.offset {
                Err(format!("`{a}` is {} but `{b}` is {}: same dimension, different scale (the master does not convert)", dimension_text(x), dimension_text(y)))
            } else {
                Ok(())
            }
        }
        _ => Err(format!(
            "`{a}` and `{b}` have different names and no BaseUnit definitions to compare them by"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::UnitDefinition;

    fn md(units: &[(&str, BaseUnit)]) -> ModelDescription {
        ModelDescription {
            unit_definitions: units
                .iter()
                .map(|(n, b)| UnitDefinition {
                    name: n.to_string(),
                    base_unit: Some(b.clone()),
                    display_units: Vec::new(),
                })
                .collect(),
            ..Default::default()
        }
    }

    #[test]
    fn units_agree_by_name_or_by_definition() {
        let nm = BaseUnit {
            kg: 1,
            m: 2,
            s: -2,
            ..Default::default()
        };
        let a = md(&[("N.m", nm.clone())]);
        let b = md(&[
            ("J", nm.clone()),
            (
                "mm",
                BaseUnit {
                    m: 1,
                    factor: 1e-3,
                    ..Default::default()
                },
            ),
            (
                "m",
                BaseUnit {
                    m: 1,
                    ..Default::default()
                },
            ),
        ]);
        assert!(same_unit(&a, Some("N.m"), &b, Some("J")).is_ok());
        assert!(same_unit(&a, Some("N.m"), &a, Some("N.m")).is_ok());
        assert!(
            same_unit(&a, None, &b, Some("J")).is_ok(),
            "an undeclared unit is not checked"
        );
        let e = same_unit(&b, Some("m"), &b, Some("mm")).unwrap_err();
        assert!(e.contains("different scale"), "{e}");
        let e = same_unit(&a, Some("N.m"), &b, Some("m")).unwrap_err();
        assert!(
            e.contains("different dimensions") && e.contains("kg^1 m^2 s^-2"),
            "{e}"
        );
        let e = same_unit(&ModelDescription::default(), Some("N"), &b, Some("m")).unwrap_err();
        assert!(e.contains("no BaseUnit"), "{e}");
    }
}
