//! Indicial and gust responses of a very high aspect ratio flat wing against the 2-D
//! references of docs/design.md section 9, each a cited closed form evaluated here:
//!
//! * Wagner's function, impulsive start: R.T. Jones' approximation
//!   φ(s) = 1 − 0.165 e^(−0.0455 s) − 0.335 e^(−0.3 s) (Jones, *The unsteady lift of a wing
//!   of finite aspect ratio*, NACA Report 681, 1940), s = 2Ut/c the distance travelled in
//!   semichords;
//! * Küssner's function, sharp-edged gust entering at the leading edge:
//!   ψ(s) = 1 − 0.236 e^(−0.058 s) − 0.513 e^(−0.364 s) − 0.171 e^(−2.42 s) (Lomax,
//!   *Structural Loads Analysis for Commercial Transport Aircraft: Theory and Practice*,
//!   AIAA Education Series, 1996, chapter 5, whose exponents 0.116, 0.728 and 4.84 per chord
//!   travelled are these per semichord);
//! * the peak lift in a 1-cos gust: Duhamel's integral of that ψ over the gust's upwash
//!   gradient, CL(s)/(CL_α w0/U) = ∫₀^min(s, L) (w'(σ)/w0) ψ(s − σ) dσ, in closed form below.

use crate::common;
use common::*;
use fmu_aero::{GustConfig, GustProfile, Scheme};

const AR: f64 = AR_2D;
const NS: usize = NS_2D;

#[test]
fn wagner_impulsive_start() {
    let errors = wagner_errors(8, Scheme::KATZ_PLOTKIN);
    for (s, e) in &errors {
        println!(
            "Wagner s = {s:5.1}: phi = {:.4}, error {:+.2} %",
            wagner(*s),
            100.0 * e
        );
    }
    let worst = errors.iter().fold(0.0f64, |m, (_, e)| m.max(e.abs()));
    // Measured +0.82 % at most (s = 5); bound three times that.
    assert!(worst < 0.025, "worst relative error {worst}");
}

#[test]
fn kussner_sharp_edged_gust() {
    // The gust penetration converges to first order in the panel length; nc = 16 is used
    // here (+0.98 % at s = 5 against the fit).
    let errors = kussner_errors(16, Scheme::KATZ_PLOTKIN);
    for (s, e) in &errors {
        println!(
            "Kussner s = {s:5.1}: psi = {:.4}, error {:+.2} %",
            kussner(*s),
            100.0 * e
        );
    }
    let worst = errors.iter().fold(0.0f64, |m, (_, e)| m.max(e.abs()));
    // Measured +0.98 % at most (s = 5); bound three times that.
    assert!(worst < 0.03, "worst relative error {worst}");
}

/// Lift of a 2-D plate in the 1-cos gust w(σ) = (w0/2)(1 − cos(2πσ/L)), 0 ≤ σ ≤ L (σ and L in
/// semichords), as CL/(CL_α w0/U) at s: Duhamel's integral of [`kussner`], term by term
/// ∫₀^m sin(ωσ) e^(bσ) dσ = [e^(bm)(b sin ωm − ω cos ωm) + ω]/(b² + ω²), m = min(s, L).
fn one_minus_cosine_lift(s: f64, l: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI / l;
    let m = s.min(l);
    let mut r = 0.5 * (1.0 - (w * m).cos());
    for (a, b) in [(0.236, 0.058), (0.513, 0.364), (0.171, 2.42)] {
        let integral = ((b * (m - s)).exp() * (b * (w * m).sin() - w * (w * m).cos())
            + w * (-b * s).exp())
            / (b * b + w * w);
        r -= 0.5 * w * a * integral;
    }
    r
}

/// The peak over s of [`one_minus_cosine_lift`] for a gust of `lg` chords: a scan of
/// 0 ≤ s ≤ 1.5 L at 3000 points, then golden-section refinement to 1e-10 semichords.
fn one_minus_cosine_peak(lg: f64) -> f64 {
    let l = 2.0 * lg;
    let f = |s: f64| one_minus_cosine_lift(s, l);
    let ds = 1.5 * l / 3000.0;
    let best = (0..=3000)
        .map(|k| k as f64 * ds)
        .max_by(|a, b| f(*a).total_cmp(&f(*b)))
        .unwrap();
    let (mut a, mut b) = ((best - ds).max(0.0), best + ds);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    while b - a > 1e-10 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    f(0.5 * (a + b))
}

/// Peak CL / (CL_alpha w0 / U) of a 1-cos gust of length `lg` chords on an `nc` x NS lattice.
fn gust_peak(lg: f64, nc: usize) -> f64 {
    let k = lift_slope(flat_rectangular(AR), nc, NS);
    let mut cfg = base(flat_rectangular(AR), nc, NS);
    let w0 = 0.01;
    cfg.gust = GustConfig {
        profile: GustProfile::OneMinusCosine,
        length: lg,
        peak: w0,
        onset: 0.0,
        ..GustConfig::default()
    };
    // The peak comes before the gust has fully passed (s < 2 L_g / c).
    let t_end = 0.8 * lg + 1.5;
    cfg.wake_rows = (t_end / cfg.dt).ceil() as usize + 2;
    let h = cl_history(cfg.clone(), cfg.dt, t_end);
    h.iter().map(|p| p.1).fold(f64::MIN, f64::max) / (k * w0 / cfg.v_inf)
}

#[test]
fn one_minus_cosine_gust_peak() {
    // The closed form at its quasi-steady limit: a gust 2000 chords long lifts the plate to
    // its steady value, CL/(CL_α w0/U) → 1.
    assert!((one_minus_cosine_peak(2000.0) - 1.0).abs() < 2e-3);
    for (lg, reference) in [
        (5.0, one_minus_cosine_peak(5.0)),
        (10.0, one_minus_cosine_peak(10.0)),
    ] {
        let p: Vec<f64> = [8, 16, 32].iter().map(|&nc| gust_peak(lg, nc)).collect();
        // First-order convergence in the panel length: Richardson extrapolation to the limit.
        let order = ((p[0] - p[1]) / (p[1] - p[2])).log2();
        let limit = 2.0 * p[2] - p[1];
        for (nc, v) in [8, 16, 32].iter().zip(&p) {
            println!("1-cos L_g = {lg}c, nc {nc}: peak CL/(CL_alpha w0/U) = {v:.4} (reference {reference:.4}, {:+.2} %)", 100.0 * (v / reference - 1.0));
        }
        println!("1-cos L_g = {lg}c: observed order {order:.2}, extrapolated limit {limit:.4} ({:+.2} %)", 100.0 * (limit / reference - 1.0));
        assert!(p[0] > p[1] && p[1] > p[2], "not monotone: {p:?}");
        assert!((0.7..1.5).contains(&order), "order {order}");
        assert!(
            (p[2] / reference - 1.0).abs() < 0.03,
            "L_g {lg}: {} vs {reference}",
            p[2]
        );
        // Measured: nc 32 within +1.96 %, the limit within +0.69 % (bound three times that).
        assert!(
            (limit / reference - 1.0).abs() < 0.021,
            "L_g {lg}: limit {limit} vs {reference}"
        );
    }
}
