//! The script case's own nominal run (docs/paper-case.md, "The script case"): the companion
//! script's point V_inf 50 m/s, l_g 6 m, V_p 5 m/s (its V_p (1 − cos) gust peaks at 10 m/s),
//! over 0.2 s and over 1 s, without and with the boom weights (self-weight on in both), full
//! shell model through the master from `examples/lpc_gust/script/system.ssd`. Prints one
//! table: the tip displacement at the last time, the maximum displacement (the script's KS
//! aggregate and the tip rib's maximum), and the total and average strain energy (the sum
//! over all time levels and that sum divided by the number of steps, as the script prints).
//!
//! `cargo xtask package && cargo run --release -p lpc-gust --example script_nominal`

use lpc_gust::system::Case;
use lpc_gust::{CaseOptions, CoSimCase, FlightPoint};

fn main() {
    let case = Case::script();
    let point = FlightPoint {
        v_inf: 50.0,
        gust_length: 6.0,
        gust_peak: 5.0,
    };
    println!("| window | booms | tip at the last time [m] | max displacement, KS [m] | max tip rib [m] | total strain energy [J] | average strain energy [J] |");
    println!("|---|---|---|---|---|---|---|");
    for stop_time in [0.2, 1.0] {
        for booms in [false, true] {
            let mut setup = case.setup.clone();
            setup.booms = booms;
            let opts = CaseOptions {
                stop_time,
                step: case.step,
                numerics: case.numerics,
                setup,
                ..CaseOptions::default()
            };
            let sim = CoSimCase::load(&case.file("system.ssd"), &opts)
                .unwrap_or_else(|e| panic!("{e} (run `cargo xtask package` first)"));
            let r = sim.run(point).unwrap_or_else(|e| panic!("{e}"));
            let h = &r.trajectories;
            let total: f64 = h.strain_energy.iter().sum();
            let steps = (h.strain_energy.len() - 1) as f64;
            println!(
                "| 0 to {stop_time} s | {} | {:.6} | {:.6} | {:.6} | {:.4} | {:.4} |",
                if booms { "on" } else { "off" },
                h.tip_dz.last().copied().unwrap_or(f64::NAN),
                r.qois.ks_max_displacement.unwrap_or(f64::NAN),
                r.qois.max_tip_dz,
                total,
                total / steps,
            );
        }
    }
}
