//! The rules of FMI 3.0: the shared valid description passes, and each broken copy of it
//! (one per rule, several for some) is refused with exactly one violation of the expected
//! rule, or by the reader when the schema already forbids it. The three cases an importer
//! must refuse clearly are checked for their message too.

use crate::common;

use std::collections::BTreeSet;

use common::fmi3::{cases, edit, Verdict, BASE, CAUSALITIES, VARIABILITIES};
use model_description::*;

fn read(xml: &str) -> ModelDescription3 {
    ModelDescription3::from_xml(xml).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_base_description_is_valid() {
    let md = read(BASE);
    assert_eq!(md.validate(), Ok(()));
    assert_eq!(md.shape(md.variable("y").unwrap()), Some(vec![3]));
}

#[test]
fn each_case_breaks_exactly_its_rule_once() {
    let mut covered = BTreeSet::new();
    for case in cases() {
        match (case.verdict, ModelDescription3::from_xml(&case.xml)) {
            (Verdict::ParseError, Err(_)) => {}
            (Verdict::ParseError, Ok(_)) => panic!("{}: read without error", case.name),
            (Verdict::Violates(_), Err(e)) => panic!("{}: {e}", case.name),
            (Verdict::Violates(rule), Ok(md)) => {
                let violations = md.validate().expect_err(case.name);
                assert_eq!(violations.len(), 1, "{}: {violations:#?}", case.name);
                assert_eq!(violations[0].rule, rule, "{}: {}", case.name, violations[0]);
                covered.insert(rule);
            }
        }
    }
    // Every rule has a case (the list is the enum's, in its order).
    let all = [
        Rule3::FmiVersion,
        Rule3::Header,
        Rule3::MissingInterface,
        Rule3::ModelIdentifier,
        Rule3::DefaultExperiment,
        Rule3::DuplicateDefinition,
        Rule3::DuplicateName,
        Rule3::VariableName,
        Rule3::DuplicateValueReference,
        Rule3::IndependentVariable,
        Rule3::CausalityVariability,
        Rule3::InitialNotAllowed,
        Rule3::StartRequired,
        Rule3::StartForbidden,
        Rule3::StructuralParameter,
        Rule3::ArrayDimension,
        Rule3::StartCount,
        Rule3::DeclaredType,
        Rule3::Unit,
        Rule3::Derivative,
        Rule3::Previous,
        Rule3::Clocks,
        Rule3::Bounds,
        Rule3::BinaryStart,
        Rule3::ModelStructure,
        Rule3::Dependencies,
    ];
    let missing: Vec<&Rule3> = all.iter().filter(|r| !covered.contains(r)).collect();
    assert!(missing.is_empty(), "rules without a case: {missing:?}");
}

fn only_violation(xml: &str) -> Violation3 {
    let mut v = read(xml).validate().unwrap_err();
    assert_eq!(v.len(), 1, "{v:#?}");
    v.remove(0)
}

#[test]
fn a_dimension_naming_a_missing_variable_names_the_array_and_the_reference() {
    let v = only_violation(&edit(
        r#"<Dimension valueReference="1"/>"#,
        r#"<Dimension valueReference="99"/>"#,
    ));
    assert_eq!(v.rule, Rule3::ArrayDimension);
    assert_eq!(v.variable.as_deref(), Some("y"));
    assert_eq!(
        v.to_string(),
        "variable `y`: dimension 1 of the array: valueReference=99 is not the value reference of any variable"
    );
}

#[test]
fn an_empty_instantiation_token_is_refused() {
    let v = only_violation(&edit(
        r#"instantiationToken="{0d3c0f5e-8b1e-4c1a-9d62-3f7a2b9c1e00}""#,
        r#"instantiationToken="  ""#,
    ));
    assert_eq!(
        (v.rule, v.variable.clone(), v.to_string()),
        (
            Rule3::Header,
            None,
            "instantiationToken is empty".to_string()
        )
    );
}

#[test]
fn a_negative_dimension_is_a_parse_error() {
    let e = ModelDescription3::from_xml(&edit(
        r#"<Dimension start="2"/>"#,
        r#"<Dimension start="-1"/>"#,
    ))
    .unwrap_err();
    assert!(
        e.to_string().contains(
            "invalid value \"-1\": expected a non-negative integer (the size of an array dimension)"
        ),
        "{e}"
    );
}

#[test]
fn every_violation_is_reported_not_just_the_first() {
    let xml = edit(r#"modelName="Base""#, r#"modelName="""#)
        .replace(r#"derivative="4""#, r#"derivative="99""#)
        .replace(
            r#"<Dimension valueReference="1"/>"#,
            r#"<Dimension valueReference="98"/>"#,
        );
    let rules: Vec<Rule3> = read(&xml)
        .validate()
        .unwrap_err()
        .iter()
        .map(|v| v.rule)
        .collect();
    assert_eq!(
        rules,
        [Rule3::Header, Rule3::Derivative, Rule3::ArrayDimension]
    );
}

#[test]
fn the_initial_table_matches_the_standard_cell_by_cell() {
    use Causality3 as C;
    use Initial as I;
    use Variability as V;
    // (causality, variability) -> allowed initial values, from FMI 3.0 sections 2.4.7.4 and
    // 2.4.7.5; every other cell is forbidden.
    let legal: &[(C, V, &[I])] = &[
        (C::Output, V::Constant, &[I::Exact]),
        (C::Local, V::Constant, &[I::Exact]),
        (C::Parameter, V::Fixed, &[I::Exact]),
        (C::Parameter, V::Tunable, &[I::Exact]),
        (C::StructuralParameter, V::Fixed, &[I::Exact]),
        (C::StructuralParameter, V::Tunable, &[I::Exact]),
        (
            C::CalculatedParameter,
            V::Fixed,
            &[I::Approx, I::Calculated],
        ),
        (
            C::CalculatedParameter,
            V::Tunable,
            &[I::Approx, I::Calculated],
        ),
        (C::Local, V::Fixed, &[I::Approx, I::Calculated]),
        (C::Local, V::Tunable, &[I::Approx, I::Calculated]),
        (C::Input, V::Discrete, &[I::Exact]),
        (C::Input, V::Continuous, &[I::Exact]),
        (
            C::Output,
            V::Discrete,
            &[I::Exact, I::Approx, I::Calculated],
        ),
        (
            C::Output,
            V::Continuous,
            &[I::Exact, I::Approx, I::Calculated],
        ),
        (C::Local, V::Discrete, &[I::Exact, I::Approx, I::Calculated]),
        (
            C::Local,
            V::Continuous,
            &[I::Exact, I::Approx, I::Calculated],
        ),
        (C::Independent, V::Continuous, &[]),
    ];
    let mut cells = 0;
    for c in CAUSALITIES {
        for v in VARIABILITIES {
            let expected = legal.iter().find(|(lc, lv, _)| *lc == c && *lv == v);
            let rule = initial_rule3(c, v);
            assert_eq!(
                rule.map(|r| r.allowed),
                expected.map(|e| e.2),
                "{c:?} {v:?}"
            );
            assert_eq!(
                forbidden_reason3(c, v).is_some(),
                expected.is_none(),
                "{c:?} {v:?}"
            );
            if let Some(r) = rule {
                assert!(
                    r.default.is_none_or(|d| r.allowed.contains(&d)),
                    "{c:?} {v:?}"
                );
            }
            cells += 1;
        }
    }
    assert_eq!(cells, 35);
}
