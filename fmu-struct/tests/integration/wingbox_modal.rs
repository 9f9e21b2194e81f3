//! Modal solver with static correction against the full model: the two QoIs of docs/design.md
//! section 4 (maximum tip_dz, mean strain_energy over the communication points) of a
//! gust-like load history, on the reference wing box, at the default number of modes.
//! Target (docs/design.md section 10): within 0.5 %.

use fmu_struct::model::{
    PanelLoads, SolverKind, Start, StructConfig, StructModel, StructuralModel, DEFAULT_MODES,
};
use wing::Wing;

/// Vertical panel forces of a uniform pressure `p` [Pa] (the static lift distribution).
fn uniform_lift(wing: &Wing, nc: usize, ns: usize, p: f64) -> PanelLoads {
    let l = wing.lattice(nc, ns).unwrap();
    let mut loads = PanelLoads::zeros(nc * ns);
    for i in 0..nc {
        for j in 0..ns {
            let (a, b, c, d) = (
                l.corner(i, j),
                l.corner(i + 1, j),
                l.corner(i + 1, j + 1),
                l.corner(i, j + 1),
            );
            let area = 0.5 * ((c[0] - a[0]) * (d[1] - b[1]) - (c[1] - a[1]) * (d[0] - b[0])).abs();
            loads.fz[l.panel_index(i, j)] = p * area;
            // A small drag so that all three components are exercised.
            loads.fx[l.panel_index(i, j)] = 0.02 * p * area;
        }
    }
    loads
}

/// 1-cos pulse ½(1 − cos 2π t/T) for 0 ≤ t ≤ T, T = 0.12 s.
fn pulse(t: f64) -> f64 {
    let tg = 0.12;
    if t <= tg {
        0.5 * (1.0 - (2.0 * std::f64::consts::PI * t / tg).cos())
    } else {
        0.0
    }
}

/// (max tip_dz, mean strain energy) over 100 steps of 0.01 s of `base · (steady + pulse(t))`.
fn qois(cfg: StructConfig, base: &PanelLoads, steady: f64) -> (f64, f64) {
    let mut m = StructModel::new(cfg).unwrap();
    let at = |t: f64| {
        let s = steady + pulse(t);
        PanelLoads {
            fx: base.fx.iter().map(|v| v * s).collect(),
            fy: base.fy.clone(),
            fz: base.fz.iter().map(|v| v * s).collect(),
        }
    };
    m.initialize(&at(0.0), &[]).unwrap();
    let (mut max_dz, mut se) = (m.outputs().tip_dz, m.outputs().strain_energy);
    for k in 1..=100 {
        m.step(&at(k as f64 * 0.01), &[]).unwrap();
        max_dz = max_dz.max(m.outputs().tip_dz);
        se += m.outputs().strain_energy;
    }
    (max_dz, se / 101.0)
}

fn compare(start: Start, steady: f64) {
    let full_cfg = StructConfig {
        start,
        ..Default::default()
    };
    let base = uniform_lift(&full_cfg.wing, full_cfg.nc, full_cfg.ns, 1000.0);
    let modal_cfg = StructConfig {
        solver: SolverKind::Modal {
            modes: DEFAULT_MODES,
        },
        ..full_cfg.clone()
    };
    let (dz_f, se_f) = qois(full_cfg, &base, steady);
    let (dz_m, se_m) = qois(modal_cfg, &base, steady);
    let (e_dz, e_se) = ((dz_m / dz_f - 1.0).abs(), (se_m / se_f - 1.0).abs());
    println!(
        "{start:?}, steady {steady}: max tip_dz full {dz_f:.7} modal {dz_m:.7} m (rel. diff {e_dz:.2e}); \
         mean strain energy full {se_f:.5} modal {se_m:.5} J (rel. diff {e_se:.2e})"
    );
    assert!(e_dz < 5e-3 && e_se < 5e-3, "{e_dz} {e_se}");
}

#[test]
fn modal_qois_match_the_full_model_gust_on_steady_lift() {
    compare(Start::StaticEquilibrium, 1.0);
}

#[test]
fn modal_qois_match_the_full_model_pulse_from_rest() {
    compare(Start::Rest, 0.0);
}
