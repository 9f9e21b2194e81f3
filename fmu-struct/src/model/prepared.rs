//! The prepared structure (mesh, assembly, factorisations, modes, load map, output rows)
//! and the process-wide cache that shares it between models of the same structure.

use super::energy::EnergyForms;
use super::gravity::ModalConstant;
use super::{LoadPath, ModelError, SolverKind, StructConfig};
use crate::assembly::{assemble, AssemblyOptions};
use crate::loadmap::LoadMap;
use crate::modal::{ModalBasis, ModalNewmark};
use crate::pressure::skin_pressure;
use crate::wingbox::WingBox;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use struct_interface::Newmark;
use struct_interface::StructError;
use struct_interface::{sparse_matvec, sparse_quadratic, Assembled, DofMap};
use struct_interface::{SparseCholesky, StaticSolver};

/// The time integrator of a prepared structure.
#[derive(Debug)]
#[allow(clippy::large_enum_variant)] // one per prepared structure, behind an Arc
pub enum Integrator {
    /// Full model: Newmark with K_eff factorised once.
    Full(Newmark),
    /// Modal model with static correction.
    Modal {
        /// Modes and load-point projections.
        basis: ModalBasis,
        /// Modal Newmark.
        integrator: ModalNewmark,
        /// Root bending moment M_x = rbm_q·q + rbm_v·q̇ + rbm_a·q̈ + rbm_f·F ([`RootMoment`]
        /// projected: u = Φq + RGF, v = Φq̇, a = Φq̈): coefficients of q, −(Kρ)ᵀΦ [N·m/(√kg·m)].
        rbm_q: Vec<f64>,
        /// Coefficients of q̇, −(α Mρ + β Kρ)ᵀΦ.
        rbm_v: Vec<f64>,
        /// Coefficients of q̈, −(Mρ)ᵀΦ.
        rbm_a: Vec<f64>,
        /// Coefficients of the load resultants r = C F \[m\]: G_Rᵀρ (loads taken directly by
        /// the supports) − G_Rᵀ R Kρ.
        rbm_f: Vec<f64>,
        /// The gravity load projected onto the modes, if gravity is on.
        constant: Option<ModalConstant>,
    },
}

/// Root bending moment as linear rows: M_x = f_row·f − k_row·u − m_row·a − (α m_row + β k_row)·v,
/// with k_row = Kρ, m_row = Mρ restricted to the free dofs and f_row = ρ on the clamped dofs.
#[derive(Debug, Clone)]
pub struct RootMoment {
    /// (dof, (Kρ)_dof) on free dofs \[N\].
    pub k_row: Vec<(usize, f64)>,
    /// (dof, (Mρ)_dof) on free dofs [kg·m].
    pub m_row: Vec<(usize, f64)>,
    /// (dof, ρ_dof) on clamped dofs \[m\].
    pub f_row: Vec<(usize, f64)>,
}

/// Everything that depends only on the structure: built once, shared by `Arc`.
#[derive(Debug)]
pub struct Prepared {
    /// The shell mesh of the wing box with its root, tip-rib and station node sets.
    pub wing_box: WingBox,
    /// The load map G (RBE3 or the skin pressure, `load_path`).
    pub load_map: LoadMap,
    /// Load points \[m\] of the load grid, index `i * ns + j`.
    pub load_points: Vec<[f64; 3]>,
    /// K and M.
    pub assembled: Assembled,
    /// Clamped-root constraint map.
    pub dofs: DofMap,
    /// Factorised K_ff (static start, static correction).
    pub statics: StaticSolver,
    /// The time integrator: full Newmark on K_eff or the modal model, chosen by the `modes`
    /// parameter.
    pub integrator: Integrator,
    /// Root bending moment rows.
    pub root_moment: RootMoment,
    /// The energy quadratic forms.
    pub energy_forms: EnergyForms,
    /// Total structural mass 1ₓᵀ M 1ₓ \[kg\].
    pub mass: f64,
    /// The constant gravity load f_c \[N\] (full length), if gravity is on.
    pub gravity_load: Option<Vec<f64>>,
    /// M_ff factorisation for the consistent rest start, made on first use.
    mass_factor: OnceLock<Result<SparseCholesky, StructError>>,
    /// The modal model's full-displacement maps (`ks_displacement`), made on first use.
    reconstruction: OnceLock<Result<Arc<super::reconstruct::Maps>, StructError>>,
    /// Rayleigh (α, β).
    rayleigh: (f64, f64),
    /// Where the modal basis came from (the disk cache, built, rebuilt), for the log; `None`
    /// for the full model.
    pub basis_source: Option<unit_cache::Outcome>,
}

/// The code version of the modal-basis cache entries (this crate's build script).
pub const SOURCE_VERSION: &str = env!("GUST_STRUCT_SOURCE_VERSION");

static FACTORISATIONS: AtomicUsize = AtomicUsize::new(0);

/// Number of sparse factorisations (static, Newmark, eigen, mass) made by this module in
/// the process so far.
pub fn factorisation_count() -> usize {
    FACTORISATIONS.load(Ordering::SeqCst)
}

