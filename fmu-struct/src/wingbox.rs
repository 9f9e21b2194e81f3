//! Wing-box shell mesher: upper and lower skins between the spars, two spar webs and the
//! ribs, generated from the shared wing geometry (docs/design.md sections 4 and 6).
//!
//! The box is a structured grid in three logical coordinates: `i` = 0..=nx chordwise from the
//! front spar (chord fraction `x_f`) to the rear spar (`x_r`), `j` = 0..=ny spanwise from the
//! root (y = 0) to the tip (y = b/2), `k` = 0..=nz through the box height from the lower skin to
//! the upper skin. A node (i, j, k) exists where it lies on a part: the lower skin (k = 0), the
//! upper skin (k = nz), the front spar (i = 0), the rear spar (i = nx) or a rib (j a multiple of
//! the bay cell count). Parts share the logical grid, so every junction (skin-spar, rib-skin,
//! rib-spar) has conforming nodes by construction.
//!
//! At chord fraction ξ and span y the section height is interpolated linearly between the
//! lower and the upper skin, z/c = z_l(ξ) + (z_u(ξ) − z_l(ξ)) k/nz, with z_u, z_l the NACA
//! section's skin heights (thickness applied vertically, [`wing::Section::upper_z`]), and mapped
//! to the wing frame by [`wing::Wing::surface_point`].
//!
//! Cell orientation (counter-clockwise about the outward normal of the closed box): upper skin
//! +z, lower skin −z, front spar −x, rear spar +x; ribs +y.

use crate::mesh::{Mesh, Section};
use wing::Wing;

// The layout both units take, with its checks, is the structural interface's; re-exported
// here, where the shell mesher reads it.
pub use struct_interface::config::{WingBoxConfig, MAX_CELLS};
pub use struct_interface::error::WingBoxError;

/// One spanwise grid line of the box: the closed ring of skin and spar nodes at span `y`.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Span station \[m\].
    pub y: f64,
    /// Ring nodes around the section. Box: lower skin front to rear, rear spar upward,
    /// upper skin rear to front, front spar downward. Full contour: lower skin from the
    /// leading to the trailing edge, upper skin back, then the spar webs' interior nodes.
    pub ring: Vec<usize>,
    /// Whether a rib lies at this station.
    pub rib: bool,
}

/// Which part of the section the shell covers (`box.contour`, docs/design.md section 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Contour {
    /// The wing box: skins between the front and the rear spar (the reference).
    #[default]
    Box,
    /// Skins over the whole section contour, leading to trailing edge, ribs across the whole
    /// section, spars where the box has them ([`crate::contour`]).
    Full,
}

impl Contour {
    /// Reads the FMI parameter `box.contour`: `box` or `full`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "box" => Some(Contour::Box),
            "full" => Some(Contour::Full),
            _ => None,
        }
    }

    /// The FMI parameter value.
    pub fn name(self) -> &'static str {
        match self {
            Contour::Box => "box",
            Contour::Full => "full",
        }
    }
}

/// Index of the upper-skin section in [`Mesh::sections`].
pub const UPPER_SKIN: usize = 0;
/// Index of the lower-skin section.
pub const LOWER_SKIN: usize = 1;
/// Index of the front spar web section.
pub const FRONT_SPAR: usize = 2;
/// Index of the rear spar web section.
pub const REAR_SPAR: usize = 3;
/// Index of the first (root) rib section; rib r has section `FIRST_RIB + r`.
pub const FIRST_RIB: usize = 4;

/// The meshed wing box with the node sets the structural model needs.
#[derive(Debug, Clone, PartialEq)]
pub struct WingBox {
    /// The shell mesh (sections: upper skin, lower skin, front spar, rear spar, rib_1..rib_n).
    pub mesh: Mesh,
    /// Every spanwise grid line, root (index 0) to tip.
    pub stations: Vec<Station>,
    /// Nodes at the root, y = 0 (clamped).
    pub root_nodes: Vec<usize>,
    /// Nodes of the tip rib (ring and rib interior), whose mean vertical displacement is
    /// `tip_dz`.
    pub tip_rib_nodes: Vec<usize>,
    /// Cell counts (chordwise, through the height, spanwise) of the generated mesh.
    pub cells: (usize, usize, usize),
}

