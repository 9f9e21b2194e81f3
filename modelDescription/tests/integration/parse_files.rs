//! Hand-written, standard-conforming files parse to the expected values: `full.xml` (every
//! optional element and attribute) compared field by field with a description built in
//! code, and files in the style of the Modelica Reference-FMUs (BouncingBall, Dahlquist,
//! Feedthrough, written from knowledge of their layout).

use crate::common;

use common::data;
use model_description::*;

fn real(f: impl FnOnce(&mut RealAttributes)) -> VariableKind {
    let mut a = RealAttributes::default();
    f(&mut a);
    VariableKind::Real(a)
}

fn sv(
    name: &str,
    vr: u32,
    c: Causality,
    v: Variability,
    initial: Option<Initial>,
    kind: VariableKind,
) -> ScalarVariable {
    ScalarVariable::new(name, vr, kind)
        .with(c, v)
        .with_initial(initial)
}

fn unknown(index: u32, deps: Option<&[u32]>, kinds: Option<&[DependencyKind]>) -> Unknown {
    Unknown {
        index,
        dependencies: deps.map(<[u32]>::to_vec),
        dependencies_kind: kinds.map(<[DependencyKind]>::to_vec),
    }
}

fn expected_full() -> ModelDescription {
    use Causality as C;
    use DependencyKind as D;
    use Variability as V;
    let base = |f: &dyn Fn(&mut BaseUnit)| {
        let mut b = BaseUnit::default();
        f(&mut b);
        Some(b)
    };
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "Full <test> model".into(),
        guid: "{a3c1e2f0-1111-2222-3333-444455556666}".into(),
        description: Some("Says \"hello\" & waves\non two lines".into()),
        author: Some("gust-uq".into()),
        version: Some("1.2.3".into()),
        copyright: Some("(c) 2026 gust-uq".into()),
        license: Some("MIT OR Apache-2.0".into()),
        generation_tool: Some("hand".into()),
        generation_date_and_time: Some("2026-12-13T00:00:00Z".into()),
        variable_naming_convention: Some(NamingConvention::Structured),
        number_of_event_indicators: Some(2),
        model_exchange: Some(ModelExchange {
            model_identifier: "full".into(),
            needs_execution_tool: false,
            completed_integrator_step_not_needed: true,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: true,
            source_files: vec!["model.c".into(), "solver.c".into()],
        }),
        co_simulation: Some(CoSimulation {
            model_identifier: "full".into(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: true,
            max_output_derivative_order: 1,
            can_run_asynchronuously: true,
            can_be_instantiated_only_once_per_process: true,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: true,
            source_files: vec!["cs.c".into()],
        }),
        unit_definitions: vec![
            UnitDefinition {
                name: "m".into(),
                base_unit: base(&|b| b.m = 1),
                display_units: vec![],
            },
            UnitDefinition {
                name: "s".into(),
                base_unit: base(&|b| b.s = 1),
                display_units: vec![],
            },
            UnitDefinition {
                name: "N".into(),
                base_unit: base(&|b| (b.kg, b.m, b.s) = (1, 1, -2)),
                display_units: vec![DisplayUnit {
                    name: "kN".into(),
                    factor: 0.001,
                    offset: 0.0,
                }],
            },
            UnitDefinition {
                name: "rad".into(),
                base_unit: base(&|b| b.rad = 1),
                display_units: vec![DisplayUnit {
                    name: "deg".into(),
                    factor: 57.29577951308232,
                    offset: 0.0,
                }],
            },
            UnitDefinition {
                name: "degC".into(),
                base_unit: base(&|b| (b.k, b.offset) = (1, 273.15)),
                display_units: vec![DisplayUnit {
                    name: "degF".into(),
                    factor: 1.8,
                    offset: 32.0,
                }],
            },
            UnitDefinition {
                name: "all".into(),
                base_unit: Some(BaseUnit {
                    kg: 1,
                    m: 2,
                    s: -3,
                    a: -1,
                    k: 4,
                    mol: 5,
                    cd: 6,
                    rad: -7,
                    factor: 2.5,
                    offset: -0.5,
                }),
                display_units: vec![],
            },
            UnitDefinition {
                name: "none".into(),
                base_unit: None,
                display_units: vec![],
            },
        ],
        type_definitions: vec![
            SimpleType {
                name: "Force".into(),
                description: Some("A force".into()),
                kind: SimpleTypeKind::Real {
                    quantity: Some("Force".into()),
                    unit: Some("N".into()),
                    display_unit: Some("kN".into()),
                    relative_quantity: false,
                    min: Some(-1e6),
                    max: Some(1e6),
                    nominal: Some(1000.0),
                    unbounded: false,
                },
            },
            SimpleType {
                name: "TemperatureDifference".into(),
                description: None,
                kind: SimpleTypeKind::Real {
                    quantity: Some("ThermodynamicTemperature".into()),
                    unit: Some("degC".into()),
                    display_unit: None,
                    relative_quantity: true,
                    min: None,
                    max: None,
                    nominal: None,
                    unbounded: true,
                },
            },
            SimpleType {
                name: "Count".into(),
                description: None,
                kind: SimpleTypeKind::Integer {
                    quantity: Some("Count".into()),
                    min: Some(0),
                    max: Some(100),
                },
            },
            SimpleType {
                name: "Switch".into(),
                description: None,
                kind: SimpleTypeKind::Boolean,
            },
            SimpleType {
                name: "Label".into(),
                description: None,
                kind: SimpleTypeKind::String,
            },
            SimpleType {
                name: "Mode".into(),
                description: Some("Solver mode".into()),
                kind: SimpleTypeKind::Enumeration {
                    quantity: Some("Mode".into()),
                    items: vec![
                        EnumItem {
                            name: "off".into(),
                            value: 0,
                            description: Some("Switched off".into()),
                        },
                        EnumItem {
                            name: "on".into(),
                            value: 1,
                            description: None,
                        },
                        EnumItem {
                            name: "auto".into(),
                            value: 2,
                            description: Some("Automatic".into()),
                        },
                    ],
                },
            },
        ],
        log_categories: vec![
            Category {
                name: "logEvents".into(),
                description: Some("Log events".into()),
            },
            Category {
                name: "logAll".into(),
                description: None,
            },
        ],
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(1.5),
            tolerance: Some(1e-6),
            step_size: Some(0.01),
        }),
        model_variables: vec![
            sv(
                "time",
                0,
                C::Independent,
                V::Continuous,
                None,
                real(|a| (a.quantity, a.unit) = (Some("Time".into()), Some("s".into()))),
            )
            .with_description("Simulation time"),
            sv(
                "x",
                1,
                C::Output,
                V::Continuous,
                Some(Initial::Exact),
                real(|a| {
                    a.declared_type = Some("Force".into());
                    a.quantity = Some("Length".into());
                    a.unit = Some("m".into());
                    (a.min, a.max, a.nominal, a.start) =
                        (Some(-10.0), Some(10.0), Some(2.0), Some(1.5));
                }),
            )
            .with_description("Position"),
            sv(
                "der(x)",
                2,
                C::Local,
                V::Continuous,
                Some(Initial::Calculated),
                real(|a| {
                    a.unit = Some("m".into());
                    a.derivative = Some(2);
                    a.reinit = true;
                }),
            ),
            ScalarVariable {
                can_handle_multiple_set_per_time_instant: Some(false),
                ..sv(
                    "Fx[1,12]",
                    3,
                    C::Input,
                    V::Continuous,
                    None,
                    real(|a| {
                        a.declared_type = Some("Force".into());
                        a.display_unit = Some("kN".into());
                        a.start = Some(-2.5e-3);
                    }),
                )
                .with_description("Load <panel 1,12>")
            },
            sv(
                "wing.sweep",
                4,
                C::Parameter,
                V::Fixed,
                Some(Initial::Exact),
                real(|a| {
                    (a.unit, a.display_unit, a.start) =
                        (Some("rad".into()), Some("deg".into()), Some(0.1));
                }),
            ),
            sv(
                "dT",
                5,
                C::CalculatedParameter,
                V::Fixed,
                Some(Initial::Approx),
                real(|a| {
                    a.declared_type = Some("TemperatureDifference".into());
                    (a.start, a.relative_quantity, a.unbounded) = (Some(20.0), true, true);
                }),
            ),
            sv(
                "n",
                0,
                C::Parameter,
                V::Tunable,
                None,
                VariableKind::Integer(IntegerAttributes {
                    declared_type: Some("Count".into()),
                    quantity: Some("Count".into()),
                    min: Some(1),
                    max: Some(50),
                    start: Some(7),
                }),
            ),
            sv(
                "flag",
                0,
                C::Output,
                V::Discrete,
                Some(Initial::Calculated),
                VariableKind::Boolean {
                    declared_type: Some("Switch".into()),
                    start: None,
                },
            ),
            sv(
                "enabled",
                1,
                C::Input,
                V::Discrete,
                None,
                VariableKind::Boolean {
                    declared_type: None,
                    start: Some(true),
                },
            ),
            sv(
                "label",
                0,
                C::Parameter,
                V::Fixed,
                Some(Initial::Exact),
                VariableKind::String {
                    declared_type: Some("Label".into()),
                    start: Some("a <b> & \"c\"".into()),
                },
            ),
            sv(
                "mode",
                1,
                C::Parameter,
                V::Tunable,
                Some(Initial::Exact),
                VariableKind::Enumeration(EnumerationAttributes {
                    declared_type: "Mode".into(),
                    quantity: Some("Mode".into()),
                    min: Some(0),
                    max: Some(2),
                    start: Some(2),
                }),
            )
            .with_description("Mode"),
            sv(
                "'quoted name'",
                6,
                C::Local,
                V::Constant,
                None,
                real(|a| a.start = Some(std::f64::consts::PI)),
            ),
            sv(
                "y",
                7,
                C::Output,
                V::Continuous,
                None,
                real(|a| a.unit = Some("N".into())),
            ),
        ],
        model_structure: ModelStructure {
            outputs: vec![
                unknown(2, Some(&[]), Some(&[])),
                unknown(8, None, None),
                unknown(13, Some(&[2, 4]), Some(&[D::Dependent, D::Constant])),
            ],
            derivatives: vec![unknown(
                3,
                Some(&[2, 4, 5, 7]),
                Some(&[D::Fixed, D::Tunable, D::Discrete, D::Dependent]),
            )],
            initial_unknowns: vec![
                unknown(3, Some(&[2]), None),
                unknown(6, None, None),
                unknown(8, None, None),
                unknown(13, None, None),
            ],
        },
    }
}

