//! `ModelStructure::derive` builds a structure that validates: for hand-picked variable
//! sets, for a unit the size of the project's aerodynamic FMU, and for random legal
//! variable lists drawn from the causality table.

use crate::common;

use common::{around, real, Rng};
use model_description::*;

#[test]
fn derive_follows_section_2_2_8() {
    let vars = vec![
        ScalarVariable::new("time", 0, real(None))
            .with(Causality::Independent, Variability::Continuous),
        ScalarVariable::new("y_exact", 1, real(Some(0.0)))
            .with(Causality::Output, Variability::Continuous)
            .with_initial(Some(Initial::Exact)),
        ScalarVariable::new("y_calc", 2, real(None))
            .with(Causality::Output, Variability::Continuous),
        ScalarVariable::new("p", 3, real(Some(1.0))).with(Causality::Parameter, Variability::Fixed),
        ScalarVariable::new("q", 4, real(None))
            .with(Causality::CalculatedParameter, Variability::Fixed),
        ScalarVariable::new("s", 5, real(Some(0.0)))
            .with(Causality::Local, Variability::Continuous)
            .with_initial(Some(Initial::Approx)),
        ScalarVariable::new(
            "der(s)",
            6,
            VariableKind::Real(RealAttributes {
                derivative: Some(6),
                ..Default::default()
            }),
        ),
        ScalarVariable::new("y_approx", 7, real(Some(2.0)))
            .with(Causality::Output, Variability::Discrete)
            .with_initial(Some(Initial::Approx)),
        ScalarVariable::new("u", 8, real(Some(0.0)))
            .with(Causality::Input, Variability::Continuous),
    ];
    let ms = ModelStructure::derive(&vars);
    let indices = |l: &[Unknown]| l.iter().map(|u| u.index).collect::<Vec<_>>();
    assert_eq!(indices(&ms.outputs), [2, 3, 8], "every output, in order");
    assert_eq!(indices(&ms.derivatives), [7]);
    // Outputs approx/calculated (3, 8), the calculated parameter (5), the state with
    // initial approx (6) and its derivative, calculated by default (7); not the exact output (2).
    assert_eq!(indices(&ms.initial_unknowns), [3, 5, 6, 7, 8]);
    assert!(ms
        .outputs
        .iter()
        .chain(&ms.initial_unknowns)
        .all(|u| u.dependencies.is_none() && u.dependencies_kind.is_none()));
    assert_eq!(around(vars).validate(), Ok(()));
}

#[test]
fn derive_validates_for_a_unit_the_size_of_the_aero_fmu() {
    let md = aero_like(6, 24, 3);
    assert!(
        md.model_variables.len() > 1700,
        "{}",
        md.model_variables.len()
    );
    assert_eq!(md.validate(), Ok(()));
    assert_eq!(ModelDescription::from_xml(&md.to_xml()).unwrap(), md);
}

/// A description shaped like the project's aerodynamic unit: geometry and flight
/// parameters, Fx/Fy/Fz per panel and their tangent channels, structured names.
pub fn aero_like(nc: usize, ns: usize, tangents: usize) -> ModelDescription {
    let mut vars = vec![ScalarVariable::new(
        "time",
        0,
        VariableKind::Real(RealAttributes {
            unit: Some("s".into()),
            ..Default::default()
        }),
    )
    .with(Causality::Independent, Variability::Continuous)];
    let unit = |u: &str, start: Option<f64>| {
        VariableKind::Real(RealAttributes {
            unit: Some(u.into()),
            start,
            ..Default::default()
        })
    };
    for (name, u, start) in [
        ("wing.semi_span", "m", 7.71),
        ("wing.root_chord", "m", 2.12),
        ("wing.taper", "1", 0.2),
        ("V_inf", "m/s", 50.0),
    ] {
        let vr = vars.len() as u32;
        vars.push(
            ScalarVariable::new(name, vr, unit(u, Some(start)))
                .with(Causality::Parameter, Variability::Fixed),
        );
    }
    vars.push(
        ScalarVariable::new(
            "wing.naca",
            0,
            VariableKind::Integer(IntegerAttributes {
                start: Some(2417),
                ..Default::default()
            }),
        )
        .with(Causality::Parameter, Variability::Fixed),
    );
    vars.push(
        ScalarVariable::new(
            "tangents",
            0,
            VariableKind::Boolean {
                declared_type: None,
                start: Some(false),
            },
        )
        .with(Causality::Parameter, Variability::Fixed),
    );
    for k in 0..=tangents {
        for c in ["Fx", "Fy", "Fz"] {
            for i in 1..=nc {
                for j in 1..=ns {
                    let name = if k == 0 {
                        format!("{c}[{i},{j}]")
                    } else {
                        format!("d{c}[{k},{i},{j}]")
                    };
                    let vr = vars.len() as u32;
                    vars.push(
                        ScalarVariable::new(name, vr, unit("N", None))
                            .with(Causality::Output, Variability::Continuous)
                            .with_initial(Some(Initial::Calculated))
                            .with_description("load at the bound-vortex midpoint of panel (i, j)"),
                    );
                }
            }
        }
    }
    let base = |kg, m, s| {
        Some(BaseUnit {
            kg,
            m,
            s,
            ..Default::default()
        })
    };
    let mut md = ModelDescription {
        model_name: "aero".into(),
        guid: "{aero}".into(),
        variable_naming_convention: Some(NamingConvention::Structured),
        co_simulation: Some(CoSimulation {
            model_identifier: "fmu_aero".into(),
            can_handle_variable_communication_step_size: true,
            ..Default::default()
        }),
        unit_definitions: vec![
            UnitDefinition {
                name: "s".into(),
                base_unit: base(0, 0, 1),
                display_units: vec![],
            },
            UnitDefinition {
                name: "m".into(),
                base_unit: base(0, 1, 0),
                display_units: vec![],
            },
            UnitDefinition {
                name: "1".into(),
                base_unit: base(0, 0, 0),
                display_units: vec![],
            },
            UnitDefinition {
                name: "m/s".into(),
                base_unit: base(0, 1, -1),
                display_units: vec![],
            },
            UnitDefinition {
                name: "N".into(),
                base_unit: base(1, 1, -2),
                display_units: vec![],
            },
        ],
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(1.0),
            tolerance: None,
            step_size: Some(0.01),
        }),
        model_variables: vars,
        ..Default::default()
    };
    md.model_structure = ModelStructure::derive(&md.model_variables);
    md
}

