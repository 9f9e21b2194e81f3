//! Post-processing of recorded co-simulation histories (docs/design.md section 7): the
//! reductions that turn a history into a quantity of interest ([`reduction`]), the QoIs and
//! figures a system file names in its `org.gust-uq.master` annotation ([`outputs`]), and,
//! with the `figures` feature, the figures themselves ([`figure`]).
//!
//! The crate knows nothing of FMI or of how the histories were computed: the master's CLI,
//! the UQ layer's co-simulation model and the coupled case's in-process path all call it.
//!
//! Names: the folder and the library are `post`; the package is `cosim-post`, a name that
//! says what is post-processed, as a package name on its own must (`post` alone says
//! nothing outside this workspace).

#![warn(missing_docs)]

#[cfg(feature = "figures")]
pub mod figure;
pub mod outputs;
pub mod reduction;

pub use outputs::{FigureDef, Outputs, OutputsError, QoiDef};
pub use reduction::{Reduction, KS_RHO};
