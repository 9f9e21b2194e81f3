//! Typed errors shared by the structural units: the sparse solvers and assembly
//! ([`StructError`], with [`ElementError`] for one element), the wing-box layout
//! ([`WingBoxError`]) and the model behind an FMU ([`ModelError`]), each naming the parameter,
//! variable, matrix or time concerned.

use thiserror::Error;
use wing::GeometryError;

/// Errors raised while building one finite element (the shell unit's MITC4 quadrilateral:
/// its section, its corner coordinates, its Jacobian at a natural point).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ElementError {
    /// A section property is non-physical (thickness ≤ 0, E ≤ 0, ν outside (−1, ½), ρ < 0, NaN).
    #[error("invalid section: {what} = {value}")]
    InvalidSection {
        /// Name of the offending property.
        what: &'static str,
        /// The refused value, in SI (thickness \[m\], E \[Pa\], ν [-], ρ [kg/m³]).
        value: f64,
    },
    /// A node coordinate is NaN or infinite.
    #[error("non-finite coordinate at element node {node}: {coord:?}")]
    NonFiniteCoordinate {
        /// Local node index 0..4.
        node: usize,
        /// The coordinate \[m\].
        coord: [f64; 3],
    },
    /// The quadrilateral is degenerate, inverted or too warped (Jacobian ≤ 0 somewhere).
    #[error(
        "degenerate element geometry: Jacobian determinant {det_j:e} at natural point ({r}, {s})"
    )]
    DegenerateGeometry {
        /// Natural coordinate r of the failing point.
        r: f64,
        /// Natural coordinate s of the failing point.
        s: f64,
        /// Determinant found \[m³\].
        det_j: f64,
    },
}

/// Errors of assembly, constraints and the solvers.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StructError {
    /// An element could not be built.
    #[error("element {cell}: {source}")]
    Element {
        /// Cell index in the mesh.
        cell: usize,
        /// What went wrong.
        #[source]
        source: ElementError,
    },
    /// The mesh is inconsistent (node or section index out of range, length mismatch).
    #[error("invalid mesh: {0}")]
    InvalidMesh(String),
    /// A dof index is out of range.
    #[error("dof {dof} out of range (model has {n_dof} dofs) in {context}")]
    DofOutOfRange {
        /// The dof index given, in the model numbering `6 node + d`.
        dof: usize,
        /// Number of dofs of the model.
        n_dof: usize,
        /// Where it was given.
        context: &'static str,
    },
    /// A vector or matrix has the wrong size.
    #[error("{what}: expected length {expected}, got {got}")]
    DimensionMismatch {
        /// The argument and the call it was passed to, e.g. `"Newmark::new matrices vs DofMap"`.
        what: &'static str,
        /// The length the call needs (a dof or load-point count).
        expected: usize,
        /// The length the argument has.
        got: usize,
    },
    /// A non-finite number (NaN or ±∞) in an input vector.
    #[error("{what}: non-finite value {value} at index {index}")]
    NonFinite {
        /// The argument and the call it was passed to, e.g. `"StaticSolver::solve_in_place loads"`.
        what: &'static str,
        /// Index of the first non-finite entry in that vector.
        index: usize,
        /// The non-finite entry itself (NaN, +∞ or −∞).
        value: f64,
    },
    /// The matrix to factorise is singular or not positive definite: usually a mechanism
    /// (missing supports, unconnected dofs) or, for a shifted eigen problem, a shift above
    /// the lowest eigenvalue.
    #[error("{matrix} is singular or indefinite (mechanism or missing supports): pivot {pivot} (free dof index {free_dof}, model dof {model_dof}) has relative size {ratio:e}")]
    Singular {
        /// Which matrix (e.g. "stiffness K_ff", "Newmark K_eff").
        matrix: &'static str,
        /// Elimination step at which the pivot failed.
        pivot: usize,
        /// Index of the failing pivot in the free (reduced) numbering.
        free_dof: usize,
        /// The same dof in the model numbering `6 node + d` (node = model_dof / 6).
        model_dof: usize,
        /// Pivot divided by the matrix diagonal entry (≤ 0 for indefinite).
        ratio: f64,
    },
    /// A scalar parameter is non-physical (time step ≤ 0, negative damping, ...).
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter as the solver calls it, e.g. `dt` or `rayleigh alpha`.
        name: &'static str,
        /// The refused value, in SI (\[s\] for `dt`).
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The eigen solver did not converge.
    #[error("eigen solver: {0}")]
    EigenNotConverged(String),
    /// An error reported by the sparse linear-algebra library.
    #[error("sparse linear algebra ({context}): {message}")]
    Sparse {
        /// The operation that failed, e.g. `"assembling K"` or `"K - shift*M"`.
        context: &'static str,
        /// The library's message.
        message: String,
    },
}

