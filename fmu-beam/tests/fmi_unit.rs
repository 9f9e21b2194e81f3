//! The FMI adapter in process: the beam unit runs like the library, and refuses non-physical
//! parameters with the parameter named. (That it declares every variable of the shell unit
//! that the coupling uses is checked against the shell in the cross-crate tests,
//! `tests/tests/beam_interface.rs`: this crate does not depend on the shell unit.)

use fmi_export::model_description::ScalarVariable;
use fmi_export::{Context, IntegerRef, Logger, RealRef, Unit, UnitError};
use fmu_beam::fmi::BeamUnit;
use fmu_beam::{BeamConfig, BeamModel};
use struct_interface::{PanelLoads, StructuralModel};

fn context() -> Context {
    Context {
        instance_name: "beam".into(),
        resources: None,
        start_time: 0.0,
        stop_time: None,
        tolerance: None,
        logger: Logger::new(None, "beam", false),
    }
}

fn find<'a>(vars: &'a [ScalarVariable], name: &str) -> Option<&'a ScalarVariable> {
    vars.iter().find(|v| v.name == name)
}

fn real(desc: &fmi_export::Description<<BeamUnit as Unit>::Vars>, name: &str) -> RealRef {
    RealRef(find(desc.table.variables(), name).unwrap().value_reference)
}

#[test]
fn the_unit_runs_like_the_library_and_refuses_bad_parameters_by_name() {
    let desc = BeamUnit::describe();
    let mut values = desc.table.start_values();
    for i in 1..=6 {
        for j in 1..=24 {
            values.set(real(&desc, &format!("Fz[{i},{j}]")), 100.0);
        }
    }
    let mut unit = BeamUnit::initialize(&desc.vars, &mut values, &context()).unwrap();
    let mut lib = BeamModel::new(BeamConfig::default()).unwrap();
    let loads = PanelLoads {
        fz: vec![100.0; 144],
        ..PanelLoads::zeros(144)
    };
    lib.initialize(&loads, &[]).unwrap();
    for k in 0..5 {
        unit.do_step(&desc.vars, &mut values, k as f64 * 0.01, 0.01, &context())
            .unwrap();
        lib.step(&loads, &[]).unwrap();
    }
    let tip = values.get(real(&desc, "tip_dz"));
    println!(
        "unit tip_dz {tip:.9e} m, library {:.9e} m, mass {:.4} kg",
        lib.outputs().tip_dz,
        values.get(real(&desc, "mass"))
    );
    assert_eq!(tip, lib.outputs().tip_dz);
    assert_eq!(values.get(real(&desc, "uz[6,24]")), lib.outputs().uz[143]);
    assert_eq!(values.get(real(&desc, "mass")), lib.mass());
    // A step other than time_step is refused, naming it.
    let e = unit
        .do_step(&desc.vars, &mut values, 0.05, 0.02, &context())
        .unwrap_err();
    assert!(e.to_string().contains("time_step"), "{e}");

    let refused = |name: &str, set: &dyn Fn(&mut fmi_export::Values)| {
        let mut v = desc.table.start_values();
        set(&mut v);
        match BeamUnit::initialize(&desc.vars, &mut v, &context()) {
            Err(UnitError::Parameter { name: n, .. }) => assert_eq!(n, name),
            Err(other) => panic!("{name}: refused without the parameter named: {other}"),
            Ok(_) => panic!("{name}: accepted"),
        }
    };
    for (name, value) in [
        ("box.skin_thickness", 0.0),
        ("material.E", -1.0),
        ("material.nu", 0.5),
        ("wing.semi_span", f64::NAN),
        ("rayleigh_alpha", -1.0),
        ("time_step", 0.0),
    ] {
        refused(name, &|v| v.set(real(&desc, name), value));
    }
    let int = |name: &str| IntegerRef(find(desc.table.variables(), name).unwrap().value_reference);
    for (name, value) in [
        ("beam.elements", 0),
        ("beam.elements", 501),
        ("box.ribs", 1),
        ("mesh.refine", 0),
    ] {
        refused(name, &|v| v.set_int(int(name), value));
    }
    // A NaN load is refused with the panel named.
    let mut v = desc.table.start_values();
    v.set(real(&desc, "Fz[2,3]"), f64::NAN);
    let e = BeamUnit::initialize(&desc.vars, &mut v, &context())
        .err()
        .expect("NaN refused");
    assert!(e.to_string().contains("Fz[2,3]"), "{e}");
}
