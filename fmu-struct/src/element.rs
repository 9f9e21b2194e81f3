//! MITC4: the 4-node Reissner-Mindlin shell element of Dvorkin & Bathe.
//!
//! References:
//! - E. N. Dvorkin, K. J. Bathe, "A continuum mechanics based four-node shell element for
//!   general nonlinear analysis", Eng. Comput. 1 (1984) 77-88 (cited as \[DB84\]);
//! - K. J. Bathe, E. N. Dvorkin, "A formulation of general shell elements — the use of mixed
//!   interpolation of tensorial components", IJNME 22 (1986) 697-722;
//! - K. J. Bathe, *Finite Element Procedures* (1996/2014), section 5.4 (cited as \[FEP\]).
//!
//! Formulation (degenerated continuum, linear kinematics, \[FEP\] section 5.4.2, degenerated
//! shell elements): the geometry is `X(r,s,t) = Σ h_k (x_k + t a/2 V_k)` with bilinear `h_k`,
//! shell thickness `a` and unit nodal directors `V_k` (the element's own surface normals at its
//! corners), and the displacement is `U = Σ h_k (u_k + t a/2 θ_k × V_k)`, with the *global*
//! rotation vector θ_k of node k as its three rotational dofs. The covariant strains
//! `e_ij = ½(g_i·U_,j + g_j·U_,i)` are transformed to a local Cartesian frame `(e1, e2, e3)`
//! (e3 normal to `g_r, g_s`) where the plane-stress law with shear factor κ = 5/6 applies.
//! Transverse shear uses the MITC4 tying (\[DB84\]; \[FEP\] section 5.4.2, MITC4):
//! `e_rt = ½(1+s) e_rt|A + ½(1−s) e_rt|C`, A = (0, 1), C = (0, −1),
//! `e_st = ½(1+r) e_st|D + ½(1−r) e_st|B`, D = (1, 0), B = (−1, 0),
//! which removes shear locking. Integration is 2×2 Gauss in the surface and 2-point Gauss
//! through the thickness.
//!
//! Drilling: the rotation about the normal has no stiffness in the shell theory. A small
//! penalty `½ k_d ∫ (θ·e3 − ω)² dA`, with `ω = ½(∂u₂/∂x₁ − ∂u₁/∂x₂)` the in-plane rotation of
//! the membrane field (Hughes & Brezzi, CMAME 72 (1989) 105-121), is added with 2×2 Gauss
//! points. It vanishes for every rigid-body motion and for constant-strain states; `k_d` is
//! scaled so that its largest nodal drilling diagonal equals [`DRILLING_RATIO`] (10⁻⁴) times
//! the smallest nodal bending-rotation diagonal of the element.
//!
//! Degrees of freedom of an element: `6 k + d`, k = 0..4 local node, d = 0..6 for
//! (u_x, u_y, u_z, θ_x, θ_y, θ_z) in the global frame [m, rad] — the same order as the mesh.

#![warn(missing_docs)]
// Index loops mirror the textbook index notation; `!(x > y)` comparisons deliberately
// reject NaN as well.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use crate::mesh::Section;
use struct_interface::{add_congruence, ElementError};
use wing::vec3::{cross, dot, norm, scale};

/// Largest nodal drilling-penalty diagonal of an element relative to its smallest nodal
/// bending-rotation diagonal (dimensionless; docs/design.md section 6): large enough to remove
/// the zero pivot of the drilling rotation, small against the shell's own stiffness.
pub const DRILLING_RATIO: f64 = 1e-4;

/// Shear correction factor κ of the Reissner-Mindlin theory (5/6, \[FEP\] section 5.4.2).
pub const SHEAR_CORRECTION: f64 = 5.0 / 6.0;

/// Element stiffness or mass matrix, 24×24, in the global dof order described in the module doc.
pub type Matrix24 = [[f64; 24]; 24];

const GAUSS: f64 = 0.577_350_269_189_625_8; // 1/√3
const NODE_R: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];
const NODE_S: [f64; 4] = [-1.0, -1.0, 1.0, 1.0];

type V3 = [f64; 3];