#[test]
fn full_file_parses_to_the_expected_values() {
    let md = ModelDescription::from_xml(&data("full.xml")).unwrap_or_else(|e| panic!("{e}"));
    let expected = expected_full();
    // Field by field first, so that a failure points at the part that differs.
    assert_eq!(md.unit_definitions, expected.unit_definitions);
    assert_eq!(md.type_definitions, expected.type_definitions);
    for (got, want) in md.model_variables.iter().zip(&expected.model_variables) {
        assert_eq!(got, want, "variable {}", want.name);
    }
    assert_eq!(md.model_structure, expected.model_structure);
    assert_eq!(md, expected);
    assert_eq!(md.validate(), Ok(()));
    // And it survives our own writer.
    assert_eq!(ModelDescription::from_xml(&md.to_xml()).unwrap(), md);
}

#[test]
fn full_file_queries() {
    let md = ModelDescription::from_xml(&data("full.xml")).unwrap();
    let names = |it: &mut dyn Iterator<Item = &ScalarVariable>| {
        it.map(|v| v.name.clone()).collect::<Vec<_>>()
    };
    assert_eq!(names(&mut md.outputs()), ["x", "flag", "y"]);
    assert_eq!(names(&mut md.inputs()), ["Fx[1,12]", "enabled"]);
    assert_eq!(
        names(&mut md.parameters()),
        ["wing.sweep", "n", "label", "mode"]
    );
    let fx = md.variable("Fx[1,12]").unwrap();
    assert_eq!(fx.value_kind(), ValueKind::Real);
    assert_eq!(fx.unit(), None, "Fx has no unit attribute of its own");
    assert_eq!(
        md.effective_unit(fx),
        Some("N"),
        "inherited from declaredType Force"
    );
    assert_eq!(
        md.variable_by_ref(ValueKind::Integer, 1).unwrap().name,
        "mode",
        "Enumeration shares Integer refs"
    );
    assert_eq!(
        md.variable_by_ref(ValueKind::Boolean, 1).unwrap().name,
        "enabled"
    );
    assert_eq!(
        md.variable_by_ref(ValueKind::String, 0).unwrap().name,
        "label"
    );
    assert!(md.variable_by_ref(ValueKind::String, 1).is_none());
    assert_eq!(md.index_of("y"), Some(13));
    let lookup = md.lookup();
    assert_eq!(lookup.variable("dT").unwrap().value_reference, 5);
    assert_eq!(lookup.index_of("der(x)"), Some(3));
    assert_eq!(
        lookup.variable_by_ref(ValueKind::Real, 7).unwrap().name,
        "y"
    );
    // Defaults of the table: n (parameter, tunable) is exact, y (output, continuous) calculated,
    // the input Fx has none.
    assert_eq!(
        md.variable("n").unwrap().effective_initial(),
        Some(Initial::Exact)
    );
    assert_eq!(
        md.variable("y").unwrap().effective_initial(),
        Some(Initial::Calculated)
    );
    assert_eq!(fx.effective_initial(), None);
}

