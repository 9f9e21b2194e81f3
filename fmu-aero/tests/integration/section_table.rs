//! Section loads from a table (docs/design.md section 5): on a two-dimensional wing the
//! table mode returns the table's c_l, past stall too; its chordwise forces sum to the
//! strip's section force; with a flat section and the flat plate's table it returns the
//! flat lattice's own loads.

use crate::common;
use common::*;
use fmu_aero::section_table::{flat_wing, SectionLoadModel, SectionTable};
use fmu_aero::steady::SteadySystem;
use fmu_aero::wake::FrozenWake;
use fmu_aero::{AeroConfig, AeroError, GustPenetration, Loads, QuasiSteadySolver};

/// A lift curve with stall for the tests (not a section's data): linear 2π (α + 4°) to
/// 14°, c_l,max 2.0 at 16°, then falling.
fn stall_table() -> SectionTable {
    SectionTable::parse("-20:-1.6, -8:-0.44, 14:1.974, 16:2.0, 18:1.85, 22:1.5, 30:1.2").unwrap()
}

/// The table model on the steady flat lattice of `cfg` (whose wing must be flat already).
fn model(cfg: &AeroConfig, table: SectionTable, section: &wing::Section) -> SectionLoadModel {
    let lat = fmu_aero::geometry::VortexLattice::new(&cfg.wing, cfg.nc, cfg.ns).unwrap();
    let d = cfg.stream_direction();
    let wake = FrozenWake::new(&lat, d, cfg.v_inf, cfg.dt, cfg.wake_rows, false);
    let sys = SteadySystem::new(lat, &wake).unwrap();
    SectionLoadModel::new(table, section, &sys, d, cfg.rho, cfg.v_inf)
}

/// Steady loads of `cfg` (the quasi-steady solver at t = 0, gust-free).
fn steady(cfg: &AeroConfig) -> Loads {
    QuasiSteadySolver::new(cfg.clone()).unwrap().loads().clone()
}

/// Normal force of strip j \[N\].
fn strip_normal(l: &Loads, lat: &fmu_aero::geometry::VortexLattice, j: usize) -> f64 {
    (0..lat.nc)
        .map(|i| {
            let k = i * lat.ns + j;
            let n = lat.normals[k];
            l.fx[k] * n[0] + l.fy[k] * n[1] + l.fz[k] * n[2]
        })
        .sum()
}

#[test]
fn in_two_dimensions_it_returns_the_tables_lift_past_stall_too() {
    let table = stall_table();
    let flat = flat_wing(&flat_rectangular(AR_2D));
    for alpha in [-6.0, 2.0, 8.0, 14.0, 16.0, 20.0, 26.0] {
        let mut cfg = base(flat.clone(), 8, NS_2D);
        cfg.alpha_deg = alpha;
        cfg.dt = 1000.0 / cfg.v_inf;
        let m = model(&cfg, table.clone(), &flat.airfoil);
        let lattice = steady(&cfg);
        let mut out = Loads::default();
        m.apply(&lattice, &mut out);
        // The root strip (the widest, nearly two-dimensional): its section lift coefficient
        // from the output forces, c_l = N / (q A cos α_e), against the table at α.
        let lat = fmu_aero::geometry::VortexLattice::new(&cfg.wing, cfg.nc, cfg.ns).unwrap();
        let s = m.strips(&lattice)[0];
        let q = 0.5 * cfg.rho * cfg.v_inf * cfg.v_inf;
        let cl = strip_normal(&out, &lat, 0)
            / (q * m.strip_areas()[0] * s.alpha_eff_deg.to_radians().cos());
        let want = table.cl(alpha);
        println!(
            "alpha {alpha:5.1}°: alpha_eff {:8.4}°, c_l {cl:.5} (table {want:.5}, {:+.2e})",
            s.alpha_eff_deg,
            cl - want
        );
        // α_e is α less the aspect-ratio-1000 wing's induced angle (measured at most 0.14 %
        // of α), and the output is the table's c_l at α_e exactly, so within the table's
        // slope (0.11 per degree) times that of the table at α: measured at most 2.2e-3 (at 20°).
        assert!(
            (s.alpha_eff_deg / alpha - 1.0).abs() < 2e-3,
            "{}",
            s.alpha_eff_deg
        );
        assert!((cl - table.cl(s.alpha_eff_deg)).abs() < 1e-12);
        assert!((cl - want).abs() < 3e-3, "alpha {alpha}: {cl} vs {want}");
    }
}

