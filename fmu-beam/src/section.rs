//! Section properties of the wing box at a span station: the thin-walled single-cell section
//! formed by the two skins (following the airfoil between the spars) and the two spar webs.
//!
//! The box section at span y is the closed contour, in the streamwise plane y = const and the
//! global (x, z) coordinates, lower skin from the front spar (chord fraction x_f) to the rear
//! spar (x_r), rear spar web upward, upper skin back to the front spar, front spar web
//! downward: the mid-surfaces of the shell mesh of `fmu_struct::wingbox` (skins at
//! z = z_LE + c z_u,l(ξ), thickness applied vertically; vertical webs). The curved skins are
//! represented by straight wall pieces ([`SKIN_PIECES`] per skin), on which every integral
//! below is evaluated exactly.
//!
//! Thin-walled theory (wall thickness t small against the section; the walls' own bending
//! about their midlines neglected), after Megson, *Aircraft Structures for Engineering
//! Students*, 4th ed., Elsevier 2007:
//! - area A = ∮ t ds, centroid x̄ = ∮ t x ds / A (ch. 15);
//! - second moments about the centroid I_xx = ∮ t (z − z̄)² ds (flap bending, about the
//!   chordwise axis), I_zz = ∮ t (x − x̄)² ds (in-plane/lag bending), I_xz = ∮ t (x − x̄)(z − z̄) ds;
//!   the principal axes ξ, ζ at φ = ½ atan2(2 I_xz, I_zz − I_xx) from the x axis (ch. 15,
//!   unsymmetrical bending), I_ξ = ∮ t ζ² ds (flap), I_ζ = ∮ t ξ² ds (lag);
//! - shear flow of a shear force S_ζ through the shear centre (ch. 16, closed sections):
//!   open-section flow q_b(s) = −(S_ζ / I_ξ) ∫₀ˢ t ζ ds, closed by the constant q₀ that makes the
//!   rate of twist vanish, ∮ (q_b + q₀)/(G t) ds = 0, i.e. q₀ = −∮ q_b/t ds / ∮ ds/t; the shear
//!   centre is where the resultant of q = q_b + q₀ acts: ξ_sc = ∮ q (r × ds) / S_ζ (and the same
//!   for S_ξ);
//! - shear stiffness (for the Timoshenko beam) from the complementary energy of that flow per
//!   unit length, ½ S²/(G A_s) = ½ ∮ q²/(G t) ds, so A_s = S² / ∮ q²/t ds \[m²\] (the
//!   energy-consistent shear area, the thin-walled form of Cowper, J. Appl. Mech. 33 (1966)
//!   335);
//! - torsion constant by Bredt-Batho, J = 4 A_e² / ∮ ds/t \[m⁴\], A_e the area enclosed by the
//!   wall midline (ch. 17, single-cell closed sections);
//! - mass per length μ = ρ A [kg/m], acting at the centroid, with the mass moments of inertia
//!   per length ρ I_ξ, ρ I_ζ and the polar ρ (I_xx + I_zz) about the centroid [kg·m].
//!
//! Ribs are plates of thickness t_r filling the enclosed area in the plane y = y_r; their mass
//! ρ t_r A_e and moments of inertia are lumped at their stations ([`rib_mass`]).

use crate::error::{BeamError, BeamFailure};
use struct_interface::WingBoxConfig;
use wing::Wing;

/// Straight pieces per skin in [`box_walls`] (the spar webs are straight: one piece each).
pub const SKIN_PIECES: usize = 100;

/// A straight wall piece of a thin-walled section: midline from `a` to `b` in section
/// coordinates (x, z) \[m\], thickness `t` \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    /// Start point (x, z) \[m\].
    pub a: [f64; 2],
    /// End point (x, z) \[m\].
    pub b: [f64; 2],
    /// Wall thickness \[m\].
    pub t: f64,
}

impl Wall {
    fn length(&self) -> f64 {
        (self.b[0] - self.a[0]).hypot(self.b[1] - self.a[1])
    }
}