impl WingBox {
    /// Meshes the box of `wing` with the layout and density of `cfg`.
    pub fn new(wing: &Wing, cfg: &WingBoxConfig) -> Result<Self, WingBoxError> {
        wing.validate()?;
        cfg.validate()?;
        let (nx, nz, ny) = cfg.cells();
        let nb = cfg.bay_cells * cfg.refine;
        let half = wing.planform.semi_span;
        let on_rib = |j: usize| j.is_multiple_of(nb);
        let exists =
            |i: usize, j: usize, k: usize| k == 0 || k == nz || i == 0 || i == nx || on_rib(j);
        let slot = |i: usize, j: usize, k: usize| (j * (nx + 1) + i) * (nz + 1) + k;

        let mut index = vec![usize::MAX; (nx + 1) * (ny + 1) * (nz + 1)];
        let mut nodes = Vec::new();
        for j in 0..=ny {
            // Exact end stations, so that root and tip nodes have y = 0 and y = b/2 exactly.
            let y = if j == ny {
                half
            } else {
                half * j as f64 / ny as f64
            };
            for i in 0..=nx {
                let xc = cfg.front_spar + (cfg.rear_spar - cfg.front_spar) * i as f64 / nx as f64;
                let (zl, zu) = (wing.airfoil.lower_z(xc), wing.airfoil.upper_z(xc));
                for k in 0..=nz {
                    if !exists(i, j, k) {
                        continue;
                    }
                    let p = match k {
                        0 => wing.skin_point(xc, y, false),
                        _ if k == nz => wing.skin_point(xc, y, true),
                        _ => wing.surface_point(xc, y, zl + (zu - zl) * k as f64 / nz as f64),
                    };
                    index[slot(i, j, k)] = nodes.len();
                    nodes.push(p);
                }
            }
        }
        let n = |i: usize, j: usize, k: usize| index[slot(i, j, k)];

        let mut quads = Vec::new();
        let mut cell_section = Vec::new();
        let mut push = |q: [usize; 4], s: usize| {
            quads.push(q);
            cell_section.push(s);
        };
        for j in 0..ny {
            for i in 0..nx {
                push(
                    [
                        n(i, j, nz),
                        n(i + 1, j, nz),
                        n(i + 1, j + 1, nz),
                        n(i, j + 1, nz),
                    ],
                    UPPER_SKIN,
                );
            }
        }
        for j in 0..ny {
            for i in 0..nx {
                push(
                    [
                        n(i, j, 0),
                        n(i, j + 1, 0),
                        n(i + 1, j + 1, 0),
                        n(i + 1, j, 0),
                    ],
                    LOWER_SKIN,
                );
            }
        }
        for j in 0..ny {
            for k in 0..nz {
                push(
                    [
                        n(0, j, k),
                        n(0, j, k + 1),
                        n(0, j + 1, k + 1),
                        n(0, j + 1, k),
                    ],
                    FRONT_SPAR,
                );
            }
        }
        for j in 0..ny {
            for k in 0..nz {
                push(
                    [
                        n(nx, j, k),
                        n(nx, j + 1, k),
                        n(nx, j + 1, k + 1),
                        n(nx, j, k + 1),
                    ],
                    REAR_SPAR,
                );
            }
        }
        for r in 0..cfg.ribs {
            let j = r * nb;
            for i in 0..nx {
                for k in 0..nz {
                    push(
                        [
                            n(i, j, k),
                            n(i, j, k + 1),
                            n(i + 1, j, k + 1),
                            n(i + 1, j, k),
                        ],
                        FIRST_RIB + r,
                    );
                }
            }
        }

        let section = |thickness| Section {
            thickness,
            material: cfg.material,
        };
        let mut sections = vec![
            section(cfg.skin_thickness),
            section(cfg.skin_thickness),
            section(cfg.spar_thickness),
            section(cfg.spar_thickness),
        ];
        let mut section_names: Vec<String> =
            ["upper_skin", "lower_skin", "front_spar", "rear_spar"]
                .iter()
                .map(|s| s.to_string())
                .collect();
        for r in 0..cfg.ribs {
            sections.push(section(cfg.rib_thickness));
            section_names.push(format!("rib_{}", r + 1));
        }

        let stations = (0..=ny)
            .map(|j| {
                let mut ring: Vec<usize> = (0..=nx).map(|i| n(i, j, 0)).collect();
                ring.extend((1..nz).map(|k| n(nx, j, k)));
                ring.extend((0..=nx).rev().map(|i| n(i, j, nz)));
                ring.extend((1..nz).rev().map(|k| n(0, j, k)));
                Station {
                    y: nodes[ring[0]][1],
                    ring,
                    rib: on_rib(j),
                }
            })
            .collect();
        let plane = |j: usize| -> Vec<usize> {
            let mut v: Vec<usize> = (0..=nx)
                .flat_map(|i| (0..=nz).map(move |k| (i, k)))
                .map(|(i, k)| n(i, j, k))
                .collect();
            v.sort_unstable();
            v
        };
        let mesh = Mesh {
            nodes,
            quads,
            cell_section,
            sections,
            section_names,
        };
        Ok(WingBox {
            mesh,
            stations,
            root_nodes: plane(0),
            tip_rib_nodes: plane(ny),
            cells: (nx, nz, ny),
        })
    }

