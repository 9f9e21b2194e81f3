//! Thin-airfoil zero-lift angles of the sections against published values.
//!
//! NACA 4-digit camber lines: thin-airfoil theory gives α_L0 = −2.077° for the NACA 2412
//! (Anderson, *Fundamentals of Aerodynamics*, 6th ed., section 4.8; −2.1° measured, Abbott
//! and von Doenhoff appendix IV), and twice that, −4.154°, for twice the camber (NACA 4412:
//! α_L0 is linear in the camber). The LS(1)-0417's camber line from the NASA TN D-7428
//! coordinates gives −4.7°, more negative than the −4° measured in TN D-7428: its aft
//! camber is partly lost to the boundary layer (viscous decambering), which thin-airfoil
//! theory, and the inviscid vortex lattice built on the same camber line, do not have.

use wing::Section;

fn alpha_l0(name: &str) -> f64 {
    Section::parse(name).unwrap().zero_lift_angle_deg()
}

#[test]
fn naca_zero_lift_angles_match_thin_airfoil_theory() {
    for (name, published) in [
        ("NACA 2412", -2.077),
        ("NACA 4412", -4.154),
        ("NACA 2417", -2.077),
    ] {
        let a = alpha_l0(name);
        println!("{name}: α_L0 = {a:.4}° (published {published}°)");
        assert!(
            (a / published - 1.0).abs() < 0.02,
            "{name}: {a} vs {published}"
        );
        assert!(
            (a - published).abs() < 1e-3,
            "{name}: {a} vs {published} (the integral is exact for this camber line)"
        );
    }
    // Thickness does not enter; a symmetric section has none.
    assert_eq!(alpha_l0("NACA 0012"), 0.0);
}

#[test]
fn the_ls1_0417_camber_line_is_aft_loaded() {
    let a = alpha_l0("LS(1)-0417");
    let measured = -4.0;
    println!("LS(1)-0417: thin-airfoil α_L0 = {a:.3}° (measured {measured}°, NASA TN D-7428; difference {:+.1} %)", 100.0 * (a / measured - 1.0));
    // Twice the 2 % camber of a NACA 2417 placed at 65 % chord: between the NACA 4412 and
    // the value of a camber line with all its slope at the trailing edge.
    assert!(a < -4.154 && a > -5.2, "{a}");
    // The same integral on the piecewise-linear camber of the table (exact in closed form,
    // ∫ (cos θ − 1) dθ = sin θ − θ per segment) agrees to the difference of the interpolants.
    let s = wing::TabulatedSection::ls1_0417();
    let theta = |x: f64| (1.0 - 2.0 * x).acos();
    let mut linear = 0.0;
    for k in 0..s.x.len() - 1 {
        let slope = (s.camber[k + 1] - s.camber[k]) / (s.x[k + 1] - s.x[k]);
        let (t0, t1) = (theta(s.x[k]), theta(s.x[k + 1]));
        linear += slope * ((t1.sin() - t1) - (t0.sin() - t0));
    }
    let linear = (-linear / std::f64::consts::PI).to_degrees();
    println!("LS(1)-0417: piecewise-linear camber α_L0 = {linear:.3}°");
    assert!((a / linear - 1.0).abs() < 0.03, "{a} vs {linear}");
}
