//! The output `ks_displacement`: the KS aggregate of |u| over every degree of freedom
//! (struct_interface::aggregate). In the modal model the full displacement is rebuilt from the
//! modes, the resultants' static correction and the constant load's (model/reconstruct.rs);
//! a static-equilibrium start is exact in both models, so there the two KS values must agree to
//! round-off. Under a pulse from rest they agree within the modal model's error, and the
//! aggregate bounds the tip displacement from above at every step.

use crate::common::uniform_lift;
use fmu_struct::model::{
    Gravity, PanelLoads, SolverKind, Start, StructConfig, StructModel, StructuralModel, LPC_BOOMS,
};
use post::KS_RHO;

fn config(solver: SolverKind, start: Start, gravity: bool) -> StructConfig {
    StructConfig {
        solver,
        start,
        ks_rho: KS_RHO,
        gravity: if gravity {
            Gravity {
                g: 9.80665,
                points: LPC_BOOMS.to_vec(),
            }
        } else {
            Gravity::default()
        },
        ..Default::default()
    }
}

/// (ks_displacement, tip_dz) at every communication point of 40 steps of 0.01 s under
/// `base · (1 + pulse)`, a 1-cos pulse of 0.12 s.
fn history(cfg: StructConfig, base: &PanelLoads) -> Vec<(f64, f64)> {
    let mut m = StructModel::new(cfg).unwrap();
    let at = |t: f64| {
        let s = 1.0
            + if t <= 0.12 {
                0.5 * (1.0 - (std::f64::consts::TAU * t / 0.12).cos())
            } else {
                0.0
            };
        PanelLoads {
            fx: base.fx.clone(),
            fy: base.fy.clone(),
            fz: base.fz.iter().map(|v| v * s).collect(),
        }
    };
    m.initialize(&at(0.0), &[]).unwrap();
    let mut h = vec![(m.outputs().ks_displacement, m.outputs().tip_dz)];
    for k in 1..=40 {
        m.step(&at(k as f64 * 0.01), &[]).unwrap();
        h.push((m.outputs().ks_displacement, m.outputs().tip_dz));
    }
    h
}

#[test]
fn the_modal_reconstruction_is_exact_in_static_equilibrium_with_and_without_gravity() {
    for gravity in [false, true] {
        let full = config(SolverKind::Full, Start::StaticEquilibrium, gravity);
        let base = uniform_lift(&full.wing, full.nc, full.ns, 1000.0);
        let modal = config(
            SolverKind::Modal { modes: 30 },
            Start::StaticEquilibrium,
            gravity,
        );
        let (f, m) = (history(full, &base), history(modal, &base));
        let rel = (m[0].0 / f[0].0 - 1.0).abs();
        println!(
            "gravity {gravity}: ks at t = 0 full {:.9} modal {:.9} m (rel. diff {rel:.1e}); tip {:.6} m",
            f[0].0, m[0].0, f[0].1
        );
        // Measured below 1e-12; the static solve's round-off bounds it.
        assert!(rel < 1e-10, "{rel}");
        // Over the pulse, within the modal model's error (30 modes; wingbox_modal.rs holds
        // 5e-3 on the QoIs with 20).
        let worst = f
            .iter()
            .zip(&m)
            .map(|(a, b)| (b.0 / a.0 - 1.0).abs())
            .fold(0.0, f64::max);
        println!("gravity {gravity}: worst ks rel. diff over the pulse {worst:.2e}");
        assert!(worst < 5e-3, "{worst}");
        for (ks, tip) in f.iter().chain(&m) {
            assert!(*ks >= tip.abs(), "ks {ks} below |tip| {tip}");
        }
    }
}

#[test]
fn ks_is_off_by_default_and_refuses_a_negative_weight() {
    let cfg = StructConfig::default();
    let base = uniform_lift(&cfg.wing, cfg.nc, cfg.ns, 1000.0);
    assert!(history(cfg, &base).iter().all(|(ks, _)| *ks == 0.0));
    let bad = StructConfig {
        ks_rho: -1.0,
        ..Default::default()
    };
    let e = StructModel::new(bad).unwrap_err().to_string();
    assert!(e.contains("ks_rho"), "{e}");
}

/// The script's ρ = 300 against the plain maximum of |u| (the KS at ρ = 1e6, which is within
/// ln(n)/1e6 < 2e-5 m of it for n < 1e8 entries): max ≤ KS_300 ≤ max + ln(n)/300 with n the
/// number of degrees of freedom, and the inflation that the script's aggregate carries on this
/// box (printed: it is a large part of the value).
#[test]
fn ks_at_the_script_weight_bounds_the_plain_maximum() {
    let cfg = config(SolverKind::Full, Start::StaticEquilibrium, false);
    let base = uniform_lift(&cfg.wing, cfg.nc, cfg.ns, 1000.0);
    let sharp = StructConfig {
        ks_rho: 1e6,
        ..cfg.clone()
    };
    let n = fmu_struct::model::prepare(&cfg).unwrap().dofs.dof_count() as f64;
    let (ks, max) = (history(cfg, &base), history(sharp, &base));
    for ((k, tip), (m, _)) in ks.iter().zip(&max) {
        let max = m - n.ln() / 1e6;
        assert!(*k >= max && *k <= m + n.ln() / KS_RHO, "{k} vs {max}");
        assert!(*m >= tip.abs());
    }
    println!(
        "t = 0: max |u| {:.6} m, KS_300 {:.6} m (+{:.1} %), bound max + ln(n)/300 = {:.6} m (n = {n})",
        max[0].0,
        ks[0].0,
        100.0 * (ks[0].0 / max[0].0 - 1.0),
        max[0].0 + n.ln() / KS_RHO
    );
}
