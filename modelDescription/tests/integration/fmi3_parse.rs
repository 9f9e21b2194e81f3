//! The FMI 3.0 reader: a hand-written description with every type, both kinds of array
//! dimensions, String and Binary starts and every `ModelStructure` list is read field by
//! field into the expected value; malformed values are refused with an error that says
//! where and why.

use crate::common;

use common::data;
use model_description::*;

fn var(name: &str, vr: u32, ty: Type3, f: impl FnOnce(&mut Variable3)) -> Variable3 {
    let mut v = Variable3::new(name, vr, ty);
    f(&mut v);
    v
}

fn param(v: &mut Variable3, variability: Variability) {
    v.causality = Causality3::Parameter;
    v.variability = Some(variability);
}

fn unknown(vr: u32, deps: Option<&[u32]>, kinds: Option<&[&str]>) -> Unknown3 {
    Unknown3 {
        value_reference: vr,
        dependencies: deps.map(<[u32]>::to_vec),
        dependencies_kind: kinds.map(|k| k.iter().map(|s| s.to_string()).collect()),
    }
}

fn some(s: &str) -> Option<String> {
    Some(s.to_string())
}

fn type_def(name: &str, ty: Type3, f: impl FnOnce(&mut TypeDefinition3)) -> TypeDefinition3 {
    let mut t = TypeDefinition3 {
        name: name.into(),
        ty,
        description: None,
        quantity: None,
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        nominal: None,
        items: Vec::new(),
    };
    f(&mut t);
    t
}

fn expected_variables() -> Vec<Variable3> {
    use Type3 as T;
    use Variability as V;
    vec![
        var("time", 0, T::Float64, |v| {
            v.causality = Causality3::Independent;
            v.variability = Some(V::Continuous);
        }),
        var("n", 1, T::UInt64, |v| {
            v.description = some("Number of points");
            v.causality = Causality3::StructuralParameter;
            v.variability = Some(V::Fixed);
            v.start = Some(Start3::Integer(vec![3]));
            v.min = some("1");
        }),
        var("x", 2, T::Float64, |v| {
            v.causality = Causality3::Output;
            v.initial = Some(Initial::Exact);
            v.declared_type = some("Position");
            v.quantity = some("Length");
            v.unit = some("m");
            v.display_unit = some("km");
            v.min = some("-50");
            v.max = some("50");
            v.nominal = Some(3.0);
            v.start = Some(Start3::Float(vec![1.5, -25.0, 0.0]));
            v.dimensions = vec![Dimension::ValueReference(1)];
        }),
        var("der(x)", 3, T::Float64, |v| {
            v.derivative = Some(2);
            v.reinit = true;
            v.intermediate_update = true;
            v.dimensions = vec![Dimension::ValueReference(1)];
        }),
        var("T", 4, T::Float32, |v| {
            v.causality = Causality3::Input;
            v.declared_type = some("Temp");
            v.can_handle_multiple_set_per_time_instant = Some(false);
            v.start = Some(Start3::Float(vec![293.15]));
        }),
        var("i8", 5, T::Int8, |v| {
            param(v, V::Tunable);
            v.start = Some(Start3::Integer(vec![-128, 127, 0, 1, 2, 3]));
            v.dimensions = vec![Dimension::Start(2), Dimension::Start(3)];
        }),
        var("u8", 6, T::UInt8, |v| {
            param(v, V::Fixed);
            v.start = Some(Start3::Integer(vec![255]));
        }),
        var("i16", 7, T::Int16, |v| {
            param(v, V::Fixed);
            v.declared_type = some("Small");
            v.start = Some(Start3::Integer(vec![-300]));
        }),
        var("u16", 8, T::UInt16, |v| {
            param(v, V::Fixed);
            v.start = Some(Start3::Integer(vec![65535]));
        }),
        var("i32", 9, T::Int32, |v| {
            param(v, V::Fixed);
            v.start = Some(Start3::Integer(vec![i32::MIN.into()]));
        }),
        var("u32", 10, T::UInt32, |v| {
            param(v, V::Fixed);
            v.start = Some(Start3::Integer(vec![u32::MAX.into()]));
        }),
        var("i64", 11, T::Int64, |v| {
            param(v, V::Fixed);
            v.start = Some(Start3::Integer(vec![i64::MIN.into()]));
            v.max = some("9223372036854775807");
        }),
        var("u64", 12, T::UInt64, |v| {
            param(v, V::Fixed);
            v.declared_type = some("Size");
            v.start = Some(Start3::Integer(vec![u64::MAX.into()]));
        }),
        var("b", 13, T::Boolean, |v| {
            param(v, V::Fixed);
            v.declared_type = some("Switch");
            v.start = Some(Start3::Boolean(vec![true, false, true, false]));
            v.dimensions = vec![Dimension::Start(4)];
        }),
        var("s", 14, T::String, |v| {
            param(v, V::Fixed);
            v.declared_type = some("Text");
            v.description = some("Two strings");
            v.start = Some(Start3::String(vec![
                "a \"quoted\" one".into(),
                String::new(),
            ]));
            v.dimensions = vec![Dimension::Start(2)];
        }),
        var("bin", 15, T::Binary, |v| {
            param(v, V::Fixed);
            v.declared_type = some("Bytes");
            v.mime_type = some("application/x-test");
            v.max_size = Some(8);
            v.start = Some(Start3::Binary(vec![vec![0x00, 0xff, 0x10]]));
        }),
        var("bin_attr", 16, T::Binary, |v| {
            param(v, V::Fixed);
            v.start = Some(Start3::Binary(vec![vec![0xca, 0xfe]]));
        }),
        var("mode", 17, T::Enumeration, |v| {
            v.causality = Causality3::Output;
            v.variability = Some(V::Discrete);
            v.declared_type = some("Mode");
            v.min = some("-1");
            v.max = some("1");
            v.initial = Some(Initial::Exact);
            v.start = Some(Start3::Integer(vec![-1]));
        }),
        var("tick", 18, T::Clock, |v| {
            v.causality = Causality3::Input;
            v.declared_type = some("Tick");
        }),
        var("z", 19, T::Float64, |v| {
            v.variability = Some(V::Discrete);
            v.initial = Some(Initial::Exact);
            v.start = Some(Start3::Float(vec![0.0]));
            v.clocks = vec![18];
            v.previous = Some(20);
        }),
        var("z_previous", 20, T::Float64, |v| {
            v.variability = Some(V::Discrete);
            v.initial = Some(Initial::Exact);
            v.start = Some(Start3::Float(vec![0.0]));
            v.clocks = vec![18];
        }),
        var("indicator", 21, T::Float64, |_| {}),
    ]
}

