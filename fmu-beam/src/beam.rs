//! The beam structure: nodes along the reference axis, Timoshenko elements between them,
//! lumped rigid masses, dense global K and M (6 dofs per node, dof `6 n + d`, d = u_x, u_y,
//! u_z, θ_x, θ_y, θ_z in the global frame, the convention of the shell unit), and the box beam
//! of the wing.
//!
//! The box beam (docs/design.md sections 4 and 6, the same `WingBoxConfig` and `Wing` as the
//! shell): `n_e` equal elements in span from the root (y = 0, clamped: the six dofs of node 0)
//! to the tip (y = b/2). Node i lies at y_i = (b/2) i/n_e on the reference axis, chordwise at
//! the shear centre and in height at the centroid of its section ([`crate::section`]), so that
//! vertical loads twist the box about its shear centre and flap bending acts about the
//! neutral axis. Each element takes the properties of the section at its mid-span, in the
//! principal axes of that section (e₃ ≈ z the flap direction), with the mass on the section
//! centroid (offset from the axis, so bending and torsion are inertially coupled). Neglected
//! (documented approximations): the stiffness offsets between centroid and shear centre (the
//! chordwise one couples only extension and lag bending, the vertical one only lag shear and
//! torsion), warping restraint at the root (Bredt-Batho torsion), and the obliqueness of the
//! streamwise section to the axis of a swept or dihedral wing (properties of the streamwise
//! section are used; exact for the reference wing, 0° sweep and dihedral).
//!
//! Ribs are lumped at the node nearest to their station as rigid bodies (mass, centroid offset
//! and inertia tensor, [`crate::section::rib_mass`]); with the default 40 elements and 9 ribs
//! every rib falls on a node.

use crate::element::{congruence, local_mass, local_stiffness, rotation, ElementProperties};
use crate::error::BeamError;
use crate::section::{box_section, rib_mass, BoxSection, RibMass};
use faer::Mat;
use struct_interface::WingBoxConfig;
use wing::vec3::{cross, normalise};
use wing::Wing;

/// One element: its end nodes, frame and properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Element {
    /// End nodes (i, j).
    pub nodes: [usize; 2],
    /// Rows e₁ (axis, i → j), e₂, e₃ of the element frame in global coordinates.
    pub axes: [[f64; 3]; 3],
    /// Properties in the element frame.
    pub properties: ElementProperties,
}

/// A rigid body lumped at a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    /// Index of the beam node the body is attached to rigidly.
    pub node: usize,
    /// Mass \[kg\].
    pub mass: f64,
    /// Offset of its centre of mass from the node (global) \[m\].
    pub offset: [f64; 3],
    /// Inertia tensor about its centre of mass (global) [kg·m²].
    pub inertia: [[f64; 3]; 3],
}

/// An assembled beam: dense K and M on all 6 n_nodes dofs, and the clamped dofs.
#[derive(Debug, Clone)]
pub struct Beam {
    /// Node positions \[m\].
    pub nodes: Vec<[f64; 3]>,
    /// The two-node Timoshenko elements, each joining two entries of `nodes`.
    pub elements: Vec<Element>,
    /// Rigid bodies lumped at nodes (the ribs of the box beam), included in `m`.
    pub point_masses: Vec<PointMass>,
    /// Stiffness K (all dofs) [N/m, N, N·m].
    pub k: Mat<f64>,
    /// Mass M (all dofs) [kg, kg·m, kg·m²].
    pub m: Mat<f64>,
    /// Clamped dofs (sorted).
    pub fixed: Vec<usize>,
}

/// The element frame of the axis `from` → `to` with e₃ the part of `up` normal to the axis.
pub fn element_axes(from: [f64; 3], to: [f64; 3], up: [f64; 3]) -> [[f64; 3]; 3] {
    let e1 = normalise([to[0] - from[0], to[1] - from[1], to[2] - from[2]]);
    let d = up[0] * e1[0] + up[1] * e1[1] + up[2] * e1[2];
    let e3 = normalise([up[0] - d * e1[0], up[1] - d * e1[1], up[2] - d * e1[2]]);
    [e1, cross(e3, e1), e3]
}

