//! Each rule of the standard other than the causality table (see causality_table.rs),
//! broken on purpose in an otherwise valid description: the violation carries the rule
//! and names the offending variable, and no unrelated rule fires.

use crate::common;

use std::collections::BTreeSet;

use common::{around, real, rich_description};
use model_description::*;

fn var<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut ScalarVariable {
    md.model_variables
        .iter_mut()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

fn real_attrs<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut RealAttributes {
    match &mut var(md, name).kind {
        VariableKind::Real(a) => a,
        _ => panic!("{name} is not Real"),
    }
}

fn rederive(md: &mut ModelDescription) {
    md.model_structure = ModelStructure::derive(&md.model_variables);
}

/// The violations, asserting that every one is of `rule` (and there is at least one).
fn only(md: &ModelDescription, rule: Rule) -> Vec<RuleViolation> {
    let violations = md.validate().expect_err("must be rejected");
    let rules: BTreeSet<Rule> = violations.iter().map(|v| v.rule).collect();
    assert_eq!(rules, BTreeSet::from([rule]), "{violations:#?}");
    violations
}

/// Exactly one violation, of `rule`, about `variable`, whose message names it.
fn one(md: &ModelDescription, rule: Rule, variable: &str) -> RuleViolation {
    let mut violations = only(md, rule);
    assert_eq!(violations.len(), 1, "{violations:#?}");
    let v = violations.remove(0);
    assert_eq!(v.variable.as_deref(), Some(variable), "{v:?}");
    assert!(
        v.message.contains(&format!("`{variable}`")),
        "message must name the variable: {}",
        v.message
    );
    let shown = v.to_string();
    assert!(
        shown.contains(&format!("[{rule}]")) && shown.contains(variable),
        "Display: {shown}"
    );
    v
}

/// Exactly one violation, of `rule`, about no single variable, whose message contains `needle`.
fn general(md: &ModelDescription, rule: Rule, needle: &str) -> RuleViolation {
    let mut violations = only(md, rule);
    assert_eq!(violations.len(), 1, "{violations:#?}");
    let v = violations.remove(0);
    assert_eq!(v.variable, None);
    assert!(
        v.message.contains(needle),
        "{:?} must contain {needle:?}",
        v.message
    );
    v
}

#[test]
fn the_base_descriptions_are_valid() {
    assert_eq!(rich_description().validate(), Ok(()));
    assert_eq!(around(vec![]).validate(), Ok(()));
}

#[test]
fn header_rules() {
    let mut md = rich_description();
    md.fmi_version = "3.0".into();
    general(&md, Rule::FmiVersion, "3.0");

    let mut md = rich_description();
    md.guid = String::new();
    general(&md, Rule::Header, "guid");

    let mut md = rich_description();
    md.model_exchange = None;
    md.co_simulation = None;
    general(&md, Rule::MissingInterface, "CoSimulation");

    let mut md = rich_description();
    md.co_simulation.as_mut().unwrap().model_identifier = "1 bad-id".into();
    general(&md, Rule::ModelIdentifier, "1 bad-id");

    let mut md = rich_description();
    md.default_experiment = Some(DefaultExperiment {
        start_time: Some(2.0),
        stop_time: Some(1.0),
        tolerance: Some(0.0),
        step_size: Some(f64::NAN),
    });
    let v = only(&md, Rule::DefaultExperiment);
    assert_eq!(v.len(), 3, "{v:#?}");
}

#[test]
fn duplicate_definitions() {
    let mut md = rich_description();
    let unit = md.unit_definitions[0].clone();
    md.unit_definitions.push(unit);
    general(&md, Rule::DuplicateDefinition, "unit \"s\"");

    let mut md = rich_description();
    md.unit_definitions[1]
        .display_units
        .push(DisplayUnit::new("kN"));
    general(&md, Rule::DuplicateDefinition, "kN");

    let mut md = rich_description();
    let t = md.type_definitions[1].clone();
    md.type_definitions.push(t);
    general(&md, Rule::DuplicateDefinition, "Count");

    let mut md = rich_description();
    md.type_definitions[2].name = "x".into();
    var(&mut md, "on").kind = VariableKind::Boolean {
        declared_type: Some("x".into()),
        start: Some(true),
    };
    general(&md, Rule::DuplicateDefinition, "name of a variable");

    let mut md = rich_description();
    if let SimpleTypeKind::Enumeration { items, .. } = &mut md.type_definitions[4].kind {
        items.push(EnumItem {
            name: "again".into(),
            value: 1,
            description: None,
        });
    }
    general(&md, Rule::DuplicateDefinition, "same value 1");

    let mut md = rich_description();
    md.log_categories.push(Category {
        name: "logAll".into(),
        description: None,
    });
    general(&md, Rule::DuplicateDefinition, "logAll");
}

#[test]
fn names_must_be_non_empty_unique_and_structured() {
    let mut md = around(vec![ScalarVariable::new("", 0, real(None))]);
    rederive(&mut md);
    let v = only(&md, Rule::EmptyName);
    assert!(v[0].message.contains("index 1"), "{}", v[0].message);

    let vars = vec![
        ScalarVariable::new("x", 0, real(Some(1.0))).with(Causality::Parameter, Variability::Fixed),
        ScalarVariable::new("x", 1, real(Some(2.0))).with(Causality::Parameter, Variability::Fixed),
    ];
    let v = one(&around(vars), Rule::DuplicateName, "x");
    assert!(
        v.message.contains("index 2") && v.message.contains("first at index 1"),
        "{}",
        v.message
    );

    let vars = vec![ScalarVariable::new("two\nlines", 0, real(None))];
    let v = one(&around(vars), Rule::FlatName, "two\nlines");
    assert!(v.message.contains("line feed"), "{}", v.message);

    let vars = vec![ScalarVariable::new("Fx[1, 2]", 0, real(None))];
    let mut md = around(vars);
    assert_eq!(
        md.validate(),
        Ok(()),
        "any non-empty name is fine under the flat convention"
    );
    md.variable_naming_convention = Some(NamingConvention::Structured);
    let v = one(&md, Rule::StructuredName, "Fx[1, 2]");
    assert!(v.message.contains("character 6"), "{}", v.message);
}

#[test]
fn independent_variable_rules() {
    let t = |name: &str| {
        ScalarVariable::new(name, 0, real(None))
            .with(Causality::Independent, Variability::Continuous)
    };
    let mut second = t("t2");
    second.value_reference = 1;
    let v = one(
        &around(vec![t("t1"), second]),
        Rule::IndependentVariable,
        "t2",
    );
    assert!(v.message.contains("`t1`"), "{}", v.message);

    let mut with_start = t("time");
    with_start.kind = real(Some(0.0));
    one(&around(vec![with_start]), Rule::StartForbidden, "time");

    let integer = ScalarVariable::new("k", 0, VariableKind::Integer(IntegerAttributes::default()))
        .with(Causality::Independent, Variability::Continuous);
    let violations = around(vec![integer]).validate().unwrap_err();
    let rules: BTreeSet<Rule> = violations.iter().map(|v| v.rule).collect();
    assert_eq!(
        rules,
        BTreeSet::from([Rule::IndependentVariable, Rule::ContinuousNotReal]),
        "{violations:#?}"
    );
}

#[test]
fn start_values_required_by_variability_and_initial() {
    // A constant needs a start value.
    let mut md = rich_description();
    var(&mut md, "empty").kind = VariableKind::String {
        declared_type: None,
        start: None,
    };
    let v = one(&md, Rule::StartRequired, "empty");
    assert!(v.message.contains("constant"), "{}", v.message);
    // An input needs a start value.
    let mut md = rich_description();
    real_attrs(&mut md, "Fx[1,12]").start = None;
    let v = one(&md, Rule::StartRequired, "Fx[1,12]");
    assert!(v.message.contains("input"), "{}", v.message);
    // initial="calculated" forbids it.
    let mut md = rich_description();
    real_attrs(&mut md, "der(x)").start = Some(0.0);
    one(&md, Rule::StartForbidden, "der(x)");
    // initial="approx" requires it.
    let mut md = rich_description();
    real_attrs(&mut md, "c").start = None;
    one(&md, Rule::StartRequired, "c");
}

#[test]
fn only_real_can_be_continuous() {
    let mut md = rich_description();
    var(&mut md, "n").variability = Variability::Continuous;
    // parameter + continuous is also a forbidden combination; use a local to isolate the rule.
    var(&mut md, "n").causality = Causality::Local;
    var(&mut md, "n").initial = Some(Initial::Exact);
    rederive(&mut md);
    let v = one(&md, Rule::ContinuousNotReal, "n");
    assert!(v.message.contains("Integer"), "{}", v.message);

    // Absent variability means continuous, which a Boolean cannot be.
    let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><CoSimulation modelIdentifier="m"/>
      <ModelVariables><ScalarVariable name="b" valueReference="0" causality="input"><Boolean start="true"/></ScalarVariable></ModelVariables>
      <ModelStructure/></fmiModelDescription>"#;
    let md = ModelDescription::from_xml(xml).unwrap();
    let v = one(&md, Rule::ContinuousNotReal, "b");
    assert!(
        v.message.contains("defaults to continuous"),
        "{}",
        v.message
    );
}

#[test]
fn units_must_be_declared() {
    let mut md = rich_description();
    real_attrs(&mut md, "x").unit = Some("furlong".into());
    let v = one(&md, Rule::UndeclaredUnit, "x");
    assert!(v.message.contains("furlong"));

    let mut md = rich_description();
    real_attrs(&mut md, "x").unit = Some("N".into());
    real_attrs(&mut md, "x").display_unit = Some("lbf".into());
    let v = one(&md, Rule::UndeclaredDisplayUnit, "x");
    assert!(
        v.message
            .contains("\"lbf\" is not a DisplayUnit of its unit \"N\""),
        "{}",
        v.message
    );

    // Display unit of the unit inherited from the declared type is accepted.
    let mut md = rich_description();
    real_attrs(&mut md, "Fx[1,12]").unit = None;
    assert_eq!(md.validate(), Ok(()));

    // A simple type's unit is checked as well.
    let mut md = rich_description();
    if let SimpleTypeKind::Real { unit, .. } = &mut md.type_definitions[0].kind {
        *unit = Some("parsec".into());
    }
    real_attrs(&mut md, "Fx[1,12]").display_unit = None;
    let violations = md.validate().unwrap_err();
    assert!(
        violations
            .iter()
            .any(|v| v.rule == Rule::UndeclaredUnit && v.message.contains("parsec")),
        "{violations:#?}"
    );
}

#[test]
fn declared_types_must_exist_and_match() {
    let mut md = rich_description();
    real_attrs(&mut md, "x").declared_type = Some("Nope".into());
    one(&md, Rule::UnknownDeclaredType, "x");

    let mut md = rich_description();
    real_attrs(&mut md, "x").declared_type = Some("Count".into());
    let v = one(&md, Rule::DeclaredTypeMismatch, "x");
    assert!(
        v.message.contains("Integer") && v.message.contains("Real"),
        "{}",
        v.message
    );

    let mut md = rich_description();
    if let VariableKind::Enumeration(a) = &mut var(&mut md, "mode").kind {
        a.declared_type = "Switch".into();
    }
    one(&md, Rule::DeclaredTypeMismatch, "mode");
}

#[test]
fn value_reference_aliases() {
    // An output and a local sharing a value reference: a legal alias.
    let mut md = rich_description();
    real_attrs(&mut md, "y").start = None;
    var(&mut md, "y").value_reference = var(&mut md, "x").value_reference;
    assert_eq!(md.validate(), Ok(()));

    // Same number in different base types: not an alias at all.
    let mut md = rich_description();
    var(&mut md, "on").value_reference = 7;
    var(&mut md, "n").value_reference = 7;
    var(&mut md, "label").value_reference = 7;
    assert_eq!(md.validate(), Ok(()));

    // Two inputs cannot share storage.
    let mut vars = vec![
        ScalarVariable::new("u1", 3, real(Some(0.0)))
            .with(Causality::Input, Variability::Continuous),
        ScalarVariable::new("u2", 3, real(Some(0.0)))
            .with(Causality::Input, Variability::Continuous),
    ];
    let v = one(&around(vars.clone()), Rule::ValueReferenceAlias, "u2");
    assert!(
        v.message.contains("`u1`") && v.message.contains("valueReference 3"),
        "{}",
        v.message
    );

    // Nor an input and a parameter.
    vars[1] = vars[1]
        .clone()
        .with(Causality::Parameter, Variability::Tunable);
    one(&around(vars), Rule::ValueReferenceAlias, "u2");

    // Enumeration shares Integer's value references.
    let mut md = rich_description();
    var(&mut md, "mode").value_reference = 0; // n is Integer parameter 0
    let v = one(&md, Rule::ValueReferenceAlias, "mode");
    assert!(v.message.contains("`n`"), "{}", v.message);

    // A constant aliased with a non-constant.
    let vars = vec![
        ScalarVariable::new("k", 0, real(Some(1.0))).with(Causality::Local, Variability::Constant),
        ScalarVariable::new("z", 0, real(None)).with(Causality::Local, Variability::Continuous),
    ];
    let v = one(&around(vars), Rule::ValueReferenceAlias, "z");
    assert!(v.message.contains("constant `k`"), "{}", v.message);
}

#[test]
fn bounds() {
    let mut md = rich_description();
    let a = real_attrs(&mut md, "Fx[1,12]");
    (a.min, a.max) = (Some(1.0), Some(0.0));
    a.start = Some(0.5);
    let violations = md.validate().unwrap_err();
    assert!(
        violations
            .iter()
            .any(|v| v.rule == Rule::MinGreaterThanMax && v.message.contains("`Fx[1,12]`")),
        "{violations:#?}"
    );

    let mut md = rich_description();
    real_attrs(&mut md, "Fx[1,12]").start = Some(2e6);
    let v = one(&md, Rule::StartOutOfBounds, "Fx[1,12]");
    assert!(v.message.contains("> max"), "{}", v.message);

    // The declared type's bounds apply when the variable has none.
    let mut md = rich_description();
    let a = real_attrs(&mut md, "Fx[1,12]");
    (a.min, a.max, a.start) = (None, None, Some(-2e300));
    let v = one(&md, Rule::StartOutOfBounds, "Fx[1,12]");
    assert!(v.message.contains("< min -1e300"), "{}", v.message);

    let mut md = rich_description();
    if let VariableKind::Integer(a) = &mut var(&mut md, "n").kind {
        a.start = Some(-6);
    }
    one(&md, Rule::StartOutOfBounds, "n");
}

#[test]
fn nan_and_infinite_values() {
    let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><CoSimulation modelIdentifier="m"/>
      <ModelVariables><ScalarVariable name="p" valueReference="0" causality="parameter" variability="fixed"><Real start="NaN"/></ScalarVariable></ModelVariables>
      <ModelStructure/></fmiModelDescription>"#;
    let md = ModelDescription::from_xml(xml).expect("NaN is an xs:double, so it parses");
    let v = one(&md, Rule::NonFiniteValue, "p");
    assert!(v.message.contains("start is NaN"));

    let md = ModelDescription::from_xml(&xml.replace("NaN", "-INF")).unwrap();
    let v = one(&md, Rule::NonFiniteValue, "p");
    assert!(v.message.contains("start is infinite"));

    // Infinite bounds are meaningful and accepted.
    let md = ModelDescription::from_xml(
        &xml.replace("start=\"NaN\"", "start=\"1\" min=\"-INF\" max=\"INF\""),
    )
    .unwrap();
    assert_eq!(md.validate(), Ok(()));
}

#[test]
fn enumeration_values_must_be_items() {
    let mut md = rich_description();
    if let VariableKind::Enumeration(a) = &mut var(&mut md, "mode").kind {
        (a.min, a.max, a.start) = (None, None, Some(0));
    }
    let v = one(&md, Rule::EnumerationValue, "mode");
    assert!(v.message.contains("start 0"), "{}", v.message);
}

#[test]
fn derivative_attribute() {
    for (target, needle) in [
        (0, "outside"),
        (99, "outside"),
        (4, "itself"),
        (7, "Integer"),
    ] {
        let mut md = rich_description();
        real_attrs(&mut md, "der(x)").derivative = Some(target);
        // Keep the structure as written: only the attribute is wrong.
        let violations = md.validate().unwrap_err();
        let v = violations
            .iter()
            .find(|v| v.rule == Rule::DerivativeAttribute)
            .unwrap_or_else(|| panic!("derivative={target}: {violations:#?}"));
        assert_eq!(v.variable.as_deref(), Some("der(x)"));
        assert!(v.message.contains(needle), "{}", v.message);
    }
}

#[test]
fn outputs_list_exactly_the_outputs_in_order() {
    let mut md = rich_description();
    md.model_structure.outputs.remove(1); // "off"
    let v = one(&md, Rule::Outputs, "off");
    assert!(v.message.contains("missing"), "{}", v.message);

    let mut md = rich_description();
    md.model_structure.outputs.push(Unknown::new(5)); // wing.semi_span, a parameter
    let v = one(&md, Rule::Outputs, "wing.semi_span");
    assert!(
        v.message.contains("causality is parameter"),
        "{}",
        v.message
    );

    let mut md = rich_description();
    let again = md.model_structure.outputs[0].clone();
    md.model_structure.outputs.push(again);
    let v = one(&md, Rule::Outputs, "x");
    assert!(v.message.contains("more than once"), "{}", v.message);

    let mut md = rich_description();
    md.model_structure.outputs.swap(0, 2);
    let v = only(&md, Rule::Outputs);
    assert_eq!(v.len(), 1);
    assert!(
        v[0].message.contains("not in the order"),
        "{}",
        v[0].message
    );
}

#[test]
fn derivatives_point_at_derivatives() {
    let mut md = rich_description();
    md.model_structure.derivatives.push(Unknown::new(3)); // x: no derivative attribute
    let v = one(&md, Rule::Derivatives, "x");
    assert!(
        v.message.contains("no derivative attribute"),
        "{}",
        v.message
    );

    let mut md = rich_description();
    let again = md.model_structure.derivatives[0].clone();
    md.model_structure.derivatives.push(again);
    one(&md, Rule::Derivatives, "der(x)");
}

#[test]
fn initial_unknowns_exactly_the_required_set_ascending() {
    let mut md = rich_description();
    md.model_structure.initial_unknowns.retain(|u| u.index != 6); // c: a calculatedParameter
    let v = one(&md, Rule::InitialUnknowns, "c");
    assert!(v.message.contains("missing"), "{}", v.message);

    let mut md = rich_description();
    md.model_structure.initial_unknowns.push(Unknown::new(3)); // x: output with initial exact
    md.model_structure.initial_unknowns.sort_by_key(|u| u.index);
    let v = one(&md, Rule::InitialUnknowns, "x");
    assert!(
        v.message.contains("not an initial unknown"),
        "{}",
        v.message
    );

    let mut md = rich_description();
    md.model_structure.initial_unknowns.reverse();
    let v = only(&md, Rule::InitialUnknowns);
    assert!(
        v.iter()
            .all(|v| v.message.contains("not strictly ascending")),
        "{v:#?}"
    );

    // A state with initial approx becomes an initial unknown; so does its derivative.
    let mut md = rich_description();
    var(&mut md, "x").initial = Some(Initial::Approx);
    let v = one(&md, Rule::InitialUnknowns, "x");
    assert!(v.message.contains("missing"), "{}", v.message);
    rederive(&mut md);
    assert_eq!(md.validate(), Ok(()));
}

#[test]
fn indices_and_dependencies_in_range() {
    let mut md = rich_description();
    md.model_structure.derivatives.push(Unknown::new(0));
    general(&md, Rule::IndexOutOfRange, "index 0");

    let mut md = rich_description();
    md.model_structure.initial_unknowns.push(Unknown::new(14));
    general(
        &md,
        Rule::IndexOutOfRange,
        "Unknown index 14 is outside 1..=13",
    );

    let mut md = rich_description();
    md.model_structure.outputs[1].dependencies = Some(vec![2, 14]);
    md.model_structure.outputs[1].dependencies_kind = None;
    let v = one(&md, Rule::DependencyOutOfRange, "off");
    assert!(v.message.contains("dependency 14"), "{}", v.message);

    let mut md = rich_description();
    md.model_structure.outputs[1].dependencies_kind = Some(vec![DependencyKind::Dependent]);
    let v = one(&md, Rule::DependenciesKind, "off");
    assert!(v.message.contains("2 dependencies but 1"), "{}", v.message);

    let mut md = rich_description();
    md.model_structure.outputs[2].dependencies_kind = Some(vec![DependencyKind::Fixed]);
    let v = one(&md, Rule::DependenciesKind, "y");
    assert!(v.message.contains("without dependencies"), "{}", v.message);
}

#[test]
fn all_violations_are_reported_at_once() {
    let mut md = rich_description();
    md.fmi_version = "1.0".into();
    real_attrs(&mut md, "x").unit = Some("furlong".into());
    var(&mut md, "wing.semi_span").variability = Variability::Continuous;
    md.model_variables[9].name = "x".into(); // label → duplicate of x
    md.model_structure.outputs.clear();
    let violations = md.validate().unwrap_err();
    let rules: Vec<Rule> = violations.iter().map(|v| v.rule).collect();
    for rule in [
        Rule::FmiVersion,
        Rule::UndeclaredUnit,
        Rule::CausalityVariability,
        Rule::DuplicateName,
        Rule::Outputs,
    ] {
        assert!(rules.contains(&rule), "{rule} missing from {violations:#?}");
    }
    assert_eq!(
        violations
            .iter()
            .filter(|v| v.rule == Rule::Outputs)
            .count(),
        3,
        "x, off and y are missing from Outputs"
    );
}

/// Rust debug text (`Some(..)`, `None`, capitalised enum variants) in a message.
fn debug_text(message: &str) -> Option<&'static str> {
    [
        "Some(",
        "None",
        "Calculated",
        "Exact",
        "Approx",
        "Output",
        "Input",
    ]
    .into_iter()
    .find(|w| message.contains(w))
}

#[test]
fn messages_speak_the_standards_spelling_not_rust_debug_text() {
    // An output listed among the initial unknowns (its initial is exact) and a
    // calculatedParameter missing from them (the issue saw `initial Some(Calculated)`).
    let mut md = rich_description();
    md.model_structure.initial_unknowns.retain(|u| u.index != 6);
    let missing = one(&md, Rule::InitialUnknowns, "c");
    assert!(
        missing
            .message
            .contains("causality calculatedParameter, initial approx"),
        "{}",
        missing.message
    );
    let mut md = rich_description();
    md.model_structure.initial_unknowns.push(Unknown::new(3));
    md.model_structure.initial_unknowns.sort_by_key(|u| u.index);
    let extra = one(&md, Rule::InitialUnknowns, "x");
    assert!(
        extra.message.contains("causality output, initial exact"),
        "{}",
        extra.message
    );
    for message in [&missing.message, &extra.message] {
        assert_eq!(debug_text(message), None, "{message}");
    }
}
