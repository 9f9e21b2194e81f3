//! Mesh and lattice convergence of both QoIs at the nominal point (in-process, full
//! structural model): the wing-box mesh refined at the reference lattice, and the lattice
//! refined (chordwise x spanwise, with the internal step scaled so the wake panels keep the
//! chordwise panel length) at the reference mesh.
//!
//! `cargo run --release -p lpc-gust --example convergence`

use fmu_aero::{AeroConfig, AeroSolver};
use fmu_struct::model::{PanelLoads, StructConfig, StructModel, StructuralModel};

/// Coupled run with an `nc x ns` lattice whose loads are summed onto the reference 6 x 24
/// load grid is not possible for other lattices, so the structure sees the lattice's own load
/// points: both units are built for the same (nc, ns).
fn run(nc: usize, ns: usize, dt_aero: f64, refine: usize) -> (f64, f64, usize) {
    let mut a = AeroConfig::reference();
    a.nc = nc;
    a.ns = ns;
    a.dt = dt_aero;
    a.wake_rows = (1.0 / dt_aero).round() as usize;
    let mut aero = AeroSolver::new(a).unwrap();
    let mut s = StructConfig {
        nc,
        ns,
        ..StructConfig::default()
    };
    s.wing_box.refine = refine;
    let mut st = StructModel::new(s).unwrap();
    let cells = st.prepared().wing_box.mesh.quads.len();
    let pl = |l: &fmu_aero::Loads| PanelLoads {
        fx: l.fx.clone(),
        fy: l.fy.clone(),
        fz: l.fz.clone(),
    };
    st.initialize(&pl(aero.loads()), &[]).unwrap();
    let (mut max_tip, mut se_sum, mut n) =
        (st.outputs().tip_dz, st.outputs().strain_energy, 1usize);
    for _ in 0..100 {
        aero.advance(0.01).unwrap();
        st.step(&pl(aero.loads()), &[]).unwrap();
        max_tip = max_tip.max(st.outputs().tip_dz);
        se_sum += st.outputs().strain_energy;
        n += 1;
    }
    (max_tip, se_sum / n as f64, cells)
}

fn main() {
    println!("nominal point V 50 m/s, l_g 6 m, Vp 10 m/s; 1 s at 0.01 s; full model\n");
    println!("wing-box mesh (lattice 6 x 24):");
    println!(
        "{:>8} {:>8} {:>16} {:>18}",
        "refine", "cells", "max tip_dz [m]", "mean SE [J]"
    );
    for r in [1, 2] {
        let (m, s, c) = run(6, 24, 0.005, r);
        println!("{r:>8} {c:>8} {m:>16.6} {s:>18.4}");
    }
    println!("\nlattice (reference mesh):");
    println!(
        "{:>8} {:>10} {:>16} {:>18}",
        "nc x ns", "dt [s]", "max tip_dz [m]", "mean SE [J]"
    );
    for (nc, ns, dt) in [(4, 16, 0.01), (6, 24, 0.005), (12, 48, 0.0025)] {
        let (m, s, _) = run(nc, ns, dt, 1);
        println!("{:>8} {dt:>10} {m:>16.6} {s:>18.4}", format!("{nc}x{ns}"));
    }
}
