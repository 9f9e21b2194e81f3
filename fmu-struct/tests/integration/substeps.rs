//! Newmark substeps inside each communication step (docs/design.md section 6, time
//! integration): with the load held they are a finer step under the same loads, bit for bit;
//! with the load interpolated linearly the scheme converges at second order in the substep
//! to the exact response of the interpolated load (closed form of one mode under a ramp), and
//! the discrete energy balance stays exact.

use fmu_struct::modal::ModalNewmark;
use fmu_struct::model::{
    PanelLoads, SolverKind, Start, StructConfig, StructModel, StructuralModel,
};
use struct_interface::{LoadInterpolation, Substeps};

/// A coarse reference box (4 chordwise x 2 through the height x 2 per bay).
fn coarse(solver: SolverKind, dt: f64, substeps: Substeps) -> StructConfig {
    let mut c = StructConfig {
        solver,
        dt,
        substeps,
        start: Start::Rest,
        ..StructConfig::default()
    };
    c.wing_box.chord_cells = 4;
    c.wing_box.height_cells = 2;
    c.wing_box.bay_cells = 2;
    c
}

/// A gust-like load history: uniform lift with a 1-cos pulse, as panel forces.
fn loads(t: f64) -> PanelLoads {
    let n = 6 * 24;
    let pulse = if t < 0.12 {
        0.5 * (1.0 - (2.0 * std::f64::consts::PI * t / 0.12).cos())
    } else {
        0.0
    };
    let mut l = PanelLoads::zeros(n);
    for p in 0..n {
        l.fz[p] = 40.0 * (1.0 + pulse) * (1.0 + (p % 24) as f64 / 24.0);
        l.fx[p] = 2.0 * pulse;
    }
    l
}

#[test]
fn held_substeps_are_a_finer_step_under_the_same_loads_bit_for_bit() {
    for solver in [SolverKind::Full, SolverKind::Modal { modes: 12 }] {
        let hold = Substeps {
            count: 4,
            loads: LoadInterpolation::Hold,
        };
        let mut a = StructModel::new(coarse(solver, 0.01, hold)).unwrap();
        let mut b = StructModel::new(coarse(solver, 0.0025, Substeps::default())).unwrap();
        a.initialize(&loads(0.0), &[]).unwrap();
        b.initialize(&loads(0.0), &[]).unwrap();
        for k in 1..=30 {
            let f = loads(k as f64 * 0.01);
            a.step(&f, &[]).unwrap();
            for _ in 0..4 {
                b.step(&f, &[]).unwrap();
            }
            let (oa, ob) = (a.outputs(), b.outputs());
            assert_eq!(
                oa.tip_dz.to_bits(),
                ob.tip_dz.to_bits(),
                "{solver:?} step {k}"
            );
            assert_eq!(oa.strain_energy.to_bits(), ob.strain_energy.to_bits());
            assert_eq!(oa.kinetic_energy.to_bits(), ob.kinetic_energy.to_bits());
        }
    }
}

#[test]
fn one_substep_is_the_plain_step_whatever_the_interpolation() {
    let mut runs: Vec<StructModel> = [LoadInterpolation::Linear, LoadInterpolation::Hold]
        .map(|loads| {
            StructModel::new(coarse(SolverKind::Full, 0.01, Substeps { count: 1, loads })).unwrap()
        })
        .into();
    for m in runs.iter_mut() {
        m.initialize(&loads(0.0), &[]).unwrap();
    }
    for k in 1..=20 {
        let f = loads(k as f64 * 0.01);
        for m in runs.iter_mut() {
            m.step(&f, &[]).unwrap();
        }
        assert_eq!(runs[0].outputs().tip_dz, runs[1].outputs().tip_dz);
    }
}

#[test]
fn interpolated_substeps_converge_at_second_order_to_the_ramp_response() {
    // q̈ + ω² q = a + b t from rest: q = (a + b t)/ω² − (a/ω²) cos ωt − (b/ω³) sin ωt. The
    // load is linear, so the linear interpolation over each communication step is exact and
    // what remains is Newmark's error, (ωΔt)²-small at second order.
    let (omega, a, b, dt) = (60.0f64, 3.0, 40.0, 0.01);
    let exact = |t: f64| {
        (a + b * t) / (omega * omega)
            - a / (omega * omega) * (omega * t).cos()
            - b / omega.powi(3) * (omega * t).sin()
    };
    let steps = 50;
    let errors: Vec<f64> = [1usize, 2, 4, 8, 16]
        .iter()
        .map(|&m| {
            let nm = ModalNewmark::new(&[omega], dt / m as f64, 0.0, 0.0);
            let mut s = nm.at_rest(&[a]);
            let mut scratch = Vec::new();
            let sub = Substeps {
                count: m,
                loads: LoadInterpolation::Linear,
            };
            (1..=steps)
                .map(|k| {
                    let t = k as f64 * dt;
                    nm.advance(&mut s, &[a + b * t], sub, &mut scratch);
                    (s.q[0] - exact(t)).abs()
                })
                .fold(0.0, f64::max)
        })
        .collect();
    // Asymptotic from two substeps on (ωΔt = 0.3; one substep, 0.6, gives 1.75).
    for w in errors[1..].windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((order - 2.0).abs() < 0.1, "order {order} from {errors:?}");
    }
    // The held load is first order: the same ramp, held, errs by about b Δt / (2 ω²).
    let nm = ModalNewmark::new(&[omega], dt / 16.0, 0.0, 0.0);
    let mut s = nm.at_rest(&[a]);
    let mut scratch = Vec::new();
    let hold = Substeps {
        count: 16,
        loads: LoadInterpolation::Hold,
    };
    let mut worst: f64 = 0.0;
    for k in 1..=steps {
        let t = k as f64 * dt;
        nm.advance(&mut s, &[a + b * t], hold, &mut scratch);
        worst = worst.max((s.q[0] - exact(t)).abs());
    }
    assert!(
        worst > 10.0 * errors[4],
        "held {worst:e} vs linear {:e}",
        errors[4]
    );
}

#[test]
fn the_discrete_energy_balance_is_exact_with_interpolated_substeps() {
    let sub = Substeps {
        count: 5,
        loads: LoadInterpolation::Linear,
    };
    let mut m = StructModel::new(coarse(SolverKind::Full, 0.01, sub)).unwrap();
    m.initialize(&loads(0.0), &[]).unwrap();
    let prep = m.prepared().clone();
    let fmu_struct::model::Integrator::Full(nm) = &prep.integrator else {
        panic!("full model")
    };
    let e0 = nm.total_energy(m.full_state().unwrap());
    let mut scale: f64 = 0.0;
    for k in 1..=40 {
        m.step(&loads(k as f64 * 0.01), &[]).unwrap();
        let s = m.full_state().unwrap();
        scale = scale.max(s.external_work.abs());
        let r = nm.energy_balance(s, e0);
        assert!(
            r.abs() <= 1e-9 * scale,
            "step {k}: residual {r:e} of {scale:e}"
        );
    }
}
