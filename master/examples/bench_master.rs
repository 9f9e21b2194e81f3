//! Benchmark: the master's own cost per communication step and per exchanged scalar.
//!
//! A chain of M instances of the `gain` fixture FMU (gain_1 -> gain_2 -> ... -> gain_M, one
//! Real per connection, so M - 1 scalars exchanged per step) is run by the master from an
//! SSD, and the same M units are stepped by a direct Rust loop that calls the unit
//! in-process through the `fmi_export::Unit` trait (the `cosim-gain` crate linked as an
//! rlib), copying each output to the next input. The gain's own work is one multiply, so
//! the difference is the master's cost: FMI calls through the C ABI (with the export
//! layer's checks), value exchange and recording.
//!
//! The same chain of the unit's FMI 3.0 archive (`gain.fmi3.fmu`, same library) shows what
//! the FMI 3.0 import's scalar view costs on top (rows `3.0`).
//!
//! Also: the per-run cost (instantiate, initialise, terminate, free) of a short run, which
//! a UQ study pays once per sample.
//!
//! Run: `cargo xtask package --fixtures` first, then
//! `cargo run --release -p master --example bench_master`.

use cosim_gain::Gain;
use fmi_export::{Context, Logger, Unit};
use master::{Plan, RunOptions, System};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `gain.fmu` (FMI 2.0) or `gain.fmi3.fmu` (FMI 3.0): the same unit, the same library.
fn gain_fmu(archive: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../target/fmu/{archive}"));
    if !p.is_file() {
        eprintln!(
            "{} is missing: run `cargo xtask package --fixtures` first",
            p.display()
        );
        std::process::exit(2);
    }
    p
}

/// An SSD with a chain of `m` gains from `archive`.
fn chain_ssd(dir: &Path, m: usize, archive: &str) -> PathBuf {
    let mut el = String::new();
    let mut con = String::new();
    let src = gain_fmu(archive).canonicalize().unwrap();
    for j in 1..=m {
        el.push_str(&format!(
            "<ssd:Component name=\"g{j}\" source=\"{}\"/>\n",
            src.display()
        ));
        if j > 1 {
            con.push_str(&format!("<ssd:Connection startElement=\"g{}\" startConnector=\"y\" endElement=\"g{j}\" endConnector=\"u\"/>\n", j - 1));
        }
    }
    let text = format!(
        "<?xml version=\"1.0\"?>\n<ssd:SystemStructureDescription xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" version=\"1.0\" name=\"chain{m}\">\n<ssd:System name=\"chain\"><ssd:Elements>\n{el}</ssd:Elements><ssd:Connections>\n{con}</ssd:Connections></ssd:System></ssd:SystemStructureDescription>\n"
    );
    let p = dir.join(format!("chain{m}-{archive}.ssd"));
    std::fs::write(&p, text).unwrap();
    p
}

const K: f64 = 0.999;
const U0: f64 = 1.0;

/// The direct loop: `m` gains stepped in-process; returns (seconds, last output).
fn direct(m: usize, steps: usize, h: f64) -> (f64, f64) {
    let desc = Gain::describe();
    let v = &desc.vars;
    let ctx = Context {
        instance_name: "g".into(),
        resources: None,
        start_time: 0.0,
        stop_time: None,
        tolerance: None,
        logger: Logger::new(None, "g", false),
    };
    let mut values: Vec<_> = (0..m).map(|_| desc.table.start_values()).collect();
    let mut units = Vec::with_capacity(m);
    for (j, vals) in values.iter_mut().enumerate() {
        vals.set(v.k, K);
        if j == 0 {
            vals.set(v.u, U0);
        }
    }
    for j in 0..m {
        if j > 0 {
            let y = values[j - 1].get(v.y);
            values[j].set(v.u, y);
        }
        units.push(Gain::initialize(v, &mut values[j], &ctx).unwrap());
    }
    let mut record = Vec::with_capacity(steps + 1);
    let t0 = Instant::now();
    for n in 0..steps {
        let t = n as f64 * h;
        for j in 0..m {
            if j > 0 {
                let y = values[j - 1].get(v.y);
                values[j].set(v.u, y);
            }
            units[j].do_step(v, &mut values[j], t, h, &ctx).unwrap();
        }
        record.push(values[m - 1].get(v.y));
    }
    let s = t0.elapsed().as_secs_f64();
    (s, *record.last().unwrap())
}

/// The master: returns (stepping seconds, last output, wall seconds of the whole run).
fn through_master(system: &System, m: usize, steps: usize, h: f64) -> (f64, f64, f64) {
    let mut settings: Vec<_> = (1..=m)
        .map(|j| system.parse_setting(&format!("g{j}.k={K}")).unwrap())
        .collect();
    settings.push(system.parse_setting(&format!("g1.u={U0}")).unwrap());
    let last = format!("g{m}.y");
    let plan = Plan::new(
        system,
        &RunOptions {
            stop: Some(steps as f64 * h),
            step: Some(h),
            settings,
            record: Some(vec![last.clone()]),
            ..Default::default()
        },
    )
    .unwrap();
    let (t, stats) = plan.run_with(&[], &mut |_, _| {}).unwrap();
    assert_eq!(stats.steps, steps);
    (
        stats.stepping.as_secs_f64(),
        *t.real(&last).unwrap().last().unwrap(),
        stats.wall.as_secs_f64(),
    )
}