/// Bilinear shape functions and their r, s derivatives at (r, s) ([FEP] section 5.3.1, four-node element).
fn shape(r: f64, s: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let mut h = [0.0; 4];
    let mut hr = [0.0; 4];
    let mut hs = [0.0; 4];
    for k in 0..4 {
        h[k] = 0.25 * (1.0 + r * NODE_R[k]) * (1.0 + s * NODE_S[k]);
        hr[k] = 0.25 * NODE_R[k] * (1.0 + s * NODE_S[k]);
        hs[k] = 0.25 * NODE_S[k] * (1.0 + r * NODE_R[k]);
    }
    (h, hr, hs)
}

/// Validated geometry of one element: corners, unit directors and thickness.
struct Geometry {
    x: [V3; 4],
    v: [V3; 4],
    a: f64,
}

fn check_section(s: &Section) -> Result<(), ElementError> {
    let m = &s.material;
    let bad = |what, value| Err(ElementError::InvalidSection { what, value });
    if !(s.thickness.is_finite() && s.thickness > 0.0) {
        return bad("thickness", s.thickness);
    }
    if !(m.e.is_finite() && m.e > 0.0) {
        return bad("Young's modulus E", m.e);
    }
    if !(m.nu.is_finite() && m.nu > -1.0 && m.nu < 0.5) {
        return bad("Poisson's ratio nu", m.nu);
    }
    if !(m.rho.is_finite() && m.rho >= 0.0) {
        return bad("density rho", m.rho);
    }
    Ok(())
}

impl Geometry {
    fn new(x: &[[f64; 3]; 4], s: &Section) -> Result<Self, ElementError> {
        check_section(s)?;
        for (node, c) in x.iter().enumerate() {
            if c.iter().any(|v| !v.is_finite()) {
                return Err(ElementError::NonFiniteCoordinate { node, coord: *c });
            }
        }
        let size2 = (0..4).map(|k| {
            let d = [
                x[(k + 1) % 4][0] - x[k][0],
                x[(k + 1) % 4][1] - x[k][1],
                x[(k + 1) % 4][2] - x[k][2],
            ];
            dot(d, d)
        });
        let size2 = size2.fold(0.0, f64::max);
        let mut v = [[0.0; 3]; 4];
        for k in 0..4 {
            let (_, hr, hs) = shape(NODE_R[k], NODE_S[k]);
            let (mut gr, mut gs) = ([0.0; 3], [0.0; 3]);
            for j in 0..4 {
                for c in 0..3 {
                    gr[c] += hr[j] * x[j][c];
                    gs[c] += hs[j] * x[j][c];
                }
            }
            let n = cross(gr, gs);
            let len = norm(n);
            if !(len > 1e-10 * size2) {
                return Err(ElementError::DegenerateGeometry {
                    r: NODE_R[k],
                    s: NODE_S[k],
                    det_j: len,
                });
            }
            v[k] = scale(n, 1.0 / len);
        }
        // Orientation check: every corner normal must agree with the centre normal (rejects
        // bow-ties, folded and strongly warped cells; 60° tolerance).
        let (_, hr, hs) = shape(0.0, 0.0);
        let (mut gr, mut gs) = ([0.0; 3], [0.0; 3]);
        for j in 0..4 {
            for c in 0..3 {
                gr[c] += hr[j] * x[j][c];
                gs[c] += hs[j] * x[j][c];
            }
        }
        let nc = cross(gr, gs);
        let lc = norm(nc);
        for k in 0..4 {
            let cosang = if lc > 0.0 { dot(v[k], nc) / lc } else { -1.0 };
            if !(cosang > 0.5) {
                return Err(ElementError::DegenerateGeometry {
                    r: NODE_R[k],
                    s: NODE_S[k],
                    det_j: cosang * lc,
                });
            }
        }
        Ok(Geometry {
            x: *x,
            v,
            a: s.thickness,
        })
    }

