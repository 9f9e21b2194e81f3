//! Free-vibration benchmarks: NAFEMS FV16 cantilevered thin square plate (NAFEMS, *Selected
//! Benchmarks for Natural Frequency Analysis*, 1987/1990, test 16), and eigen-solver properties
//! (M-orthonormal shapes, agreement between consistent/lumped mass, shift invariance).

#![allow(clippy::needless_range_loop)]

use crate::common;

use common::{gid, grid, section};
use fmu_struct::assembly::{
    assemble, sparse_matvec, sparse_quadratic, Assembled, AssemblyOptions, DofMap,
};
use fmu_struct::eigen::lowest_modes;
use fmu_struct::mesh::Mesh;

/// FV16: a 10 m, h 0.05 m, E 200 GPa, ν 0.3, ρ 8000 kg/m³, clamped along x = 0.
fn fv16(n: usize, lumped: bool) -> (Mesh, Assembled, DofMap) {
    let mesh = grid(n, n, section(0.05, 200e9, 0.3, 8000.0), |x, y| {
        [10.0 * x, 10.0 * y, 0.0]
    });
    let mut fixed = Vec::new();
    for j in 0..=n {
        let node = gid(n, 0, j);
        fixed.extend((0..6).map(|d| 6 * node + d));
    }
    let asm = assemble(
        &mesh,
        &AssemblyOptions {
            lumped_mass: lumped,
        },
    )
    .unwrap();
    let dofs = DofMap::new(mesh.dof_count(), &fixed).unwrap();
    (mesh, asm, dofs)
}

const FV16_HZ: [f64; 5] = [0.421, 1.029, 2.582, 3.306, 3.753];

#[test]
fn nafems_fv16_cantilever_plate() {
    let (_, asm, dofs) = fv16(16, false);
    let modes = lowest_modes(&asm, &dofs, 5, 0.0).unwrap();
    let f = modes.frequencies_hz();
    for (i, (&got, &reference)) in f.iter().zip(&FV16_HZ).enumerate() {
        println!(
            "FV16 16x16 consistent mass, mode {}: {got:.4} Hz (reference {reference}), ratio {:.4}",
            i + 1,
            got / reference
        );
    }
    for (&got, &reference) in f.iter().zip(&FV16_HZ) {
        assert!((got / reference - 1.0).abs() < 0.01, "{got} vs {reference}");
    }
    // Shapes are mass-normalised, M-orthogonal and satisfy K φ = ω² M φ.
    let n = dofs.dof_count();
    let (mut kp, mut mp) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..5 {
        for j in 0..5 {
            let mij = sparse_quadratic(&asm.m, &modes.shapes[i], &modes.shapes[j]);
            let expect = if i == j { 1.0 } else { 0.0 };
            assert!((mij - expect).abs() < 1e-8, "phi_{i}^T M phi_{j} = {mij}");
        }
        sparse_matvec(&asm.k, &modes.shapes[i], &mut kp);
        sparse_matvec(&asm.m, &modes.shapes[i], &mut mp);
        let l = modes.omega_squared[i];
        let num = dofs
            .free_dofs()
            .iter()
            .map(|&d| (kp[d] - l * mp[d]).powi(2))
            .sum::<f64>()
            .sqrt();
        let den = dofs
            .free_dofs()
            .iter()
            .map(|&d| kp[d].powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(num < 1e-7 * den, "mode {i} residual {:e}", num / den);
    }
}

#[test]
fn fv16_lumped_mass_and_shift_invariance() {
    let (_, asm, dofs) = fv16(16, true);
    let modes = lowest_modes(&asm, &dofs, 5, 0.0).unwrap();
    let f = modes.frequencies_hz();
    for (i, (&got, &reference)) in f.iter().zip(&FV16_HZ).enumerate() {
        println!(
            "FV16 16x16 lumped mass, mode {}: {got:.4} Hz (reference {reference}), ratio {:.4}",
            i + 1,
            got / reference
        );
        assert!((got / reference - 1.0).abs() < 0.02, "{got} vs {reference}");
    }
    // A negative shift finds the same eigenvalues.
    let shifted = lowest_modes(&asm, &dofs, 5, -10.0).unwrap();
    for (a, b) in modes.omega_squared.iter().zip(&shifted.omega_squared) {
        assert!((a - b).abs() < 1e-8 * a, "{a} vs {b}");
    }
}

#[test]
fn shift_above_lowest_eigenvalue_is_a_typed_error() {
    let (_, asm, dofs) = fv16(4, false);
    let w1 = lowest_modes(&asm, &dofs, 1, 0.0).unwrap().omega_squared[0];
    let err = lowest_modes(&asm, &dofs, 1, 2.0 * w1).unwrap_err();
    println!("{err}");
    assert!(matches!(err, fmu_struct::StructError::Singular { .. }));
}

/// Simply supported square plate (hard support, membrane held): the (1,2) and (2,1) modes
/// form an exactly double eigenvalue; both copies must be found. Kirchhoff reference
/// ω_mn = π² (m² + n²)/a² √(D/ρh).
#[test]
fn double_eigenvalues_of_a_square_plate_are_both_found() {
    let n = 16;
    let (a, h, e, nu, rho) = (1.0, 0.01, 70e9, 0.3, 2700.0);
    let mesh = grid(n, n, section(h, e, nu, rho), |x, y| [a * x, a * y, 0.0]);
    let mut fixed = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let node = gid(n, i, j);
            fixed.extend([6 * node, 6 * node + 1, 6 * node + 5]);
            if i == 0 || i == n {
                fixed.extend([6 * node + 2, 6 * node + 3]);
            }
            if j == 0 || j == n {
                fixed.extend([6 * node + 2, 6 * node + 4]);
            }
        }
    }
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let dofs = DofMap::new(mesh.dof_count(), &fixed).unwrap();
    let modes = lowest_modes(&asm, &dofs, 4, 0.0).unwrap();
    let d = e * h * h * h / (12.0 * (1.0 - nu * nu));
    let w0 = std::f64::consts::PI.powi(2) / (a * a) * (d / (rho * h)).sqrt();
    let reference = [2.0 * w0, 5.0 * w0, 5.0 * w0, 8.0 * w0];
    for (i, (&got, &r)) in modes.omega.iter().zip(&reference).enumerate() {
        println!(
            "SS square plate 16x16, mode {}: omega {got:.3} rad/s, Kirchhoff {r:.3}, ratio {:.4}",
            i + 1,
            got / r
        );
    }
    for (&got, &r) in modes.omega.iter().zip(&reference) {
        assert!((got / r - 1.0).abs() < 0.03, "{got} vs {r}");
    }
    assert!(
        (modes.omega[1] / modes.omega[2] - 1.0).abs() < 1e-8,
        "double eigenvalue split: {:?}",
        modes.omega
    );
}