impl Beam {
    /// Assembles K and M (element matrices rotated to the global frame, T_eᵀ k T_e), adds the
    /// point masses (rigid-body mass matrix
    /// [m I, −m\[e\]×; m\[e\]×, J_c − m\[e\]×\[e\]×]) and clamps `fixed`.
    pub fn assemble(
        nodes: Vec<[f64; 3]>,
        elements: Vec<Element>,
        point_masses: Vec<PointMass>,
        mut fixed: Vec<usize>,
    ) -> Self {
        let n = 6 * nodes.len();
        let mut k = Mat::<f64>::zeros(n, n);
        let mut m = Mat::<f64>::zeros(n, n);
        for e in &elements {
            let [i, j] = e.nodes;
            let (a, b) = (nodes[i], nodes[j]);
            let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
            let t = rotation(e.axes);
            let kg = congruence(&local_stiffness(&e.properties, l), &t);
            let mg = congruence(&local_mass(&e.properties, l), &t);
            let dof = |r: usize| if r < 6 { 6 * i + r } else { 6 * j + r - 6 };
            for r in 0..12 {
                for c in 0..12 {
                    k[(dof(r), dof(c))] += kg[r][c];
                    m[(dof(r), dof(c))] += mg[r][c];
                }
            }
        }
        for p in &point_masses {
            let e = p.offset;
            let s = [[0.0, -e[2], e[1]], [e[2], 0.0, -e[0]], [-e[1], e[0], 0.0]];
            let base = 6 * p.node;
            for r in 0..3 {
                m[(base + r, base + r)] += p.mass;
                for c in 0..3 {
                    m[(base + r, base + 3 + c)] -= p.mass * s[r][c];
                    m[(base + 3 + r, base + c)] += p.mass * s[r][c];
                    let ss: f64 = (0..3).map(|q| s[r][q] * s[q][c]).sum();
                    m[(base + 3 + r, base + 3 + c)] += p.inertia[r][c] - p.mass * ss;
                }
            }
        }
        fixed.sort_unstable();
        fixed.dedup();
        Beam {
            nodes,
            elements,
            point_masses,
            k,
            m,
            fixed,
        }
    }

    /// Number of dofs 6 n_nodes.
    pub fn dof_count(&self) -> usize {
        6 * self.nodes.len()
    }

    /// The free dofs (all but the clamped ones), in increasing order.
    pub fn free_dofs(&self) -> Vec<usize> {
        (0..self.dof_count())
            .filter(|d| self.fixed.binary_search(d).is_err())
            .collect()
    }

    /// Total mass \[kg\]: e_xᵀ M e_x with e_x the rigid translation along x.
    pub fn total_mass(&self) -> f64 {
        let n = self.nodes.len();
        let mut s = 0.0;
        for a in 0..n {
            for b in 0..n {
                s += self.m[(6 * a, 6 * b)];
            }
        }
        s
    }
}

/// The box beam of the wing: the assembled beam and the sections it was built from.
#[derive(Debug, Clone)]
pub struct BoxBeam {
    /// The assembled beam (node 0 at the root, clamped).
    pub beam: Beam,
    /// Section at every node (defines the node positions).
    pub node_sections: Vec<BoxSection>,
    /// Section at every element mid-span (defines the element properties).
    pub element_sections: Vec<BoxSection>,
    /// The ribs and the nodes they are lumped at.
    pub ribs: Vec<(usize, RibMass)>,
    /// Row c with tip_dz = cᵀ u: the vertical displacement of the rigid tip section at the box
    /// centre (mid-way between the spars), u_z + (θ × r)_z, r from the tip node to that point.
    pub tip_functional: Vec<(usize, f64)>,
}

/// Largest element count accepted (the matrices are dense).
pub const MAX_ELEMENTS: usize = 500;