/// Geometric properties of a closed single-cell thin-walled section (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellProperties {
    /// Wall area A = ∮ t ds \[m²\].
    pub area: f64,
    /// Centroid (x̄, z̄) \[m\].
    pub centroid: [f64; 2],
    /// I_xx = ∮ t (z − z̄)² ds, about the chordwise axis through the centroid \[m⁴\].
    pub i_xx: f64,
    /// I_zz = ∮ t (x − x̄)² ds, about the vertical axis through the centroid \[m⁴\].
    pub i_zz: f64,
    /// Product I_xz = ∮ t (x − x̄)(z − z̄) ds \[m⁴\].
    pub i_xz: f64,
    /// Angle φ \[rad\] from the x axis to the principal axis ξ (positive from x toward z).
    pub principal_angle: f64,
    /// Principal flap second moment I_ξ = ∮ t ζ² ds \[m⁴\] (bending about ξ ≈ x).
    pub i_flap: f64,
    /// Principal lag second moment I_ζ = ∮ t ξ² ds \[m⁴\] (bending about ζ ≈ z).
    pub i_lag: f64,
    /// Area enclosed by the wall midline A_e \[m²\].
    pub enclosed_area: f64,
    /// Bredt-Batho torsion constant J = 4 A_e² / ∮ ds/t \[m⁴\].
    pub torsion_constant: f64,
    /// Shear centre (x, z) \[m\].
    pub shear_centre: [f64; 2],
    /// Energy-consistent shear area for shear along ζ (flap), A_s = S²/∮ q²/t ds \[m²\].
    pub shear_area_flap: f64,
    /// Energy-consistent shear area for shear along ξ (lag) \[m²\].
    pub shear_area_lag: f64,
}

