//! The gust response kernel: the convected-frame vortex lattice as one convolution per output
//! (docs/design.md section 5, "Response kernel").
//!
//! # Why a kernel is exact
//! In the convected frame ([`crate::AeroConfig::row_length`]) the wake rows have a fixed
//! length Δ and the internal step is Δ/V_inf, so the lattice, the wake blocks and the bound
//! system depend on the geometry, α, Δ and the scheme only. The marching scheme in deviation
//! form (`solver` module docs),
//!
//! A' δΓ(n) = −n_z ∘ w(n) − Σ_(k<W) C̃_k P δΓ(n−1−k),
//!
//! is then linear and shift-invariant in the step index with one input: every collocation
//! point sees a weighted sum of delayed samples of the root gust signal
//! s(n) = w_g(x_LE,root, t_n) ([`crate::gust::ConvectedSampling`]). Its circulation response
//! to any gust is therefore a convolution with the response K_Γ to one unit sample,
//!
//! δΓ(n) = Σ_(i = lo..J) K_Γ(i) s(n − i)   (lo = −1: the sampling reads one step ahead),
//!
//! and on a grid through any output time t the samples are s(n − i) = W(σ − iΔ), with
//! σ = V_inf (t − T0) the distance the gust front has travelled past the root leading edge and
//! W(x) = a Vp (1 − cos(2π x / l_g)) on 0 < x < l_g. The grid's phase does not matter: the
//! run starts in the steady state, so a run on the grid through t is the same run whatever
//! grid the other output times lie on. Outputs at times that are whole steps apart are
//! exactly those of the time-marching solver on that grid (tested to 1e-12).
//!
//! # Loads
//! With Γ = V γ̂₀ + δΓ (γ̂₀ the steady circulation per unit V_inf), Q = V d + w e_z and
//! ∂Γ/∂t = V ∂δΓ/∂s (s = V t), the pressure jump of K&P eq. 13.37 splits into
//!
//! Δp = ρ [ V² p̂₀ + V p̂(δΓ) + V w ĥ(γ̂₀) + w ĥ(δΓ) ],
//!
//! p̂(Γ) = (d·τ_c) D_c Γ + (d·τ_s) D_s Γ + rate(Γ)/Δ, ĥ(Γ) = τ_c,z D_c Γ + τ_s,z D_s Γ,
//!
//! D_c, D_s the chordwise and spanwise differences of `loads`, rate the backward or BDF2
//! difference in steps. Every load is a fixed direction times s_q Δp ΔS, s_q = (V_q/V)².
//! The linear part is precomputed as output kernels on the load grid (3 forces per cell,
//! lift, root bending moment): L(t) = Σ_i K(i) W(σ − iΔ), which a run evaluates from
//! prefix sums of K(i)·{1, cos, sin}(2π iΔ/l_g) in O(outputs) per output time
//! ([`response`]). The last term, quadratic in the gust, is a panel kernel K_H convolved
//! directly while the gust is on the wing.
//!
//! # Building it
//! [`GustKernel::build`] computes K_Γ without ever forming the N x ns·W wake blocks: the
//! trailing-edge row obeys the ns-channel recursion δγ(n) = P A'⁻¹ u(n) − Σ_k D_k δγ(n−1−k),
//! D_k = P A'⁻¹ C̃_k (ns x ns), marched in blocks of steps; the wake sums Σ_k C̃_k δγ(n−1−k)
//! at every collocation point then follow for all steps at once by FFT convolution; one LU
//! solve with all steps as right-hand sides gives δΓ. [`GustKernel::build_by_marching`] is
//! the plain recursion on the stored blocks, the reference it is tested against.

mod build;
pub mod response;

pub use response::KernelSolver;

use crate::config::{AeroConfig, Scheme};
use crate::AeroError;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// The code version of the kernel's cache entries (this crate's build script).
pub const SOURCE_VERSION: &str = env!("GUST_AERO_SOURCE_VERSION");

/// Kernels kept in memory by the process (least recently used dropped first).
pub const MEMORY_CAPACITY: usize = 4;

type Memory = Mutex<(HashMap<Vec<u64>, (Arc<GustKernel>, u64)>, u64)>;
static MEMORY: OnceLock<Memory> = OnceLock::new();

