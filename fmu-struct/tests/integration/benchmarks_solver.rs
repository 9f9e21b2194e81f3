//! Static solver: residual at round-off, several right-hand sides, typed errors for
//! mechanisms and bad input; constraint map round trips.

#![allow(clippy::needless_range_loop)]

use crate::common;

use common::{gid, grid, relative_residual, section};
use fmu_struct::assembly::{assemble, node_dofs, AssemblyOptions, DofMap};
use fmu_struct::mesh::Mesh;
use fmu_struct::StructError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use struct_interface::{Newmark, NewmarkState, StaticSolver};

/// A warped, curved 12 × 8 shell panel (aluminium, 5 mm), clamped on one edge.
fn panel() -> (Mesh, Vec<usize>) {
    let (nx, ny) = (12, 8);
    let mesh = grid(nx, ny, section(0.005, 69e9, 0.33, 2700.0), |x, y| {
        [
            2.0 * x + 0.1 * y * y,
            1.0 * y,
            0.3 * (3.0 * x).sin() * (1.0 + 0.2 * y),
        ]
    });
    let clamped: Vec<usize> = (0..=ny).map(|j| gid(nx, 0, j)).collect();
    (mesh, node_dofs(&clamped))
}

#[test]
fn residual_is_at_round_off() {
    let (mesh, fixed) = panel();
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let dofs = DofMap::new(mesh.dof_count(), &fixed).unwrap();
    let solver = StaticSolver::new(&asm.k, &dofs).unwrap();
    println!(
        "panel: {} free dofs, min pivot ratio {:e}, nnz(L) {}",
        dofs.free_count(),
        solver.factor().min_pivot_ratio(),
        solver.factor().factor_nnz()
    );
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let f: Vec<f64> = (0..mesh.dof_count())
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    let u = solver.solve(&f).unwrap();
    // Normwise backward error |Ku - f| / (|K| |u| + |f|) (infinity norms): round-off level
    // for a backward-stable Cholesky solve (Higham, *Accuracy and Stability of Numerical
    // Algorithms*, 2002, section 7.1).
    let res = relative_residual(&asm.k, &u, &f, dofs.free_dofs());
    let kff = dofs.reduce_matrix(&asm.k).unwrap();
    let knorm = (0..kff.ncols())
        .map(|j| {
            kff.as_ref()
                .val_of_col(j)
                .iter()
                .map(|v| v.abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max); // symmetric: max column sum = max row sum
    let unorm = u.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let fnorm = f.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let backward = res * fnorm / (knorm * unorm + fnorm);
    println!("|Ku - f|/|f| = {res:e}, backward error |Ku - f|/(|K||u| + |f|) = {backward:e}");
    assert!(backward < 1e-14, "backward error {backward:e}");
    for &d in &fixed {
        assert_eq!(u[d], 0.0);
    }
    // Several right-hand sides at once give the same answers.
    let n = mesh.dof_count();
    let mut many: Vec<f64> = f.iter().copied().chain(f.iter().map(|v| 2.0 * v)).collect();
    solver.solve_in_place(&mut many, 2).unwrap();
    for d in 0..n {
        assert!((many[d] - u[d]).abs() <= 1e-12 * unorm);
        assert!((many[n + d] - 2.0 * u[d]).abs() <= 2e-12 * unorm);
    }
}

#[test]
fn mechanisms_are_typed_errors() {
    let (mesh, fixed) = panel();
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    // No supports at all: six rigid-body modes.
    let free = DofMap::new(mesh.dof_count(), &[]).unwrap();
    let err = StaticSolver::new(&asm.k, &free).unwrap_err();
    println!("no supports: {err}");
    assert!(matches!(err, StructError::Singular { .. }));
    // A pin: translations of one node held, the three rigid rotations about it remain.
    let pin = gid(12, 6, 4);
    let pinned = DofMap::new(mesh.dof_count(), &[6 * pin, 6 * pin + 1, 6 * pin + 2]).unwrap();
    let err = StaticSolver::new(&asm.k, &pinned).unwrap_err();
    println!("pinned at one node: {err}");
    assert!(matches!(err, StructError::Singular { .. }));
    // The properly clamped panel factorises.
    assert!(StaticSolver::new(&asm.k, &DofMap::new(mesh.dof_count(), &fixed).unwrap()).is_ok());
}

#[test]
fn bad_input_is_rejected() {
    let (mesh, fixed) = panel();
    let n = mesh.dof_count();
    assert!(matches!(
        DofMap::new(n, &[n]),
        Err(StructError::DofOutOfRange { .. })
    ));
    let dofs = DofMap::new(n, &fixed).unwrap();
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let solver = StaticSolver::new(&asm.k, &dofs).unwrap();
    assert!(matches!(
        solver.solve(&vec![0.0; n - 1]),
        Err(StructError::DimensionMismatch { .. })
    ));
    let mut f = vec![0.0; n];
    f[10] = f64::INFINITY;
    assert!(matches!(
        solver.solve(&f),
        Err(StructError::NonFinite { index: 10, .. })
    ));
    let mut bad = mesh.clone();
    bad.quads[3][2] = bad.nodes.len();
    assert!(matches!(
        assemble(&bad, &AssemblyOptions::default()),
        Err(StructError::InvalidMesh(_))
    ));
    let mut bad = mesh.clone();
    bad.sections[0].thickness = -1.0;
    assert!(matches!(
        assemble(&bad, &AssemblyOptions::default()),
        Err(StructError::Element { cell: 0, .. })
    ));
    // Round trip of the constraint map.
    let full: Vec<f64> = (0..n)
        .map(|i| if fixed.contains(&i) { 0.0 } else { i as f64 })
        .collect();
    assert_eq!(dofs.expand(&dofs.reduce(&full).unwrap()).unwrap(), full);
    assert_eq!(
        dofs.reduce_matrix(&asm.k).unwrap().nrows(),
        dofs.free_count()
    );
}

/// Static equilibrium is a fixed point of Newmark under the same constant load.
#[test]
fn static_equilibrium_is_a_newmark_fixed_point() {
    let (mesh, fixed) = panel();
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let dofs = DofMap::new(mesh.dof_count(), &fixed).unwrap();
    let solver = StaticSolver::new(&asm.k, &dofs).unwrap();
    let mut f = vec![0.0; mesh.dof_count()];
    f[6 * gid(12, 12, 4) + 2] = 100.0;
    let mut s = NewmarkState::static_equilibrium(&solver, &f).unwrap();
    let u0 = s.u.clone();
    let nm = Newmark::new(&asm, &dofs, 0.01, 0.0, 0.0).unwrap();
    for _ in 0..20 {
        nm.step(&mut s, &f).unwrap();
    }
    let umax = u0.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let drift =
        s.u.iter()
            .zip(&u0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
    println!("static start: drift after 20 steps {:e} of {umax:e}", drift);
    assert!(drift < 1e-9 * umax);
}