#[test]
fn the_chordwise_forces_sum_to_the_strip_force() {
    // The LPC wing with its LS(1)-0417: camber loading on, in a uniform gust, quasi-steady.
    let mut cfg = AeroConfig {
        nc: 6,
        ns: 12,
        wake_rows: 60,
        ..AeroConfig::reference()
    };
    let section = cfg.wing.airfoil.clone();
    cfg.wing = flat_wing(&cfg.wing);
    cfg.gust.penetration = GustPenetration::Uniform;
    let m = model(&cfg, SectionTable::ls1_0417(), &section);
    let (kappa, cl_ideal) = m.camber_loading();
    let sum: f64 = kappa.iter().sum();
    println!(
        "LS(1)-0417 camber loading per chord panel {kappa:.4?}, sum {sum:.6}, pi A1 {cl_ideal:.6}"
    );
    assert!((sum - cl_ideal).abs() < 1e-12 && cl_ideal > 0.1);
    // Aft loading: the last chord panel carries a larger share of the camber's load than of
    // the flat plate's (root strip).
    let last = kappa.len() - 1;
    let phi_last = m.fractions()[last * cfg.ns];
    println!(
        "last panel: camber share {:.3}, flat-plate share {phi_last:.3}",
        kappa[last] / sum
    );
    assert!(kappa[last] / sum > 1.5 * phi_last);
    let mut s = QuasiSteadySolver::new(cfg.clone()).unwrap();
    let lat = s.lattice().clone();
    let q = 0.5 * cfg.rho * cfg.v_inf * cfg.v_inf;
    let mut out = Loads::default();
    for t in [0.0, 0.08, 0.11, 0.14] {
        s.advance_to(t).unwrap();
        m.apply(s.loads(), &mut out);
        let mut worst: f64 = 0.0;
        for (j, st) in m.strips(s.loads()).iter().enumerate() {
            let want = q * m.strip_areas()[j] * st.cl * st.alpha_eff_deg.to_radians().cos();
            worst = worst.max((strip_normal(&out, &lat, j) / want - 1.0).abs());
        }
        println!(
            "t = {t}: worst relative strip-sum error {worst:.1e}, lift {:.1} N (lattice {:.1} N)",
            out.lift,
            s.loads().lift
        );
        assert!(worst < 1e-12, "{worst}");
    }
}

#[test]
fn with_the_flat_plate_table_it_is_the_flat_lattice() {
    // The flat LPC planform (tapered, swept, with dihedral as in the reference), steady.
    let mut cfg = AeroConfig {
        nc: 6,
        ns: 12,
        wake_rows: 60,
        ..AeroConfig::reference()
    };
    cfg.wing = flat_wing(&cfg.wing);
    let section = cfg.wing.airfoil.clone();
    for (table, alphas, tol) in [
        // 2π sin α (tabulated every 0.05°): equal to the interpolation error.
        (SectionTable::flat_plate(), vec![-5.0, 2.0, 8.0, 15.0], 1e-6),
        // The brief's 2π α: equal to O(α²/6) in the linear range.
        (
            SectionTable::parse("-10:-1.0966227112321507, 10:1.0966227112321507").unwrap(),
            vec![1.0, 2.0, 3.0],
            5e-4,
        ),
    ] {
        for alpha in alphas {
            cfg.alpha_deg = alpha;
            let m = model(&cfg, table.clone(), &section);
            let lattice = steady(&cfg);
            let mut out = Loads::default();
            m.apply(&lattice, &mut out);
            let scale = lattice.fz.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let worst = out
                .fz
                .iter()
                .chain(&out.fx)
                .chain(&out.fy)
                .zip(lattice.fz.iter().chain(&lattice.fx).chain(&lattice.fy))
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
                / scale;
            let dl = out.lift / lattice.lift - 1.0;
            println!(
                "{}: alpha {alpha}°: max |dF|/max|Fz| {worst:.2e}, lift {dl:+.2e}",
                table.name
            );
            assert!(worst < tol && dl.abs() < tol, "{worst} {dl}");
        }
    }
}

#[test]
fn bad_tables_are_refused() {
    for text in [
        "",
        "1:0.1",
        "0:0, 0:1",
        "a:1, 2:3",
        "1-2, 3:4",
        "0:0, 1:nan",
    ] {
        assert!(
            matches!(
                SectionTable::parse(text),
                Err(AeroError::SectionTable { .. })
            ),
            "{text}"
        );
    }
    let t = SectionTable::parse("0:0, 10:1").unwrap();
    assert_eq!((t.cl(-5.0), t.cl(5.0), t.cl(20.0)), (0.0, 0.5, 1.0));
    // The built-in LS(1)-0417: the thin-airfoil line of its camber, α_L0 from the section.
    let ls = SectionTable::ls1_0417();
    let a0 = wing::Section::parse("LS(1)-0417")
        .unwrap()
        .zero_lift_angle_deg();
    assert!(
        ls.cl(a0).abs() < 1e-12
            && (ls.cl(a0 + 1.0) - 2.0 * std::f64::consts::PI * 1f64.to_radians()).abs() < 1e-12
    );
}
