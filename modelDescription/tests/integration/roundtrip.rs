//! Write → read round trips: rich hand-built descriptions and randomized ones compare equal,
//! reals come back bit for bit, strings with markup characters come back unchanged.

use crate::common;

use common::{rich_description, Rng};
use model_description::*;

#[test]
fn rich_description_is_valid_and_round_trips() {
    let md = rich_description();
    assert_eq!(md.validate(), Ok(()));
    let xml = md.to_xml();
    let back = ModelDescription::from_xml(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    assert_eq!(back, md);
    // Writing is deterministic and idempotent.
    assert_eq!(back.to_xml(), xml);
}

#[test]
fn reals_round_trip_bit_for_bit() {
    let values = [
        0.1,
        1.0 / 3.0,
        -0.0,
        5e-324,
        f64::MAX,
        -f64::MIN_POSITIVE,
        299_792_458.0,
        1e21,
        1e-7,
        0.1 + 0.2,
    ];
    let vars = values
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            ScalarVariable::new(format!("p{i}"), i as u32, common::real(Some(x)))
                .with(Causality::Parameter, Variability::Fixed)
        })
        .collect();
    let md = common::around(vars);
    let back = ModelDescription::from_xml(&md.to_xml()).unwrap();
    for (v, &x) in back.model_variables.iter().zip(&values) {
        let VariableKind::Real(a) = &v.kind else {
            panic!("{} is not Real", v.name)
        };
        assert_eq!(
            a.start.map(f64::to_bits),
            Some(x.to_bits()),
            "{}: {x:?}",
            v.name
        );
    }
}

#[test]
fn markup_characters_are_escaped_and_restored() {
    let mut md = rich_description();
    let nasty = "<tag attr=\"v\"> & &amp; ]]> '\n\t\r end";
    md.description = Some(nasty.into());
    md.model_variables[1].name = "Fx[1,12]".into();
    let xml = md.to_xml();
    assert!(xml.contains("description=\"&lt;tag attr=&quot;v&quot;&gt; &amp; &amp;amp; ]]&gt; '&#10;&#9;&#13; end\""), "{xml}");
    assert!(xml.contains("name=\"Fx[1,12]\""));
    let back = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(back.description.as_deref(), Some(nasty));
}

#[test]
fn written_xml_uses_the_standards_spelling() {
    let xml = rich_description().to_xml();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName="));
    for needle in [
        "variableNamingConvention=\"structured\"",
        "numberOfEventIndicators=\"0\"",
        "generationDateAndTime=",
        "<CoSimulation modelIdentifier=\"rich\" needsExecutionTool=\"true\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"true\" maxOutputDerivativeOrder=\"3\" canRunAsynchronuously=\"true\" canBeInstantiatedOnlyOncePerProcess=\"true\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"true\">",
        "completedIntegratorStepNotNeeded=\"true\"",
        "<SourceFiles>",
        "<File name=\"b &amp; c.c\"/>",
        "<BaseUnit kg=\"-1\" m=\"2\" s=\"3\" A=\"-4\" K=\"5\" mol=\"-6\" cd=\"7\" rad=\"-8\" factor=\"0.30000000000000004\" offset=\"-273.15\"/>",
        "<DisplayUnit name=\"kN\" factor=\"0.001\"/>",
        "<Real quantity=\"Force\" unit=\"N\" displayUnit=\"kN\" relativeQuantity=\"true\" min=\"-1e300\" max=\"INF\" nominal=\"1234.5678901234567\" unbounded=\"true\"/>",
        "<Item name=\"off\" value=\"-1\" description=\"switched off\"/>",
        "<Category name=\"logAll\"/>",
        "<DefaultExperiment startTime=\"0.0\" stopTime=\"1.0\" tolerance=\"1e-8\" stepSize=\"0.01\"/>",
        "valueReference=\"1\"",
        "causality=\"calculatedParameter\" variability=\"tunable\" initial=\"approx\"",
        "canHandleMultipleSetPerTimeInstant=\"true\"",
        "<Real derivative=\"3\" reinit=\"true\"/>",
        "<Enumeration declaredType=\"Mode\" quantity=\"Mode\" min=\"-1\" max=\"1\" start=\"1\"/>",
        "<Unknown index=\"3\" dependencies=\"\" dependenciesKind=\"\"/>",
        "dependenciesKind=\"dependent constant fixed tunable discrete\"",
        "<InitialUnknowns>",
    ] {
        assert!(xml.contains(needle), "missing {needle}\n{xml}");
    }
}

