//! fmu-beam: a box-beam structural unit of gust-uq with the structural interface of the
//! shell unit `gust_struct` (same inputs, outputs and parameters; docs/design.md sections 3, 4 and
//! 6), so that a system file swaps one for the other by changing the FMU source of its
//! structural component. It depends on the interface (`struct_interface`), not on the shell.
//!
//! The wing box of `struct_interface::WingBoxConfig` on the shared `wing::Wing` is reduced
//! to its thin-walled section properties ([`section`]), carried by Timoshenko space-frame
//! elements ([`element`]) along the shear-centre axis from the clamped root to the tip
//! ([`beam`]), loaded through a statically equivalent map of the aerodynamic load points
//! ([`loadmap`]), solved statically and by the interface's Newmark average acceleration with
//! sparse Cholesky factorisations made once (`struct_interface::{cholesky, newmark}`; the
//! dense matrices and the natural modes in [`dynamics`]); [`model`] defines the outputs
//! exactly as the shell unit does, and [`fmi`] (feature `fmi`) is the FMI 2.0 Co-Simulation
//! adapter (`modelIdentifier` `gust_beam`), whose binary is the one-line crate
//! `fmu-beam/fmu`.

#![warn(missing_docs)]

pub mod beam;
pub mod dynamics;
pub mod element;
pub mod error;
#[cfg(feature = "fmi")]
pub mod fmi;
pub mod loadmap;
pub mod model;
pub mod section;

pub use beam::{Beam, BoxBeam};
pub use error::{BeamError, BeamFailure};
pub use model::{BeamConfig, BeamModel, BeamState, DEFAULT_ELEMENTS};
pub use section::{box_section, BoxSection, CellProperties};