impl BoxBeam {
    /// Builds the box beam of `wing` and `cfg` with `n_elements` elements (module docs).
    /// The mesh parameters of `cfg` (`mesh.*`) are not used.
    pub fn new(wing: &Wing, cfg: &WingBoxConfig, n_elements: usize) -> Result<Self, BeamError> {
        wing.validate()?;
        cfg.validate()?;
        if !(1..=MAX_ELEMENTS).contains(&n_elements) {
            return Err(BeamError::Parameter {
                name: "beam.elements",
                value: n_elements as f64,
                why: "must be 1 to 500",
            });
        }
        let half = wing.planform.semi_span;
        let y_node = |i: usize| {
            if i == n_elements {
                half
            } else {
                half * i as f64 / n_elements as f64
            }
        };
        let node_sections = (0..=n_elements)
            .map(|i| box_section(wing, cfg, y_node(i)))
            .collect::<Result<Vec<_>, _>>()?;
        let element_sections = (0..n_elements)
            .map(|e| box_section(wing, cfg, 0.5 * (y_node(e) + y_node(e + 1))))
            .collect::<Result<Vec<_>, _>>()?;
        let nodes: Vec<[f64; 3]> = node_sections
            .iter()
            .map(|s| [s.cell.shear_centre[0], s.y, s.cell.centroid[1]])
            .collect();
        let elements = element_sections
            .iter()
            .enumerate()
            .map(|(e, s)| {
                let (a, b) = (nodes[e], nodes[e + 1]);
                let phi = s.cell.principal_angle;
                let axes = element_axes(a, b, [-phi.sin(), 0.0, phi.cos()]);
                let mid = [
                    0.5 * (a[0] + b[0]),
                    0.5 * (a[1] + b[1]),
                    0.5 * (a[2] + b[2]),
                ];
                let off = [
                    s.cell.centroid[0] - mid[0],
                    0.0,
                    s.cell.centroid[1] - mid[2],
                ];
                let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
                let properties = ElementProperties {
                    ea: s.ea,
                    gj: s.gj,
                    ei_3: s.ei_flap,
                    ei_2: s.ei_lag,
                    gas_3: s.gas_flap,
                    gas_2: s.gas_lag,
                    mu: s.mass_per_length,
                    polar: s.polar_inertia,
                    rotary_3: s.flap_rotary_inertia,
                    rotary_2: s.lag_rotary_inertia,
                    mass_offset: [dot(off, axes[1]), dot(off, axes[2])],
                };
                Element {
                    nodes: [e, e + 1],
                    axes,
                    properties,
                }
            })
            .collect();
        let ribs: Vec<(usize, RibMass)> = (0..cfg.ribs)
            .map(|r| {
                let y = half * r as f64 / (cfg.ribs - 1) as f64;
                let node = ((y / half * n_elements as f64).round() as usize).min(n_elements);
                (node, rib_mass(wing, cfg, y))
            })
            .collect();
        let point_masses = ribs
            .iter()
            .map(|(node, rib)| {
                let x = nodes[*node];
                PointMass {
                    node: *node,
                    mass: rib.mass,
                    offset: [rib.centroid[0] - x[0], rib.y - x[1], rib.centroid[1] - x[2]],
                    inertia: rib.inertia,
                }
            })
            .collect();
        let tip = n_elements;
        let r = [node_sections[tip].box_centre_x - nodes[tip][0], 0.0];
        // (θ × r)_z = θ_x r_y − θ_y r_x with r_y = 0.
        let tip_functional = vec![(6 * tip + 2, 1.0), (6 * tip + 4, -r[0])];
        let beam = Beam::assemble(nodes, elements, point_masses, (0..6).collect());
        Ok(BoxBeam {
            beam,
            node_sections,
            element_sections,
            ribs,
            tip_functional,
        })
    }

    /// tip_dz \[m\] of a full dof vector `u`.
    pub fn tip_dz(&self, u: &[f64]) -> f64 {
        self.tip_functional.iter().map(|&(d, c)| c * u[d]).sum()
    }
}
