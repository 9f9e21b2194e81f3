//! Shell mesh: nodes, 4-node quadrilateral cells and their sections.
//!
//! The contract between the mesher (`wingbox`), the element and assembly code and the
//! VTK writer. Degrees of freedom: node n carries dofs `6 n + d`, d = 0..6 for
//! (u_x, u_y, u_z, θ_x, θ_y, θ_z) in the global frame [m, rad].

/// The material, shared with the beam unit through the wing-box layout.
pub use struct_interface::config::Material;

/// Shell section: a thickness and a material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Shell thickness h \[m\].
    pub thickness: f64,
    /// The section's material.
    pub material: Material,
}

/// A quadrilateral shell mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Node coordinates \[m\].
    pub nodes: Vec<[f64; 3]>,
    /// Cells as four node indices, counter-clockwise about the shell normal.
    pub quads: Vec<[usize; 4]>,
    /// Section index of each cell into `sections`.
    pub cell_section: Vec<usize>,
    /// The sections (e.g. upper skin, lower skin, spars, ribs).
    pub sections: Vec<Section>,
    /// Human-readable name of each section, same order as `sections` (for VTK and reports).
    pub section_names: Vec<String>,
}

impl Mesh {
    /// Number of degrees of freedom, 6 per node.
    pub fn dof_count(&self) -> usize {
        6 * self.nodes.len()
    }
}
