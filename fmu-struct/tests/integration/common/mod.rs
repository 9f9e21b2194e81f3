//! Mesh and load helpers shared by the benchmark tests.
#![allow(dead_code)]

use fmu_struct::assembly::{cell_coordinates, cell_dofs};
use fmu_struct::mesh::{Material, Mesh, Section};

/// Structured (nx × ny) quad mesh of the map `f(ξ, η)`, ξ, η ∈ [0, 1]; node (i, j) has index
/// `i + j (nx + 1)`; cells are counter-clockwise in (ξ, η).
pub fn grid(nx: usize, ny: usize, section: Section, f: impl Fn(f64, f64) -> [f64; 3]) -> Mesh {
    let mut nodes = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            nodes.push(f(i as f64 / nx as f64, j as f64 / ny as f64));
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
    Mesh {
        nodes,
        quads,
        cell_section: vec![0; nq],
        sections: vec![section],
        section_names: vec!["shell".into()],
    }
}

/// Node index of (i, j) in a [`grid`] mesh.
pub fn gid(nx: usize, i: usize, j: usize) -> usize {
    i + j * (nx + 1)
}

/// A shell section: thickness `h` \[m\] of an isotropic material with Young's modulus `e`
/// \[Pa\], Poisson's ratio `nu` [-] and density `rho` [kg/m³].
pub fn section(h: f64, e: f64, nu: f64, rho: f64) -> Section {
    Section {
        thickness: h,
        material: Material { e, nu, rho },
    }
}

/// Consistent nodal loads of a distributed surface traction `p(x)` [N/m²] (2×2 Gauss on each
/// cell's bilinear mid-surface).
pub fn surface_load(mesh: &Mesh, p: impl Fn([f64; 3]) -> [f64; 3]) -> Vec<f64> {
    let g = 1.0 / 3f64.sqrt();
    let nr = [-1.0, 1.0, 1.0, -1.0];
    let ns = [-1.0, -1.0, 1.0, 1.0];
    let mut f = vec![0.0; mesh.dof_count()];
    for c in 0..mesh.quads.len() {
        let x = cell_coordinates(mesh, c);
        let dofs = cell_dofs(mesh, c);
        for &r in &[-g, g] {
            for &s in &[-g, g] {
                let mut h = [0.0; 4];
                let (mut xr, mut xs, mut xp) = ([0.0; 3], [0.0; 3], [0.0; 3]);
                for k in 0..4 {
                    h[k] = 0.25 * (1.0 + r * nr[k]) * (1.0 + s * ns[k]);
                    let hr = 0.25 * nr[k] * (1.0 + s * ns[k]);
                    let hs = 0.25 * ns[k] * (1.0 + r * nr[k]);
                    for d in 0..3 {
                        xr[d] += hr * x[k][d];
                        xs[d] += hs * x[k][d];
                        xp[d] += h[k] * x[k][d];
                    }
                }
                let n = [
                    xr[1] * xs[2] - xr[2] * xs[1],
                    xr[2] * xs[0] - xr[0] * xs[2],
                    xr[0] * xs[1] - xr[1] * xs[0],
                ];
                let da = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                let t = p(xp);
                for k in 0..4 {
                    for d in 0..3 {
                        f[dofs[6 * k + d]] += h[k] * t[d] * da;
                    }
                }
            }
        }
    }
    f
}

/// ‖K u − f‖∞ / ‖f‖∞ on the given (free) dofs.
pub fn relative_residual(
    k: &faer::sparse::SparseColMat<usize, f64>,
    u: &[f64],
    f: &[f64],
    free: &[usize],
) -> f64 {
    let mut ku = vec![0.0; u.len()];
    fmu_struct::assembly::sparse_matvec(k, u, &mut ku);
    let num = free
        .iter()
        .map(|&d| (ku[d] - f[d]).abs())
        .fold(0.0, f64::max);
    let den = free.iter().map(|&d| f[d].abs()).fold(0.0, f64::max);
    num / den
}

/// Uniform pressure `p` [Pa] on every lattice panel as vertical panel forces [N] (planform
/// area of each panel).
pub fn uniform_lift(
    wing: &wing::Wing,
    nc: usize,
    ns: usize,
    p: f64,
) -> fmu_struct::model::PanelLoads {
    let l = wing.lattice(nc, ns).unwrap();
    let mut loads = fmu_struct::model::PanelLoads::zeros(nc * ns);
    for i in 0..nc {
        for j in 0..ns {
            let (a, b, c, d) = (
                l.corner(i, j),
                l.corner(i + 1, j),
                l.corner(i + 1, j + 1),
                l.corner(i, j + 1),
            );
            let area = 0.5 * ((c[0] - a[0]) * (d[1] - b[1]) - (c[1] - a[1]) * (d[0] - b[0])).abs();
            loads.fz[l.panel_index(i, j)] = p * area;
        }
    }
    loads
}