    /// Covariant base vectors g_r, g_s, g_t at (r, s, t) ([FEP] section 5.4.2).
    fn basis(&self, r: f64, s: f64, t: f64) -> [V3; 3] {
        let (h, hr, hs) = shape(r, s);
        let mut g = [[0.0; 3]; 3];
        let ha = 0.5 * self.a;
        for k in 0..4 {
            for c in 0..3 {
                let p = self.x[k][c] + t * ha * self.v[k][c];
                g[0][c] += hr[k] * p;
                g[1][c] += hs[k] * p;
                g[2][c] += h[k] * ha * self.v[k][c];
            }
        }
        g
    }

    /// Operators G_i (3×24) with `U_,i = G_i q` for i = r, s, t at (r, s, t).
    fn disp_derivatives(&self, r: f64, s: f64, t: f64) -> [[[f64; 24]; 3]; 3] {
        let (h, hr, hs) = shape(r, s);
        let mut gop = [[[0.0; 24]; 3]; 3];
        let ha = 0.5 * self.a;
        for k in 0..4 {
            // θ × (a/2 V) = W θ with W = −(a/2)[V]×.
            let vk = self.v[k];
            let w = [
                [0.0, ha * vk[2], -ha * vk[1]],
                [-ha * vk[2], 0.0, ha * vk[0]],
                [ha * vk[1], -ha * vk[0], 0.0],
            ];
            let coef = [hr[k], hs[k]];
            for (i, &ci) in coef.iter().enumerate() {
                for c in 0..3 {
                    gop[i][c][6 * k + c] = ci;
                    for d in 0..3 {
                        gop[i][c][6 * k + 3 + d] = ci * t * w[c][d];
                    }
                }
            }
            for c in 0..3 {
                for d in 0..3 {
                    gop[2][c][6 * k + 3 + d] = h[k] * w[c][d];
                }
            }
        }
        gop
    }

    /// Covariant strain rows e_ij (as linear forms of the 24 dofs) at (r, s, t):
    /// index order rr, ss, tt, rs, rt, st.
    fn covariant_strains(&self, r: f64, s: f64, t: f64) -> [[f64; 24]; 6] {
        let g = self.basis(r, s, t);
        let gop = self.disp_derivatives(r, s, t);
        let pairs = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
        let mut e = [[0.0; 24]; 6];
        for (row, &(i, j)) in pairs.iter().enumerate() {
            for q in 0..24 {
                let mut acc = 0.0;
                for c in 0..3 {
                    acc += g[i][c] * gop[j][c][q] + g[j][c] * gop[i][c][q];
                }
                e[row][q] = 0.5 * acc;
            }
        }
        e
    }
}

/// Local Cartesian frame (e1 along g_r, e3 normal to g_r and g_s) and the contravariant
/// projections `a[i][l] = g^i · e_l`; returns also det J [m³ per unit natural volume].
fn frame(g: &[V3; 3]) -> ([V3; 3], [[f64; 3]; 3], f64) {
    let det = dot(g[0], cross(g[1], g[2]));
    let contra = [
        scale(cross(g[1], g[2]), 1.0 / det),
        scale(cross(g[2], g[0]), 1.0 / det),
        scale(cross(g[0], g[1]), 1.0 / det),
    ];
    let n = cross(g[0], g[1]);
    let e3 = scale(n, 1.0 / norm(n));
    let e1 = scale(g[0], 1.0 / norm(g[0]));
    let e2 = cross(e3, e1);
    let e = [e1, e2, e3];
    let mut a = [[0.0; 3]; 3];
    for i in 0..3 {
        for l in 0..3 {
            a[i][l] = dot(contra[i], e[l]);
        }
    }
    (e, a, det)
}

/// Plane-stress Reissner-Mindlin material matrix for [ε11, ε22, γ12, γ13, γ23]
/// ([FEP] section 5.4.2, shell stress-strain law in the lamina frame, with shear factor κ
/// on γ13, γ23) [Pa].
fn material_matrix(s: &Section) -> [[f64; 5]; 5] {
    let (e, nu) = (s.material.e, s.material.nu);
    let c = e / (1.0 - nu * nu);
    let g = e / (2.0 * (1.0 + nu));
    let mut d = [[0.0; 5]; 5];
    d[0][0] = c;
    d[1][1] = c;
    d[0][1] = c * nu;
    d[1][0] = c * nu;
    d[2][2] = g;
    d[3][3] = SHEAR_CORRECTION * g;
    d[4][4] = SHEAR_CORRECTION * g;
    d
}

