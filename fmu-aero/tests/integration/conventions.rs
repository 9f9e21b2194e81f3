//! The paper case's aerodynamic conventions against the plain solution: loads turned into
//! forces at the dynamic pressure of another speed V_q are the V_inf loads times (V_q/V_inf)²
//! at every step, with the same lift coefficient; the script's gust Vp (1 − cos) is the
//! paper's ½ Vp (1 − cos) with twice the peak.

use fmu_aero::{AeroConfig, AeroSolver, GustConvention, Loads};

fn small() -> AeroConfig {
    AeroConfig {
        nc: 4,
        ns: 8,
        dt: 0.005,
        wake_rows: 40,
        alpha_deg: 2.0,
        ..AeroConfig::reference()
    }
}

fn history(cfg: AeroConfig) -> Vec<Loads> {
    let mut s = AeroSolver::new(cfg).unwrap();
    let mut h = vec![s.loads().clone()];
    for _ in 0..40 {
        s.advance(0.01).unwrap();
        h.push(s.loads().clone());
    }
    h
}

fn worst(a: &[Loads], b: &[Loads], scale: f64) -> f64 {
    let mut w: f64 = 0.0;
    for (x, y) in a.iter().zip(b) {
        for (p, q) in
            x.fx.iter()
                .chain(&x.fz)
                .chain(&x.fy)
                .zip(y.fx.iter().chain(&y.fz).chain(&y.fy))
        {
            w = w.max((p - scale * q).abs() / (scale * q).abs().max(1e-3));
        }
        w = w.max((x.lift - scale * y.lift).abs() / (scale * y.lift).abs());
    }
    w
}

#[test]
fn the_cruise_dynamic_pressure_scales_every_load_by_the_speed_ratio_squared() {
    let plain = history(small());
    let vq = 61.25;
    let scaled = history(AeroConfig {
        dynamic_pressure_speed: Some(vq),
        ..small()
    });
    let ratio = (vq / 50.0) * (vq / 50.0);
    let w = worst(&scaled, &plain, ratio);
    println!("loads at V_q = {vq} m/s vs (V_q/V_inf)² x loads at V_inf: worst relative difference {w:.2e}");
    assert!(w < 1e-12, "{w}");
    for (a, b) in scaled.iter().zip(&plain) {
        assert!(
            (a.cl - b.cl).abs() <= 1e-12 * b.cl.abs(),
            "CL {} vs {}",
            a.cl,
            b.cl
        );
    }
    assert!(AeroSolver::new(AeroConfig {
        dynamic_pressure_speed: Some(0.0),
        ..small()
    })
    .is_err());
}

#[test]
fn the_script_gust_is_the_paper_gust_of_twice_the_peak() {
    let mut script = small();
    script.gust.convention = GustConvention::Script;
    let mut paper = small();
    paper.gust.peak *= 2.0;
    let w = worst(&history(script), &history(paper), 1.0);
    println!("script convention vs paper convention with 2 Vp: worst relative difference {w:.2e}");
    assert!(w < 1e-13, "{w}");
}
