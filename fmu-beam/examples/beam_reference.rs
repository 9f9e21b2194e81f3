//! In-process static solution of the beam model under a uniform panel force, printed as
//! `tip_dz strain_energy mass` (one line), so that the interop check can compare FMPy's run
//! of `gust_beam.fmu` with the library called directly.
//!
//! Usage: `cargo run --release -p fmu-beam --example beam_reference -- FZ_PER_PANEL`.

use fmu_beam::{BeamConfig, BeamModel};
use struct_interface::{PanelLoads, StructuralModel};

fn main() {
    let fz: f64 = match std::env::args().nth(1).map(|s| s.parse()) {
        None => 100.0,
        Some(Ok(v)) => v,
        Some(Err(e)) => {
            eprintln!("beam_reference: FZ_PER_PANEL must be a number ({e})");
            std::process::exit(2);
        }
    };
    let cfg = BeamConfig::default();
    let n = cfg.nc * cfg.ns;
    let run = || -> Result<(f64, f64, f64), fmu_beam::BeamError> {
        let mut model = BeamModel::new(cfg)?;
        model.initialize(
            &PanelLoads {
                fz: vec![fz; n],
                ..PanelLoads::zeros(n)
            },
            &[],
        )?;
        Ok((
            model.outputs().tip_dz,
            model.outputs().strain_energy,
            model.mass(),
        ))
    };
    match run() {
        Ok((tip, se, mass)) => println!("{tip:?} {se:?} {mass:?}"),
        Err(e) => {
            eprintln!("beam_reference: {e}");
            std::process::exit(1);
        }
    }
}
