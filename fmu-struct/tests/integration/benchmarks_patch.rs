//! Patch tests on the distorted 5-element patch of MacNeal & Harder (Finite Elem. Anal. Des.
//! 1 (1985) 3-20, section 2): constant membrane strain and constant bending curvature must be
//! reproduced exactly, in the xy-plane and in an arbitrarily rotated plane; plus element
//! rigid-body and symmetry properties.

#![allow(clippy::needless_range_loop)]

use crate::common;

use common::section;
use fmu_struct::assembly::{assemble, sparse_matvec, AssemblyOptions, DofMap};
use fmu_struct::element;
use fmu_struct::mesh::Mesh;
use struct_interface::StaticSolver;

/// The patch: 0.24 × 0.12 rectangle, four distorted interior nodes.
fn patch_plane() -> (Vec<[f64; 2]>, Vec<[usize; 4]>) {
    let p = vec![
        [0.0, 0.0],
        [0.24, 0.0],
        [0.24, 0.12],
        [0.0, 0.12],
        [0.04, 0.02],
        [0.18, 0.03],
        [0.16, 0.08],
        [0.08, 0.08],
    ];
    let q = vec![
        [0, 1, 5, 4],
        [1, 2, 6, 5],
        [2, 3, 7, 6],
        [3, 0, 4, 7],
        [4, 5, 6, 7],
    ];
    (p, q)
}

/// Rotation matrix from Euler-like angles (a proper rotation).
fn rotation(a: f64, b: f64, c: f64) -> [[f64; 3]; 3] {
    let rz = |t: f64| {
        [
            [t.cos(), -t.sin(), 0.0],
            [t.sin(), t.cos(), 0.0],
            [0.0, 0.0, 1.0],
        ]
    };
    let rx = |t: f64| {
        [
            [1.0, 0.0, 0.0],
            [0.0, t.cos(), -t.sin()],
            [0.0, t.sin(), t.cos()],
        ]
    };
    let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| {
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        m
    };
    mul(rz(a), mul(rx(b), rz(c)))
}

fn apply(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|k| r[i][k] * v[k]).sum())
}

/// Runs a patch test: the exact local field `exact(x, y) -> (u[3], θ[3])` is prescribed on the
/// boundary nodes 0..4; returns the largest interior-node error relative to the largest exact
/// value, in the norm max(|u|, L|θ|) with the patch length L.
fn run_patch(rot: &[[f64; 3]; 3], exact: impl Fn(f64, f64) -> ([f64; 3], [f64; 3])) -> f64 {
    let (p, quads) = patch_plane();
    let origin = [0.3, -0.2, 0.5];
    let nodes: Vec<[f64; 3]> = p
        .iter()
        .map(|q| {
            let x = apply(rot, [q[0], q[1], 0.0]);
            [x[0] + origin[0], x[1] + origin[1], x[2] + origin[2]]
        })
        .collect();
    let mesh = Mesh {
        nodes,
        quads,
        cell_section: vec![0; 5],
        sections: vec![section(0.001, 1.0e6, 0.25, 1.0)],
        section_names: vec!["patch".into()],
    };
    let n = mesh.dof_count();
    let mut u_exact = vec![0.0; n];
    for (i, q) in p.iter().enumerate() {
        let (u, th) = exact(q[0], q[1]);
        let (u, th) = (apply(rot, u), apply(rot, th));
        for d in 0..3 {
            u_exact[6 * i + d] = u[d];
            u_exact[6 * i + 3 + d] = th[d];
        }
    }
    let asm = assemble(&mesh, &AssemblyOptions::default()).unwrap();
    let fixed: Vec<usize> = (0..4 * 6).collect();
    let dofs = DofMap::new(n, &fixed).unwrap();
    // Prescribed boundary values: f = −K u_c, then u = u_f + u_c.
    let mut uc = vec![0.0; n];
    uc[..24].copy_from_slice(&u_exact[..24]);
    let mut f = vec![0.0; n];
    sparse_matvec(&asm.k, &uc, &mut f);
    f.iter_mut().for_each(|v| *v = -*v);
    let solver = StaticSolver::new(&asm.k, &dofs).unwrap();
    let uf = solver.solve(&f).unwrap();
    // Dimensionally consistent norm: rotations are converted to displacements with the patch
    // length L = 0.24 m, |(u, θ)| = max(|u|, L |θ|).
    let len = 0.24;
    let w = |d: usize| if d % 6 < 3 { 1.0 } else { len };
    let scale = (0..n).map(|d| w(d) * u_exact[d].abs()).fold(0.0, f64::max);
    for d in 0..6 {
        let e = (4..8)
            .map(|i| w(d) * (uf[6 * i + d] - u_exact[6 * i + d]).abs())
            .fold(0.0, f64::max)
            / scale;
        println!("  component {d}: {e:e}");
    }
    (24..n)
        .map(|d| w(d) * (uf[d] - u_exact[d]).abs())
        .fold(0.0, f64::max)
        / scale
}

