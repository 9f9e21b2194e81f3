//! The second-order scheme (`Scheme::SECOND_ORDER`: midpoint shedding, BDF2 rate, camber
//! normals; docs/design.md section 5) against the references of docs/design.md section 9 on
//! the very high aspect ratio flat wing, beside Katz & Plotkin's scheme: its order in the time
//! step, Wagner's and Küssner's functions under chordwise refinement, and the zero-lift angle
//! of a cambered section with few chordwise panels.
//!
//! Measured (printed): at a fixed 16-panel chord both schemes tend to the same 1-cos peak as
//! the step shrinks, 0.690 at L_g = 5c, 9 % above the 2-D value 0.631 (Duhamel's integral of
//! Lomax's Küssner fit, `unsteady_indicial.rs`): that is the lattice's chordwise error, which
//! the default scheme's tied step dt = c/(nc U) offsets with its step error of the opposite
//! sign. The indicial responses of the second-order scheme converge slowly in the chordwise
//! panels (Küssner at s = 5: +5.6, +4.1, +2.9 % at nc 8, 16, 32; order about 0.5).

use crate::common;
use common::*;
use fmu_aero::{AeroSolver, GustConfig, GustProfile, Scheme};

/// Peak CL of a 1-cos gust of `lg` chords with `scheme` on an `nc` x NS_2D lattice with the
/// internal step `dt` \[s\] (V = 1 m/s, chord 1 m).
fn gust_peak(lg: f64, nc: usize, dt: f64, scheme: Scheme) -> f64 {
    let mut cfg = base(flat_rectangular(AR_2D), nc, NS_2D);
    cfg.scheme = scheme;
    cfg.dt = dt;
    cfg.gust = GustConfig {
        profile: GustProfile::OneMinusCosine,
        length: lg,
        peak: 0.01,
        onset: 0.0,
        ..GustConfig::default()
    };
    let t_end = 0.8 * lg + 1.5;
    cfg.wake_rows = (t_end / dt).ceil() as usize + 2;
    let mut s = AeroSolver::new(cfg).expect("config");
    let mut peak = f64::MIN;
    while s.time() < t_end - 1e-9 {
        s.advance(dt).expect("step");
        peak = peak.max(s.loads().cl);
    }
    peak
}

/// Observed order of f(h), f(h/2), f(h/4): log2 of the ratio of successive differences.
fn order(f: [f64; 3]) -> f64 {
    ((f[0] - f[1]) / (f[1] - f[2])).log2()
}

#[test]
fn the_second_order_scheme_converges_faster_in_the_step() {
    // Lattice fixed (16 chordwise panels), the step halved twice from one panel length.
    const NC: usize = 16;
    let lg = 5.0;
    let norm = lift_slope(flat_rectangular(AR_2D), NC, NS_2D) * 0.01;
    let h0 = 1.0 / NC as f64;
    let run = |scheme| [1.0, 0.5, 0.25].map(|f| gust_peak(lg, NC, f * h0, scheme) / norm);
    let kp = run(Scheme::KATZ_PLOTKIN);
    let so = run(Scheme::SECOND_ORDER);
    let (p_kp, p_so) = (order(kp), order(so));
    println!("1-cos L_g = 5c, nc 16, dt = c/16, /2, /4: Katz-Plotkin {kp:?} (order {p_kp:.2}), second order {so:?} (order {p_so:.2})");
    // Richardson's limits of both; measured 0.6895 and 0.6904 (0.12 % apart), orders 1.17
    // and 1.79.
    let limit = |f: [f64; 3], p: f64| f[2] + (f[2] - f[1]) / (2f64.powf(p) - 1.0);
    let (l_kp, l_so) = (limit(kp, p_kp), limit(so, p_so));
    println!("limits: Katz-Plotkin {l_kp:.4}, second order {l_so:.4}");
    assert!((0.8..1.5).contains(&p_kp), "Katz-Plotkin order {p_kp}");
    assert!((1.5..2.5).contains(&p_so), "second-order order {p_so}");
    assert!(
        (l_kp / l_so - 1.0).abs() < 0.005,
        "the schemes tend to different limits: {l_kp} vs {l_so}"
    );
    assert!(
        (so[0] - so[2]).abs() < 0.5 * (kp[0] - kp[2]).abs(),
        "second-order step error {} not below half of Katz-Plotkin's {}",
        (so[0] - so[2]).abs(),
        (kp[0] - kp[2]).abs()
    );
}

#[test]
fn wagner_within_three_percent_at_sixteen_chordwise_panels() {
    // nc 8 misses by 3.6 % at s = 5 (printed); nc 16 holds the default scheme's 3 %.
    for nc in [8, 16] {
        let errors = wagner_errors(nc, Scheme::SECOND_ORDER);
        let worst = errors.iter().fold(0.0f64, |m, (_, e)| m.max(e.abs()));
        println!("Wagner, second order, nc {nc}: {errors:.4?}, worst {worst:.4}");
        if nc == 16 {
            assert!(worst < 0.03, "worst relative error {worst}");
        }
    }
}

#[test]
fn kussner_error_falls_with_the_chordwise_panels() {
    let at5: Vec<f64> = [8, 16, 32]
        .iter()
        .map(|&nc| {
            let e = kussner_errors(nc, Scheme::SECOND_ORDER);
            println!("Kussner, second order, nc {nc}: {e:.4?}");
            e[0].1
        })
        .collect();
    // Measured +5.6, +4.1, +2.9 % at s = 5: from above, falling by 1.39 per doubling.
    assert!(at5.iter().all(|e| *e > 0.0), "{at5:?}");
    for w in at5.windows(2) {
        assert!(w[0] / w[1] > 1.25, "not converging: {at5:?}");
    }
    assert!(at5[2] < 0.035, "nc 32: {}", at5[2]);
}

#[test]
fn camber_normals_reach_the_thin_airfoil_zero_lift_angle_with_few_panels() {
    let section = "LS(1)-0417";
    let thin = wing::Section::parse(section).unwrap().zero_lift_angle_deg();
    let ring = lattice_zero_lift_angle(section, 12, Scheme::KATZ_PLOTKIN);
    let camber = lattice_zero_lift_angle(section, 12, Scheme::SECOND_ORDER);
    println!("{section}, 12 chordwise panels: thin airfoil {thin:.3}°, ring normals {ring:.3}°, camber normals {camber:.3}°");
    // Measured: −4.348° (7.9 % short) and −4.660° (1.3 % short) against −4.721°.
    assert!(
        (camber - thin).abs() < 0.25 * (ring - thin).abs(),
        "camber normals {camber} not much closer to {thin} than ring normals {ring}"
    );
    assert!((camber / thin - 1.0).abs() < 0.02, "{camber} vs {thin}");
}
