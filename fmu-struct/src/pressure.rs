//! The companion script's load path as an option (`load_path = skin_pressure`,
//! docs/design.md section 6): each load point's vertical force becomes a pressure on the outer
//! skin under its lattice panel, applied along the skin's normals, and the resulting nodal
//! traction field is integrated over every cell that touches the loaded skin nodes, so the
//! spar and rib cells along the skin carry interpolated traction too (the "spill").
//!
//! Patch. Panel (i, j) of the lattice covers the chord strip ξ_i ≤ ξ ≤ ξ_{i+1} and the span
//! strip y_j ≤ y ≤ y_{j+1}; its patch is that strip of the upper and of the lower skin (in the
//! skins' own coordinates (ξ, y), in which every skin cell is a rectangle). The vortex lattice
//! gives the pressure jump Δp across the lifting surface; it is split equally between the
//! surfaces, suction q = Δp/2 on the upper skin (traction +q n, n the outward normal) and
//! pressure q on the lower skin (traction −q n): the lifting part of thin-airfoil theory,
//! whose surface velocities are U ± γ/2, so that each surface carries half the jump
//! ρ U γ (Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., section 5.2). The thickness
//! part of the pressure, which the lattice does not model, carries no net force.
//!
//! Pressure over the patch: q(y) = c₀ + c₁ (y − ȳ)/h (ȳ, h the strip's middle and width),
//! uniform in ξ, with (c₀, c₁) such that the discrete vertical resultant of the skin tractions
//! is F_z and their moment about the x axis, Σ (y f_z − z f_y), is y_p F_z, that of F_z at
//! the load point p: total vertical force and root bending moment equal the aerodynamic ones.
//! (The linear term is small: it moves the strip's centre of pressure from its area centroid
//! to the load point's span station.) The consistent nodal forces f_a = ∫ N_a t dA are
//! integrated cell by cell over the cell's part inside the patch, 2 x 2 Gauss points on each
//! part, with the cell's bilinear geometry for dA and n. The in-plane components F_x, F_y of
//! the load point, which a pressure on a nearly horizontal skin cannot carry, go through the
//! RBE3 map of the default path ([`crate::loadmap`]).
//!
//! Spill (`skin_pressure_spill`, default true). The nodal tractions are the lumped projection
//! of the traction field, t_a = f_a / A_a with A_a = ∫_skin N_a dA; the field t_h = Σ N_a t_a
//! integrated over every spar and rib cell adds f_b = Σ_a (∫_cell N_b N_a dA) t_a to that
//! cell's nodes b, as the script's integration over every cell does. For a parallelogram
//! cell ∫ N_a dA = A/4, so a cell with skin nodes a adds (A/4) Σ_a t_a in total: extra
//! vertical load, on top of the aerodynamic force.

use crate::loadmap::{LoadMap, LoadMapError, Resultants};
use crate::wingbox::{WingBox, LOWER_SKIN, UPPER_SKIN};
use std::collections::BTreeMap;
use wing::vec3::cross;
use wing::{Lattice, Wing};

/// Gauss points of the 2-point rule on [−1, 1].
const G2: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];

/// Bilinear shape functions at (r, s), corner order (−1,−1), (1,−1), (1,1), (−1,1).
fn shape(r: f64, s: f64) -> [f64; 4] {
    [
        0.25 * (1.0 - r) * (1.0 - s),
        0.25 * (1.0 + r) * (1.0 - s),
        0.25 * (1.0 + r) * (1.0 + s),
        0.25 * (1.0 - r) * (1.0 + s),
    ]
}

/// Position, area element and unit normal of the bilinear cell `x` at (r, s):
/// (x, |x_r × x_s|, (x_r × x_s)/|…|).
fn geometry(x: &[[f64; 3]; 4], r: f64, s: f64) -> ([f64; 3], f64, [f64; 3]) {
    let h = shape(r, s);
    let hr = [-(1.0 - s), 1.0 - s, 1.0 + s, -(1.0 + s)].map(|v| 0.25 * v);
    let hs = [-(1.0 - r), -(1.0 + r), 1.0 + r, 1.0 - r].map(|v| 0.25 * v);
    let (mut p, mut gr, mut gs) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for a in 0..4 {
        for d in 0..3 {
            p[d] += h[a] * x[a][d];
            gr[d] += hr[a] * x[a][d];
            gs[d] += hs[a] * x[a][d];
        }
    }
    let n = cross(gr, gs);
    let da = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    (p, da, n.map(|v| v / da))
}