/// The legal (causality, variability, allowed initial values) cells of FMI 2.0 section 2.2.7.
const CELLS: &[(Causality, Variability, &[Option<Initial>])] = {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    &[
        (C::Output, V::Constant, &[None, Some(I::Exact)]),
        (C::Local, V::Constant, &[None, Some(I::Exact)]),
        (C::Parameter, V::Fixed, &[None, Some(I::Exact)]),
        (C::Parameter, V::Tunable, &[None, Some(I::Exact)]),
        (
            C::CalculatedParameter,
            V::Fixed,
            &[None, Some(I::Approx), Some(I::Calculated)],
        ),
        (
            C::CalculatedParameter,
            V::Tunable,
            &[None, Some(I::Approx), Some(I::Calculated)],
        ),
        (
            C::Local,
            V::Fixed,
            &[None, Some(I::Approx), Some(I::Calculated)],
        ),
        (
            C::Local,
            V::Tunable,
            &[None, Some(I::Approx), Some(I::Calculated)],
        ),
        (C::Input, V::Discrete, &[None]),
        (C::Input, V::Continuous, &[None]),
        (
            C::Output,
            V::Discrete,
            &[None, Some(I::Exact), Some(I::Approx), Some(I::Calculated)],
        ),
        (
            C::Output,
            V::Continuous,
            &[None, Some(I::Exact), Some(I::Approx), Some(I::Calculated)],
        ),
        (
            C::Local,
            V::Discrete,
            &[None, Some(I::Exact), Some(I::Approx), Some(I::Calculated)],
        ),
        (
            C::Local,
            V::Continuous,
            &[None, Some(I::Exact), Some(I::Approx), Some(I::Calculated)],
        ),
    ]
};

#[test]
fn derive_validates_for_random_legal_variable_lists() {
    let mut rng = Rng(7);
    for case in 0..300 {
        let n = 1 + rng.below(40) as usize;
        let mut vars: Vec<ScalarVariable> = Vec::with_capacity(n);
        let mut counts = [0u32; 4];
        for i in 0..n {
            let (c, v, initials) = CELLS[rng.below(CELLS.len() as u64) as usize];
            let initial = initials[rng.below(initials.len() as u64) as usize];
            // Real for continuous cells, any type otherwise.
            let kind_pick = if v == Variability::Continuous {
                0
            } else {
                rng.below(4)
            };
            let mut var = ScalarVariable::new(
                format!("v{i}"),
                0,
                VariableKind::Real(RealAttributes::default()),
            )
            .with(c, v)
            .with_initial(initial);
            let needs_start = matches!(
                var.effective_initial(),
                Some(Initial::Exact | Initial::Approx)
            ) || c == Causality::Input;
            var.kind = match kind_pick {
                0 => {
                    // Some continuous locals become derivatives of an earlier Real.
                    let derivative = (v == Variability::Continuous
                        && c == Causality::Local
                        && i > 0
                        && rng.chance(30))
                    .then(|| rng.below(i as u64) as usize)
                    .filter(|&j| matches!(vars[j].kind, VariableKind::Real(_)))
                    .map(|j| j as u32 + 1);
                    VariableKind::Real(RealAttributes {
                        start: needs_start.then(|| rng.finite()),
                        derivative,
                        ..Default::default()
                    })
                }
                1 => VariableKind::Integer(IntegerAttributes {
                    start: needs_start.then(|| rng.next() as i32),
                    ..Default::default()
                }),
                2 => VariableKind::Boolean {
                    declared_type: None,
                    start: needs_start.then(|| rng.chance(50)),
                },
                _ => VariableKind::String {
                    declared_type: None,
                    start: needs_start.then(|| rng.text()),
                },
            };
            let slot = var.value_kind() as usize;
            var.value_reference = counts[slot];
            counts[slot] += 1;
            vars.push(var);
        }
        if rng.chance(50) {
            vars.insert(
                0,
                ScalarVariable::new("time", 1_000_000, real(None))
                    .with(Causality::Independent, Variability::Continuous),
            );
            // Inserting shifts indices: fix up derivative references.
            for v in &mut vars[1..] {
                if let VariableKind::Real(RealAttributes {
                    derivative: Some(d),
                    ..
                }) = &mut v.kind
                {
                    *d += 1;
                }
            }
        }
        let md = around(vars);
        if let Err(violations) = md.validate() {
            panic!("case {case}: {violations:#?}");
        }
        let ms = &md.model_structure;
        assert!(
            ms.initial_unknowns
                .windows(2)
                .all(|w| w[0].index < w[1].index),
            "case {case}: ascending"
        );
        assert_eq!(ms.outputs.len(), md.outputs().count());
    }
}
