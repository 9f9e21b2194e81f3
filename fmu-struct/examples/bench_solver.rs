//! Timings of the structural core on a generated plate of the wing box's size.
//!
//! `cargo run --release -p fmu-struct --example bench_solver [nx ny]` (default 50 × 50 =
//! 2500 MITC4 cells, aluminium 10 mm, slightly curved so that membrane and bending couple,
//! clamped on one edge). Prints assembly, factorisation, Newmark step and eigen timings and
//! the docs/design.md section 10 budget they imply (100 steps under 300 ms).

use fmu_struct::assembly::{assemble, node_dofs, AssemblyOptions, DofMap};
use fmu_struct::eigen::lowest_modes;
use fmu_struct::mesh::{Material, Mesh, Section};
use std::time::Instant;
use struct_interface::{Newmark, NewmarkState, StaticSolver};

fn plate(nx: usize, ny: usize) -> (Mesh, Vec<usize>) {
    let (lx, ly) = (7.7, 1.0);
    let mut nodes = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            let (x, y) = (lx * i as f64 / nx as f64, ly * j as f64 / ny as f64);
            nodes.push([x, y, 0.05 * (std::f64::consts::PI * y / ly).sin()]);
        }
    }
    let mut quads = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let n0 = i + j * (nx + 1);
            quads.push([n0, n0 + 1, n0 + nx + 2, n0 + nx + 1]);
        }
    }
    let nq = quads.len();
    let mesh = Mesh {
        nodes,
        quads,
        cell_section: vec![0; nq],
        sections: vec![Section {
            thickness: 0.01,
            material: Material::ALUMINIUM,
        }],
        section_names: vec!["plate".into()],
    };
    let root: Vec<usize> = (0..=ny).map(|j| j * (nx + 1)).collect();
    (mesh, node_dofs(&root))
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (nx, ny) = (
        args.first().copied().unwrap_or(50),
        args.get(1).copied().unwrap_or(50),
    );
    let (mesh, fixed) = plate(nx, ny);
    println!(
        "plate {nx} x {ny}: {} cells, {} nodes, {} dofs",
        mesh.quads.len(),
        mesh.nodes.len(),
        mesh.dof_count()
    );

    let t = Instant::now();
    let asm = assemble(&mesh, &AssemblyOptions::default())?;
    let t_asm = ms(t);
    println!(
        "assembly (K and consistent M): {t_asm:.1} ms  ({:.1} us per cell), nnz(K) = {}",
        t_asm * 1e3 / mesh.quads.len() as f64,
        asm.k.compute_nnz()
    );

    let dofs = DofMap::new(mesh.dof_count(), &fixed)?;
    let t = Instant::now();
    let st = StaticSolver::new(&asm.k, &dofs)?;
    let t_fac = ms(t);
    println!(
        "static factorisation K_ff: {t_fac:.1} ms, nnz(L) = {}, min pivot ratio {:.2e}",
        st.factor().factor_nnz(),
        st.factor().min_pivot_ratio()
    );
    let mut f = vec![0.0; mesh.dof_count()];
    for j in 0..=ny {
        f[6 * (nx + j * (nx + 1)) + 2] = 100.0;
    }
    let t = Instant::now();
    let u = st.solve(&f)?;
    println!(
        "static solve: {:.2} ms (tip u_z = {:.4e} m)",
        ms(t),
        u[6 * nx + 2]
    );

    let t = Instant::now();
    let nm = Newmark::new(&asm, &dofs, 0.01, 0.0, 0.0)?;
    let t_nm = ms(t);
    println!("Newmark K_eff factorisation: {t_nm:.1} ms");
    let mut s = NewmarkState::static_equilibrium(&st, &f)?;
    let g = vec![0.0; mesh.dof_count()];
    nm.step(&mut s, &g)?; // first step sizes the scratch
    let steps = 100;
    let t = Instant::now();
    for _ in 0..steps {
        nm.step(&mut s, &g)?;
    }
    let t_step = ms(t) / steps as f64;
    println!("Newmark step: {t_step:.3} ms; 100 steps {:.1} ms (target of docs/design.md section 10: 100 steps < 300 ms with a reused factorisation)", 100.0 * t_step);
    println!(
        "  physical + 3 tangent states, separate steps: {:.1} ms per 100 steps",
        400.0 * t_step
    );
    let mut batch: Vec<NewmarkState> = (0..4).map(|_| s.clone()).collect();
    let loads: Vec<&[f64]> = (0..4).map(|_| g.as_slice()).collect();
    nm.step_batch(&mut batch, &loads)?;
    let t = Instant::now();
    for _ in 0..steps {
        nm.step_batch(&mut batch, &loads)?;
    }
    println!(
        "  physical + 3 tangent states, step_batch (one 4-column solve): {:.1} ms per 100 steps",
        ms(t) * 100.0 / steps as f64
    );
    let mut y = vec![0.0; mesh.dof_count()];
    let t = Instant::now();
    for _ in 0..steps {
        fmu_struct::assembly::sparse_matvec(&asm.m, &s.u, &mut y);
    }
    println!(
        "  of which M v product: {:.3} ms (nnz(M) = {})",
        ms(t) / steps as f64,
        asm.m.compute_nnz()
    );

    for m in [20, 40] {
        let t = Instant::now();
        let modes = lowest_modes(&asm, &dofs, m, 0.0)?;
        let hz = modes.frequencies_hz();
        println!(
            "lowest {m} modes: {:.1} ms (f1 = {:.3} Hz, f{m} = {:.3} Hz)",
            ms(t),
            hz[0],
            hz[m - 1]
        );
    }
    Ok(())
}