    /// The clamped dofs: all six dofs of every root node (docs/design.md section 4).
    pub fn fixed_dofs(&self) -> Vec<usize> {
        self.root_nodes
            .iter()
            .flat_map(|&n| (0..6).map(move |d| 6 * n + d))
            .collect()
    }

    /// Mean vertical displacement of the tip-rib nodes \[m\] from a full dof vector `u`
    /// (node n's u_z is `u[6 n + 2]`).
    pub fn tip_dz(&self, u: &[f64]) -> f64 {
        self.tip_rib_nodes
            .iter()
            .map(|&n| u[6 * n + 2])
            .sum::<f64>()
            / self.tip_rib_nodes.len() as f64
    }

    /// Structural mass from the mesh geometry, Σ ρ h A over the cells \[kg\]; each cell's area
    /// is that of its bilinear surface by 2x2 Gauss quadrature.
    pub fn mesh_mass(&self) -> f64 {
        let m = &self.mesh;
        m.quads
            .iter()
            .zip(&m.cell_section)
            .map(|(q, &s)| {
                let sec = m.sections[s];
                sec.material.rho * sec.thickness * quad_area(q.map(|n| m.nodes[n]))
            })
            .sum()
    }
}

/// Area \[m²\] of the bilinear quadrilateral through four corners: ∫∫ |x_ξ × x_η| dξ dη
/// with 2x2 Gauss points (exact for flat parallelograms, accurate for mildly warped cells).
pub fn quad_area(x: [[f64; 3]; 4]) -> f64 {
    let g = 1.0 / 3f64.sqrt();
    let mut area = 0.0;
    for (xi, eta) in [(-g, -g), (g, -g), (g, g), (-g, g)] {
        let dn_dxi = [-(1.0 - eta), 1.0 - eta, 1.0 + eta, -(1.0 + eta)];
        let dn_deta = [-(1.0 - xi), -(1.0 + xi), 1.0 + xi, 1.0 - xi];
        let mut a = [0.0; 3];
        let mut b = [0.0; 3];
        for c in 0..4 {
            for d in 0..3 {
                a[d] += 0.25 * dn_dxi[c] * x[c][d];
                b[d] += 0.25 * dn_deta[c] * x[c][d];
            }
        }
        let cr = [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ];
        area += (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
    }
    area
}
