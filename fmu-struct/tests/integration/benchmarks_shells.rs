//! Curved-shell benchmarks of the MacNeal-Harder set (Finite Elem. Anal. Des. 1 (1985) 3-20;
//! Belytschko et al., CMAME 51 (1985) 221-258): Scordelis-Lo roof and pinched hemisphere.

#![allow(clippy::needless_range_loop)]

use crate::common;

use common::{gid, grid, section, surface_load};
use fmu_struct::assembly::{assemble, AssemblyOptions, DofMap};
use struct_interface::StaticSolver;

/// Scordelis-Lo roof: R 25, L 50, 80° arc, t 0.25, E 4.32e8, ν 0, self-weight 90 per area,
/// rigid diaphragms. Quarter model: x ∈ [0, 25] (diaphragm at x = 0, midspan symmetry at
/// x = 25), φ ∈ [0°, 40°] (crown symmetry at φ = 0, free edge at 40°). Returns the vertical
/// displacement magnitude at the free-edge midspan.
fn scordelis_lo(n: usize) -> f64 {
    let (r, half_l, t, e) = (25.0, 25.0, 0.25, 4.32e8);
    let phi_max = 40f64.to_radians();
    let mesh = grid(n, n, section(t, e, 0.0, 1.0), |xi, eta| {
        let phi = phi_max * eta;
        [half_l * xi, r * phi.sin(), r * phi.cos()]
    });
    let mut fixed = Vec::new();
    for k in 0..=n {
        let d = gid(n, 0, k); // diaphragm: u_y = u_z = 0, θ_x = 0
        fixed.extend([6 * d + 1, 6 * d + 2, 6 * d + 3]);
        let m = gid(n, n, k); // midspan symmetry x = 25: u_x = 0, θ_y = θ_z = 0
        fixed.extend([6 * m, 6 * m + 4, 6 * m + 5]);
        let c = gid(n, k, 0); // crown symmetry y = 0: u_y = 0, θ_x = θ_z = 0
        fixed.extend([6 * c + 1, 6 * c + 3, 6 * c + 5]);
    }
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let dofs = DofMap::new(mesh.dof_count(), &fixed).unwrap();
    let f = surface_load(&mesh, |_| [0.0, 0.0, -90.0]);
    let u = StaticSolver::new(&asm.k, &dofs).unwrap().solve(&f).unwrap();
    -u[6 * gid(n, n, n) + 2]
}

#[test]
fn scordelis_lo_roof() {
    let w = scordelis_lo(16);
    let reference = 0.3024;
    println!(
        "Scordelis-Lo 16x16: w = {w:.5} (reference {reference}), ratio {:.4}",
        w / reference
    );
    assert!((w / reference - 1.0).abs() < 0.02);
}

/// Pinched hemisphere with an 18° hole: R 10, t 0.04, E 6.825e7, ν 0.3, four alternating
/// radial loads of 2 on the equator. Octant model (symmetry planes x = 0 and y = 0, loads of 1
/// on them), one u_z held against the rigid translation. Returns the radial displacement
/// under the outward load at (R, 0, 0).
fn pinched_hemisphere(n: usize) -> f64 {
    let (r, t, e, nu) = (10.0, 0.04, 6.825e7, 0.3);
    let beta_max = 72f64.to_radians();
    let mesh = grid(n, n, section(t, e, nu, 1.0), |xi, eta| {
        let lam = std::f64::consts::FRAC_PI_2 * xi;
        let beta = beta_max * eta;
        [
            r * beta.cos() * lam.cos(),
            r * beta.cos() * lam.sin(),
            r * beta.sin(),
        ]
    });
    let mut fixed = Vec::new();
    for k in 0..=n {
        let a = gid(n, 0, k); // plane y = 0: u_y = 0, θ_x = θ_z = 0
        fixed.extend([6 * a + 1, 6 * a + 3, 6 * a + 5]);
        let b = gid(n, n, k); // plane x = 0: u_x = 0, θ_y = θ_z = 0
        fixed.extend([6 * b, 6 * b + 4, 6 * b + 5]);
    }
    fixed.push(6 * gid(n, n / 2, n) + 2); // a point of the hole edge: u_z = 0 (loads have no z resultant)
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let dofs = DofMap::new(mesh.dof_count(), &fixed).unwrap();
    let mut f = vec![0.0; mesh.dof_count()];
    f[6 * gid(n, 0, 0)] = 1.0; // outward at (R, 0, 0)
    f[6 * gid(n, n, 0) + 1] = -1.0; // inward at (0, R, 0)
    let u = StaticSolver::new(&asm.k, &dofs).unwrap().solve(&f).unwrap();
    u[6 * gid(n, 0, 0)]
}

#[test]
fn pinched_hemisphere_with_hole() {
    let w = pinched_hemisphere(16);
    let reference = 0.094;
    println!(
        "pinched hemisphere 16x16: u = {w:.5} (reference {reference}), ratio {:.4}",
        w / reference
    );
    assert!((w / reference - 1.0).abs() < 0.03);
}