fn expected_full() -> ModelDescription3 {
    use Type3 as T;
    ModelDescription3 {
        fmi_version: "3.0".into(),
        model_name: "Full <3.0> model".into(),
        instantiation_token: "{5b0e1f6a-3c2d-4e8f-9a1b-7c6d5e4f3a2b}".into(),
        description: some("Every type, both kinds of dimensions, every ModelStructure list"),
        author: some("gust-uq"),
        version: some("3.1.4"),
        copyright: some("(c) 2026 gust-uq"),
        license: some("MIT OR Apache-2.0"),
        generation_tool: some("hand"),
        generation_date_and_time: some("2026-12-13T00:00:00Z"),
        variable_naming_convention: Some(NamingConvention::Structured),
        model_exchange: Some(Interface3 {
            model_identifier: "full_me".into(),
            needs_execution_tool: false,
            can_be_instantiated_only_once_per_process: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: false,
            provides_directional_derivatives: true,
            provides_adjoint_derivatives: false,
            provides_per_element_dependencies: true,
        }),
        co_simulation: Some(CoSimulation3 {
            common: Interface3 {
                model_identifier: "full_cs".into(),
                needs_execution_tool: true,
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                provides_adjoint_derivatives: true,
                ..Interface3::default()
            },
            can_handle_variable_communication_step_size: true,
            fixed_internal_step_size: Some(0.001),
            max_output_derivative_order: 2,
            recommended_intermediate_input_smoothness: 1,
            provides_intermediate_update: true,
            might_return_early_from_do_step: true,
            can_return_early_after_intermediate_update: true,
            has_event_mode: true,
            provides_evaluate_discrete_states: true,
        }),
        scheduled_execution: Some(Interface3 {
            model_identifier: "full_se".into(),
            provides_directional_derivatives: true,
            ..Interface3::default()
        }),
        unit_definitions: vec![
            UnitDefinition {
                name: "m".into(),
                base_unit: Some(BaseUnit {
                    m: 1,
                    ..BaseUnit::default()
                }),
                display_units: vec![
                    DisplayUnit {
                        name: "mm".into(),
                        factor: 1000.0,
                        offset: 0.0,
                    },
                    DisplayUnit {
                        name: "km".into(),
                        factor: 0.001,
                        offset: 0.5,
                    },
                ],
            },
            UnitDefinition {
                name: "K".into(),
                base_unit: Some(BaseUnit {
                    k: 1,
                    offset: 273.15,
                    ..BaseUnit::default()
                }),
                display_units: vec![],
            },
        ],
        type_definitions: vec![
            type_def("Position", T::Float64, |t| {
                t.description = some("A length");
                t.quantity = some("Length");
                t.unit = some("m");
                t.display_unit = some("mm");
                t.min = some("-100");
                t.max = some("100");
                t.nominal = Some(2.5);
            }),
            type_def("Temp", T::Float32, |t| {
                t.unit = some("K");
                t.min = some("0");
            }),
            type_def("Small", T::Int16, |t| {
                t.quantity = some("Count");
                t.min = some("-300");
                t.max = some("300");
            }),
            type_def("Size", T::UInt64, |t| t.max = some("18446744073709551615")),
            type_def("Switch", T::Boolean, |t| t.description = some("On or off")),
            type_def("Text", T::String, |_| {}),
            type_def("Bytes", T::Binary, |_| {}),
            type_def("Mode", T::Enumeration, |t| {
                t.quantity = some("Mode");
                t.items = vec![
                    ("off".into(), -1, some("Switched off")),
                    ("on".into(), 1, None),
                ];
            }),
            type_def("Tick", T::Clock, |_| {}),
        ],
        log_categories: vec![
            Category {
                name: "logEvents".into(),
                description: some("Events"),
            },
            Category {
                name: "logStatusError".into(),
                description: None,
            },
        ],
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.5),
            stop_time: Some(10.0),
            tolerance: Some(1e-6),
            step_size: Some(0.25),
        }),
        model_variables: expected_variables(),
        model_structure: ModelStructure3 {
            outputs: vec![
                unknown(2, Some(&[2, 4]), Some(&["dependent", "constant"])),
                unknown(17, None, None),
            ],
            continuous_state_derivatives: vec![unknown(3, Some(&[2]), None)],
            clocked_states: vec![unknown(19, Some(&[]), None)],
            initial_unknowns: vec![unknown(3, Some(&[2, 4]), Some(&["dependent", "dependent"]))],
            event_indicators: vec![unknown(21, Some(&[2]), None)],
        },
    }
}

