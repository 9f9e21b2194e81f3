//! The two-node Timoshenko space-frame element: 6 dofs per node (u₁, u₂, u₃, θ₁, θ₂, θ₃ in the
//! element frame e₁ along the axis, e₂, e₃ the principal axes of the section), stiffness with
//! shear deformation and consistent mass with rotary inertia and a mass-axis offset.
//!
//! References: Przemieniecki, *Theory of Matrix Structural Analysis*, McGraw-Hill 1968,
//! ch. 5 (beam stiffness including shear deformation, Φ = 12 EI / (G A_s L²)) and ch. 11
//! (consistent mass of the uniform beam, with rotary inertia); the same matrices are in
//! Cook, Malkus, Plesha & Witt, *Concepts and Applications of Finite Element Analysis*, 4th
//! ed., 2002, sections 2.4 and 11.3.
//!
//! Per element (length L, constant properties):
//! - axial EA/L [1 −1; −1 1] and torsion GJ/L [1 −1; −1 1];
//! - bending in the plane (e₁, e_b), w the deflection along e_b and ψ = dw/dx the section
//!   rotation, with Φ = 12 EI/(G A_s L²):
//!   `EI/((1+Φ)L³) [12, 6L, −12, 6L; 6L, (4+Φ)L², −6L, (2−Φ)L²; −12, −6L, 12, −6L; 6L, (2−Φ)L², −6L, (4+Φ)L²]`,
//!   which is nodally exact for a uniform cantilever (tip deflection P L³/(3EI) + P L/(G A_s));
//!   in the (e₁, e₂) plane ψ = θ₃, in the (e₁, e₃) plane ψ = −θ₂;
//! - mass μL/420 [156, 22L, 54, −13L; 22L, 4L², 13L, −3L²; 54, 13L, 156, −22L; −13L, −3L², −22L, 4L²]
//!   (Euler-Bernoulli consistent mass, used with the Timoshenko stiffness) plus the rotary
//!   inertia ρI/(30L) [36, 3L, −36, 3L; 3L, 4L², −3L, −L²; −36, −3L, 36, −3L; 3L, −L², −3L, 4L²];
//!   axial μL/6 [2 1; 1 2], torsion I_p L/6 [2 1; 1 2];
//! - the mass acts on the mass axis (section centroid) at the offset e from the reference
//!   axis: with the rigid-section map u_cg = u + θ × e of each node, M = Tₑᵀ M_cg Tₑ (the
//!   offset-beam treatment of, e.g., MSC Nastran's CBEAM offsets).

use struct_interface::add_congruence;

/// Stiffness and inertia of one element (constant along it), in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementProperties {
    /// Axial stiffness EA \[N\].
    pub ea: f64,
    /// Torsional stiffness GJ [N·m²].
    pub gj: f64,
    /// Bending stiffness for deflection along e₃ (about e₂), EI₂ [N·m²] (flap).
    pub ei_3: f64,
    /// Bending stiffness for deflection along e₂ (about e₃), EI₃ [N·m²] (lag).
    pub ei_2: f64,
    /// Shear stiffness along e₃, G A_s \[N\]; `f64::INFINITY` gives Euler-Bernoulli.
    pub gas_3: f64,
    /// Shear stiffness along e₂ \[N\].
    pub gas_2: f64,
    /// Mass per length μ [kg/m].
    pub mu: f64,
    /// Polar mass moment per length about the mass axis I_p [kg·m].
    pub polar: f64,
    /// Rotary inertia per length for bending along e₃ (about e₂) [kg·m].
    pub rotary_3: f64,
    /// Rotary inertia per length for bending along e₂ (about e₃) [kg·m].
    pub rotary_2: f64,
    /// Offset of the mass axis from the reference axis in the element frame (e₂, e₃) \[m\].
    pub mass_offset: [f64; 2],
}

/// A 12 x 12 element matrix.
pub type Mat12 = [[f64; 12]; 12];

/// Places a 4 x 4 planar bending matrix on (w, ψ) into `out` at displacement dof `w` and
/// rotation dof `r` of each node, with ψ = `sign` θ_r.
fn place_bending(out: &mut Mat12, b: [[f64; 4]; 4], w: usize, r: usize, sign: f64) {
    let dofs = [w, r, 6 + w, 6 + r];
    let s = [1.0, sign, 1.0, sign];
    for i in 0..4 {
        for j in 0..4 {
            out[dofs[i]][dofs[j]] += s[i] * s[j] * b[i][j];
        }
    }
}

fn place_bar(out: &mut Mat12, d: usize, k: f64, off: f64) {
    out[d][d] += k;
    out[d + 6][d + 6] += k;
    out[d][d + 6] += off;
    out[d + 6][d] += off;
}

