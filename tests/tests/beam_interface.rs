//! The beam unit declares every variable of the shell unit that the coupling uses (same
//! name, causality, variability, type, unit and start value), so that a system file swaps one
//! for the other (`examples/lpc_gust/STRUCTURAL_INTERFACE.md`); beyond them it has only
//! `beam.elements`. Here because it needs both units, which do not depend on each other.

use fmi_export::model_description::{Causality, ScalarVariable, VariableKind};
use fmi_export::Unit;
use fmu_beam::fmi::BeamUnit;
use fmu_struct::fmi::StructUnit;

/// Shell-only options the beam does not declare.
const SHELL_ONLY: [&str; 12] = [
    "modes",
    "lumped_mass",
    "vtk_dir",
    "gravity",
    "booms.inner_mass",
    "booms.outer_mass",
    "booms.inner_y",
    "booms.outer_y",
    "booms.chord_fraction",
    "box.contour",
    "load_path",
    "skin_pressure_spill",
];

fn find<'a>(vars: &'a [ScalarVariable], name: &str) -> Option<&'a ScalarVariable> {
    vars.iter().find(|v| v.name == name)
}

#[test]
fn the_beam_declares_every_coupling_variable_of_the_shell_unit() {
    let shell = StructUnit::describe();
    let beam = BeamUnit::describe();
    let (sv, bv) = (shell.table.variables(), beam.table.variables());
    let mut checked = 0;
    for s in sv.iter().filter(|s| !SHELL_ONLY.contains(&s.name.as_str())) {
        let b = find(bv, &s.name).unwrap_or_else(|| panic!("gust_beam lacks `{}`", s.name));
        assert_eq!(
            (b.causality, b.variability),
            (s.causality, s.variability),
            "{}",
            s.name
        );
        assert_eq!(b.kind, s.kind, "{}: type, unit or start differ", s.name);
        checked += 1;
    }
    let extra: Vec<&str> = bv
        .iter()
        .filter(|b| find(sv, &b.name).is_none())
        .map(|b| b.name.as_str())
        .collect();
    let inputs = sv
        .iter()
        .filter(|s| s.causality == Causality::Input)
        .count();
    println!("{checked} shell variables found in the beam ({inputs} inputs); beam-only: {extra:?}; model identifier {}", beam.info.model_identifier);
    assert_eq!(extra, ["beam.elements"]);
    assert_eq!(beam.info.model_identifier, "gust_beam");
    assert!(matches!(
        find(bv, "beam.elements").unwrap().kind,
        VariableKind::Integer { .. }
    ));
}