fn cross2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Three-point Gauss-Legendre rule on [0, 1] (exact for polynomials of degree 5).
const GAUSS3: [(f64, f64); 3] = [
    (0.112_701_665_379_258_3, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// Closed-cell shear flow of a unit-direction shear force (module docs, ch. 16): returns the
/// resultant R (ξ, ζ) [N], its moment about the centroid M [N·m] and ∮ q²/t ds [N²/m].
/// `coord(p)` is the section coordinate (ξ or ζ) whose first moment drives the flow, `inertia`
/// the matching principal second moment; `pts` are wall end points in principal coordinates.
fn unit_shear_flow(
    walls: &[Wall],
    pts: &[([f64; 2], [f64; 2])],
    coord: usize,
    inertia: f64,
) -> ([f64; 2], f64, f64) {
    // Open-section flow at the start of each wall, and ∫ q_b dτ per wall.
    let mut q_start = Vec::with_capacity(walls.len());
    let mut q = 0.0;
    for (w, (a, b)) in walls.iter().zip(pts) {
        q_start.push(q);
        let l = w.length();
        q -= w.t * l / inertia * 0.5 * (a[coord] + b[coord]);
    }
    let qb = |k: usize, tau: f64| {
        let (a, b) = pts[k];
        let (w, l) = (&walls[k], walls[k].length());
        q_start[k] - w.t * l / inertia * (a[coord] * tau + (b[coord] - a[coord]) * tau * tau / 2.0)
    };
    let (mut num, mut den) = (0.0, 0.0);
    for (k, w) in walls.iter().enumerate() {
        let l = w.length();
        num += l / w.t * GAUSS3.iter().map(|&(tau, g)| g * qb(k, tau)).sum::<f64>();
        den += l / w.t;
    }
    let q0 = -num / den;
    let (mut r, mut m, mut e) = ([0.0; 2], 0.0, 0.0);
    for (k, w) in walls.iter().enumerate() {
        let (a, b) = pts[k];
        let l = w.length();
        let int_q = l * GAUSS3
            .iter()
            .map(|&(tau, g)| g * (qb(k, tau) + q0))
            .sum::<f64>();
        let int_q2 = l / w.t
            * GAUSS3
                .iter()
                .map(|&(tau, g)| g * (qb(k, tau) + q0).powi(2))
                .sum::<f64>();
        let tangent = [(b[0] - a[0]) / l, (b[1] - a[1]) / l];
        r[0] += int_q * tangent[0];
        r[1] += int_q * tangent[1];
        m += cross2(a, tangent) * int_q;
        e += int_q2;
    }
    (r, m, e)
}

/// Properties of the closed single cell whose wall pieces `walls` run once around the
/// contour, end to end (module docs). `y` only labels errors.
pub fn cell_properties(walls: &[Wall], y: f64) -> Result<CellProperties, BeamError> {
    if walls.len() < 3 {
        return Err(BeamFailure::Section {
            y,
            why: "a closed cell needs at least three walls",
        }
        .into());
    }
    if walls
        .iter()
        .any(|w| !(w.t > 0.0 && w.length() > 0.0 && w.length().is_finite()))
    {
        return Err(BeamFailure::Section {
            y,
            why: "every wall needs a positive thickness and length",
        }
        .into());
    }
    // Area and centroid.
    let (mut area, mut sx, mut sz) = (0.0, 0.0, 0.0);
    for w in walls {
        let tl = w.t * w.length();
        area += tl;
        sx += tl * 0.5 * (w.a[0] + w.b[0]);
        sz += tl * 0.5 * (w.a[1] + w.b[1]);
    }
    let c = [sx / area, sz / area];
    // Second moments: ∫₀¹ (a + τd)_i (a + τd)_j dτ = a_i a_j + (a_i d_j + d_i a_j)/2 + d_i d_j/3.
    let (mut ixx, mut izz, mut ixz) = (0.0, 0.0, 0.0);
    for w in walls {
        let a = [w.a[0] - c[0], w.a[1] - c[1]];
        let d = [w.b[0] - w.a[0], w.b[1] - w.a[1]];
        let tl = w.t * w.length();
        let m = |i: usize, j: usize| {
            a[i] * a[j] + 0.5 * (a[i] * d[j] + d[i] * a[j]) + d[i] * d[j] / 3.0
        };
        ixx += tl * m(1, 1);
        izz += tl * m(0, 0);
        ixz += tl * m(0, 1);
    }
    let phi = 0.5 * (2.0 * ixz).atan2(izz - ixx);
    let (cs, sn) = (phi.cos(), phi.sin());
    let to_principal = |p: [f64; 2]| {
        let (x, z) = (p[0] - c[0], p[1] - c[1]);
        [cs * x + sn * z, -sn * x + cs * z]
    };
    let pts: Vec<([f64; 2], [f64; 2])> = walls
        .iter()
        .map(|w| (to_principal(w.a), to_principal(w.b)))
        .collect();
    let (mut i_flap, mut i_lag) = (0.0, 0.0);
    for (w, (a, b)) in walls.iter().zip(&pts) {
        let tl = w.t * w.length();
        let d = [b[0] - a[0], b[1] - a[1]];
        i_lag += tl * (a[0] * a[0] + a[0] * d[0] + d[0] * d[0] / 3.0);
        i_flap += tl * (a[1] * a[1] + a[1] * d[1] + d[1] * d[1] / 3.0);
    }
    // Enclosed area (shoelace) and Bredt-Batho.
    let enclosed = 0.5 * walls.iter().map(|w| cross2(w.a, w.b)).sum::<f64>().abs();
    let ds_over_t: f64 = walls.iter().map(|w| w.length() / w.t).sum();
    if !(enclosed > 0.0 && i_flap > 0.0 && i_lag > 0.0) {
        return Err(BeamFailure::Section {
            y,
            why: "the wall contour encloses no area",
        }
        .into());
    }
    let torsion_constant = 4.0 * enclosed * enclosed / ds_over_t;
    // Shear centre and shear areas from unit shear forces along ζ and ξ.
    let (r_z, m_z, e_z) = unit_shear_flow(walls, &pts, 1, i_flap);
    let (r_x, m_x, e_x) = unit_shear_flow(walls, &pts, 0, i_lag);
    let xi_sc = m_z / r_z[1];
    let zeta_sc = -m_x / r_x[0];
    let shear_centre = [
        c[0] + cs * xi_sc - sn * zeta_sc,
        c[1] + sn * xi_sc + cs * zeta_sc,
    ];
    let shear_area_flap = (r_z[0] * r_z[0] + r_z[1] * r_z[1]) / e_z;
    let shear_area_lag = (r_x[0] * r_x[0] + r_x[1] * r_x[1]) / e_x;
    Ok(CellProperties {
        area,
        centroid: c,
        i_xx: ixx,
        i_zz: izz,
        i_xz: ixz,
        principal_angle: phi,
        i_flap,
        i_lag,
        enclosed_area: enclosed,
        torsion_constant,
        shear_centre,
        shear_area_flap,
        shear_area_lag,
    })
}

/// The wall contour of the box at span station `y` \[m\] (module docs), with `skin_pieces`
/// straight pieces per skin, in the global (x, z) coordinates of that station.
pub fn box_walls(wing: &Wing, cfg: &WingBoxConfig, y: f64, skin_pieces: usize) -> Vec<Wall> {
    let n = skin_pieces.max(1);
    let point = |xi: f64, upper: bool| {
        let p = wing.skin_point(xi, y, upper);
        [p[0], p[2]]
    };
    let xi = |i: usize| cfg.front_spar + (cfg.rear_spar - cfg.front_spar) * i as f64 / n as f64;
    let mut walls = Vec::with_capacity(2 * n + 2);
    for i in 0..n {
        walls.push(Wall {
            a: point(xi(i), false),
            b: point(xi(i + 1), false),
            t: cfg.skin_thickness,
        });
    }
    walls.push(Wall {
        a: point(cfg.rear_spar, false),
        b: point(cfg.rear_spar, true),
        t: cfg.spar_thickness,
    });
    for i in (0..n).rev() {
        walls.push(Wall {
            a: point(xi(i + 1), true),
            b: point(xi(i), true),
            t: cfg.skin_thickness,
        });
    }
    walls.push(Wall {
        a: point(cfg.front_spar, true),
        b: point(cfg.front_spar, false),
        t: cfg.spar_thickness,
    });
    walls
}

/// Stiffness and inertia of the box beam at one span station (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxSection {
    /// Span station \[m\].
    pub y: f64,
    /// The geometric properties (global x, z coordinates of the station).
    pub cell: CellProperties,
    /// Axial stiffness E A \[N\].
    pub ea: f64,
    /// Flap bending stiffness E I_ξ [N·m²].
    pub ei_flap: f64,
    /// In-plane (lag) bending stiffness E I_ζ [N·m²].
    pub ei_lag: f64,
    /// Torsional stiffness G J [N·m²], G = E / (2 (1 + ν)).
    pub gj: f64,
    /// Flap shear stiffness G A_s,ζ \[N\].
    pub gas_flap: f64,
    /// Lag shear stiffness G A_s,ξ \[N\].
    pub gas_lag: f64,
    /// Mass per length μ = ρ A [kg/m] (ribs excluded, see [`rib_mass`]).
    pub mass_per_length: f64,
    /// Rotary inertia per length about ξ, ρ I_ξ [kg·m].
    pub flap_rotary_inertia: f64,
    /// Rotary inertia per length about ζ, ρ I_ζ [kg·m].
    pub lag_rotary_inertia: f64,
    /// Polar mass moment per length about the centroid, ρ (I_xx + I_zz) [kg·m].
    pub polar_inertia: f64,
    /// x of the box centre, mid-way between the spars \[m\] (where `tip_dz` is taken).
    pub box_centre_x: f64,
}

/// The box section of `wing` with the layout and sizing of `cfg` at span station `y` \[m\].
pub fn box_section(wing: &Wing, cfg: &WingBoxConfig, y: f64) -> Result<BoxSection, BeamError> {
    let cell = cell_properties(&box_walls(wing, cfg, y, SKIN_PIECES), y)?;
    let m = cfg.material;
    let g = m.e / (2.0 * (1.0 + m.nu));
    let box_centre_x = wing.surface_point(0.5 * (cfg.front_spar + cfg.rear_spar), y, 0.0)[0];
    Ok(BoxSection {
        y,
        cell,
        ea: m.e * cell.area,
        ei_flap: m.e * cell.i_flap,
        ei_lag: m.e * cell.i_lag,
        gj: g * cell.torsion_constant,
        gas_flap: g * cell.shear_area_flap,
        gas_lag: g * cell.shear_area_lag,
        mass_per_length: m.rho * cell.area,
        flap_rotary_inertia: m.rho * cell.i_flap,
        lag_rotary_inertia: m.rho * cell.i_lag,
        polar_inertia: m.rho * (cell.i_xx + cell.i_zz),
        box_centre_x,
    })
}

/// Mass and inertia of one rib: a plate of thickness t_r filling the enclosed area of the box
/// section in the plane y = y_r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RibMass {
    /// Span station \[m\].
    pub y: f64,
    /// Mass ρ t_r A_e \[kg\].
    pub mass: f64,
    /// Centroid (x, z) \[m\].
    pub centroid: [f64; 2],
    /// Inertia tensor about the centroid in the global frame [kg·m²], rows/columns x, y, z:
    /// J_xx = ρ t ∫ z'² dA, J_yy = ρ t ∫ (x'² + z'²) dA, J_zz = ρ t ∫ x'² dA, J_xz = −ρ t ∫ x' z' dA.
    pub inertia: [[f64; 3]; 3],
}

