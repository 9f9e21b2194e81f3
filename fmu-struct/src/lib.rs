//! fmu-struct: the structural unit of gust-uq.
//!
//! A Reissner-Mindlin shell model of the wing box: MITC4 elements ([`element`]), sparse
//! assembly and constraints ([`assembly`]), shift-invert Lanczos modes ([`eigen`]) and the
//! modal solver with static correction ([`modal`]), on the mesh contract of [`mesh`] (dofs
//! `6 node + d`, d = u_x, u_y, u_z, θ_x, θ_y, θ_z). The static solver, the sparse Cholesky
//! factorisation and Newmark average-acceleration dynamics are those of the structural
//! interface (`struct_interface::{cholesky, newmark}`), shared with the beam unit, and so are
//! the loads, outputs, wing-box layout and errors the model speaks.
//! See docs/design.md section 6.

pub mod assembly;
pub mod eigen;
pub mod element;
pub mod mesh;

// The wing box: mesher, load mapping, the model the FMU wraps, VTK output.
pub mod contour;
pub mod loadmap;
pub mod modal;
pub mod model;
pub mod pressure;
pub mod vtk;
pub mod wingbox;

pub use assembly::{assemble, Assembled, AssemblyOptions, DofMap};
pub use eigen::{lowest_modes, Modes};
pub use mesh::{Material, Mesh, Section};
pub use struct_interface::{
    ElementError, Newmark, NewmarkState, SparseCholesky, StaticSolver, StructError,
};

/// The FMI 2.0 Co-Simulation adapter (its `fmi2` symbols are exported by the cdylib crate
/// `fmu-struct/fmu`), with the feature `fmi`.
#[cfg(feature = "fmi")]
pub mod fmi;
