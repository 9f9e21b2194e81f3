//! Wing geometry shared by the aerodynamic and the structural unit (docs/design.md sections 3-4).
//!
//! One source for the planform, the section (NACA 4-digit or tabulated), the vortex-lattice
//! grid and the load points, so that both units agree on where every load acts.
//!
//! Frame (docs/design.md section 3): x aft (streamwise), y along the half span from the symmetry
//! plane (root at y = 0, tip at y = b/2), z up; SI units.

pub mod airfoil;
#[cfg(feature = "fmi")]
pub mod fmi;
pub mod lattice;
pub mod planform;
pub mod section;
pub mod tabulated;
pub mod vec3;

pub use airfoil::Naca4;
pub use lattice::{panel_var, Lattice};
pub use planform::Planform;
pub use section::Section;
pub use tabulated::TabulatedSection;

use thiserror::Error;

/// A geometry parameter that cannot describe a wing.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum GeometryError {
    /// A planform parameter outside its physical range (see [`Planform::validate`]).
    #[error("wing parameter `{name}` = {value} is not physical: {why}")]
    Parameter {
        /// The FMI parameter name, e.g. `wing.taper`.
        name: &'static str,
        /// The refused value, in the parameter's unit (m, -, deg).
        value: f64,
        /// The admissible range, in words.
        why: &'static str,
    },
    /// A section code that is not a valid NACA 4-digit designation (the offending text).
    #[error("`{0}` is not a NACA 4-digit code (four digits, thickness > 0, e.g. 2417)")]
    Naca(String),
    /// A `wing.section` value naming no known section (the offending text).
    #[error("`wing.section` = {0:?} is not a known section: give a NACA 4-digit code (`NACA 2417`) or `LS(1)-0417`")]
    Section(String),
    /// A vortex-lattice size with an empty direction.
    #[error("lattice size {nc} x {ns} is not allowed: both counts must be at least 1")]
    Lattice {
        /// Requested number of chordwise panels.
        nc: usize,
        /// Requested number of spanwise panels.
        ns: usize,
    },
}

/// The whole wing: planform and section.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Wing {
    /// The planform (`wing.semi_span`, ...).
    pub planform: Planform,
    /// The section (`wing.section`); the default is the baseline case's NACA 2417.
    pub airfoil: Section,
}

impl Wing {
    /// Checks every parameter; see [`Planform::validate`].
    pub fn validate(&self) -> Result<(), GeometryError> {
        self.planform.validate()
    }

    /// Point on the mean camber surface \[m\] at chord fraction `xc` in \[0, 1\] and span
    /// station `y` \[m\] (0 at the root, `semi_span` at the tip).
    pub fn camber_point(&self, xc: f64, y: f64) -> [f64; 3] {
        self.surface_point(xc, y, self.airfoil.camber(xc))
    }

    /// Point on the upper (`upper = true`) or lower skin \[m\], thickness applied
    /// vertically about the camber line (the structural box convention).
    pub fn skin_point(&self, xc: f64, y: f64, upper: bool) -> [f64; 3] {
        let zc = if upper {
            self.airfoil.upper_z(xc)
        } else {
            self.airfoil.lower_z(xc)
        };
        self.surface_point(xc, y, zc)
    }

    /// Maps section coordinates (chord fraction `xc`, height `zc` in chords) at span
    /// station `y` to the wing frame: x = x_LE(y) + xc c(y), z = z_LE(y) + zc c(y).
    pub fn surface_point(&self, xc: f64, y: f64, zc: f64) -> [f64; 3] {
        let c = self.planform.chord(y);
        [
            self.planform.x_le(y) + xc * c,
            y,
            self.planform.z_le(y) + zc * c,
        ]
    }

    /// The `nc` x `ns` vortex-lattice grid on the mean camber surface (docs/design.md section 4).
    pub fn lattice(&self, nc: usize, ns: usize) -> Result<Lattice, GeometryError> {
        Lattice::new(self, nc, ns)
    }
}
