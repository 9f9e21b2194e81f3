//! Errors of the box-beam unit, each with the parameter, variable or time concerned: the
//! variants every structural unit has (`struct_interface::ModelError`) and the beam's own
//! ([`BeamFailure`]).

use struct_interface::ModelError;
use thiserror::Error;

/// The failures of the beam model beside those every structural unit has.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BeamFailure {
    /// The wing-box section at a span station cannot carry load (degenerate wall contour).
    #[error("section at y = {y} m is degenerate: {why}")]
    Section {
        /// Span station \[m\].
        y: f64,
        /// What is wrong.
        why: &'static str,
    },
    /// A matrix that must be symmetric positive definite is not.
    #[error("the {what} matrix is not positive definite (the structure is unsupported or a property is zero)")]
    NotPositiveDefinite {
        /// Which matrix: `stiffness K_ff`, `effective stiffness K_eff`, `mass M_ff`.
        what: &'static str,
    },
    /// The symmetric eigensolver did not converge.
    #[error("the eigensolver did not converge on the beam's {n} x {n} problem")]
    Eigen {
        /// Order n of the eigenproblem: the number of free dofs.
        n: usize,
    },
    /// A load point cannot be attached to the beam.
    #[error("load point {index} at y = {y} m lies outside the beam span [0, {span}] m")]
    LoadPointOutside {
        /// Load point index `i * ns + j`.
        index: usize,
        /// Its span station \[m\].
        y: f64,
        /// The semi-span \[m\].
        span: f64,
    },
}

/// Why the beam model refused a configuration, a load or a call.
pub type BeamError = ModelError<BeamFailure>;

impl From<BeamFailure> for BeamError {
    fn from(e: BeamFailure) -> Self {
        ModelError::Unit(e)
    }
}
