//! Newmark average-acceleration properties on a small cantilever shell strip ([FEP]
//! section 9.4.4): exact energy conservation without load and damping, the discrete energy
//! balance with load and Rayleigh damping, the period elongation (ωΔt)²/12, and second-order
//! convergence.

#![allow(clippy::needless_range_loop)]

use crate::common;

use common::{gid, grid, section};
use fmu_struct::assembly::{assemble, sparse_quadratic, Assembled, AssemblyOptions, DofMap};
use fmu_struct::eigen::{lowest_modes, Modes};
use std::sync::Arc;
use struct_interface::{Newmark, NewmarkState, StaticSolver};

/// Cantilever strip L 10, b 1, h 0.5, E 1e7, ν 0.3, ρ 1, 10 × 2 MITC4 cells, clamped at x = 0.
fn strip() -> (Assembled, DofMap, usize) {
    let (nx, ny) = (10, 2);
    let mesh = grid(nx, ny, section(0.5, 1.0e7, 0.3, 1.0), |x, y| {
        [10.0 * x, y, 0.0]
    });
    let mut fixed = Vec::new();
    for j in 0..=ny {
        fixed.extend((0..6).map(|d| 6 * gid(nx, 0, j) + d));
    }
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let dofs = DofMap::new(mesh.dof_count(), &fixed).unwrap();
    (asm, dofs, gid(nx, nx, 1))
}

fn modes(asm: &Assembled, dofs: &DofMap) -> Modes {
    lowest_modes(asm, dofs, 3, 0.0).unwrap()
}

/// Free vibration after release from the static deflection under a tip load: E constant over
/// 1000 steps (it is exactly conserved by the scheme; only round-off remains: measured
/// 1.1e-11, bound three times that).
#[test]
fn undamped_free_vibration_conserves_energy() {
    let (asm, dofs, tip) = strip();
    let w1 = modes(&asm, &dofs).omega[0];
    let dt = 0.1 / w1;
    let nm = Newmark::new(&asm, &dofs, dt, 0.0, 0.0).unwrap();
    let mut f0 = vec![0.0; dofs.dof_count()];
    f0[6 * tip + 2] = 1.0;
    f0[6 * tip + 1] = 0.3; // also excite in-plane and torsional modes
    f0[6 * tip + 3] = 0.2;
    let st = StaticSolver::new(&asm.k, &dofs).unwrap();
    // Release from the static deflection: u₀ = K⁻¹ f₀, v₀ = 0, load 0 from t = 0 on.
    let u0 = NewmarkState::static_equilibrium(&st, &f0).unwrap().u;
    let zero = vec![0.0; dofs.dof_count()];
    let mut s = nm.initial_state(&u0, &zero, &zero).unwrap();
    let e0 = nm.total_energy(&s);
    let mut worst: f64 = 0.0;
    let mut max_ke: f64 = 0.0;
    for _ in 0..1000 {
        nm.step(&mut s, &zero).unwrap();
        worst = worst.max((nm.total_energy(&s) - e0).abs() / e0);
        max_ke = max_ke.max(nm.kinetic_energy(&s.v));
    }
    println!(
        "free vibration: max |E - E0|/E0 over 1000 steps = {worst:e} (max kinetic/E0 {:.3})",
        max_ke / e0
    );
    assert!(worst < 3.4e-11, "{worst}");
    assert!(max_ke > 0.5 * e0, "the structure must actually vibrate");
}

/// Forced and damped response: E − E₀ = W_ext − W_damp to round-off (measured 5.9e-12 of the
/// energy scale, bound three times that); damping dissipates.
#[test]
fn energy_balance_with_load_and_rayleigh_damping() {
    let (asm, dofs, tip) = strip();
    let w1 = modes(&asm, &dofs).omega[0];
    let dt = 0.05 / w1;
    for (alpha, beta) in [(0.0, 0.0), (0.5, 1e-4)] {
        let nm = Newmark::new(&asm, &dofs, dt, alpha, beta).unwrap();
        let mut s = NewmarkState::at_rest(dofs.dof_count());
        let mut f = vec![0.0; dofs.dof_count()];
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for n in 1..=800 {
            let t = n as f64 * dt;
            f[6 * tip + 2] = (1.3 * w1 * t).sin() + 0.5 * (0.4 * w1 * t).sin();
            nm.step(&mut s, &f).unwrap();
            scale = scale.max(nm.total_energy(&s)).max(s.external_work.abs());
            worst = worst.max(nm.energy_balance(&s, 0.0).abs());
        }
        println!(
            "alpha {alpha}, beta {beta}: energy balance residual / scale = {:e}, W_ext {:.4e}, W_damp {:.4e}",
            worst / scale,
            s.external_work,
            s.damping_work
        );
        assert!(worst < 1.8e-11 * scale, "{:e}", worst / scale);
        if alpha > 0.0 {
            assert!(s.damping_work > 0.0);
        }
    }
}

/// Mass-normalised mode i of the strip as a Newmark start: u = φ, v = 0, a = −ω² φ.
fn modal_start(m: &Modes, amps: &[f64]) -> NewmarkState {
    let n = m.shapes[0].len();
    let mut s = NewmarkState::at_rest(n);
    for (i, &c) in amps.iter().enumerate() {
        for d in 0..n {
            s.u[d] += c * m.shapes[i][d];
            s.a[d] -= c * m.omega_squared[i] * m.shapes[i][d];
        }
    }
    s
}

