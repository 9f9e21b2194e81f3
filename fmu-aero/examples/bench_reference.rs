//! Reference-case benchmark (docs/design.md section 10): one run = build the lattice, the bound
//! and frozen-wake influence, solve t = 0, and march 1 s with communication step 0.01 s.
//! Prints the median run time with and without tangents and their ratio, then the total
//! lift over time at the nominal point (V 50 m/s, l_g 6 m, Vp 10 m/s, T0 0.05 s).
//!
//! `cargo run --release -p fmu-aero --example bench_reference`

use fmu_aero::geometry::VortexLattice;
use fmu_aero::wake::FrozenWake;
use fmu_aero::{AeroConfig, AeroSolver};
use std::time::Instant;

const T_END: f64 = 1.0;
const DT_COMM: f64 = 0.01;

/// One full run; returns (lift history, max lift tangents).
fn run(cfg: &AeroConfig) -> Vec<(f64, f64, f64, f64, [f64; 3])> {
    let mut s = AeroSolver::new(cfg.clone()).expect("reference case");
    let steps = (T_END / DT_COMM).round() as usize;
    let mut out = Vec::with_capacity(steps + 1);
    let rec = |s: &AeroSolver, out: &mut Vec<_>| {
        let l = s.loads();
        let t = [0, 1, 2].map(|k| s.tangent(k).map_or(0.0, |d| d.lift));
        out.push((
            s.time(),
            l.gust_velocity_root_le,
            l.lift,
            l.root_bending_moment,
            t,
        ));
    };
    rec(&s, &mut out);
    for _ in 0..steps {
        s.advance(DT_COMM).expect("step");
        rec(&s, &mut out);
    }
    out
}

/// Minimum over `reps` builds of the frozen-wake influence, without and with ∂/∂V_inf [ms].
fn wake_timings(cfg: &AeroConfig, reps: usize) -> (f64, f64) {
    let lat = VortexLattice::new(&cfg.wing, cfg.nc, cfg.ns).expect("reference lattice");
    let dir = cfg.stream_direction();
    let time = |tangents: bool| {
        (0..reps)
            .map(|_| {
                let t0 = Instant::now();
                std::hint::black_box(FrozenWake::new(
                    &lat,
                    dir,
                    cfg.v_inf,
                    cfg.dt,
                    cfg.wake_rows,
                    tangents,
                ));
                t0.elapsed().as_secs_f64() * 1e3
            })
            .fold(f64::INFINITY, f64::min)
    };
    (time(false), time(true))
}

/// (median, minimum) over `reps` runs of (whole run, set-up in `AeroSolver::new`) [ms].
fn timings(cfg: &AeroConfig, reps: usize) -> ((f64, f64), (f64, f64)) {
    let (mut whole, mut setup) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        let t0 = Instant::now();
        std::hint::black_box(run(cfg));
        whole.push(t0.elapsed().as_secs_f64() * 1e3);
        let t0 = Instant::now();
        std::hint::black_box(AeroSolver::new(cfg.clone()).expect("reference case"));
        setup.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    let stat = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2], v[0])
    };
    (stat(whole), stat(setup))
}

fn main() {
    let cfg = AeroConfig::reference();
    let mut cfg_t = cfg.clone();
    cfg_t.tangents = true;
    println!(
        "reference case: {} x {} lattice, dt {} s (wake rows {:.3} m), {} wake rows, 1 s at dt_comm {} s",
        cfg.nc, cfg.ns, cfg.dt, cfg.v_inf * cfg.dt, cfg.wake_rows, DT_COMM
    );
    // Warm up, then time.
    run(&cfg);
    run(&cfg_t);
    let reps = 21;
    let ((plain, plain_min), (setup, setup_min)) = timings(&cfg, reps);
    let ((tang, tang_min), (setup_t, setup_t_min)) = timings(&cfg_t, reps);
    let (wake_plain, wake_dv) = wake_timings(&cfg, reps);
    println!("run time, median of {reps} runs (minimum in brackets):");
    println!("  without tangents {plain:.2} ms ({plain_min:.2} ms)   [target < 20 ms]; of which set-up (lattice, influence, t = 0) {setup:.2} ms ({setup_min:.2} ms)");
    println!("  with tangents    {tang:.2} ms ({tang_min:.2} ms); of which set-up {setup_t:.2} ms ({setup_t_min:.2} ms)");
    println!("  frozen-wake build (minimum): {wake_plain:.2} ms values only, {wake_dv:.2} ms with the V_inf derivative blocks");
    println!(
        "  ratio with/without tangents {:.2} (medians), {:.2} (minima)",
        tang / plain,
        tang_min / plain_min
    );

    let hist = run(&cfg_t);
    println!("\n  t [s]   Vg_rootLE [m/s]   lift [N]   M_root [N m]   dL/dV_inf [N s/m]   dL/dl_g [N/m]   dL/dVp [N s/m]");
    for (t, g, l, m, d) in &hist {
        println!(
            "{t:7.2} {g:12.3} {l:14.1} {m:14.1} {:16.2} {:16.2} {:16.2}",
            d[0], d[1], d[2]
        );
    }
    let (imax, max) =
        hist.iter().enumerate().fold(
            (0, f64::MIN),
            |a, (i, h)| if h.2 > a.1 { (i, h.2) } else { a },
        );
    println!(
        "\nsteady lift at t = 0: {:.1} N (half wing); peak lift {max:.1} N at t = {:.2} s",
        hist[0].2, hist[imax].0
    );
}
