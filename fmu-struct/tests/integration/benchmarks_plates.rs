//! Plate benchmarks: square plates under uniform pressure (Timoshenko & Woinowsky-Krieger,
//! *Theory of Plates and Shells*, 1959, tables 8 and 35) and the cantilever strip
//! (Timoshenko beam theory).

#![allow(clippy::needless_range_loop)]

use crate::common;

use common::{gid, grid, section, surface_load};
use fmu_struct::assembly::{assemble, AssemblyOptions, DofMap};
use struct_interface::StaticSolver;

/// Centre deflection of a square plate a = 1, h = 0.01 (a/h = 100), ν = 0.3, q = 1 on an
/// n × n mesh, normalised by q a⁴ / D. `clamped`: all rotations held on the edges; otherwise
/// hard simple support (w and the rotation about the edge normal held).
fn square_plate(n: usize, clamped: bool) -> f64 {
    let (a, h, e, nu, q) = (1.0, 0.01, 1.0e7, 0.3, 1.0);
    let mesh = grid(n, n, section(h, e, nu, 1.0), |x, y| [a * x, a * y, 0.0]);
    let mut fixed = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let node = gid(n, i, j);
            // Membrane and drilling dofs are decoupled from bending in a flat plate.
            fixed.extend([6 * node, 6 * node + 1, 6 * node + 5]);
            let on_x_edge = i == 0 || i == n; // edge along y
            let on_y_edge = j == 0 || j == n; // edge along x
            if on_x_edge || on_y_edge {
                fixed.push(6 * node + 2);
                if clamped {
                    fixed.extend([6 * node + 3, 6 * node + 4]);
                } else {
                    if on_x_edge {
                        fixed.push(6 * node + 3); // θx = ∂w/∂y = 0 along x = const
                    }
                    if on_y_edge {
                        fixed.push(6 * node + 4); // θy = −∂w/∂x = 0 along y = const
                    }
                }
            }
        }
    }
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let dofs = DofMap::new(mesh.dof_count(), &fixed).unwrap();
    let f = surface_load(&mesh, |_| [0.0, 0.0, -q]);
    let u = StaticSolver::new(&asm.k, &dofs).unwrap().solve(&f).unwrap();
    let d = e * h * h * h / (12.0 * (1.0 - nu * nu));
    -u[6 * gid(n, n / 2, n / 2) + 2] / (q * a.powi(4) / d)
}

#[test]
fn simply_supported_square_plate() {
    let w = square_plate(16, false);
    let reference = 0.00406;
    println!(
        "SS plate 16x16: w_c D/(q a^4) = {w:.6} (reference {reference}), ratio {:.4}",
        w / reference
    );
    assert!((w / reference - 1.0).abs() < 0.02);
}

#[test]
fn clamped_square_plate() {
    let w = square_plate(16, true);
    let reference = 0.00126;
    println!(
        "clamped plate 16x16: w_c D/(q a^4) = {w:.6} (reference {reference}), ratio {:.4}",
        w / reference
    );
    assert!((w / reference - 1.0).abs() < 0.02);
}

/// Cantilever strip L = 10, b = 1, h = 0.5, ν = 0, tip shear P = 1: Timoshenko beam tip
/// deflection P L³/(3EI) + P L/(κ G A), κ = 5/6.
#[test]
fn cantilever_strip_tip_deflection() {
    let (l, b, h, e, p) = (10.0, 1.0, 0.5, 1.0e7, 1.0);
    let (nx, ny) = (20, 2);
    let mesh = grid(nx, ny, section(h, e, 0.0, 1.0), |x, y| [l * x, b * y, 0.0]);
    let mut fixed = Vec::new();
    for j in 0..=ny {
        let node = gid(nx, 0, j);
        fixed.extend((0..6).map(|d| 6 * node + d));
    }
    let mut f = vec![0.0; mesh.dof_count()];
    for j in 0..=ny {
        let w = if j == 0 || j == ny { 0.5 } else { 1.0 } / ny as f64;
        f[6 * gid(nx, nx, j) + 2] = p * w;
    }
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let dofs = DofMap::new(mesh.dof_count(), &fixed).unwrap();
    let u = StaticSolver::new(&asm.k, &dofs).unwrap().solve(&f).unwrap();
    let tip = (0..=ny).map(|j| u[6 * gid(nx, nx, j) + 2]).sum::<f64>() / (ny + 1) as f64;
    let i = b * h * h * h / 12.0;
    let g = e / 2.0;
    let reference = p * l.powi(3) / (3.0 * e * i) + p * l / (5.0 / 6.0 * g * b * h);
    println!(
        "cantilever strip 20x2: tip {tip:.6e}, reference {reference:.6e}, ratio {:.5}",
        tip / reference
    );
    assert!((tip / reference - 1.0).abs() < 0.01);
}
