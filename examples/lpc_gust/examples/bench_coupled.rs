//! Benchmark of one coupled run at the reference size (6 x 24 lattice, full wake, the
//! ~2150-cell wing box, 1 s at 0.01 s), full and modal structural model, with and without
//! tangents: the FMI path (master stepping the packaged units) against the in-process path
//! (the same solvers called directly), measured side by side; the ratio is the master's
//! overhead. Targets (docs/design.md section 10): < 350 ms full, < 30 ms modal, overhead < 2 %;
//! a run with tangents at most 3 times a run without (printed per model at the end).
//!
//! `cargo xtask package --fixtures && cargo run --release -p lpc-gust --example bench_coupled`

use lpc_gust::{run_in_process, system_file, CaseOptions, CoSimCase, FlightPoint};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn minimum(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn main() {
    let reps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    println!("coupled run, reference size, median of {reps} runs (ms); structure prepared once per process\n");
    println!(
        "{:<26} {:>12} {:>12} {:>10}",
        "model", "in-process", "FMI/master", "ratio"
    );
    // (median, minimum) of the FMI runs without tangents, full and modal; on a shared machine
    // the minima are the steadier measure of the cost of tangents.
    let mut no_tangents = [(0.0, 0.0); 2];
    let mut summary = Vec::new();
    for (label, modes, tangents) in [
        ("full", 0, false),
        ("modal (20 modes)", 20, false),
        ("full + tangents", 0, true),
        ("modal + tangents", 20, true),
    ] {
        let opts = CaseOptions {
            modes,
            tangents,
            ..CaseOptions::default()
        };
        let file = if tangents {
            "system_gradients.ssd"
        } else {
            "system.ssd"
        };
        let case = CoSimCase::load(&system_file(file), &opts)
            .expect("packaged units: run `cargo xtask package --fixtures` first");
        let plan = case.plan().unwrap();
        // Warm both caches (the structure is prepared once per process and per library).
        run_in_process(FlightPoint::NOMINAL, &opts).unwrap();
        case.run_with_plan(&plan, FlightPoint::NOMINAL).unwrap();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for _ in 0..reps {
            let t = Instant::now();
            run_in_process(FlightPoint::NOMINAL, &opts).unwrap();
            a.push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            case.run_with_plan(&plan, FlightPoint::NOMINAL).unwrap();
            b.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let (mb_min, ma_min) = (minimum(&b), minimum(&a));
        let (ma, mb) = (median(a), median(b));
        println!("{label:<26} {ma:>12.1} {mb:>12.1} {:>10.4}", mb / ma);
        let base = &mut no_tangents[(modes > 0) as usize];
        if !tangents {
            *base = (mb, mb_min);
        } else {
            let (r_med, r_min) = (mb / base.0, mb_min / base.1);
            println!("{:<26} {:>38.2}", "  cost of tangents (x)", r_med);
            summary.push((label, base.1, mb_min, r_min, r_med, ma_min));
        }
    }
    println!("\ncost of tangents, FMI/master path (target <= 3):");
    for (label, without, with, r_min, r_med, in_proc) in summary {
        println!(
            "  {label:<20} {without:8.1} ms without, {with:8.1} ms with (minima): {r_min:.2}x (medians {r_med:.2}x; in-process minimum {in_proc:.1} ms)"
        );
    }
}