/// Area, centroid and central second moments (∫ x'² dA, ∫ z'² dA, ∫ x' z' dA) of a polygon
/// with vertices `p` (x, z), either orientation (Green's theorem; e.g. Bourke, "Calculating
/// the area and centroid of a polygon", 1988).
pub fn polygon_moments(p: &[[f64; 2]]) -> (f64, [f64; 2], [f64; 3]) {
    let n = p.len();
    let (mut a, mut cx, mut cz, mut ixx, mut izz, mut ixz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let (x0, z0) = (p[i][0], p[i][1]);
        let (x1, z1) = (p[(i + 1) % n][0], p[(i + 1) % n][1]);
        let cr = x0 * z1 - x1 * z0;
        a += 0.5 * cr;
        cx += (x0 + x1) * cr / 6.0;
        cz += (z0 + z1) * cr / 6.0;
        izz += (x0 * x0 + x0 * x1 + x1 * x1) * cr / 12.0;
        ixx += (z0 * z0 + z0 * z1 + z1 * z1) * cr / 12.0;
        ixz += (x0 * z1 + 2.0 * x0 * z0 + 2.0 * x1 * z1 + x1 * z0) * cr / 24.0;
    }
    let s = a.signum();
    let (a, cx, cz, ixx, izz, ixz) = (a * s, cx * s, cz * s, ixx * s, izz * s, ixz * s);
    let c = [cx / a, cz / a];
    (
        a,
        c,
        [
            izz - a * c[0] * c[0],
            ixx - a * c[1] * c[1],
            ixz - a * c[0] * c[1],
        ],
    )
}

/// The rib at span station `y` \[m\] of the box of `wing` and `cfg`.
pub fn rib_mass(wing: &Wing, cfg: &WingBoxConfig, y: f64) -> RibMass {
    let poly: Vec<[f64; 2]> = box_walls(wing, cfg, y, SKIN_PIECES)
        .iter()
        .map(|w| w.a)
        .collect();
    let (area, centroid, [ix2, iz2, ixz]) = polygon_moments(&poly);
    let rt = cfg.material.rho * cfg.rib_thickness;
    RibMass {
        y,
        mass: rt * area,
        centroid,
        inertia: [
            [rt * iz2, 0.0, -rt * ixz],
            [0.0, rt * (ix2 + iz2), 0.0],
            [-rt * ixz, 0.0, rt * ix2],
        ],
    }
}