/// A wing-box parameter that cannot describe a structure.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum WingBoxError {
    /// A physical or mesh parameter is out of range; `name` is its FMI-style name.
    #[error("wing-box parameter `{name}` = {value} is not physical: {why}")]
    Parameter {
        /// FMI-style parameter name.
        name: &'static str,
        /// The refused value, in the parameter's SI unit (a count for `box.ribs` and `mesh.*`).
        value: f64,
        /// What the value must satisfy, e.g. `"must be in (-1, 0.5)"`.
        why: &'static str,
    },
    /// The wing geometry itself is invalid.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

/// Why a structural model refused a configuration, a load or a call, with the parameter,
/// variable or time concerned. The variants are those every structural unit has; `E` holds
/// the failures of one unit's own model (its mesh, load map, output files...), so that each
/// unit names its error `ModelError<ItsFailure>`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError<E> {
    /// A model parameter is out of range; `name` is the setting's name in the unit's
    /// configuration (e.g. `dt`, `rayleigh_alpha`, `beam.elements`).
    #[error("structural parameter `{name}` = {value} is not allowed: {why}")]
    Parameter {
        /// Name of the setting.
        name: &'static str,
        /// The refused value, in the setting's SI unit; a count (`modes`, `tangent_channels`)
        /// as a number.
        value: f64,
        /// What the value must satisfy, e.g. `"must be finite and > 0 s"`.
        why: &'static str,
    },
    /// A wing-box parameter (`box.*`, `material.*`, `mesh.*`) is out of range.
    #[error(transparent)]
    WingBox(#[from] WingBoxError),
    /// The wing geometry (`wing.*`) is invalid.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// Assembly or a solver (a factorisation, names the matrix and the dof) failed.
    #[error(transparent)]
    Solver(#[from] StructError),
    /// A load array has the wrong length.
    #[error("{what}: {got} values given, the load grid has {expected} panels")]
    LoadLength {
        /// Which array (e.g. `Fz`, `tangent 2 of Fx`).
        what: String,
        /// Panel count nc ns.
        expected: usize,
        /// The number of values in the array given.
        got: usize,
    },
    /// The number of tangent load sets differs from the configured tangent channels.
    #[error("{got} tangent load sets given, the model has {expected} tangent channels")]
    TangentCount {
        /// The configured `tangent_channels`.
        expected: usize,
        /// Number of tangent load sets given.
        got: usize,
    },
    /// A load is NaN or infinite.
    #[error("load {variable} = {value} at t = {time} s is not finite")]
    NonFiniteLoad {
        /// FMI name of the load, e.g. `Fz[3,12]` or `tangent 1 of Fz[3,12]`.
        variable: String,
        /// The non-finite value (NaN, +∞ or −∞) of that load or tangent load.
        value: f64,
        /// Time of the load \[s\].
        time: f64,
    },
    /// `step` was called before `initialize`.
    #[error("step called before initialize")]
    NotInitialized,
    /// A saved state that does not fit this model (built with another configuration).
    #[error("the saved state does not fit this model: {why}")]
    State {
        /// What differs, e.g. `displacements have 120 values, the model 96`.
        why: String,
    },
    /// A failure of the unit's own model.
    #[error(transparent)]
    Unit(E),
}