fn main() {
    let dir = tempfile::tempdir().unwrap();
    let h = 0.01;
    let steps = 100_000;
    println!("master vs direct in-process loop, chain of M gain units, {steps} steps of h = {h} s (release, one thread)\n");
    println!(
        "{:>4} {:>4} {:>9} {:>14} {:>14} {:>8} {:>16} {:>18}",
        "FMI",
        "M",
        "scalars",
        "master ns/step",
        "direct ns/step",
        "ratio",
        "overhead ns/step",
        "ns/exchanged scalar"
    );
    for (version, m) in [
        ("2.0", 2usize),
        ("2.0", 8),
        ("2.0", 32),
        ("3.0", 2),
        ("3.0", 8),
        ("3.0", 32),
    ] {
        let archive = if version == "2.0" {
            "gain.fmu"
        } else {
            "gain.fmi3.fmu"
        };
        let system = System::load(&chain_ssd(dir.path(), m, archive)).unwrap();
        // Warm up, then take the best of three of each.
        let _ = through_master(&system, m, 1000, h);
        let _ = direct(m, 1000, h);
        let mut best_master = f64::INFINITY;
        let mut best_direct = f64::INFINITY;
        for _ in 0..3 {
            let (s, y_master, _) = through_master(&system, m, steps, h);
            let (d, y_direct) = direct(m, steps, h);
            assert_eq!(
                y_master, y_direct,
                "the master and the direct loop compute the same chain"
            );
            best_master = best_master.min(s);
            best_direct = best_direct.min(d);
        }
        let per_step = best_master / steps as f64 * 1e9;
        let per_step_direct = best_direct / steps as f64 * 1e9;
        let scalars = m - 1;
        let overhead = per_step - per_step_direct;
        println!(
            "{version:>4} {m:>4} {scalars:>9} {per_step:>14.1} {per_step_direct:>14.1} {:>8.1} {overhead:>16.1} {:>18.1}",
            per_step / per_step_direct,
            per_step / scalars as f64
        );
    }
    // Per-run cost for a UQ sample: a short run (100 steps, as the 1 s gust case at 0.01 s).
    let m = 2;
    let system = System::load(&chain_ssd(dir.path(), m, "gain.fmu")).unwrap();
    let runs = 2000;
    let _ = through_master(&system, m, 100, h);
    let t0 = Instant::now();
    let mut stepping = 0.0;
    for _ in 0..runs {
        let (s, _, _) = through_master(&system, m, 100, h);
        stepping += s;
    }
    let total = t0.elapsed().as_secs_f64();
    println!(
        "\nshort runs (M = {m}, 100 steps, plan + instantiate + initialise + step + terminate + free), {runs} runs: {:.1} us per run, of which stepping {:.1} us",
        total / runs as f64 * 1e6,
        stepping / runs as f64 * 1e6
    );
    coupled();
    println!("reference (docs/design.md section 10): the master's own cost must stay under 2 % of a coupled run (30 ms modal => 600 us per run).");
}

/// The coupled baseline case as the FMI 2.0 system (432 scalar connections) and as the FMI
/// 3.0 system (three array connections), side by side: stepping time of a 0.3 s run, best of
/// three, and the check that both give the same tip displacement.
fn coupled() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/lpc_gust");
    let mut best = [f64::INFINITY; 2];
    let mut tips = [0.0; 2];
    for (k, file) in ["system.ssd", "system_fmi3.ssd"].iter().enumerate() {
        let system = System::load(&dir.join(file)).unwrap_or_else(|e| {
            eprintln!("{e}\nhint: `cargo xtask package` writes the units into target/fmu");
            std::process::exit(2)
        });
        let plan = Plan::new(
            &system,
            &RunOptions {
                stop: Some(0.3),
                ..Default::default()
            },
        )
        .unwrap();
        for _ in 0..3 {
            let (t, stats) = plan.run_with(&[], &mut |_, _| {}).unwrap();
            best[k] = best[k].min(stats.stepping.as_secs_f64());
            tips[k] = *t.real("struct.tip_dz").unwrap().last().unwrap();
        }
    }
    assert_eq!(tips[0], tips[1], "the FMI 2.0 and 3.0 systems agree");
    println!(
        "\ncoupled baseline case, 30 steps, 2191 recorded columns: stepping FMI 2.0 system {:.1} ms, FMI 3.0 system {:.1} ms, ratio 3.0/2.0 = {:.3}",
        best[0] * 1e3,
        best[1] * 1e3,
        best[1] / best[0]
    );
}