fn counted<T>(r: Result<T, StructError>) -> Result<T, StructError> {
    FACTORISATIONS.fetch_add(1, Ordering::SeqCst);
    r
}

/// Number of prepared structures kept by the cache (least recently used evicted first).
pub const CACHE_CAPACITY: usize = 4;

type Cache = Mutex<(HashMap<Vec<u64>, (Arc<Prepared>, u64)>, u64)>;
static CACHE: OnceLock<Cache> = OnceLock::new();

/// Drops every cached structure (models holding one keep theirs).
pub fn clear_cache() {
    if let Some(c) = CACHE.get() {
        c.lock().unwrap_or_else(|e| e.into_inner()).0.clear();
    }
}

/// The prepared structure of `cfg`, from the cache or built (and cached), its modal basis
/// from the disk cache the environment names ([`unit_cache::Cache::from_env`]). Building
/// holds the cache lock, so concurrent requests for one structure build it once.
pub fn prepare(cfg: &StructConfig) -> Result<Arc<Prepared>, ModelError> {
    prepare_with(cfg, &unit_cache::Cache::from_env())
}

/// [`prepare`] with the modal basis from `disk` (a process-wide cached structure is returned
/// as it is, whatever `disk` says).
pub fn prepare_with(
    cfg: &StructConfig,
    disk: &unit_cache::Cache,
) -> Result<Arc<Prepared>, ModelError> {
    cfg.validate()?;
    let key = cfg.key();
    let cache = CACHE.get_or_init(|| Mutex::new((HashMap::new(), 0)));
    let mut guard = cache.lock().unwrap_or_else(|e| e.into_inner());
    let (map, clock) = &mut *guard;
    *clock += 1;
    if let Some((p, used)) = map.get_mut(&key) {
        *used = *clock;
        return Ok(p.clone());
    }
    let p = Arc::new(Prepared::build(cfg, disk)?);
    if map.len() >= CACHE_CAPACITY {
        if let Some(old) = map
            .iter()
            .min_by_key(|(_, (_, u))| *u)
            .map(|(k, _)| k.clone())
        {
            map.remove(&old);
        }
    }
    map.insert(key, (p.clone(), *clock));
    Ok(p)
}

fn sparse_row(v: &[f64], keep: impl Fn(usize) -> bool) -> Vec<(usize, f64)> {
    v.iter()
        .enumerate()
        .filter(|&(d, x)| *x != 0.0 && keep(d))
        .map(|(d, &x)| (d, x))
        .collect()
}

fn row_dot(row: &[(usize, f64)], x: &[f64]) -> f64 {
    row.iter().map(|&(d, c)| c * x[d]).sum()
}