/// A random description (not necessarily valid: round trips must hold for any content).
fn random_description(rng: &mut Rng) -> ModelDescription {
    let opt_text = |rng: &mut Rng| rng.chance(50).then(|| rng.text());
    let opt_real = |rng: &mut Rng| {
        rng.chance(60).then(|| match rng.below(20) {
            0 => f64::INFINITY,
            1 => f64::NEG_INFINITY,
            _ => rng.finite(),
        })
    };
    let opt_int = |rng: &mut Rng| rng.chance(50).then(|| rng.next() as i32);
    let causalities = [
        Causality::Parameter,
        Causality::CalculatedParameter,
        Causality::Input,
        Causality::Output,
        Causality::Local,
        Causality::Independent,
    ];
    let variabilities = [
        Variability::Constant,
        Variability::Fixed,
        Variability::Tunable,
        Variability::Discrete,
        Variability::Continuous,
    ];
    let initials = [Initial::Exact, Initial::Approx, Initial::Calculated];
    let kinds = [
        DependencyKind::Dependent,
        DependencyKind::Constant,
        DependencyKind::Fixed,
        DependencyKind::Tunable,
        DependencyKind::Discrete,
    ];
    let n = rng.below(30) as usize;
    let mut vars = Vec::with_capacity(n);
    for _ in 0..n {
        let kind = match rng.below(5) {
            0 => VariableKind::Real(RealAttributes {
                declared_type: opt_text(rng),
                quantity: opt_text(rng),
                unit: opt_text(rng),
                display_unit: opt_text(rng),
                relative_quantity: rng.chance(50),
                min: opt_real(rng),
                max: opt_real(rng),
                nominal: opt_real(rng),
                unbounded: rng.chance(50),
                start: opt_real(rng),
                derivative: rng.chance(30).then(|| rng.next() as u32),
                reinit: rng.chance(50),
            }),
            1 => VariableKind::Integer(IntegerAttributes {
                declared_type: opt_text(rng),
                quantity: opt_text(rng),
                min: opt_int(rng),
                max: opt_int(rng),
                start: opt_int(rng),
            }),
            2 => VariableKind::Boolean {
                declared_type: opt_text(rng),
                start: rng.chance(50).then(|| rng.chance(50)),
            },
            3 => VariableKind::String {
                declared_type: opt_text(rng),
                start: opt_text(rng),
            },
            _ => VariableKind::Enumeration(EnumerationAttributes {
                declared_type: rng.text(),
                quantity: opt_text(rng),
                min: opt_int(rng),
                max: opt_int(rng),
                start: opt_int(rng),
            }),
        };
        vars.push(ScalarVariable {
            name: rng.text(),
            value_reference: rng.next() as u32,
            description: opt_text(rng),
            causality: causalities[rng.below(6) as usize],
            variability: variabilities[rng.below(5) as usize],
            initial: rng.chance(60).then(|| initials[rng.below(3) as usize]),
            can_handle_multiple_set_per_time_instant: rng.chance(30).then(|| rng.chance(50)),
            kind,
        });
    }
    let unknowns = |rng: &mut Rng| -> Vec<Unknown> {
        (0..rng.below(5))
            .map(|_| {
                let deps: Option<Vec<u32>> = rng
                    .chance(50)
                    .then(|| (0..rng.below(4)).map(|_| rng.next() as u32).collect());
                let dependencies_kind = rng.chance(50).then(|| {
                    (0..rng.below(4))
                        .map(|_| kinds[rng.below(5) as usize])
                        .collect()
                });
                Unknown {
                    index: rng.next() as u32,
                    dependencies: deps,
                    dependencies_kind,
                }
            })
            .collect()
    };
    let model_structure = ModelStructure {
        outputs: unknowns(rng),
        derivatives: unknowns(rng),
        initial_unknowns: unknowns(rng),
    };
    ModelDescription {
        fmi_version: rng.text(),
        model_name: rng.text(),
        guid: rng.text(),
        description: opt_text(rng),
        author: opt_text(rng),
        version: opt_text(rng),
        copyright: opt_text(rng),
        license: opt_text(rng),
        generation_tool: opt_text(rng),
        generation_date_and_time: opt_text(rng),
        variable_naming_convention: rng.chance(50).then(|| {
            if rng.chance(50) {
                NamingConvention::Flat
            } else {
                NamingConvention::Structured
            }
        }),
        number_of_event_indicators: rng.chance(50).then(|| rng.next() as u32),
        model_exchange: rng.chance(50).then(|| ModelExchange {
            model_identifier: rng.text(),
            needs_execution_tool: rng.chance(50),
            completed_integrator_step_not_needed: rng.chance(50),
            can_be_instantiated_only_once_per_process: rng.chance(50),
            can_not_use_memory_management_functions: rng.chance(50),
            can_get_and_set_fmu_state: rng.chance(50),
            can_serialize_fmu_state: rng.chance(50),
            provides_directional_derivative: rng.chance(50),
            source_files: (0..rng.below(3)).map(|_| rng.text()).collect(),
        }),
        co_simulation: rng.chance(70).then(|| CoSimulation {
            model_identifier: rng.text(),
            needs_execution_tool: rng.chance(50),
            can_handle_variable_communication_step_size: rng.chance(50),
            can_interpolate_inputs: rng.chance(50),
            max_output_derivative_order: rng.next() as u32,
            can_run_asynchronuously: rng.chance(50),
            can_be_instantiated_only_once_per_process: rng.chance(50),
            can_not_use_memory_management_functions: rng.chance(50),
            can_get_and_set_fmu_state: rng.chance(50),
            can_serialize_fmu_state: rng.chance(50),
            provides_directional_derivative: rng.chance(50),
            source_files: (0..rng.below(3)).map(|_| rng.text()).collect(),
        }),
        unit_definitions: (0..rng.below(4))
            .map(|_| UnitDefinition {
                name: rng.text(),
                base_unit: rng.chance(70).then(|| BaseUnit {
                    kg: rng.next() as i32,
                    m: rng.below(5) as i32 - 2,
                    s: rng.below(5) as i32 - 2,
                    a: rng.below(3) as i32,
                    k: rng.below(3) as i32,
                    mol: rng.below(3) as i32,
                    cd: rng.below(3) as i32,
                    rad: rng.below(3) as i32,
                    factor: rng.finite(),
                    offset: if rng.chance(50) { 0.0 } else { rng.finite() },
                }),
                display_units: (0..rng.below(3))
                    .map(|_| DisplayUnit {
                        name: rng.text(),
                        factor: if rng.chance(30) { 1.0 } else { rng.finite() },
                        offset: rng.finite(),
                    })
                    .collect(),
            })
            .collect(),
        type_definitions: (0..rng.below(5))
            .map(|_| SimpleType {
                name: rng.text(),
                description: opt_text(rng),
                kind: match rng.below(5) {
                    0 => SimpleTypeKind::Real {
                        quantity: opt_text(rng),
                        unit: opt_text(rng),
                        display_unit: opt_text(rng),
                        relative_quantity: rng.chance(50),
                        min: opt_real(rng),
                        max: opt_real(rng),
                        nominal: opt_real(rng),
                        unbounded: rng.chance(50),
                    },
                    1 => SimpleTypeKind::Integer {
                        quantity: opt_text(rng),
                        min: opt_int(rng),
                        max: opt_int(rng),
                    },
                    2 => SimpleTypeKind::Boolean,
                    3 => SimpleTypeKind::String,
                    _ => SimpleTypeKind::Enumeration {
                        quantity: opt_text(rng),
                        items: (0..1 + rng.below(3))
                            .map(|_| EnumItem {
                                name: rng.text(),
                                value: rng.next() as i32,
                                description: opt_text(rng),
                            })
                            .collect(),
                    },
                },
            })
            .collect(),
        log_categories: (0..rng.below(3))
            .map(|_| Category {
                name: rng.text(),
                description: opt_text(rng),
            })
            .collect(),
        default_experiment: rng.chance(50).then(|| DefaultExperiment {
            start_time: opt_real(rng),
            stop_time: opt_real(rng),
            tolerance: opt_real(rng),
            step_size: opt_real(rng),
        }),
        model_variables: vars,
        model_structure,
    }
}

#[test]
fn random_descriptions_round_trip() {
    let mut rng = Rng(0x005E_ED0F_F1A1);
    for case in 0..300 {
        let md = random_description(&mut rng);
        let xml = md.to_xml();
        match ModelDescription::from_xml(&xml) {
            Ok(back) => assert_eq!(back, md, "case {case}\n{xml}"),
            Err(e) => panic!("case {case}: {e}\n{xml}"),
        }
    }
}
