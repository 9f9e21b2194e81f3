//! Every cell of causality (6) x variability (5) x initial (absent, exact, approx,
//! calculated) of FMI 2.0.4 section 2.2.7, written out here independently of the crate's
//! own table: legal cells validate, illegal ones are rejected with exactly one violation
//! of the right rule, naming the variable. The start-value rules are swept over the same
//! legal cells.

use crate::common;

use model_description::*;

const CAUSALITIES: [&str; 6] = [
    "parameter",
    "calculatedParameter",
    "input",
    "output",
    "local",
    "independent",
];
const VARIABILITIES: [&str; 5] = ["constant", "fixed", "tunable", "discrete", "continuous"];
const INITIALS: [Option<&str>; 4] = [None, Some("exact"), Some("approx"), Some("calculated")];

/// The legal combinations, as printed in the standard: (variability, causality, case,
/// default initial, allowed initial values).
type Cell = (
    &'static str,
    &'static str,
    char,
    Option<&'static str>,
    &'static [&'static str],
);

const LEGAL: &[Cell] = &[
    ("constant", "output", 'A', Some("exact"), &["exact"]),
    ("constant", "local", 'A', Some("exact"), &["exact"]),
    ("fixed", "parameter", 'B', Some("exact"), &["exact"]),
    ("tunable", "parameter", 'B', Some("exact"), &["exact"]),
    (
        "fixed",
        "calculatedParameter",
        'C',
        Some("calculated"),
        &["approx", "calculated"],
    ),
    (
        "tunable",
        "calculatedParameter",
        'C',
        Some("calculated"),
        &["approx", "calculated"],
    ),
    (
        "fixed",
        "local",
        'C',
        Some("calculated"),
        &["approx", "calculated"],
    ),
    (
        "tunable",
        "local",
        'C',
        Some("calculated"),
        &["approx", "calculated"],
    ),
    ("discrete", "input", 'D', None, &[]),
    ("continuous", "input", 'D', None, &[]),
    (
        "discrete",
        "output",
        'E',
        Some("calculated"),
        &["exact", "approx", "calculated"],
    ),
    (
        "continuous",
        "output",
        'E',
        Some("calculated"),
        &["exact", "approx", "calculated"],
    ),
    (
        "discrete",
        "local",
        'E',
        Some("calculated"),
        &["exact", "approx", "calculated"],
    ),
    (
        "continuous",
        "local",
        'E',
        Some("calculated"),
        &["exact", "approx", "calculated"],
    ),
    ("continuous", "independent", 'F', None, &[]),
];

/// A one-variable description read from XML (so the attribute spellings are exercised
/// too), with its model structure derived.
fn model(
    name: &str,
    causality: &str,
    variability: &str,
    initial: Option<&str>,
    start: bool,
) -> ModelDescription {
    let initial = initial
        .map(|i| format!(" initial=\"{i}\""))
        .unwrap_or_default();
    let start = if start { " start=\"0.5\"" } else { "" };
    let xml = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="cell" guid="{{cell}}">
  <CoSimulation modelIdentifier="cell"/>
  <ModelVariables>
    <ScalarVariable name="{name}" valueReference="1" causality="{causality}" variability="{variability}"{initial}>
      <Real{start}/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#
    );
    let mut md = ModelDescription::from_xml(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    md.model_structure = ModelStructure::derive(&md.model_variables);
    md
}