/// The discrete period of mode 1 exceeds 2π/ω by (ωΔt)²/12: measured ratio 0.9970 (the
/// formula is the leading term of the exact 2 atan(ωΔt/2) phase), bound three times the
/// measured 0.3 %.
#[test]
fn period_elongation_matches_theory() {
    let (asm, dofs, _) = strip();
    let m = modes(&asm, &dofs);
    let w = m.omega[0];
    let steps_per_period = 30.0;
    let dt = 2.0 * std::f64::consts::PI / w / steps_per_period;
    let nm = Newmark::new(&asm, &dofs, dt, 0.0, 0.0).unwrap();
    let mut s = modal_start(&m, &[1.0]);
    let zero = vec![0.0; dofs.dof_count()];
    // Modal coordinate q = φᵀ M u; collect its upward zero crossings (linear interpolation).
    let q = |u: &[f64]| sparse_quadratic(&asm.m, &m.shapes[0], u);
    let mut prev = q(&s.u);
    let mut crossings = Vec::new();
    for n in 1..=(steps_per_period as usize * 20) {
        nm.step(&mut s, &zero).unwrap();
        let cur = q(&s.u);
        if prev < 0.0 && cur >= 0.0 {
            crossings.push((n as f64 - 1.0 + prev / (prev - cur)) * dt);
        }
        prev = cur;
    }
    let periods = (crossings.len() - 1) as f64;
    let t_num = (crossings[crossings.len() - 1] - crossings[0]) / periods;
    let t_exact = 2.0 * std::f64::consts::PI / w;
    let measured = t_num / t_exact - 1.0;
    let theory = (w * dt).powi(2) / 12.0;
    println!(
        "period error: measured {measured:.5e}, (w dt)^2/12 = {theory:.5e}, ratio {:.4}",
        measured / theory
    );
    assert!(
        (measured / theory - 1.0).abs() < 0.009,
        "ratio {}",
        measured / theory
    );
}

/// Displacement error at a fixed time against the exact two-mode solution
/// u(t) = Σ c_i φ_i cos(ω_i t) falls by 4 per halving of Δt: observed order 2 ± 0.2.
#[test]
fn second_order_convergence() {
    let (asm, dofs, _) = strip();
    let m = modes(&asm, &dofs);
    let amps = [1.0, 0.5];
    let t_end = 2.0 * 2.0 * std::f64::consts::PI / m.omega[0];
    let n = dofs.dof_count();
    let zero = vec![0.0; n];
    let mut errors = Vec::new();
    for k in 0..4 {
        let steps = 800usize << k;
        let dt = t_end / steps as f64;
        let nm = Arc::new(Newmark::new(&asm, &dofs, dt, 0.0, 0.0).unwrap());
        let mut s = modal_start(&m, &amps);
        for _ in 0..steps {
            nm.step(&mut s, &zero).unwrap();
        }
        let mut err2 = 0.0;
        let mut ref2 = 0.0;
        for d in 0..n {
            let exact: f64 = (0..2)
                .map(|i| amps[i] * m.shapes[i][d] * (m.omega[i] * t_end).cos())
                .sum();
            err2 += (s.u[d] - exact).powi(2);
            ref2 += exact * exact;
        }
        errors.push((err2 / ref2).sqrt());
    }
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("Newmark errors {errors:?}, observed orders {orders:?}");
    for p in orders {
        assert!((p - 2.0).abs() < 0.2, "observed order {p}");
    }
}

/// One shared integrator steps several states identically (tangent channels); bad input is
/// a typed error.
#[test]
fn shared_integrator_and_bad_input() {
    let (asm, dofs, tip) = strip();
    let nm = Arc::new(Newmark::new(&asm, &dofs, 1e-3, 0.0, 0.0).unwrap());
    let n = dofs.dof_count();
    let mut f = vec![0.0; n];
    f[6 * tip + 2] = 1.0;
    let mut a = NewmarkState::at_rest(n);
    let mut b = a.clone();
    let nm2 = Arc::clone(&nm);
    let fb = f.clone();
    let handle = std::thread::spawn(move || {
        for _ in 0..10 {
            nm2.step(&mut b, &fb).unwrap();
        }
        b
    });
    for _ in 0..10 {
        nm.step(&mut a, &f).unwrap();
    }
    let b = handle.join().unwrap();
    assert_eq!(a.u, b.u);
    // The batched step (one multi-column solve) agrees with separate steps.
    let mut g = f.clone();
    g[6 * tip + 1] = -0.7;
    let mut sep = [a.clone(), a.clone()];
    let mut bat = [a.clone(), a.clone()];
    for _ in 0..5 {
        nm.step(&mut sep[0], &f).unwrap();
        nm.step(&mut sep[1], &g).unwrap();
        nm.step_batch(&mut bat, &[&f, &g]).unwrap();
    }
    for c in 0..2 {
        let scale = sep[c].u.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let diff = sep[c]
            .u
            .iter()
            .zip(&bat[c].u)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            diff <= 1e-12 * scale,
            "batch vs separate: {diff:e} of {scale:e}"
        );
        assert_eq!(sep[c].steps, bat[c].steps);
    }
    assert!(Newmark::new(&asm, &dofs, 0.0, 0.0, 0.0).is_err());
    assert!(Newmark::new(&asm, &dofs, 1e-3, -1.0, 0.0).is_err());
    f[3] = f64::NAN;
    assert!(nm.step(&mut a, &f).is_err());
    assert!(nm.step(&mut a, &f[..n - 1]).is_err());
}