/// Strain-displacement matrix B (5×24) at (r, s, t) for [ε11, ε22, γ12, γ13, γ23] in the local
/// frame, with MITC4 tied transverse shear. Returns (B, det J).
fn b_matrix(geo: &Geometry, r: f64, s: f64, t: f64) -> Result<([[f64; 24]; 5], f64), ElementError> {
    b_matrix_tied(geo, &TyingStrains::new(geo, t), r, s, t)
}

/// Covariant transverse shear strains at the MITC4 tying points A, B, C, D for one t.
struct TyingStrains {
    ea: [[f64; 24]; 6],
    eb: [[f64; 24]; 6],
    ec: [[f64; 24]; 6],
    ed: [[f64; 24]; 6],
}

impl TyingStrains {
    fn new(geo: &Geometry, t: f64) -> Self {
        TyingStrains {
            ea: geo.covariant_strains(0.0, 1.0, t),
            eb: geo.covariant_strains(-1.0, 0.0, t),
            ec: geo.covariant_strains(0.0, -1.0, t),
            ed: geo.covariant_strains(1.0, 0.0, t),
        }
    }
}

/// [`b_matrix`] with precomputed tying-point strains for the same t.
fn b_matrix_tied(
    geo: &Geometry,
    tie: &TyingStrains,
    r: f64,
    s: f64,
    t: f64,
) -> Result<([[f64; 24]; 5], f64), ElementError> {
    let g = geo.basis(r, s, t);
    let (_, a, det) = frame(&g);
    if !(det > 0.0) {
        return Err(ElementError::DegenerateGeometry { r, s, det_j: det });
    }
    let mut e = geo.covariant_strains(r, s, t);
    // MITC4 tying of the transverse shear ([DB84]).
    let (ea, eb, ec, ed) = (&tie.ea, &tie.eb, &tie.ec, &tie.ed);
    for q in 0..24 {
        e[4][q] = 0.5 * (1.0 + s) * ea[4][q] + 0.5 * (1.0 - s) * ec[4][q];
        e[5][q] = 0.5 * (1.0 + r) * ed[5][q] + 0.5 * (1.0 - r) * eb[5][q];
    }
    // Full symmetric tensor index → row of `e`.
    let idx = [[0, 3, 4], [3, 1, 5], [4, 5, 2]];
    let comps = [
        (0, 0, 1.0),
        (1, 1, 1.0),
        (0, 1, 2.0),
        (0, 2, 2.0),
        (1, 2, 2.0),
    ];
    let mut b = [[0.0; 24]; 5];
    for (row, &(l, m, f)) in comps.iter().enumerate() {
        for i in 0..3 {
            for j in 0..3 {
                let c = f * a[i][l] * a[j][m];
                if c != 0.0 {
                    let er = &e[idx[i][j]];
                    for q in 0..24 {
                        b[row][q] += c * er[q];
                    }
                }
            }
        }
    }
    Ok((b, det))
}

/// Drilling constraint row `θ·e3 − ω` (1×24) at (r, s) on the mid-surface, and dA/(dr ds).
fn drilling_row(geo: &Geometry, r: f64, s: f64) -> ([f64; 24], f64) {
    let g = geo.basis(r, s, 0.0);
    let (e, a, _) = frame(&g);
    let gop = geo.disp_derivatives(r, s, 0.0);
    let (h, _, _) = shape(r, s);
    let mut row = [0.0; 24];
    for q in 0..24 {
        // ∂U/∂x_l = Σ_i U_,i a[i][l]; ω = ½(e2·∂U/∂x1 − e1·∂U/∂x2).
        let mut w = 0.0;
        for i in 0..3 {
            for c in 0..3 {
                w += 0.5 * gop[i][c][q] * (e[1][c] * a[i][0] - e[0][c] * a[i][1]);
            }
        }
        row[q] = -w;
    }
    for k in 0..4 {
        for c in 0..3 {
            row[6 * k + 3 + c] += h[k] * e[2][c];
        }
    }
    (row, norm(cross(g[0], g[1])))
}

