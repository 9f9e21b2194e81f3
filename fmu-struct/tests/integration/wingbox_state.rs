//! Saving and restoring the wing-box model's state in process (the FMU state of
//! `gust_struct`, docs/design.md section 2): a restored model continues exactly as the one
//! that saved the state, in the full and the modal model, and a state of the other model
//! kind or of another mesh is refused with the model unchanged.

use fmu_struct::model::{
    PanelLoads, SolverKind, Start, StructConfig, StructModel, StructuralModel,
};
use fmu_struct::wingbox::WingBoxConfig;

fn coarse(solver: SolverKind, chord_cells: usize) -> StructConfig {
    StructConfig {
        nc: 3,
        ns: 8,
        wing_box: WingBoxConfig {
            chord_cells,
            height_cells: 2,
            bay_cells: 2,
            ..Default::default()
        },
        solver,
        start: Start::Rest,
        ..Default::default()
    }
}

fn lift(n: usize, s: f64) -> PanelLoads {
    PanelLoads {
        fx: vec![s; n],
        fy: vec![0.0; n],
        fz: (0..n).map(|p| s * (50.0 + 5.0 * p as f64)).collect(),
    }
}

fn tips(m: &mut StructModel, steps: usize) -> Vec<(f64, f64)> {
    (0..steps)
        .map(|k| {
            m.step(&lift(24, 1.0 + 0.01 * k as f64), &[]).unwrap();
            (m.outputs().tip_dz, m.outputs().kinetic_energy)
        })
        .collect()
}

#[test]
fn a_restored_model_continues_exactly() {
    for solver in [SolverKind::Full, SolverKind::Modal { modes: 8 }] {
        let mut a = StructModel::new(coarse(solver, 4)).unwrap();
        a.initialize(&lift(24, 1.0), &[]).unwrap();
        tips(&mut a, 10);
        let saved = a.state().unwrap();
        let at_save = a.outputs().clone();
        let first = tips(&mut a, 20);
        let mut b = StructModel::new(coarse(solver, 4)).unwrap();
        b.set_state(saved).unwrap();
        assert_eq!(b.outputs(), &at_save);
        assert_eq!(first, tips(&mut b, 20), "{solver:?}");
        assert!(first[0] != first[19]);
    }
}

#[test]
fn a_state_of_another_model_is_refused() {
    let mut full = StructModel::new(coarse(SolverKind::Full, 4)).unwrap();
    full.initialize(&lift(24, 1.0), &[]).unwrap();
    let mut modal = StructModel::new(coarse(SolverKind::Modal { modes: 8 }, 4)).unwrap();
    modal.initialize(&lift(24, 1.0), &[]).unwrap();
    let before = modal.outputs().clone();
    let err = modal.set_state(full.state().unwrap()).unwrap_err();
    assert!(err.to_string().contains("full model"), "{err}");
    assert_eq!(modal.outputs(), &before);

    let mut finer = StructModel::new(coarse(SolverKind::Full, 6)).unwrap();
    finer.initialize(&lift(24, 1.0), &[]).unwrap();
    let err = finer.set_state(full.state().unwrap()).unwrap_err();
    assert!(err.to_string().contains("displacements have"), "{err}");
}
