//! Timings and reference numbers of the wing-box model on the reference mesh.
//!
//! `cargo run --release -p fmu-struct --example bench_wingbox`
//!
//! Prints mesh, assembly, factorisation and per-step times, a 100-step full-model run with
//! a reused factorisation (docs/design.md section 10 target: < 300 ms) and a modal run (< 5 ms),
//! the structural mass, the static tip deflection under a uniform lift of 1 kPa on the
//! planform, and the first five natural frequencies.

use fmu_struct::assembly::{assemble, AssemblyOptions, DofMap};
use fmu_struct::eigen::lowest_modes;
use fmu_struct::model::{
    factorisation_count, PanelLoads, SolverKind, StructConfig, StructModel, StructuralModel,
    DEFAULT_MODES,
};
use fmu_struct::wingbox::WingBox;
use std::time::Instant;
use struct_interface::{Newmark, NewmarkState, StaticSolver};
use wing::Wing;

/// Uniform pressure `p` [Pa] on every lattice panel as vertical panel forces [N].
fn uniform_lift(wing: &Wing, nc: usize, ns: usize, p: f64) -> PanelLoads {
    let l = wing.lattice(nc, ns).expect("valid lattice");
    let mut loads = PanelLoads::zeros(nc * ns);
    for i in 0..nc {
        for j in 0..ns {
            let (a, b, c, d) = (
                l.corner(i, j),
                l.corner(i + 1, j),
                l.corner(i + 1, j + 1),
                l.corner(i, j + 1),
            );
            // Planform (x-y projected) area of the panel.
            let area = 0.5 * ((c[0] - a[0]) * (d[1] - b[1]) - (c[1] - a[1]) * (d[0] - b[0])).abs();
            loads.fz[l.panel_index(i, j)] = p * area;
        }
    }
    loads
}

/// 1-cos gust-like history: the static lift times 1 + ½(1 − cos(2π t/T)) for t < T = 0.12 s.
fn gust_factor(t: f64) -> f64 {
    let tg = 0.12;
    if t < tg {
        1.0 + 0.5 * (1.0 - (2.0 * std::f64::consts::PI * t / tg).cos())
    } else {
        1.0
    }
}

fn scaled(l: &PanelLoads, s: f64) -> PanelLoads {
    let f = |v: &Vec<f64>| v.iter().map(|x| x * s).collect();
    PanelLoads {
        fx: f(&l.fx),
        fy: f(&l.fy),
        fz: f(&l.fz),
    }
}

fn run(model: &mut StructModel, lift: &PanelLoads, steps: usize) -> (f64, f64, f64) {
    let t0 = Instant::now();
    model.initialize(lift, &[]).expect("initialize");
    let (mut max_dz, mut se_sum) = (model.outputs().tip_dz, model.outputs().strain_energy);
    let mut loads = lift.clone();
    for k in 1..=steps {
        let s = gust_factor(k as f64 * 0.01);
        for (dst, src) in loads.fz.iter_mut().zip(&lift.fz) {
            *dst = src * s;
        }
        model.step(&loads, &[]).expect("step");
        max_dz = max_dz.max(model.outputs().tip_dz);
        se_sum += model.outputs().strain_energy;
    }
    (
        t0.elapsed().as_secs_f64() * 1e3,
        max_dz,
        se_sum / (steps + 1) as f64,
    )
}

/// Repetitions of each timed run (the best is reported).
const REPEAT: usize = 5;

