//! struct-interface: the contract every structural unit of gust-uq provides, and the pieces
//! the units share (docs/design.md sections 3, 4 and 6).
//!
//! - The interface itself: the load grid, its gathering and the load vectors a model keeps
//!   ([`loads`]), the outputs ([`outputs`]), the wing-box layout both units take and the
//!   settings every unit has, with their checks ([`config`], [`unit_config!`]), the typed
//!   errors ([`error`]) and the contract of a model ([`model::StructuralModel`]).
//! - The solvers both units integrate with: dense element-matrix products ([`dense`]),
//!   sparse matrices and the constraint map ([`sparse`]), the sparse Cholesky factorisation
//!   and the static solver ([`cholesky`]) and Newmark average-acceleration time integration
//!   of M ü + C u̇ + K u = f ([`newmark`]).
//! - With the feature `fmi`, the FMI face (`fmi`): the variable table of the interface, the
//!   shared parameter declarations and the generic FMU body `fmi::Running`, which with a
//!   unit's `fmi::StructuralUnit` is that unit's FMU. Without the feature the crate builds
//!   without the export layer, as `wing` does.
//!
//! The units: `fmu-struct` (MITC4 shell wing box, `gust_struct`) and `fmu-beam` (Timoshenko
//! box beam, `gust_beam`); each depends on this crate and not on the other.

#![warn(missing_docs)]

pub mod aggregate;
pub mod cholesky;
pub mod config;
pub mod dense;
pub mod error;
#[cfg(feature = "fmi")]
pub mod fmi;
pub mod loads;
pub mod model;
pub mod newmark;
pub mod outputs;
pub mod sparse;

pub use aggregate::ks_of_magnitudes;
pub use cholesky::{SparseCholesky, StaticSolver, PIVOT_TOLERANCE};
pub use config::{
    check_ks_rho, check_settings, LoadInterpolation, Material, Settings, Start, Substeps,
    WingBoxConfig, MAX_CELLS, MAX_SUBSTEPS, MAX_TANGENT_CHANNELS,
};
pub use dense::add_congruence;
pub use error::{ElementError, ModelError, StructError, WingBoxError};
pub use loads::{LoadVectors, PanelLoads};
pub use model::{
    same_length, same_load_shape, same_newmark_shape, same_output_shape, StructuralModel,
};
pub use newmark::{Newmark, NewmarkState};
pub use outputs::{ScalarTangents, StructOutputs};
pub use sparse::{sparse_matvec, sparse_quadratic, Assembled, DofMap};