/// MITC4 stiffness matrix [N/m, N, N·m per dof pair] in global dofs, including the small
/// drilling penalty (module doc). `x`: corner coordinates \[m\], counter-clockwise about the
/// normal; `s`: thickness and material.
///
/// K = Σ_gp Bᵀ D B det J (2×2×2 Gauss), \[FEP\] section 5.4.2, with B from the MITC4 assumed
/// strains.
pub fn stiffness(x: &[[f64; 3]; 4], s: &Section) -> Result<Matrix24, ElementError> {
    let geo = Geometry::new(x, s)?;
    let d = material_matrix(s);
    let mut k = [[0.0; 24]; 24];
    let pts = [-GAUSS, GAUSS];
    for &t in &pts {
        let tie = TyingStrains::new(&geo, t);
        for &r in &pts {
            for &ss in &pts {
                let (b, det) = b_matrix_tied(&geo, &tie, r, ss, t)?;
                // K += det Bᵀ (D B) (D is block-diagonal-sparse: its zeros are skipped).
                add_congruence(&mut k, &d, &b, det);
            }
        }
    }
    add_drilling(&geo, &mut k);
    symmetrize(&mut k);
    Ok(k)
}

fn symmetrize(k: &mut Matrix24) {
    for p in 0..24 {
        for q in p + 1..24 {
            let m = 0.5 * (k[p][q] + k[q][p]);
            k[p][q] = m;
            k[q][p] = m;
        }
    }
}

/// Adds `½ k_d ∫ (θ·e3 − ω)² dA` (2×2 Gauss), with k_d scaled as in the module doc.
fn add_drilling(geo: &Geometry, k: &mut Matrix24) {
    // Smallest nodal bending-rotation diagonal: rotations about two tangents ⟂ V_k.
    let mut kb_min = f64::INFINITY;
    for n in 0..4 {
        let v = geo.v[n];
        let helper = if v[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let t1 = cross(v, helper);
        let t1 = scale(t1, 1.0 / norm(t1));
        let t2 = cross(v, t1);
        for t in [t1, t2] {
            let mut q = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    q += t[i] * k[6 * n + 3 + i][6 * n + 3 + j] * t[j];
                }
            }
            kb_min = kb_min.min(q);
        }
    }
    let mut kd = [[0.0; 24]; 24];
    for &r in &[-GAUSS, GAUSS] {
        for &s in &[-GAUSS, GAUSS] {
            let (row, da) = drilling_row(geo, r, s);
            for p in 0..24 {
                for q in 0..24 {
                    kd[p][q] += row[p] * row[q] * da;
                }
            }
        }
    }
    let mut kd_max: f64 = 0.0;
    for n in 0..4 {
        let v = geo.v[n];
        let mut q = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                q += v[i] * kd[6 * n + 3 + i][6 * n + 3 + j] * v[j];
            }
        }
        kd_max = kd_max.max(q);
    }
    if kd_max > 0.0 && kb_min.is_finite() && kb_min > 0.0 {
        let c = DRILLING_RATIO * kb_min / kd_max;
        for p in 0..24 {
            for q in 0..24 {
                k[p][q] += c * kd[p][q];
            }
        }
    }
}

