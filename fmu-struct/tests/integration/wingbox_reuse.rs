//! Reuse of the prepared structure: a second model with the same structure factors nothing
//! and gives bit-identical outputs, in threads as serially; a reset factors nothing; a
//! changed thickness factors again. One test function, because the factorisation counter is
//! process-wide.

use fmu_struct::model::{
    factorisation_count, PanelLoads, SolverKind, StructConfig, StructModel, StructOutputs,
    StructuralModel,
};
use fmu_struct::wingbox::WingBoxConfig;
use std::sync::Arc;

fn cfg(solver: SolverKind) -> StructConfig {
    StructConfig {
        nc: 4,
        ns: 10,
        wing_box: WingBoxConfig {
            chord_cells: 4,
            height_cells: 2,
            bay_cells: 2,
            ..Default::default()
        },
        solver,
        tangent_channels: 2,
        ..Default::default()
    }
}

fn loads(n: usize, t: f64, s: f64) -> PanelLoads {
    let f = |c: f64| {
        (0..n)
            .map(|p| s * c * (1.0 + 0.1 * p as f64) * (1.0 + (7.0 * t).sin()))
            .collect()
    };
    PanelLoads {
        fx: f(0.5),
        fy: f(-0.2),
        fz: f(10.0),
    }
}

fn run(model: &mut StructModel) -> Vec<StructOutputs> {
    let n = model.config().nc * model.config().ns;
    let tan = |t| vec![loads(n, t, 0.3), loads(n, t, -1.0)];
    model.initialize(&loads(n, 0.0, 1.0), &tan(0.0)).unwrap();
    let mut out = vec![model.outputs().clone()];
    for k in 1..=20 {
        let t = k as f64 * 0.01;
        model.step(&loads(n, t, 1.0), &tan(t)).unwrap();
        out.push(model.outputs().clone());
    }
    out
}

#[test]
fn prepared_structures_are_reused_and_results_bit_identical() {
    for solver in [SolverKind::Full, SolverKind::Modal { modes: 12 }] {
        let c0 = factorisation_count();
        let mut a = StructModel::new(cfg(solver)).unwrap();
        let c1 = factorisation_count();
        assert!(c1 > c0, "the first model factors");
        let ra = run(&mut a);
        let mut b = StructModel::new(cfg(solver)).unwrap();
        assert_eq!(
            factorisation_count(),
            c1,
            "{solver:?}: second model of the same structure factors nothing"
        );
        assert!(Arc::ptr_eq(a.prepared(), b.prepared()));
        let rb = run(&mut b);
        assert_eq!(ra, rb, "bit-identical outputs");
        a.reset();
        assert_eq!(run(&mut a), ra, "reset and rerun");
        // Concurrent models in threads give the serial results bit for bit.
        let handles: Vec<_> = (0..3)
            .map(|_| {
                std::thread::spawn(move || {
                    let mut m = StructModel::new(cfg(solver)).unwrap();
                    run(&mut m)
                })
            })
            .collect();
        for h in handles {
            assert_eq!(h.join().unwrap(), ra, "thread results");
        }
        assert_eq!(
            factorisation_count(),
            c1,
            "{solver:?}: no factorisation in the threads either"
        );
        // A different thickness is a different structure.
        let mut thick = cfg(solver);
        thick.wing_box.skin_thickness = 0.012;
        let mut c = StructModel::new(thick).unwrap();
        let c2 = factorisation_count();
        assert!(c2 > c1, "{solver:?}: changed thickness factors again");
        let rc = run(&mut c);
        assert!(rc[5].tip_dz < ra[5].tip_dz, "thicker skin, stiffer box");
        println!(
            "{solver:?}: first model {} factorisations, second 0, thicker skin {}; tip_dz {:.6e} vs {:.6e}",
            c1 - c0,
            c2 - c1,
            ra[5].tip_dz,
            rc[5].tip_dz
        );
    }
}