#[test]
fn the_full_description_reads_field_by_field() {
    let md = ModelDescription3::from_xml(&data("fmi3_full.xml")).unwrap();
    let expected = expected_full();
    // Variable by variable first, so that a difference names the variable.
    assert_eq!(md.model_variables.len(), expected.model_variables.len());
    for (got, want) in md.model_variables.iter().zip(&expected.model_variables) {
        assert_eq!(got, want, "variable {}", want.name);
    }
    assert_eq!(md.type_definitions, expected.type_definitions);
    assert_eq!(md.model_structure, expected.model_structure);
    assert_eq!(md, expected);
    assert_eq!(md.validate(), Ok(()));
    let every_type: std::collections::BTreeSet<Type3> =
        md.model_variables.iter().map(|v| v.ty).collect();
    assert_eq!(
        every_type.len(),
        Type3::ALL.len(),
        "all 15 types are exercised"
    );
}

#[test]
fn shapes_resolve_both_kinds_of_dimensions() {
    let md = ModelDescription3::from_xml(&data("fmi3_full.xml")).unwrap();
    let shape = |name: &str| md.shape(md.variable(name).unwrap());
    assert_eq!(shape("x"), Some(vec![3]));
    assert_eq!(shape("i8"), Some(vec![2, 3]));
    assert_eq!(shape("time"), Some(vec![]));
    assert_eq!(md.effective_unit(md.variable("T").unwrap()), Some("K"));
}

