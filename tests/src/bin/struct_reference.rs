//! In-process static solution of the structural model under a uniform panel force, printed as
//! `tip_dz strain_energy mass` (one line), so the interop checks can compare FMPy's run of
//! `gust_struct.fmu` with the library called directly.
//!
//! Usage: `struct_reference FZ_PER_PANEL [MODES]`.

use fmu_struct::model::{PanelLoads, SolverKind, StructConfig, StructModel, StructuralModel};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let fz: f64 = a
        .first()
        .map(|s| s.parse().expect("a number"))
        .unwrap_or(100.0);
    let modes: usize = a.get(1).map(|s| s.parse().expect("a count")).unwrap_or(0);
    let cfg = StructConfig {
        solver: if modes == 0 {
            SolverKind::Full
        } else {
            SolverKind::Modal { modes }
        },
        ..StructConfig::default()
    };
    let n = cfg.nc * cfg.ns;
    let mut model = StructModel::new(cfg).unwrap_or_else(|e| panic!("{e}"));
    let loads = PanelLoads {
        fz: vec![fz; n],
        ..PanelLoads::zeros(n)
    };
    model
        .initialize(&loads, &[])
        .unwrap_or_else(|e| panic!("{e}"));
    let o = model.outputs();
    println!("{:?} {:?} {:?}", o.tip_dz, o.strain_energy, model.mass());
}
