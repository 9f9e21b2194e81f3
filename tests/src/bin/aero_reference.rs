//! In-process reference run of the aerodynamic solver, written as CSV to stdout, so the
//! interop checks can compare FMPy's run of `gust_aero.fmu` with the library called directly.
//!
//! Usage: `aero_reference [V_inf gust_length gust_peak [stop_time [step [tangents]]]]`.
//! Columns: time, lift, CL, root_bending_moment, gust_velocity, then every `Fx[i,j]`,
//! `Fy[i,j]`, `Fz[i,j]` in FMI order (i chordwise, j spanwise, 1-based), then with tangents
//! the `tangent[k].lift` of k = 1..3.

use fmu_aero::{AeroConfig, AeroSolver, Loads};
use std::io::Write;
use wing::panel_var;

fn row(out: &mut impl Write, t: f64, l: &Loads, tangents: &[&Loads]) {
    let mut s = format!(
        "{t:?},{:?},{:?},{:?},{:?}",
        l.lift, l.cl, l.root_bending_moment, l.gust_velocity_root_le
    );
    for comp in [&l.fx, &l.fy, &l.fz] {
        for v in comp.iter() {
            s.push_str(&format!(",{v:?}"));
        }
    }
    for tl in tangents {
        s.push_str(&format!(",{:?}", tl.lift));
    }
    writeln!(out, "{s}").unwrap();
}

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("numeric arguments"))
        .collect();
    let mut cfg = AeroConfig::reference();
    if a.len() >= 3 {
        cfg.v_inf = a[0];
        cfg.gust.length = a[1];
        cfg.gust.peak = a[2];
    }
    let stop = a.get(3).copied().unwrap_or(1.0);
    let step = a.get(4).copied().unwrap_or(0.01);
    cfg.tangents = a.get(5).is_some_and(|&t| t != 0.0);
    let (nc, ns) = (cfg.nc, cfg.ns);
    let mut solver = AeroSolver::new(cfg).unwrap_or_else(|e| panic!("{e}"));
    let mut out = std::io::BufWriter::new(std::io::stdout());
    let mut header = "time,lift,CL,root_bending_moment,gust_velocity".to_string();
    for c in ["Fx", "Fy", "Fz"] {
        for i in 0..nc {
            for j in 0..ns {
                // Quoted: the structured names contain commas.
                header.push_str(&format!(",\"{}\"", panel_var(c, i, j)));
            }
        }
    }
    let ntan = if solver.tangent(0).is_some() { 3 } else { 0 };
    for k in 0..ntan {
        header.push_str(&format!(",tangent[{}].lift", k + 1));
    }
    writeln!(out, "{header}").unwrap();
    let n = (stop / step).round() as usize;
    for k in 0..=n {
        if k > 0 {
            solver.advance(step).unwrap_or_else(|e| panic!("{e}"));
        }
        let tangents: Vec<&Loads> = (0..ntan).filter_map(|k| solver.tangent(k)).collect();
        row(&mut out, k as f64 * step, solver.loads(), &tangents);
    }
}