#[test]
fn bytes_with_a_byte_order_mark_read_the_same() {
    let text = data("fmi3_full.xml");
    let mut bytes = "\u{FEFF}".as_bytes().to_vec();
    bytes.extend_from_slice(text.as_bytes());
    assert_eq!(
        ModelDescription3::from_bytes(&bytes).unwrap(),
        ModelDescription3::from_xml(&text).unwrap()
    );
    let e = ModelDescription3::from_bytes(b"<fmiModelDescription \xff/>").unwrap_err();
    assert!(matches!(e.kind, ParseErrorKind::Encoding(_)), "{e}");
}

#[test]
fn the_version_is_sniffed_from_the_root_alone() {
    assert_eq!(sniff_fmi_version(&data("fmi3_full.xml")).unwrap(), "3.0");
    assert_eq!(sniff_fmi_version(&data("dahlquist.xml")).unwrap(), "2.0");
    // Everything after the root's start tag is not read, broken or not.
    let broken =
        "\u{FEFF}<?xml version=\"1.0\"?><!-- c --><fmiModelDescription fmiVersion=\"3.1\"><<<";
    assert_eq!(sniff_fmi_version(broken).unwrap(), "3.1");
    let e = sniff_fmi_version("<fmiModelDescription modelName=\"m\"/>").unwrap_err();
    assert_eq!(
        (e.kind, e.attribute.as_deref()),
        (ParseErrorKind::MissingAttribute, Some("fmiVersion"))
    );
    let e = sniff_fmi_version("<html/>").unwrap_err();
    assert!(matches!(e.kind, ParseErrorKind::WrongRoot { .. }), "{e}");
    assert_eq!(
        sniff_fmi_version("  ").unwrap_err().kind,
        ParseErrorKind::EmptyDocument
    );
}

/// A description with one variable element `var` (and the independent variable).
fn with_variable(var: &str) -> String {
    format!(
        r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>
    {var}
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#
    )
}

fn parse_error(var: &str) -> ParseError {
    ModelDescription3::from_xml(&with_variable(var)).unwrap_err()
}

#[test]
fn a_negative_dimension_is_refused_plainly() {
    let e = parse_error(
        r#"<Float64 name="a" valueReference="1" start="0"><Dimension start="-1"/></Float64>"#,
    );
    assert_eq!(e.attribute.as_deref(), Some("start"));
    assert_eq!(e.element.as_deref(), Some("Float64 name=\"a\"/Dimension"));
    assert_eq!(e.line, 5, "{e}");
    assert!(
        e.to_string().ends_with(
            "invalid value \"-1\": expected a non-negative integer (the size of an array dimension)"
        ),
        "{e}"
    );
}