/// The kernel of `spec`: from the process's memory (second value `None`), else from the disk
/// cache `disk`, else built and stored there (the [`unit_cache::Outcome`] says which). Building
/// holds the memory's lock, so the threads of one process build a kernel once; the disk
/// cache's lock does the same for processes.
pub fn shared(
    spec: &KernelSpec,
    disk: &unit_cache::Cache,
) -> Result<(Arc<GustKernel>, Option<unit_cache::Outcome>), AeroError> {
    spec.validate()?;
    let key = spec.fingerprint();
    let memory = MEMORY.get_or_init(|| Mutex::new((HashMap::new(), 0)));
    let mut guard = memory.lock().unwrap_or_else(|e| e.into_inner());
    let (map, clock) = &mut *guard;
    *clock += 1;
    if let Some((k, used)) = map.get_mut(&key) {
        *used = *clock;
        return Ok((k.clone(), None));
    }
    let file_key = unit_cache::Key::new("gust-kernel", SOURCE_VERSION, &key);
    let (kernel, outcome) = disk.get_or_build(&file_key, || GustKernel::build(spec))?;
    if kernel.key != key {
        return Err(AeroError::State {
            why: "the cached response kernel was built for another configuration".into(),
        });
    }
    let kernel = Arc::new(kernel);
    if map.len() >= MEMORY_CAPACITY {
        if let Some(old) = map
            .iter()
            .min_by_key(|(_, (_, u))| *u)
            .map(|(k, _)| k.clone())
        {
            map.remove(&old);
        }
    }
    map.insert(key, (kernel.clone(), *clock));
    Ok((kernel, Some(outcome)))
}

/// Drops the kernels kept in memory (runs holding one keep theirs).
pub fn clear_memory() {
    if let Some(m) = MEMORY.get() {
        m.lock().unwrap_or_else(|e| e.into_inner()).0.clear();
    }
}

/// What a kernel depends on: lattice, stream direction, row length, wake rows, scheme,
/// kernel length and the load grid its outputs are summed onto. Not V_inf, ρ, V_q or the
/// gust.
#[derive(Debug, Clone, PartialEq)]
pub struct KernelSpec {
    /// Wing geometry.
    pub wing: wing::Wing,
    /// Chordwise panels of the lattice.
    pub nc: usize,
    /// Spanwise panels of the lattice.
    pub ns: usize,
    /// Angle of attack α \[deg\].
    pub alpha_deg: f64,
    /// Wake row length Δ \[m\].
    pub row_length: f64,
    /// Wake rows W.
    pub wake_rows: usize,
    /// The numerical scheme.
    pub scheme: Scheme,
    /// Steps of the response kept after the first delay (the kernel covers gust travel up
    /// to about `length` · Δ past the root leading edge).
    pub length: usize,
    /// The load grid (chordwise, spanwise cells); each must divide the lattice's count.
    pub grid: (usize, usize),
}

/// Largest number of lattice panels times kernel steps accepted (the kernel's panel part
/// holds that many values; 4e8 values = 3.2 GB).
pub const MAX_KERNEL_VALUES: usize = 400_000_000;

impl KernelSpec {
    /// The kernel of `cfg` (which must use the convected frame) on the load grid `grid`,
    /// `cfg.wake_rows` steps long.
    pub fn of(cfg: &AeroConfig, grid: (usize, usize)) -> Result<Self, AeroError> {
        let row_length = cfg.row_length.ok_or(AeroError::Parameter {
            name: "wake_row_length",
            value: 0.0,
            why: "the kernel solver needs the convected frame: give the wake row length in m",
        })?;
        if cfg.gust.penetration != crate::GustPenetration::Convected {
            return Err(AeroError::Parameter {
                name: "gust_penetration",
                value: 1.0,
                why: "the kernel solver convolves one convected gust signal: use 'convected' (or solver=marching for 'uniform')",
            });
        }
        let spec = KernelSpec {
            wing: cfg.wing.clone(),
            nc: cfg.nc,
            ns: cfg.ns,
            alpha_deg: cfg.alpha_deg,
            row_length,
            wake_rows: cfg.wake_rows,
            scheme: cfg.scheme,
            length: cfg.wake_rows,
            grid,
        };
        spec.validate()?;
        Ok(spec)
    }

    /// Refuses sizes the kernel cannot be built for, naming the parameter.
    pub fn validate(&self) -> Result<(), AeroError> {
        let bad = |name: &'static str, value: f64, why: &'static str| {
            Err(AeroError::Parameter { name, value, why })
        };
        if !(self.row_length.is_finite() && self.row_length > 0.0) {
            return bad(
                "wake_row_length",
                self.row_length,
                "must be finite and > 0 m",
            );
        }
        let (gc, gs) = self.grid;
        if gc == 0 || gs == 0 || !self.nc.is_multiple_of(gc) || !self.ns.is_multiple_of(gs) {
            return bad(
                "lattice.refine",
                self.nc as f64,
                "the lattice must refine the load grid by whole factors",
            );
        }
        if self.wake_rows == 0 || self.length == 0 {
            return bad("wake_rows", self.wake_rows as f64, "must be at least 1");
        }
        let n = self.nc.saturating_mul(self.ns);
        if n.saturating_mul(self.length) > MAX_KERNEL_VALUES {
            return bad(
                "wake_rows",
                self.length as f64,
                "the response kernel would be too large (panels x wake_rows > 4e8)",
            );
        }
        self.wing.validate()?;
        Ok(())
    }