fn membrane(x: f64, y: f64) -> ([f64; 3], [f64; 3]) {
    ([1e-3 * (x + 0.5 * y), 1e-3 * (y + 0.5 * x), 0.0], [0.0; 3])
}

/// w = 10⁻³ (x² + xy + y²)/2, θx = ∂w/∂y, θy = −∂w/∂x (Kirchhoff, zero transverse shear).
fn bending(x: f64, y: f64) -> ([f64; 3], [f64; 3]) {
    let w = 1e-3 * (x * x + x * y + y * y) / 2.0;
    (
        [0.0, 0.0, w],
        [1e-3 * (0.5 * x + y), -1e-3 * (x + 0.5 * y), 0.0],
    )
}

#[test]
fn membrane_patch_test_is_exact() {
    let err = run_patch(&rotation(0.0, 0.0, 0.0), membrane);
    println!("membrane patch, xy-plane: relative error {err:e}");
    assert!(err < 1e-10, "membrane patch error {err:e}");
    let err = run_patch(&rotation(0.7, 1.1, -0.4), membrane);
    println!("membrane patch, rotated plane: relative error {err:e}");
    assert!(err < 1e-10, "rotated membrane patch error {err:e}");
}

/// Constant membrane stress of the patch: σ = E/(1−ν²) [ε11 + ν ε22, ε22 + ν ε11, (1−ν)/2 γ12]
/// with ε11 = ε22 = γ12 = 10⁻³ at every Gauss point of every element, in the xy frame.
#[test]
fn membrane_patch_stresses_are_constant() {
    let (p, quads) = patch_plane();
    let s = section(0.001, 1.0e6, 0.25, 1.0);
    let (e, nu) = (1.0e6, 0.25);
    let c = e / (1.0 - nu * nu);
    let expect = [
        c * (1.0 + nu) * 1e-3,
        c * (1.0 + nu) * 1e-3,
        c * (1.0 - nu) / 2.0 * 1e-3,
    ];
    let g = 1.0 / 3f64.sqrt();
    let mut worst: f64 = 0.0;
    for q in &quads {
        let x = q.map(|n| [p[n][0], p[n][1], 0.0]);
        let mut ue = [0.0; 24];
        for k in 0..4 {
            let (u, _) = membrane(x[k][0], x[k][1]);
            ue[6 * k] = u[0];
            ue[6 * k + 1] = u[1];
        }
        for (r, t) in [(-g, -g), (g, -g), (g, g), (-g, g), (0.0, 0.0)] {
            let st = element::stress_at(&x, &s, &ue, r, t, 0.5).unwrap();
            // Rotate the local in-plane stress to the xy frame: σ_xy = R σ_loc Rᵀ.
            let (e1, e2) = (st.frame[0], st.frame[1]);
            let sl = [[st.stress[0], st.stress[2]], [st.stress[2], st.stress[1]]];
            let r2 = [[e1[0], e2[0]], [e1[1], e2[1]]];
            let mut sg = [[0.0; 2]; 2];
            for i in 0..2 {
                for j in 0..2 {
                    sg[i][j] = (0..2)
                        .flat_map(|k| (0..2).map(move |l| (k, l)))
                        .map(|(k, l)| r2[i][k] * sl[k][l] * r2[j][l])
                        .sum();
                }
            }
            worst = worst
                .max((sg[0][0] - expect[0]).abs())
                .max((sg[1][1] - expect[1]).abs())
                .max((sg[0][1] - expect[2]).abs())
                .max(st.stress[3].abs())
                .max(st.stress[4].abs());
        }
    }
    println!(
        "membrane patch stresses: max error {:e} of {:e}",
        worst, expect[0]
    );
    assert!(worst < 1e-10 * expect[0]);
}

