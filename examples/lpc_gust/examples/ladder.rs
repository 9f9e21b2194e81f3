//! The reproduction ladder: from the baseline case to the paper case one change at a time
//! (`lpc_gust::setup::ladder`), then the two options the paper case leaves off. For every
//! rung the nominal-point QoIs (full shell model, through the master), and for the first
//! rung, the paper case and the last rung the ground truth of the study (mean, std and 95th
//! percentile of both QoIs from direct Sobol runs, modal structural model: 20 modes after
//! the baseline's static start, 400 after a start at rest).
//!
//! `cargo run --release -p lpc-gust --example ladder [-- --truth-runs 32768 --out out/ladder]`
//!
//! Every ground-truth run is appended to OUT/<rung>/runs.jsonl, so a second invocation
//! reuses them; the table is printed and written to OUT/ladder.md.

use lpc_gust::setup::{ladder, Rung};
use lpc_gust::{system::Case, CaseOptions, CoSimCase, FlightPoint};
use std::fmt::Write as _;
use std::path::PathBuf;
use uq::cosim::{CosimModel, CosimSpec};
use uq::study::Study;
use uq::truth::{sobol_truth, GroundTruth};
use uq::Engine;

fn arg(name: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

/// Ground truth of the study's inputs and QoIs on `rung`, through the baseline system file
/// with the rung's settings.
fn truth(rung: &Rung, runs: usize, out: &std::path::Path) -> String {
    let study = Study::paper();
    let modes = if rung.setup.start_at_rest { 400 } else { 20 };
    let mut spec = CosimSpec::lpc_gust();
    spec.gradient_system = None;
    spec.settings = rung.setup.settings();
    spec.settings.push(format!("struct.modes={modes}"));
    spec.qois[1].reduction = rung.setup.averaging;
    let model = CosimModel::new(spec, study.inputs.clone(), study.qois.clone())
        .unwrap_or_else(|e| panic!("{e}"));
    let dir = out.join(rung.label.replace(' ', "_"));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let engine = Engine::with_results_file(&model, &dir.join("runs.jsonl"), 0)
        .unwrap_or_else(|e| panic!("{e}"));
    let gt = GroundTruth {
        sobol_runs: runs,
        replicates: 16,
        kriging_runs: 0,
        ..study.ground_truth.clone()
    };
    let t = sobol_truth(&engine, &gt, study.seed).unwrap_or_else(|e| panic!("{e}"));
    let mut s = String::new();
    for (q, name) in study.qois.iter().enumerate() {
        let (r, sh) = (&t.sobol[q], &t.shapes[q]);
        let _ = write!(
            s,
            "{name}: {:.6} / {:.6} / {:.6} (skewness {:+.2}); ",
            r.mean, r.std, r.p95, sh.skewness
        );
    }
    s.trim_end_matches("; ").to_string()
}

fn main() {
    let runs: usize = arg("--truth-runs")
        .map(|s| s.parse().expect("--truth-runs N"))
        .unwrap_or(32768);
    let out = PathBuf::from(arg("--out").unwrap_or_else(|| "out/ladder".into()));
    std::fs::create_dir_all(&out).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
    let rungs = ladder();
    let paper = rungs
        .iter()
        .position(|r| r.setup == lpc_gust::Setup::paper())
        .expect("the paper case is a rung");
    let mut md = String::new();
    let _ = writeln!(md, "| # | rung | change | max tip displacement [m] | average strain energy [J] |\n|---|---|---|---|---|");
    for (k, r) in rungs.iter().enumerate() {
        let opts = CaseOptions {
            setup: r.setup.clone(),
            ..CaseOptions::default()
        };
        let sim = CoSimCase::load(&Case::baseline().file("system.ssd"), &opts)
            .unwrap_or_else(|e| panic!("{e}"));
        let q = sim
            .run(FlightPoint::NOMINAL)
            .unwrap_or_else(|e| panic!("{}: {e}", r.label))
            .qois;
        let mark = if k == paper { " (the paper case)" } else { "" };
        let _ = writeln!(
            md,
            "| {k} | {}{mark} | {} | {:.6} | {:.4} |",
            r.label, r.change, q.max_tip_dz, q.avg_strain_energy
        );
        eprintln!(
            "rung {k} {}: {:.6} m, {:.4} J",
            r.label, q.max_tip_dz, q.avg_strain_energy
        );
    }
    let _ = writeln!(
        md,
        "\nGround truth ({runs} Sobol runs in 16 scramblings), mean / std / 95th percentile:\n"
    );
    for k in [0, paper, rungs.len() - 1] {
        let r = &rungs[k];
        eprintln!("ground truth of rung {k} ({})...", r.label);
        let _ = writeln!(md, "- rung {k}, {}: {}", r.label, truth(r, runs, &out));
    }
    print!("{md}");
    let path = out.join("ladder.md");
    std::fs::write(&path, &md).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    eprintln!("written to {}", path.display());
}