/// Timoshenko bending stiffness on (w₁, ψ₁, w₂, ψ₂) [N/m, N, N·m] (module docs).
pub fn bending_stiffness(ei: f64, gas: f64, l: f64) -> [[f64; 4]; 4] {
    let phi = 12.0 * ei / (gas * l * l);
    let c = ei / ((1.0 + phi) * l * l * l);
    let l2 = l * l;
    [
        [12.0 * c, 6.0 * l * c, -12.0 * c, 6.0 * l * c],
        [
            6.0 * l * c,
            (4.0 + phi) * l2 * c,
            -6.0 * l * c,
            (2.0 - phi) * l2 * c,
        ],
        [-12.0 * c, -6.0 * l * c, 12.0 * c, -6.0 * l * c],
        [
            6.0 * l * c,
            (2.0 - phi) * l2 * c,
            -6.0 * l * c,
            (4.0 + phi) * l2 * c,
        ],
    ]
}

/// Consistent bending mass with rotary inertia on (w₁, ψ₁, w₂, ψ₂) [kg, kg·m, kg·m²].
pub fn bending_mass(mu: f64, rotary: f64, l: f64) -> [[f64; 4]; 4] {
    let (t, r) = (mu * l / 420.0, rotary / (30.0 * l));
    let l2 = l * l;
    [
        [
            156.0 * t + 36.0 * r,
            22.0 * l * t + 3.0 * l * r,
            54.0 * t - 36.0 * r,
            -13.0 * l * t + 3.0 * l * r,
        ],
        [
            22.0 * l * t + 3.0 * l * r,
            4.0 * l2 * t + 4.0 * l2 * r,
            13.0 * l * t - 3.0 * l * r,
            -3.0 * l2 * t - l2 * r,
        ],
        [
            54.0 * t - 36.0 * r,
            13.0 * l * t - 3.0 * l * r,
            156.0 * t + 36.0 * r,
            -22.0 * l * t - 3.0 * l * r,
        ],
        [
            -13.0 * l * t + 3.0 * l * r,
            -3.0 * l2 * t - l2 * r,
            -22.0 * l * t - 3.0 * l * r,
            4.0 * l2 * t + 4.0 * l2 * r,
        ],
    ]
}

/// Element stiffness in the element frame [N/m, N, N·m] (module docs).
pub fn local_stiffness(p: &ElementProperties, l: f64) -> Mat12 {
    let mut k = [[0.0; 12]; 12];
    place_bar(&mut k, 0, p.ea / l, -p.ea / l);
    place_bar(&mut k, 3, p.gj / l, -p.gj / l);
    place_bending(&mut k, bending_stiffness(p.ei_2, p.gas_2, l), 1, 5, 1.0);
    place_bending(&mut k, bending_stiffness(p.ei_3, p.gas_3, l), 2, 4, -1.0);
    k
}

/// Element consistent mass in the element frame, on the reference axis (mass offset
/// applied) [kg, kg·m, kg·m²] (module docs).
pub fn local_mass(p: &ElementProperties, l: f64) -> Mat12 {
    let mut m = [[0.0; 12]; 12];
    place_bar(&mut m, 0, p.mu * l / 3.0, p.mu * l / 6.0);
    place_bar(&mut m, 3, p.polar * l / 3.0, p.polar * l / 6.0);
    place_bending(&mut m, bending_mass(p.mu, p.rotary_2, l), 1, 5, 1.0);
    place_bending(&mut m, bending_mass(p.mu, p.rotary_3, l), 2, 4, -1.0);
    // Offset: u_cg = u + θ × e, e = (0, e₂, e₃): T = [I, −[e]×; 0, I] per node.
    let [e2, e3] = p.mass_offset;
    if e2 == 0.0 && e3 == 0.0 {
        return m;
    }
    let ex = [[0.0, -e3, e2], [e3, 0.0, 0.0], [-e2, 0.0, 0.0]]; // [e]×
    let mut t = [[0.0; 12]; 12];
    for n in 0..2 {
        for i in 0..6 {
            t[6 * n + i][6 * n + i] = 1.0;
        }
        for i in 0..3 {
            for j in 0..3 {
                t[6 * n + i][6 * n + 3 + j] = -ex[i][j];
            }
        }
    }
    congruence(&m, &t)
}

/// Tᵀ A T for 12 x 12 matrices (`struct_interface::add_congruence`).
pub fn congruence(a: &Mat12, t: &Mat12) -> Mat12 {
    let mut out = [[0.0; 12]; 12];
    add_congruence(&mut out, a, t, 1.0);
    out
}

/// The global-to-element rotation T = diag(R, R, R, R), R's rows the element axes e₁, e₂, e₃
/// in global coordinates, so that u_local = T u_global.
pub fn rotation(axes: [[f64; 3]; 3]) -> Mat12 {
    let mut t = [[0.0; 12]; 12];
    for b in 0..4 {
        for i in 0..3 {
            for j in 0..3 {
                t[3 * b + i][3 * b + j] = axes[i][j];
            }
        }
    }
    t
}