fn legal_cell(
    causality: &str,
    variability: &str,
) -> Option<(char, Option<&'static str>, &'static [&'static str])> {
    LEGAL
        .iter()
        .find(|(v, c, ..)| *v == variability && *c == causality)
        .map(|&(_, _, case, d, a)| (case, d, a))
}

/// Whether the standard requires a start value, given the initial in force.
fn needs_start(causality: &str, variability: &str, initial: Option<&str>) -> bool {
    matches!(initial, Some("exact" | "approx")) || causality == "input" || variability == "constant"
}

#[test]
fn every_cell_of_the_table() {
    let (mut accepted, mut rejected) = (0, 0);
    for c in CAUSALITIES {
        for v in VARIABILITIES {
            for i in INITIALS {
                let name = format!("v_{c}_{v}_{}", i.unwrap_or("none"));
                let cell = legal_cell(c, v);
                let allowed =
                    cell.is_some_and(|(_, _, allowed)| i.is_none_or(|i| allowed.contains(&i)));
                let in_force = match cell {
                    Some((_, default, _)) if allowed => i.or(default),
                    Some((_, default, _)) => default,
                    None => i,
                };
                let start = cell.is_some() && needs_start(c, v, in_force);
                let md = model(&name, c, v, i, start);
                match (cell, md.validate()) {
                    (Some(_), Ok(())) if allowed => accepted += 1,
                    (Some((case, _, allowed_values)), Err(violations)) if !allowed => {
                        assert_eq!(violations.len(), 1, "{name}: {violations:#?}");
                        let x = &violations[0];
                        assert_eq!(x.rule, Rule::InitialNotAllowed, "{name}");
                        assert_eq!(x.variable.as_deref(), Some(name.as_str()));
                        assert!(x.message.contains(&name), "{}", x.message);
                        assert!(x.message.contains(&format!("case ({case})")), "{}", x.message);
                        if allowed_values.is_empty() {
                            assert!(x.message.contains("initial must be absent"), "{}", x.message);
                        }
                        rejected += 1;
                    }
                    (None, Err(violations)) => {
                        assert_eq!(violations.len(), 1, "{name}: {violations:#?}");
                        let x = &violations[0];
                        assert_eq!(x.rule, Rule::CausalityVariability, "{name}");
                        assert_eq!(x.variable.as_deref(), Some(name.as_str()));
                        assert!(x.message.contains(&name) && x.message.contains(c) && x.message.contains(v), "{}", x.message);
                        assert!(x.to_string().contains("CausalityVariability"), "Display names the rule: {x}");
                        rejected += 1;
                    }
                    (cell, result) => panic!("{name}: legal cell {cell:?}, initial allowed {allowed}, but validate gave {result:?}"),
                }
            }
        }
    }
    assert_eq!(accepted + rejected, 6 * 5 * 4);
    // A, B: absent or exact (2 x 4 combinations); C: absent, approx, calculated (3 x 4);
    // D, F: absent only (1 x 3); E: all four (4 x 4).
    assert_eq!(accepted, 2 * 4 + 3 * 4 + 3 + 4 * 4);
}

#[test]
fn crate_table_matches_the_standard() {
    let parse_c = |s: &str| -> Causality { serde_plain(s) };
    let parse_v = |s: &str| -> Variability { serde_plain(s) };
    for c in CAUSALITIES {
        for v in VARIABILITIES {
            let ours = initial_rule(parse_c(c), parse_v(v));
            match legal_cell(c, v) {
                None => {
                    assert!(ours.is_none(), "{c}/{v}");
                    assert!(forbidden_reason(parse_c(c), parse_v(v)).is_some());
                }
                Some((case, default, allowed)) => {
                    let ours = ours.unwrap_or_else(|| panic!("{c}/{v} must be legal"));
                    assert_eq!(ours.case, case);
                    assert_eq!(ours.default, default.map(serde_plain::<Initial>));
                    assert_eq!(
                        ours.allowed,
                        allowed
                            .iter()
                            .map(|a| serde_plain::<Initial>(a))
                            .collect::<Vec<_>>()
                    );
                    // effective_initial gives the default when the attribute is absent.
                    let var = ScalarVariable::new("x", 0, common::real(None))
                        .with(parse_c(c), parse_v(v));
                    assert_eq!(var.effective_initial(), ours.default);
                }
            }
        }
    }
}

/// Reads an FMI enumeration spelling through serde (the crate's own reading path).
fn serde_plain<T: for<'de> serde::Deserialize<'de>>(s: &str) -> T {
    T::deserialize(serde::de::value::StrDeserializer::<serde::de::value::Error>::new(s)).unwrap()
}

#[test]
fn start_rules_over_the_legal_cells() {
    for &(v, c, _, default, allowed) in LEGAL {
        for i in std::iter::once(None).chain(allowed.iter().map(|a| Some(*a))) {
            let in_force = i.or(default);
            let needed = needs_start(c, v, in_force);
            let forbidden = in_force == Some("calculated") || c == "independent";
            assert!(
                !(needed && forbidden),
                "the standard never both requires and forbids: {c}/{v}/{i:?}"
            );
            let name = format!("s_{c}_{v}_{}", i.unwrap_or("none"));
            if needed {
                let violations = model(&name, c, v, i, false).validate().unwrap_err();
                assert_eq!(violations.len(), 1, "{violations:#?}");
                assert_eq!(violations[0].rule, Rule::StartRequired);
                assert!(violations[0].message.contains(&name));
            } else if forbidden {
                let violations = model(&name, c, v, i, true).validate().unwrap_err();
                assert_eq!(violations.len(), 1, "{violations:#?}");
                assert_eq!(violations[0].rule, Rule::StartForbidden);
                assert!(violations[0].message.contains(&name));
            } else {
                // Optional start (none of the FMI 2.0 cells): both forms are valid.
                assert_eq!(model(&name, c, v, i, true).validate(), Ok(()));
                assert_eq!(model(&name, c, v, i, false).validate(), Ok(()));
            }
        }
    }
}