impl Prepared {
    fn build(cfg: &StructConfig, disk: &unit_cache::Cache) -> Result<Self, ModelError> {
        let wing_box = WingBox::build(&cfg.wing, &cfg.wing_box, cfg.contour)?;
        let lattice = cfg.wing.lattice(cfg.nc, cfg.ns)?;
        let load_map = match cfg.load_path {
            LoadPath::Rbe3 => LoadMap::rbe3(&wing_box, &lattice.load_points)?,
            LoadPath::SkinPressure { spill } => {
                skin_pressure(&wing_box, &cfg.wing, &lattice, spill)?
            }
        };
        let load_points = lattice.load_points;
        let mesh = &wing_box.mesh;
        let assembled = assemble(
            mesh,
            &AssemblyOptions {
                lumped_mass: cfg.lumped_mass,
            },
        )?;
        let n = mesh.dof_count();
        let dofs = DofMap::new(n, &wing_box.fixed_dofs())?;
        let statics = counted(StaticSolver::new(&assembled.k, &dofs))?;

        let mut ex = vec![0.0; n];
        (0..mesh.nodes.len()).for_each(|i| ex[6 * i] = 1.0);
        let mass = sparse_quadratic(&assembled.m, &ex, &ex);

        // ρ: rigid rotation about the x axis, on the clamped dofs only.
        let mut rho = vec![0.0; n];
        for &i in &wing_box.root_nodes {
            let x = mesh.nodes[i];
            rho[6 * i + 1] = -x[2];
            rho[6 * i + 2] = x[1];
            rho[6 * i + 3] = 1.0;
        }
        let free = |d: usize| dofs.free_index(d).is_some();
        let mut k_rho = vec![0.0; n];
        let mut m_rho = vec![0.0; n];
        sparse_matvec(&assembled.k, &rho, &mut k_rho);
        sparse_matvec(&assembled.m, &rho, &mut m_rho);
        let root_moment = RootMoment {
            k_row: sparse_row(&k_rho, free),
            m_row: sparse_row(&m_rho, free),
            f_row: sparse_row(&rho, |d| !free(d)),
        };
        let (alpha, beta) = (cfg.rayleigh_alpha, cfg.rayleigh_beta);
        // Newmark's own step: the communication step over the substeps.
        let substep = cfg.dt / cfg.substeps.count as f64;
        let gravity_load = if cfg.gravity.is_on() {
            Some(cfg.gravity.nodal_forces(&cfg.wing, &wing_box, &assembled)?)
        } else {
            None
        };
        let mut basis_source = None;
        let time_integrator = match cfg.solver {
            SolverKind::Full => Integrator::Full(counted(Newmark::new(
                &assembled, &dofs, substep, alpha, beta,
            ))?),
            SolverKind::Modal { modes } => {
                let m = modes.min(dofs.free_count());
                let mut tip = vec![0.0; n];
                let w = 1.0 / wing_box.tip_rib_nodes.len() as f64;
                wing_box
                    .tip_rib_nodes
                    .iter()
                    .for_each(|&i| tip[6 * i + 2] = w);
                let mut k_free = k_rho.clone();
                let mut m_free = m_rho.clone();
                for d in (0..n).filter(|&d| !free(d)) {
                    k_free[d] = 0.0;
                    m_free[d] = 0.0;
                }
                let key = unit_cache::Key::new("modal-basis", SOURCE_VERSION, &cfg.basis_key());
                let (basis, source) = disk.get_or_build(&key, || {
                    counted(ModalBasis::new(
                        &assembled,
                        &dofs,
                        &statics,
                        &load_map,
                        m,
                        &[tip.clone(), k_free.clone()],
                    ))
                })?;
                basis_source = Some(source);
                let constant = gravity_load
                    .as_ref()
                    .map(|f| ModalConstant::new(f, &basis, &statics, &tip, &rho, &k_free))
                    .transpose()?;
                let integrator = ModalNewmark::new(&basis.omega, substep, alpha, beta);
                let on_m: Vec<f64> = basis
                    .shapes
                    .iter()
                    .map(|phi| m_free.iter().zip(phi).map(|(a, b)| a * b).sum())
                    .collect();
                let (k_q, k_f) = &basis.functionals[1];
                let rbm_q = k_q.iter().map(|v| -v).collect();
                let rbm_a: Vec<f64> = on_m.iter().map(|v| -v).collect();
                let rbm_v = (0..m).map(|i| -(alpha * on_m[i] + beta * k_q[i])).collect();
                let mut rho_g = vec![0.0; basis.n_r];
                basis.space.gather(&rho, &mut rho_g);
                let rbm_f = rho_g.iter().zip(k_f).map(|(r, k)| r - k).collect();
                Integrator::Modal {
                    basis,
                    integrator,
                    rbm_q,
                    rbm_v,
                    rbm_a,
                    rbm_f,
                    constant,
                }
            }
        };
        let energy_forms = EnergyForms::new(&assembled);
        Ok(Prepared {
            wing_box,
            load_map,
            load_points,
            assembled,
            dofs,
            statics,
            integrator: time_integrator,
            root_moment,
            energy_forms,
            mass,
            gravity_load,
            mass_factor: OnceLock::new(),
            reconstruction: OnceLock::new(),
            rayleigh: (alpha, beta),
            basis_source,
        })
    }

    /// Root bending moment [N·m] of a full-model state (module docs).
    pub fn root_bending_moment(&self, u: &[f64], v: &[f64], a: &[f64], f: &[f64]) -> f64 {
        let r = &self.root_moment;
        let (alpha, beta) = self.rayleigh;
        let mut m = row_dot(&r.f_row, f) - row_dot(&r.k_row, u) - row_dot(&r.m_row, a);
        if alpha != 0.0 {
            m -= alpha * row_dot(&r.m_row, v);
        }
        if beta != 0.0 {
            m -= beta * row_dot(&r.k_row, v);
        }
        m
    }

    /// The modal model's maps from (q, r) to the full displacement (built on first use, then
    /// shared by every model of this structure); `None` for the full model.
    pub(super) fn reconstruction(
        &self,
    ) -> Option<Result<Arc<super::reconstruct::Maps>, StructError>> {
        let Integrator::Modal { basis, .. } = &self.integrator else {
            return None;
        };
        Some(
            self.reconstruction
                .get_or_init(|| {
                    super::reconstruct::Maps::new(
                        basis,
                        &self.statics,
                        self.gravity_load.as_deref(),
                    )
                    .map(Arc::new)
                })
                .clone(),
        )
    }

    /// a₀ = M⁻¹ f on the free dofs (factorises M_ff on first use).
    pub(super) fn rest_acceleration(&self, f: &[f64]) -> Result<Vec<f64>, StructError> {
        let chol = self.mass_factor.get_or_init(|| {
            let mff = self.dofs.reduce_matrix(&self.assembled.m)?;
            counted(SparseCholesky::factorize(
                &mff,
                "mass M_ff",
                self.dofs.free_dofs(),
            ))
        });
        let chol = chol.as_ref().map_err(|e| e.clone())?;
        let mut r = self.dofs.reduce(f)?;
        chol.solve_vec(&mut r);
        self.dofs.expand(&r)
    }
}
