//! Per-run cost of the script case through the master, with and without its KS output
//! (the full displacement rebuilt at each communication point), the modal model of 400
//! modes, after the set-up (the basis from the disk cache, the maps built once).
//!
//! `cargo xtask package && cargo run --release -p lpc-gust --example bench_script`

use lpc_gust::system::Case;
use lpc_gust::{CaseOptions, CoSimCase, FlightPoint};
use std::time::Instant;

fn main() {
    let case = Case::script();
    for ks in [false, true] {
        let mut setup = case.setup.clone();
        setup.ks_max_displacement = ks;
        let opts = CaseOptions {
            step: case.step,
            numerics: case.numerics,
            modes: 400,
            setup,
            ..CaseOptions::default()
        };
        // The paper case's system file with the script's settings (all of them are in the
        // setup, the numerics and the step), so that KS off is the unit's default.
        let sim = CoSimCase::load(&Case::paper().file("system.ssd"), &opts)
            .unwrap_or_else(|e| panic!("{e} (run `cargo xtask package` first)"));
        let plan = sim.plan().unwrap_or_else(|e| panic!("{e}"));
        let t0 = Instant::now();
        let first = sim.run_with_plan(&plan, FlightPoint::NOMINAL).unwrap();
        let setup_s = t0.elapsed().as_secs_f64();
        let reps = 5;
        let t1 = Instant::now();
        for _ in 0..reps {
            sim.run_with_plan(&plan, FlightPoint::NOMINAL).unwrap();
        }
        let per_run = t1.elapsed().as_secs_f64() / reps as f64;
        println!(
            "KS {}: first run (with set-up) {setup_s:.2} s, then {:.1} ms per run; max displacement {:.6} m",
            if ks { "on " } else { "off" },
            per_run * 1e3,
            first.qois.ks_max_displacement.unwrap_or(first.qois.max_tip_dz)
        );
    }
}