#[test]
fn a_dimension_needs_exactly_one_of_start_and_value_reference() {
    for (dimension, says) in [
        (r#"<Dimension start="2" valueReference="0"/>"#, "has both"),
        (r#"<Dimension/>"#, "has neither"),
    ] {
        let e = parse_error(&format!(
            r#"<Float64 name="a" valueReference="1">{dimension}</Float64>"#
        ));
        let ParseErrorKind::Constraint(message) = &e.kind else {
            panic!("{dimension}: {e}");
        };
        assert!(message.contains(says), "{message}");
        assert!(message.contains("exactly one"), "{message}");
    }
}

#[test]
fn numeric_values_outside_their_type_are_refused() {
    for (var, value, expected) in [
        (
            r#"<Int8 name="a" valueReference="1" start="300"/>"#,
            "300",
            "8-bit",
        ),
        (
            r#"<Int8 name="a" valueReference="1" start="1 -129"/>"#,
            "-129",
            "8-bit",
        ),
        (
            r#"<UInt8 name="a" valueReference="1" start="-1"/>"#,
            "-1",
            "unsigned 8-bit",
        ),
        (
            r#"<Int16 name="a" valueReference="1" max="32768"/>"#,
            "32768",
            "16-bit",
        ),
        (
            r#"<UInt32 name="a" valueReference="1" start="4294967296"/>"#,
            "4294967296",
            "unsigned 32-bit",
        ),
        (
            r#"<UInt64 name="a" valueReference="1" start="18446744073709551616"/>"#,
            "18446744073709551616",
            "unsigned 64-bit",
        ),
        (
            r#"<Int64 name="a" valueReference="1" start="1.5"/>"#,
            "1.5",
            "64-bit",
        ),
        (
            r#"<Float32 name="a" valueReference="1" start="1e39"/>"#,
            "1e39",
            "32-bit float",
        ),
        (
            r#"<Float64 name="a" valueReference="1" start="1 two"/>"#,
            "two",
            "real number",
        ),
        (
            r#"<Boolean name="a" valueReference="1" start="yes"/>"#,
            "yes",
            "boolean",
        ),
        (
            r#"<Binary name="a" valueReference="1" start="abc"/>"#,
            "abc",
            "hexadecimal",
        ),
        (
            r#"<Binary name="a" valueReference="1"><Start value="0g"/></Binary>"#,
            "0g",
            "hexadecimal",
        ),
        (
            r#"<Enumeration name="a" valueReference="1" declaredType="E" start="9223372036854775808"/>"#,
            "9223372036854775808",
            "64-bit",
        ),
    ] {
        let e = parse_error(var);
        let ParseErrorKind::InvalidValue {
            value: v,
            expected: x,
        } = &e.kind
        else {
            panic!("{var}: {e}");
        };
        assert_eq!(v, value, "{var}");
        assert!(x.contains(expected), "{var}: {x}");
    }
}

#[test]
fn schema_violations_inside_variables_are_refused() {
    let e = parse_error(r#"<Enumeration name="a" valueReference="1"/>"#);
    assert_eq!(
        (e.kind, e.attribute.as_deref()),
        (ParseErrorKind::MissingAttribute, Some("declaredType"))
    );
    let e = parse_error(r#"<Float64 name="a" valueReference="1"><Start value="1"/></Float64>"#);
    assert!(
        matches!(e.kind, ParseErrorKind::UnexpectedElement { .. }),
        "{e}"
    );
    let e = parse_error(r#"<Real name="a" valueReference="1"/>"#);
    assert!(
        matches!(e.kind, ParseErrorKind::UnexpectedElement { .. }),
        "{e}"
    );
    let e = parse_error(
        r#"<Binary name="a" valueReference="1" start="00"><Start value="01"/></Binary>"#,
    );
    assert!(matches!(e.kind, ParseErrorKind::Constraint(_)), "{e}");
    let e = parse_error(r#"<Float64 name="a" valueReference="-1"/>"#);
    assert_eq!(e.attribute.as_deref(), Some("valueReference"));
    let e = ModelDescription3::from_xml(
        r#"<fmiModelDescription fmiVersion="3.0" modelName="m"><ModelVariables/><ModelStructure/></fmiModelDescription>"#,
    )
    .unwrap_err();
    assert_eq!(e.attribute.as_deref(), Some("instantiationToken"));
    let e = ModelDescription3::from_xml(
        r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t"><ModelVariables/></fmiModelDescription>"#,
    )
    .unwrap_err();
    assert_eq!(
        e.kind,
        ParseErrorKind::MissingElement {
            child: "ModelStructure"
        }
    );
    let e = ModelDescription3::from_xml(&with_variable("").replace(
        "<ModelStructure/>",
        r#"<ModelStructure><Output valueReference="1" dependenciesKind="sometimes"/></ModelStructure>"#,
    ))
    .unwrap_err();
    assert!(
        matches!(&e.kind, ParseErrorKind::InvalidValue { value, .. } if value == "sometimes"),
        "{e}"
    );
}

#[test]
fn unknown_root_children_are_skipped() {
    let xml = with_variable("").replace(
        "<ModelStructure/>",
        "<ModelStructure/><Terminals><Terminal name=\"t\"><TerminalMemberVariable/></Terminal></Terminals>",
    );
    let md = ModelDescription3::from_xml(&xml).unwrap();
    assert_eq!(md.model_variables.len(), 1);
}