#[test]
fn bouncing_ball_reference_style() {
    let md =
        ModelDescription::from_xml(&data("bouncing_ball.xml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(md.validate(), Ok(()));
    assert_eq!(md.model_name, "BouncingBall");
    assert_eq!(md.guid, "{1AE5E10D-9521-4DE3-80B9-D0EAAA7D5AF1}");
    assert_eq!(md.number_of_event_indicators, Some(1));
    let cs = md.co_simulation.as_ref().unwrap();
    assert!(
        cs.can_handle_variable_communication_step_size
            && cs.can_get_and_set_fmu_state
            && !cs.can_interpolate_inputs
    );
    assert_eq!(cs.source_files, ["all.c"]);
    assert_eq!(
        md.model_exchange.as_ref().unwrap().model_identifier,
        "BouncingBall"
    );
    assert_eq!(md.model_variables.len(), 8);
    let g = md.variable("g").unwrap();
    assert_eq!(
        (g.causality, g.variability),
        (Causality::Parameter, Variability::Fixed)
    );
    let VariableKind::Real(a) = &g.kind else {
        panic!("g is Real")
    };
    assert_eq!(a.start, Some(-9.81));
    assert_eq!(md.effective_unit(g), Some("m/s2"));
    let v_min = md.variable("v_min").unwrap();
    assert_eq!(
        (
            v_min.causality,
            v_min.variability,
            v_min.effective_initial()
        ),
        (
            Causality::Local,
            Variability::Constant,
            Some(Initial::Exact)
        )
    );
    let VariableKind::Real(der_v) = &md.variable("der(v)").unwrap().kind else {
        panic!()
    };
    assert_eq!(der_v.derivative, Some(4));
    assert_eq!(
        md.default_experiment,
        Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(3.0),
            tolerance: None,
            step_size: Some(0.01)
        })
    );
    // The derived structure equals the one the file declares.
    assert_eq!(
        ModelStructure::derive(&md.model_variables),
        md.model_structure
    );
}

