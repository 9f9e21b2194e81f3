//! Shared builders for the integration tests.
#![allow(dead_code)]

pub mod fmi3;

use model_description::*;

/// Path of a test data file.
pub fn data(name: &str) -> String {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

pub fn real(start: Option<f64>) -> VariableKind {
    VariableKind::Real(RealAttributes {
        start,
        ..Default::default()
    })
}

/// A valid, minimal Co-Simulation description around `vars`, with a unit "1" declared and
/// the model structure derived.
pub fn around(vars: Vec<ScalarVariable>) -> ModelDescription {
    let mut md = ModelDescription {
        model_name: "test".into(),
        guid: "{00000000-0000-0000-0000-000000000001}".into(),
        co_simulation: Some(CoSimulation {
            model_identifier: "test".into(),
            ..Default::default()
        }),
        unit_definitions: vec![UnitDefinition {
            name: "1".into(),
            base_unit: Some(BaseUnit::default()),
            display_units: vec![],
        }],
        model_variables: vars,
        ..Default::default()
    };
    md.model_structure = ModelStructure::derive(&md.model_variables);
    md
}

/// A description using every optional element and attribute and every variable kind,
/// with strings that need escaping and reals that need all 17 digits.
pub fn rich_description() -> ModelDescription {
    let force = SimpleType {
        name: "Force".into(),
        description: Some("a force <in N> & \"more\"".into()),
        kind: SimpleTypeKind::Real {
            quantity: Some("Force".into()),
            unit: Some("N".into()),
            display_unit: Some("kN".into()),
            relative_quantity: true,
            min: Some(-1e300),
            max: Some(f64::INFINITY),
            nominal: Some(1234.5678901234567),
            unbounded: true,
        },
    };
    let types = vec![
        force,
        SimpleType {
            name: "Count".into(),
            description: None,
            kind: SimpleTypeKind::Integer {
                quantity: Some("Count".into()),
                min: Some(i32::MIN),
                max: Some(i32::MAX),
            },
        },
        SimpleType {
            name: "Switch".into(),
            description: None,
            kind: SimpleTypeKind::Boolean,
        },
        SimpleType {
            name: "Label".into(),
            description: Some("text".into()),
            kind: SimpleTypeKind::String,
        },
        SimpleType {
            name: "Mode".into(),
            description: None,
            kind: SimpleTypeKind::Enumeration {
                quantity: Some("Mode".into()),
                items: vec![
                    EnumItem {
                        name: "off".into(),
                        value: -1,
                        description: Some("switched off".into()),
                    },
                    EnumItem {
                        name: "on".into(),
                        value: 1,
                        description: None,
                    },
                ],
            },
        },
    ];
    let units = vec![
        UnitDefinition {
            name: "s".into(),
            base_unit: Some(BaseUnit {
                s: 1,
                ..Default::default()
            }),
            display_units: vec![],
        },
        UnitDefinition {
            name: "N".into(),
            base_unit: Some(BaseUnit {
                kg: 1,
                m: 1,
                s: -2,
                ..Default::default()
            }),
            display_units: vec![DisplayUnit {
                name: "kN".into(),
                factor: 0.001,
                offset: 0.0,
            }],
        },
        UnitDefinition {
            name: "weird".into(),
            base_unit: Some(BaseUnit {
                kg: -1,
                m: 2,
                s: 3,
                a: -4,
                k: 5,
                mol: -6,
                cd: 7,
                rad: -8,
                factor: 0.1 + 0.2,
                offset: -273.15,
            }),
            display_units: vec![DisplayUnit {
                name: "w&<>\"".into(),
                factor: 3.0,
                offset: 1e-300,
            }],
        },
        UnitDefinition {
            name: "empty".into(),
            base_unit: None,
            display_units: vec![],
        },
        UnitDefinition {
            name: "1".into(),
            base_unit: Some(BaseUnit::default()),
            display_units: vec![DisplayUnit::new("%")],
        },
    ];
    let vars = vec![
        ScalarVariable::new(
            "time",
            0,
            VariableKind::Real(RealAttributes {
                unit: Some("s".into()),
                ..Default::default()
            }),
        )
        .with(Causality::Independent, Variability::Continuous)
        .with_description("time\twith\ttabs"),
        ScalarVariable::new(
            "Fx[1,12]",
            1,
            VariableKind::Real(RealAttributes {
                declared_type: Some("Force".into()),
                quantity: Some("Force".into()),
                unit: Some("N".into()),
                display_unit: Some("kN".into()),
                relative_quantity: true,
                min: Some(-1e6),
                max: Some(1e6),
                nominal: Some(0.1),
                unbounded: true,
                start: Some(1.0 / 3.0),
                derivative: None,
                reinit: false,
            }),
        )
        .with(Causality::Input, Variability::Continuous)
        .with_description("load on panel <1,12> & \"friends\"\nsecond line\r\nthird"),
        ScalarVariable::new("x", 2, real(Some(-0.0)))
            .with(Causality::Output, Variability::Continuous)
            .with_initial(Some(Initial::Exact)),
        ScalarVariable::new(
            "der(x)",
            3,
            VariableKind::Real(RealAttributes {
                derivative: Some(3),
                reinit: true,
                ..Default::default()
            }),
        )
        .with(Causality::Local, Variability::Continuous)
        .with_initial(Some(Initial::Calculated)),
        ScalarVariable::new("wing.semi_span", 4, real(Some(7.71)))
            .with(Causality::Parameter, Variability::Fixed),
        ScalarVariable::new("c", 5, real(Some(f64::MIN_POSITIVE)))
            .with(Causality::CalculatedParameter, Variability::Tunable)
            .with_initial(Some(Initial::Approx)),
        ScalarVariable::new(
            "n",
            0,
            VariableKind::Integer(IntegerAttributes {
                declared_type: Some("Count".into()),
                quantity: Some("Count".into()),
                min: Some(-5),
                max: Some(i32::MAX),
                start: Some(-5),
            }),
        )
        .with(Causality::Parameter, Variability::Tunable)
        .with_initial(Some(Initial::Exact)),
        ScalarVariable {
            can_handle_multiple_set_per_time_instant: Some(true),
            ..ScalarVariable::new(
                "on",
                0,
                VariableKind::Boolean {
                    declared_type: Some("Switch".into()),
                    start: Some(true),
                },
            )
            .with(Causality::Input, Variability::Discrete)
        },
        ScalarVariable::new(
            "off",
            1,
            VariableKind::Boolean {
                declared_type: None,
                start: None,
            },
        )
        .with(Causality::Output, Variability::Discrete),
        ScalarVariable::new(
            "label",
            0,
            VariableKind::String {
                declared_type: Some("Label".into()),
                start: Some("a <b> & 'c' \"d\" ü €".into()),
            },
        )
        .with(Causality::Parameter, Variability::Fixed),
        ScalarVariable::new(
            "empty",
            1,
            VariableKind::String {
                declared_type: None,
                start: Some(String::new()),
            },
        )
        .with(Causality::Local, Variability::Constant),
        ScalarVariable::new(
            "mode",
            1,
            VariableKind::Enumeration(EnumerationAttributes {
                declared_type: "Mode".into(),
                quantity: Some("Mode".into()),
                min: Some(-1),
                max: Some(1),
                start: Some(1),
            }),
        )
        .with(Causality::Input, Variability::Discrete),
        ScalarVariable::new("y", 6, real(None))
            .with(Causality::Output, Variability::Discrete)
            .with_initial(Some(Initial::Calculated)),
    ];
    let mut md = ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "Rich <model> & co".into(),
        guid: "{12345678-9abc-def0-1234-56789abcdef0}".into(),
        description: Some("All \"optional\" things".into()),
        author: Some("gust-uq".into()),
        version: Some("0.1.0".into()),
        copyright: Some("© 2026".into()),
        license: Some("MIT OR Apache-2.0".into()),
        generation_tool: Some("tests".into()),
        generation_date_and_time: Some("2026-12-13T00:00:00Z".into()),
        variable_naming_convention: Some(NamingConvention::Structured),
        number_of_event_indicators: Some(0),
        model_exchange: Some(ModelExchange {
            model_identifier: "rich".into(),
            needs_execution_tool: true,
            completed_integrator_step_not_needed: true,
            can_be_instantiated_only_once_per_process: true,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: true,
            source_files: vec!["a.c".into(), "b & c.c".into()],
        }),
        co_simulation: Some(CoSimulation {
            model_identifier: "rich".into(),
            needs_execution_tool: true,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: true,
            max_output_derivative_order: 3,
            can_run_asynchronuously: true,
            can_be_instantiated_only_once_per_process: true,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: true,
            source_files: vec!["cs.c".into()],
        }),
        unit_definitions: units,
        type_definitions: types,
        log_categories: vec![
            Category {
                name: "logEvents".into(),
                description: Some("events".into()),
            },
            Category {
                name: "logAll".into(),
                description: None,
            },
        ],
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(1.0),
            tolerance: Some(1e-8),
            step_size: Some(0.01),
        }),
        model_variables: vars,
        model_structure: ModelStructure::default(),
    };
    md.model_structure = ModelStructure::derive(&md.model_variables);
    // Exercise every form of dependencies: unspecified, empty, with and without kinds.
    md.model_structure.outputs[0].dependencies = Some(vec![]);
    md.model_structure.outputs[0].dependencies_kind = Some(vec![]);
    md.model_structure.outputs[1].dependencies = Some(vec![2, 8]);
    md.model_structure.outputs[1].dependencies_kind =
        Some(vec![DependencyKind::Dependent, DependencyKind::Discrete]);
    md.model_structure.derivatives[0].dependencies = Some(vec![2, 3, 5, 6, 7]);
    md.model_structure.derivatives[0].dependencies_kind = Some(vec![
        DependencyKind::Dependent,
        DependencyKind::Constant,
        DependencyKind::Fixed,
        DependencyKind::Tunable,
        DependencyKind::Discrete,
    ]);
    md.model_structure.initial_unknowns[0].dependencies = Some(vec![5]);
    md
}

/// splitmix64: a small deterministic generator for randomized tests.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }

    pub fn chance(&mut self, percent: u64) -> bool {
        self.below(100) < percent
    }

    /// Any finite f64 (random bits), or a "nice" decimal.
    pub fn finite(&mut self) -> f64 {
        loop {
            let x = if self.chance(50) {
                f64::from_bits(self.next())
            } else {
                (self.below(2_000_001) as f64 - 1e6) / 1e3
            };
            if x.is_finite() {
                return x;
            }
        }
    }

    /// A string drawn from characters that need escaping, non-ASCII and whitespace.
    pub fn text(&mut self) -> String {
        const ALPHABET: &[char] = &[
            'a', 'Z', '0', ' ', '<', '>', '&', '"', '\'', '\n', '\t', '\r', 'é', '€', '😀', ';',
            '#', '[', ']',
        ];
        let n = self.below(12) as usize;
        (0..n)
            .map(|_| ALPHABET[self.below(ALPHABET.len() as u64) as usize])
            .collect()
    }
}