    /// Every number the kernel depends on, as bits (for a content-addressed cache key).
    pub fn fingerprint(&self) -> Vec<u64> {
        let mut k = self.wing.fingerprint();
        k.extend([self.alpha_deg, self.row_length].map(f64::to_bits));
        k.extend(
            [
                self.nc,
                self.ns,
                self.wake_rows,
                self.length,
                self.grid.0,
                self.grid.1,
            ]
            .map(|v| v as u64),
        );
        k.extend([
            self.scheme.shedding as u64,
            self.scheme.rate as u64,
            self.scheme.normals as u64,
        ]);
        k
    }
}

/// Where a lattice panel's force goes among the kernel's outputs: its load-grid cell, its
/// normal, and its weights in the lift and the root bending moment (per unit force).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct PanelOut {
    /// Cell of the load grid, i·ns_grid + j.
    pub cell: usize,
    /// Unit normal n \[-\].
    pub normal: [f64; 3],
    /// Lift per unit force magnitude, n_z cos α − n_x sin α \[-\].
    pub lift: f64,
    /// Root bending moment per unit force magnitude, y n_z − z n_y at the load point \[m\].
    pub moment: f64,
}

/// The precomputed response of one lattice to the root gust signal, per unit ρ (and V_inf
/// as the module docs say), on a load grid. Output rows: F_x of every cell, then F_y, then
/// F_z (cell i·ns + j), then the lift, then the root bending moment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GustKernel {
    /// Lattice panels N.
    pub(crate) n: usize,
    /// Load-grid cells (chordwise, spanwise).
    pub(crate) grid: (usize, usize),
    /// Wake row length Δ \[m\].
    pub(crate) delta: f64,
    /// First delay lo (−1 or less) and the number of delays kept.
    pub(crate) lo: i64,
    pub(crate) len: usize,
    /// Output rows R = 3 cells + 2.
    pub(crate) rows: usize,
    /// Linear output kernel, `len` x R row-major: ΔS p̂(K_Γ(i)) summed per output \[N s/m³\].
    pub(crate) lin: Vec<f64>,
    /// Steady outputs per unit ρ V², R values: ΔS p̂₀ summed per output \[m²\].
    pub(crate) steady: Vec<f64>,
    /// Quadratic-term panel kernel, `len` x N row-major: ΔS ĥ(K_Γ(i)) \[m s\].
    pub(crate) quad: Vec<f64>,
    /// Steady part of the gust-velocity term per panel per unit V: ΔS ĥ(γ̂₀) \[m²\].
    pub(crate) h0: Vec<f64>,
    /// Output directions of every panel.
    pub(crate) panels: Vec<PanelOut>,
    /// Sampling stencil of every panel: first delay and four weights.
    pub(crate) stencil: Vec<(i64, [f64; 4])>,
    /// Steady circulation per unit V_inf, γ̂₀ \[m\].
    pub(crate) gamma0: Vec<f64>,
    /// Half-wing area \[m²\] (reference of CL).
    pub(crate) half_area: f64,
    /// x of the root leading edge \[m\].
    pub(crate) x_le_root: f64,
    /// The fingerprint of the spec it was built for ([`KernelSpec::fingerprint`]).
    pub(crate) key: Vec<u64>,
}

impl GustKernel {
    /// Builds the kernel of `spec` (module docs, "Building it").
    pub fn build(spec: &KernelSpec) -> Result<Self, AeroError> {
        spec.validate()?;
        build::fast(spec)
    }

    /// Builds the kernel by marching the recursion on the stored wake blocks (the reference
    /// of [`GustKernel::build`]; memory N·ns·W values).
    pub fn build_by_marching(spec: &KernelSpec) -> Result<Self, AeroError> {
        spec.validate()?;
        build::marching(spec)
    }

    /// The first delay and one past the last one the kernel holds.
    pub fn delays(&self) -> (i64, i64) {
        (self.lo, self.lo + self.len as i64)
    }

    /// Wake row length Δ \[m\].
    pub fn row_length(&self) -> f64 {
        self.delta
    }

    /// Steady circulation per unit V_inf, γ̂₀ \[m\] (index i·ns + j).
    pub fn steady_circulation(&self) -> &[f64] {
        &self.gamma0
    }

    /// The linear output kernel, steps x output rows, row-major (type docs) \[N s/m³ per
    /// unit ρ V_inf\].
    pub fn linear_kernel(&self) -> &[f64] {
        &self.lin
    }

    /// The quadratic term's panel kernel, steps x panels, row-major \[m s\].
    pub fn quadratic_kernel(&self) -> &[f64] {
        &self.quad
    }

    /// Bytes of the kernel's arrays (what the cache stores).
    pub fn size_bytes(&self) -> usize {
        8 * (self.lin.len() + self.steady.len() + self.quad.len() + self.h0.len())
    }
}