#[test]
fn dahlquist_reference_style() {
    let md = ModelDescription::from_xml(&data("dahlquist.xml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(md.validate(), Ok(()));
    assert_eq!(md.unit_definitions, vec![]);
    assert_eq!(
        md.co_simulation.as_ref().unwrap().source_files,
        Vec::<String>::new()
    );
    assert_eq!(md.model_structure.derivatives, vec![Unknown::new(3)]);
    assert_eq!(md.model_structure.initial_unknowns, vec![Unknown::new(3)]);
    assert_eq!(
        ModelStructure::derive(&md.model_variables),
        md.model_structure
    );
    let k = md.variable("k").unwrap();
    assert_eq!(k.value_kind(), ValueKind::Real);
    assert_eq!(md.parameters().count(), 1);
}

#[test]
fn feedthrough_reference_style() {
    let md = ModelDescription::from_xml(&data("feedthrough.xml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(md.validate(), Ok(()));
    assert_eq!(md.inputs().count(), 5);
    assert_eq!(md.outputs().count(), 5);
    // Causality and variability omitted: input, continuous by default.
    let u = md.variable("Float64_continuous_input").unwrap();
    assert_eq!(
        (u.causality, u.variability),
        (Causality::Input, Variability::Continuous)
    );
    let p = md.variable("Float64_fixed_parameter").unwrap();
    assert_eq!(p.effective_initial(), Some(Initial::Exact));
    let e = md.variable("Enumeration_input").unwrap();
    assert_eq!(e.value_kind(), ValueKind::Integer);
    assert_eq!(
        md.variable_by_ref(ValueKind::Integer, 33).unwrap().name,
        "Enumeration_input"
    );
    let VariableKind::String { start, .. } = &md.variable("String_parameter").unwrap().kind else {
        panic!()
    };
    assert_eq!(start.as_deref(), Some("Set me!"));
    let SimpleTypeKind::Enumeration { items, .. } = &md.simple_type("Option").unwrap().kind else {
        panic!()
    };
    assert_eq!(
        items
            .iter()
            .map(|i| (i.name.as_str(), i.value))
            .collect::<Vec<_>>(),
        [("Option 1", 1), ("Option 2", 2)]
    );
    let out = &md.model_structure.outputs[4];
    assert_eq!(
        (
            out.index,
            out.dependencies.as_deref(),
            out.dependencies_kind.as_deref()
        ),
        (
            14,
            Some(&[13u32][..]),
            Some(&[DependencyKind::Dependent][..])
        )
    );
    assert_eq!(md.default_experiment.as_ref().unwrap().stop_time, Some(2.0));
    assert_eq!(ModelDescription::from_xml(&md.to_xml()).unwrap(), md);
}

#[test]
fn modelica_tool_style_with_aliases_and_annotations() {
    let md = ModelDescription::from_xml(&data("openmodelica_style.xml"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        md.validate(),
        Ok(()),
        "aliases of one Real value reference are legal"
    );
    assert!(md.co_simulation.is_none() && md.model_exchange.is_some());
    let aliases: Vec<&str> = md
        .model_variables
        .iter()
        .filter(|v| v.value_kind() == ValueKind::Real && v.value_reference == 1)
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(aliases, ["inertia1.w", "inertia2.w", "w_out"]);
    assert_eq!(
        md.variable_by_ref(ValueKind::Real, 1).unwrap().name,
        "inertia1.w",
        "the first alias"
    );
    let w_out = md.variable("w_out").unwrap();
    assert_eq!(md.effective_unit(w_out), Some("rad/s"));
    assert_eq!(
        md.outputs().map(|v| v.name.as_str()).collect::<Vec<_>>(),
        ["w_out"]
    );
    let VariableKind::Enumeration(e) = &md.variable("initType").unwrap().kind else {
        panic!()
    };
    assert_eq!(
        (e.declared_type.as_str(), e.start),
        ("Modelica.Blocks.Types.Init", Some(3))
    );
    assert_eq!(md.log_categories.len(), 11);
    assert_eq!(
        md.default_experiment.as_ref().unwrap().tolerance,
        Some(1e-6)
    );
    assert_eq!(
        ModelStructure::derive(&md.model_variables)
            .initial_unknowns
            .iter()
            .map(|u| u.index)
            .collect::<Vec<_>>(),
        [3, 4, 6, 9]
    );
    assert_eq!(ModelDescription::from_xml(&md.to_xml()).unwrap(), md);
}

#[test]
fn byte_order_mark_and_bytes_input() {
    let text = format!("\u{FEFF}{}", data("dahlquist.xml"));
    let a = ModelDescription::from_xml(&text).unwrap();
    let b = ModelDescription::from_bytes(text.as_bytes()).unwrap();
    assert_eq!(a, b);
}