/// Mass matrix [kg, kg·m²] in global dofs.
///
/// Consistent (`lumped = false`): translational `ρ h ∫ h_k h_j dA · I₃` and rotary inertia
/// `ρ h³/12 ∫ h_k h_j dA · I₃` on the three rotation components (Mindlin plate mass,
/// \[FEP\] section 4.2.1, M = ∫ ρ Hᵀ H dV, with the shell displacement field integrated
/// through the thickness; the drilling component gets the same rotary inertia so that M is
/// positive definite). Lumped (`lumped = true`): the row sums, `ρ h ∫ h_k dA` and
/// `ρ h³/12 ∫ h_k dA` on the diagonal.
pub fn mass(x: &[[f64; 3]; 4], s: &Section, lumped: bool) -> Result<Matrix24, ElementError> {
    let geo = Geometry::new(x, s)?;
    let rho = s.material.rho;
    let h = s.thickness;
    let (mt, mr) = (rho * h, rho * h * h * h / 12.0);
    let mut hh = [[0.0; 4]; 4];
    for &r in &[-GAUSS, GAUSS] {
        for &ss in &[-GAUSS, GAUSS] {
            let g = geo.basis(r, ss, 0.0);
            let da = norm(cross(g[0], g[1]));
            if !(da > 0.0) {
                return Err(ElementError::DegenerateGeometry {
                    r,
                    s: ss,
                    det_j: da,
                });
            }
            let (sh, _, _) = shape(r, ss);
            for i in 0..4 {
                for j in 0..4 {
                    hh[i][j] += sh[i] * sh[j] * da;
                }
            }
        }
    }
    let mut m = [[0.0; 24]; 24];
    for i in 0..4 {
        for j in 0..4 {
            let w = if lumped {
                if i != j {
                    continue;
                }
                hh[i].iter().sum::<f64>()
            } else {
                hh[i][j]
            };
            for c in 0..3 {
                m[6 * i + c][6 * j + c] += mt * w;
                m[6 * i + 3 + c][6 * j + 3 + c] += mr * w;
            }
        }
    }
    Ok(m)
}

/// Mid-surface area of the element \[m²\] (2×2 Gauss of |g_r × g_s|).
pub fn area(x: &[[f64; 3]; 4]) -> f64 {
    let mut a = 0.0;
    for &r in &[-GAUSS, GAUSS] {
        for &s in &[-GAUSS, GAUSS] {
            let (_, hr, hs) = shape(r, s);
            let (mut gr, mut gs) = ([0.0; 3], [0.0; 3]);
            for k in 0..4 {
                for c in 0..3 {
                    gr[c] += hr[k] * x[k][c];
                    gs[c] += hs[k] * x[k][c];
                }
            }
            a += norm(cross(gr, gs));
        }
    }
    a
}

/// Strain energy ½ qᵀ K q of one element \[J\] for element dofs `q` (global frame).
pub fn strain_energy(x: &[[f64; 3]; 4], s: &Section, q: &[f64; 24]) -> Result<f64, ElementError> {
    let k = stiffness(x, s)?;
    let mut e = 0.0;
    for p in 0..24 {
        for r in 0..24 {
            e += q[p] * k[p][r] * q[r];
        }
    }
    Ok(0.5 * e)
}

/// Stress state at one point of the shell, in the local Cartesian frame of that point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointStress {
    /// Local frame: e1 (along ∂X/∂r), e2, e3 (normal), unit vectors in the global frame.
    pub frame: [[f64; 3]; 3],
    /// [σ11, σ22, τ12, τ13, τ23] \[Pa\] (τ13, τ23 from the MITC4 assumed shear strains).
    pub stress: [f64; 5],
}

/// Stresses at natural point (r, s) and thickness coordinate t ∈ [−1, 1] (t = ±1: top/bottom
/// surface) for element dofs `q`: σ = D B q (\[FEP\] section 5.4.2).
pub fn stress_at(
    x: &[[f64; 3]; 4],
    s: &Section,
    q: &[f64; 24],
    r: f64,
    ss: f64,
    t: f64,
) -> Result<PointStress, ElementError> {
    let geo = Geometry::new(x, s)?;
    let (b, _) = b_matrix(&geo, r, ss, t)?;
    let (frame_e, _, _) = frame(&geo.basis(r, ss, t));
    let d = material_matrix(s);
    let mut eps = [0.0; 5];
    for i in 0..5 {
        eps[i] = (0..24).map(|p| b[i][p] * q[p]).sum();
    }
    let mut stress = [0.0; 5];
    for i in 0..5 {
        stress[i] = (0..5).map(|j| d[i][j] * eps[j]).sum();
    }
    Ok(PointStress {
        frame: frame_e,
        stress,
    })
}