fn main() {
    let wing = Wing::default();
    let cfg = StructConfig::default();

    let t = Instant::now();
    let wb = WingBox::new(&wing, &cfg.wing_box).expect("mesh");
    let t_mesh = t.elapsed().as_secs_f64() * 1e3;
    println!(
        "mesh: {} quads, {} nodes, {} dofs ({} free): {t_mesh:.2} ms",
        wb.mesh.quads.len(),
        wb.mesh.nodes.len(),
        wb.mesh.dof_count(),
        wb.mesh.dof_count() - wb.fixed_dofs().len()
    );
    let t = Instant::now();
    let asm = assemble(&wb.mesh, &AssemblyOptions::default()).expect("assembly");
    println!(
        "assembly: {:.1} ms (nnz K {})",
        t.elapsed().as_secs_f64() * 1e3,
        asm.k.compute_nnz()
    );
    let dofs = DofMap::new(wb.mesh.dof_count(), &wb.fixed_dofs()).expect("dofs");
    let t = Instant::now();
    let st = StaticSolver::new(&asm.k, &dofs).expect("factor K");
    println!(
        "factorisation K_ff: {:.1} ms (factor nnz {})",
        t.elapsed().as_secs_f64() * 1e3,
        st.factor().factor_nnz()
    );
    let t = Instant::now();
    let nm = Newmark::new(&asm, &dofs, 0.01, 0.0, 0.0).expect("factor K_eff");
    println!(
        "factorisation K_eff (Newmark): {:.1} ms",
        t.elapsed().as_secs_f64() * 1e3
    );
    let f: Vec<f64> = (0..wb.mesh.dof_count())
        .map(|d| if d % 6 == 2 { 1.0 } else { 0.0 })
        .collect();
    let mut s = NewmarkState::at_rest(wb.mesh.dof_count());
    let t_nm = (0..REPEAT)
        .map(|_| {
            let t = Instant::now();
            (0..100).for_each(|_| nm.step(&mut s, &f).expect("step"));
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min);
    println!(
        "Newmark step alone (no outputs): {:.2} ms/step (best of {REPEAT} x 100 steps)",
        t_nm / 100.0
    );
    let t = Instant::now();
    let modes = lowest_modes(&asm, &dofs, 5, 0.0).expect("modes");
    println!("5 modes: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    let hz = modes.frequencies_hz();
    println!(
        "first 5 natural frequencies [Hz]: {}",
        hz.iter()
            .map(|f| format!("{f:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    );

    let lift = uniform_lift(&wing, cfg.nc, cfg.ns, 1000.0);
    let total: f64 = lift.fz.iter().sum();

    // Full model: the first construction prepares (and caches) the structure.
    let t = Instant::now();
    let mut full = StructModel::new(cfg.clone()).expect("model");
    println!(
        "full model prepared (mesh, assembly, 2 factorisations): {:.1} ms",
        t.elapsed().as_secs_f64() * 1e3
    );
    println!(
        "mass: {:.2} kg (mesh geometry: {:.2} kg)",
        full.mass(),
        wb.mesh_mass()
    );
    full.initialize(&lift, &[]).expect("initialize");
    let static_dz = full.outputs().tip_dz;
    println!(
        "static tip deflection under a uniform 1 kPa lift ({total:.0} N on the half wing): {:.5} m, root bending moment {:.0} N·m",
        full.outputs().tip_dz,
        full.outputs().root_bending_moment
    );
    let n_fact = factorisation_count();
    let t = Instant::now();
    let mut again = StructModel::new(cfg.clone()).expect("model");
    println!(
        "second model, same structure: {:.3} ms, {} new factorisations",
        t.elapsed().as_secs_f64() * 1e3,
        factorisation_count() - n_fact
    );
    let (t_first, dz_full, se_full) = run(&mut again, &lift, 100);
    // The machine is shared: report the best of REPEAT runs as the cost of a run.
    let t_full = (0..REPEAT)
        .map(|_| run(&mut full, &lift, 100).0)
        .fold(f64::INFINITY, f64::min);
    println!(
        "full model, 100 steps (reused factorisation): best of {REPEAT} {t_full:.1} ms ({:.2} ms/step; first run {t_first:.1} ms), target < 300 ms",
        t_full / 100.0
    );

    let mcfg = StructConfig {
        solver: SolverKind::Modal {
            modes: DEFAULT_MODES,
        },
        ..cfg.clone()
    };
    let t = Instant::now();
    let mut modal = StructModel::new(mcfg.clone()).expect("modal model");
    println!(
        "modal model prepared ({DEFAULT_MODES} modes, residual flexibility): {:.1} ms",
        t.elapsed().as_secs_f64() * 1e3
    );
    let (_, dz_m, se_m) = run(&mut modal, &lift, 100);
    let t_modal = (0..REPEAT)
        .map(|_| run(&mut modal, &lift, 100).0)
        .fold(f64::INFINITY, f64::min);
    println!("modal model, 100 steps: best of {REPEAT} {t_modal:.2} ms, target < 5 ms");
    println!(
        "QoIs full vs modal: max tip_dz {dz_full:.7} vs {dz_m:.7} m (rel. {:+.2e}), mean strain energy {se_full:.4} vs {se_m:.4} J (rel. {:+.2e}); target 5e-3",
        dz_m / dz_full - 1.0,
        se_m / se_full - 1.0
    );
    let tcfg = StructConfig {
        tangent_channels: 3,
        ..cfg.clone()
    };
    let mut tan = StructModel::new(tcfg).expect("model");
    let tl = vec![lift.clone(), scaled(&lift, 0.5), scaled(&lift, -1.0)];
    let t_tan = (0..REPEAT)
        .map(|_| {
            let t = Instant::now();
            tan.initialize(&lift, &tl).expect("init");
            (0..100).for_each(|_| tan.step(&lift, &tl).expect("step"));
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min);
    println!("full model with 3 tangent channels, 100 steps: best of {REPEAT} {t_tan:.1} ms");
    let mut tanm = StructModel::new(StructConfig {
        tangent_channels: 3,
        ..mcfg
    })
    .expect("model");
    let t_tanm = (0..REPEAT)
        .map(|_| {
            let t = Instant::now();
            tanm.initialize(&lift, &tl).expect("init");
            (0..100).for_each(|_| tanm.step(&lift, &tl).expect("step"));
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min);
    println!("modal model with 3 tangent channels, 100 steps: best of {REPEAT} {t_tanm:.2} ms");

    // Mesh convergence of the static tip deflection and the frequencies: refinement factor 2.
    let fine_cfg = StructConfig {
        wing_box: fmu_struct::wingbox::WingBoxConfig {
            refine: 2,
            ..cfg.wing_box
        },
        ..cfg.clone()
    };
    let t = Instant::now();
    let mut fine = StructModel::new(fine_cfg).expect("fine model");
    fine.initialize(&lift, &[]).expect("initialize");
    let pf = fine.prepared().clone();
    let fine_modes = lowest_modes(&pf.assembled, &pf.dofs, 5, 0.0).expect("modes");
    println!(
        "refined mesh ({} quads): tip deflection {:.5} m (reference mesh {:.5} m), frequencies [Hz] {} ({:.1} s)",
        pf.wing_box.mesh.quads.len(),
        fine.outputs().tip_dz,
        static_dz,
        fine_modes.frequencies_hz().iter().map(|f| format!("{f:.3}")).collect::<Vec<_>>().join(", "),
        t.elapsed().as_secs_f64()
    );
}
