//! Runs the nominal point in-process and prints the QoIs and the run time, for the baseline
//! (full model and 20 modes) and the paper case (full model and 400 modes).
//!
//! `cargo run --release -p lpc-gust --example nominal`
use lpc_gust::{run_in_process, CaseOptions, FlightPoint, Setup};
use std::time::Instant;

fn main() {
    for (name, setup, modes) in [
        ("baseline", Setup::baseline(), [0usize, 20]),
        ("paper", Setup::paper(), [0, 400]),
    ] {
        for modes in modes {
            let opts = CaseOptions {
                modes,
                setup: setup.clone(),
                ..CaseOptions::default()
            };
            let _ = run_in_process(FlightPoint::NOMINAL, &opts).unwrap(); // warm the structure cache
            let t0 = Instant::now();
            let reps = 5;
            let mut r = None;
            for _ in 0..reps {
                r = Some(run_in_process(FlightPoint::NOMINAL, &opts).unwrap());
            }
            let dt = t0.elapsed() / reps;
            let q = r.expect("one run").qois;
            println!(
                "{name:>8}, modes {modes:>3}: max tip_dz {:.6} m at t = {:.2} s, average strain energy {:.4} J, run {:.1} ms",
                q.max_tip_dz,
                q.time_of_max,
                q.avg_strain_energy,
                dt.as_secs_f64() * 1e3
            );
        }
    }
}