/// Nodal force vector of one pressure basis field: node → (f_x, f_y, f_z) \[N\].
type Forces = BTreeMap<usize, [f64; 3]>;

fn add(f: &mut Forces, node: usize, v: [f64; 3]) {
    let e = f.entry(node).or_insert([0.0; 3]);
    for d in 0..3 {
        e[d] += v[d];
    }
}

/// Vertical resultant Σ f_z \[N\] and moment about the x axis Σ (y f_z − z f_y) [N·m].
fn resultants(f: &Forces, nodes: &[[f64; 3]]) -> (f64, f64) {
    f.iter().fold((0.0, 0.0), |(z, m), (&n, v)| {
        let x = nodes[n];
        (z + v[2], m + x[1] * v[2] - x[2] * v[1])
    })
}

/// The skin-pressure map G (module docs): F_z of each load point through the pressure on its
/// panel's skin patch (with the spill into the adjacent spar and rib cells if `spill`), F_x and
/// F_y through RBE3. The resultant space of the modal model is the load-point forces themselves
/// (G_R = G, [`Resultants::direct`]): the pressure does not factor through the stations'
/// resultants.
pub fn skin_pressure(
    wb: &WingBox,
    wing: &Wing,
    lattice: &Lattice,
    spill: bool,
) -> Result<LoadMap, LoadMapError> {
    let rbe3 = LoadMap::rbe3(wb, &lattice.load_points)?;
    let mesh = &wb.mesh;
    let nodes = &mesh.nodes;
    let (nc, ns) = (lattice.nc, lattice.ns);
    let xi = |n: usize| {
        let p = nodes[n];
        (p[0] - wing.planform.x_le(p[1])) / wing.planform.chord(p[1])
    };
    let is_skin = |c: usize| matches!(mesh.cell_section[c], UPPER_SKIN | LOWER_SKIN);
    // Basis forces per load point: [uniform, linear in span].
    let mut basis: Vec<[Forces; 2]> = (0..nc * ns).map(|_| Default::default()).collect();
    let mut area = vec![0.0; nodes.len()];
    for (c, q) in mesh.quads.iter().enumerate().filter(|&(c, _)| is_skin(c)) {
        let x = q.map(|n| nodes[n]);
        let sign = if mesh.cell_section[c] == UPPER_SKIN {
            1.0
        } else {
            -1.0
        };
        let (xs, ys) = (q.map(xi), q.map(|n| nodes[n][1]));
        for (r, s) in [
            (G2[0], G2[0]),
            (G2[1], G2[0]),
            (G2[1], G2[1]),
            (G2[0], G2[1]),
        ] {
            let (_, da, _) = geometry(&x, r, s);
            let h = shape(r, s);
            for a in 0..4 {
                area[q[a]] += h[a] * da;
            }
        }
        // The cell is a rectangle in (ξ, y): which local axis runs along ξ.
        let xi_along_r = (xs[1] - xs[0]).abs() > (xs[3] - xs[0]).abs();
        let (xi_m, xi_p, y_m, y_p) = if xi_along_r {
            (xs[0], xs[1], ys[0], ys[3])
        } else {
            (xs[0], xs[3], ys[0], ys[1])
        };
        let to_local = |v: f64, m: f64, p: f64| -1.0 + 2.0 * (v - m) / (p - m);
        let (lo_xi, hi_xi) = (xi_m.min(xi_p), xi_m.max(xi_p));
        let (lo_y, hi_y) = (y_m.min(y_p), y_m.max(y_p));
        for i in 0..nc {
            let (a, b) = (lattice.xc[i].max(lo_xi), lattice.xc[i + 1].min(hi_xi));
            if b <= a {
                continue;
            }
            for j in 0..ns {
                let (ya, yb) = (lattice.y[j].max(lo_y), lattice.y[j + 1].min(hi_y));
                if yb <= ya {
                    continue;
                }
                let k = lattice.panel_index(i, j);
                let (ybar, hw) = (
                    0.5 * (lattice.y[j] + lattice.y[j + 1]),
                    lattice.y[j + 1] - lattice.y[j],
                );
                let (u0, u1) = (to_local(a, xi_m, xi_p), to_local(b, xi_m, xi_p));
                let (v0, v1) = (to_local(ya, y_m, y_p), to_local(yb, y_m, y_p));
                let (rr, ss) = if xi_along_r {
                    ((u0, u1), (v0, v1))
                } else {
                    ((v0, v1), (u0, u1))
                };
                let (jr, js) = (0.5 * (rr.1 - rr.0).abs(), 0.5 * (ss.1 - ss.0).abs());
                for gr in G2 {
                    for gs in G2 {
                        let r = 0.5 * (rr.0 + rr.1) + 0.5 * (rr.1 - rr.0) * gr;
                        let s = 0.5 * (ss.0 + ss.1) + 0.5 * (ss.1 - ss.0) * gs;
                        let (p, da, n) = geometry(&x, r, s);
                        let w = da * jr * js;
                        let h = shape(r, s);
                        let phi = [1.0, (p[1] - ybar) / hw];
                        for (f, ph) in basis[k].iter_mut().zip(phi) {
                            for a in 0..4 {
                                add(f, q[a], n.map(|v| sign * v * ph * h[a] * w));
                            }
                        }
                    }
                }
            }
        }
    }
    // Spill weights: skin node a → (node b, ∫_cell N_b N_a dA / A_a) over non-skin cells.
    let mut spill_w: BTreeMap<usize, BTreeMap<usize, f64>> = BTreeMap::new();
    if spill {
        for (_, q) in mesh.quads.iter().enumerate().filter(|&(c, _)| !is_skin(c)) {
            let x = q.map(|n| nodes[n]);
            for a in (0..4).filter(|&a| area[q[a]] > 0.0) {
                let e = spill_w.entry(q[a]).or_default();
                for gr in G2 {
                    for gs in G2 {
                        let (_, da, _) = geometry(&x, gr, gs);
                        let h = shape(gr, gs);
                        for b in 0..4 {
                            *e.entry(q[b]).or_insert(0.0) += h[b] * h[a] * da / area[q[a]];
                        }
                    }
                }
            }
        }
    }
    let mut col_ptr = vec![0];
    let (mut row, mut val) = (Vec::new(), Vec::new());
    for (k, [f0, f1]) in basis.iter().enumerate() {
        for comp in 0..2 {
            for (r, v) in rbe3.column(3 * k + comp) {
                row.push(r);
                val.push(v);
            }
            col_ptr.push(row.len());
        }
        let (z0, m0) = resultants(f0, nodes);
        let (z1, m1) = resultants(f1, nodes);
        let yp = lattice.load_points[k][1];
        let det = z0 * m1 - z1 * m0;
        if !(z0 > 0.0 && det.is_finite() && det != 0.0) {
            return Err(LoadMapError::NoSkin { index: k });
        }
        // [z0 z1; m0 m1] (c0, c1) = (1, y_p).
        let (c0, c1) = ((m1 - z1 * yp) / det, (z0 * yp - m0) / det);
        let mut f: Forces = BTreeMap::new();
        for (fb, cb) in [(f0, c0), (f1, c1)] {
            for (&n, v) in fb {
                add(&mut f, n, v.map(|x| cb * x));
            }
        }
        if spill {
            let skin: Vec<(usize, [f64; 3])> = f.iter().map(|(&n, v)| (n, *v)).collect();
            for (a, fa) in skin {
                if let Some(ws) = spill_w.get(&a) {
                    for (&b, &w) in ws {
                        add(&mut f, b, fa.map(|x| w * x));
                    }
                }
            }
        }
        for (n, v) in f {
            for (d, vd) in v.into_iter().enumerate() {
                row.push(6 * n + d);
                val.push(vd);
            }
        }
        col_ptr.push(row.len());
    }
    let n_dof = mesh.dof_count();
    let resultants = Resultants::direct(n_dof, &col_ptr, &row, &val);
    Ok(LoadMap {
        n_dof,
        n_points: nc * ns,
        col_ptr,
        row,
        val,
        resultants,
    })
}
