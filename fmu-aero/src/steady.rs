//! The steady vortex lattice with a steady wake of finite length (docs/design.md section 5,
//! quasi-steady aerodynamics; Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., section 12.3).
//!
//! Every one of the W wake rows carries the trailing-edge circulation γ = P Γ, so the
//! zero-normal-flow condition at the collocation points for an onset velocity Q_p reads
//!
//! (A + S P) Γ = −Q_p·n_p,   S = Σ_k C_k,
//!
//! with A the bound influence matrix and C_k the wake blocks (`wake`). This is the system
//! of the time-marching solver's steady start; here it is factorised once and solved for any
//! number of onset flows.

use crate::geometry::VortexLattice;
use crate::influence::bound_influence;
use crate::wake::FrozenWake;
use crate::AeroError;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Mat, MatMut};

/// A + S P \[1\]: the bound influence matrix `a` of `lat` with the steady wake's summed
/// influence `wake.total` added to the trailing-edge columns (every wake row carries the
/// trailing-edge circulation; module docs). The time-marching solver's steady start and
/// [`SteadySystem`] both solve it.
pub(crate) fn with_steady_wake(
    mut a: Mat<f64>,
    wake: &FrozenWake,
    lat: &VortexLattice,
) -> Mat<f64> {
    let (n, ns) = (lat.panel_count(), lat.ns);
    let te0 = (lat.nc - 1) * ns;
    for p in 0..n {
        for j in 0..ns {
            a[(p, te0 + j)] += wake.total[(p, j)];
        }
    }
    a
}

/// The factorised steady system of one lattice and its steady wake.
pub struct SteadySystem {
    lat: VortexLattice,
    lu: PartialPivLu<f64>,
}

impl SteadySystem {
    /// Assembles A + S P from the lattice and the wake's summed influence `wake.total`
    /// (N x ns) and factorises it (dense LU with partial pivoting).
    pub fn new(lat: VortexLattice, wake: &FrozenWake) -> Result<Self, AeroError> {
        let n = lat.panel_count();
        // The same assembly as the time-marching solver's steady start (bit for bit).
        let lu = with_steady_wake(bound_influence(&lat), wake, &lat).partial_piv_lu();
        let mut probe = Mat::<f64>::from_fn(n, 1, |p, _| 1.0 + p as f64);
        lu.solve_in_place(probe.as_mut());
        if !(0..n).all(|p| probe[(p, 0)].is_finite()) {
            return Err(AeroError::Singular {
                what: "steady vortex-lattice system",
            });
        }
        Ok(SteadySystem { lat, lu })
    }

    /// The lattice of the system.
    pub fn lattice(&self) -> &VortexLattice {
        &self.lat
    }

    /// Solves (A + S P) Γ = b in place: `rhs` holds b = −Q_p·n_p [m/s] on entry and the ring
    /// circulations Γ [m²/s] (index `i * ns + j`) on return; several right sides may be given
    /// side by side (column-major, N values each).
    pub fn solve_in_place(&self, rhs: &mut [f64]) {
        let n = self.lat.panel_count();
        let cols = rhs.len() / n;
        self.lu
            .solve_in_place(MatMut::from_column_major_slice_mut(rhs, n, cols));
    }
}