#[test]
fn bending_patch_test_is_exact() {
    let err = run_patch(&rotation(0.0, 0.0, 0.0), bending);
    println!("bending patch, xy-plane: relative error {err:e}");
    assert!(err < 1e-10, "bending patch error {err:e}");
    let err = run_patch(&rotation(0.7, 1.1, -0.4), bending);
    println!("bending patch, rotated plane: relative error {err:e}");
    assert!(err < 1e-10, "rotated bending patch error {err:e}");
}

/// Six rigid-body motions of a warped element produce no forces; K is symmetric; M has the
/// element mass ρ h A on every translation.
#[test]
fn element_rigid_body_modes_symmetry_and_mass() {
    let x = [
        [0.0, 0.0, 0.0],
        [1.1, 0.1, 0.05],
        [1.0, 0.9, -0.04],
        [-0.1, 1.0, 0.03],
    ];
    let s = section(0.02, 7.0e10, 0.3, 2700.0);
    let k = element::stiffness(&x, &s).unwrap();
    let kmax = k.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    let mut asym: f64 = 0.0;
    for p in 0..24 {
        for q in 0..24 {
            asym = asym.max((k[p][q] - k[q][p]).abs());
        }
    }
    assert!(asym <= 1e-14 * kmax, "asymmetry {asym:e}");
    let mut worst: f64 = 0.0;
    for mode in 0..6 {
        let mut q = [0.0; 24];
        for n in 0..4 {
            if mode < 3 {
                q[6 * n + mode] = 1.0;
            } else {
                let mut om = [0.0; 3];
                om[mode - 3] = 1.0;
                let p = x[n];
                let u = [
                    om[1] * p[2] - om[2] * p[1],
                    om[2] * p[0] - om[0] * p[2],
                    om[0] * p[1] - om[1] * p[0],
                ];
                for d in 0..3 {
                    q[6 * n + d] = u[d];
                    q[6 * n + 3 + d] = om[d];
                }
            }
        }
        for p in 0..24 {
            let f: f64 = (0..24).map(|r| k[p][r] * q[r]).sum();
            worst = worst.max(f.abs());
        }
    }
    println!("rigid-body force / max K entry: {:e}", worst / kmax);
    assert!(
        worst < 1e-11 * kmax,
        "rigid-body forces {worst:e} vs {kmax:e}"
    );
    let area = element::area(&x);
    for lumped in [false, true] {
        let m = element::mass(&x, &s, lumped).unwrap();
        let total: f64 = (0..4)
            .flat_map(|a| (0..4).map(move |b| (a, b)))
            .map(|(a, b)| m[6 * a][6 * b])
            .sum();
        let expect = 2700.0 * 0.02 * area;
        assert!(
            (total - expect).abs() < 1e-12 * expect,
            "mass {total} vs {expect}"
        );
    }
}

#[test]
fn element_rejects_bad_input() {
    let x = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    assert!(element::stiffness(&x, &section(0.0, 1.0, 0.3, 1.0)).is_err());
    assert!(element::stiffness(&x, &section(0.1, 1.0, 0.5, 1.0)).is_err());
    assert!(element::stiffness(&x, &section(0.1, f64::NAN, 0.3, 1.0)).is_err());
    let collapsed = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    assert!(element::stiffness(&collapsed, &section(0.1, 1.0, 0.3, 1.0)).is_err());
    let inverted = [
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
    ];
    // Clockwise about +z is a valid element with normal −z, but a bow-tie is not.
    assert!(element::stiffness(&inverted, &section(0.1, 1.0, 0.3, 1.0)).is_ok());
    let bowtie = [
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    assert!(element::stiffness(&bowtie, &section(0.1, 1.0, 0.3, 1.0)).is_err());
}
