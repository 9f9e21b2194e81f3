//! Quasi-steady aerodynamics (docs/design.md section 5, "Quasi-steady aerodynamics"): at
//! every time the steady lattice is solved for the instantaneous onset flow, with no wake
//! memory and no ∂Γ/∂t, the model of the paper's companion script.
//!
//! At time t the onset velocity at collocation point p is Q_p = V_inf d + w_g(x_p, t) e_z,
//! with w_g the 1-cos gust convected (w_g(x, t) = V_g(t − (x − x_LE,root)/V_inf)) or uniform
//! (w_g = V_g(t) at every point, [`crate::GustPenetration`]). The circulation solves the
//! steady system of [`crate::steady`] (all W wake rows carry the current trailing-edge
//! circulation, the wake along d):
//!
//! (A + S P) Γ(t) = −V_inf d·n_p − w_g(x_p, t) n_z,p,
//!
//! factorised once per run. The loads are the steady Bernoulli (Kutta-Joukowski) form of
//! K&P eq. 13.37 ([`crate::loads`] with ∂Γ/∂t = 0):
//! Δp = ρ [(Q·τ_i)(Γ_ij − Γ_(i−1)j)/Δc + (Q·τ_j)(Γ_ij − Γ_i(j−1))/Δb].
//! Nothing carries over from one time to the next, so the loads at t depend on t alone and
//! any communication step is exact; at the gust-free t = 0 they equal the time-marching
//! solver's steady start bit for bit.

use crate::config::AeroConfig;
use crate::geometry::VortexLattice;
use crate::gust::Gust;
use crate::loads::{panel_loads, FlowState, Loads};
use crate::steady::SteadySystem;
use crate::wake::FrozenWake;
use crate::AeroError;

/// The quasi-steady vortex-lattice solver of the half wing in a gust.
pub struct QuasiSteadySolver {
    cfg: AeroConfig,
    sys: SteadySystem,
    dir: [f64; 3],
    /// Free-stream term −V_inf d·n_p [m/s].
    b0: Vec<f64>,
    gust: Gust<f64>,
    time: f64,
    gamma: Vec<f64>,
    panel_gust: Vec<f64>,
    loads: Loads,
}

impl QuasiSteadySolver {
    /// Validates `cfg` (tangents are refused: the quasi-steady unit has no derivative
    /// outputs), builds the lattice and its steady wake (`wake_rows` rows of V_inf `time_step`
    /// or of `wake_row_length`), factorises the steady system and evaluates the loads at t = 0.
    pub fn new(cfg: AeroConfig) -> Result<Self, AeroError> {
        cfg.validate_for_marching()?;
        if cfg.tangents {
            return Err(AeroError::Parameter {
                name: "tangents",
                value: 1.0,
                why: "the quasi-steady aerodynamics has no tangent outputs (use aerodynamics = 'unsteady' for them)",
            });
        }
        let lat = VortexLattice::with_normals(&cfg.wing, cfg.nc, cfg.ns, cfg.scheme.normals)?;
        let dir = cfg.stream_direction();
        let wake = match cfg.row_length {
            Some(delta) => FrozenWake::with_row_length(&lat, dir, delta, cfg.wake_rows),
            None => FrozenWake::new(&lat, dir, cfg.v_inf, cfg.dt, cfg.wake_rows, false),
        };
        let n = lat.panel_count();
        let b0 = lat
            .normals
            .iter()
            .map(|nv| -cfg.v_inf * (dir[0] * nv[0] + dir[1] * nv[1] + dir[2] * nv[2]))
            .collect();
        let gust = Gust::new(&cfg.gust, cfg.v_inf, lat.x_le_root);
        let sys = SteadySystem::new(lat, &wake)?;
        let mut s = QuasiSteadySolver {
            sys,
            dir,
            b0,
            gust,
            time: 0.0,
            gamma: vec![0.0; n],
            panel_gust: vec![0.0; n],
            loads: Loads::zeros(n),
            cfg,
        };
        s.evaluate(0.0)?;
        Ok(s)
    }

    /// The configuration of this run.
    pub fn config(&self) -> &AeroConfig {
        &self.cfg
    }

    /// The ring lattice.
    pub fn lattice(&self) -> &VortexLattice {
        self.sys.lattice()
    }

    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Loads at the current time.
    pub fn loads(&self) -> &Loads {
        &self.loads
    }

    /// Ring circulations Γ(t) [m²/s] at the current time, index `i * ns + j`.
    pub fn circulation(&self) -> &[f64] {
        &self.gamma
    }

    /// Advances by `dt_comm` > 0 \[s\] (any step: the solution has no memory).
    pub fn advance(&mut self, dt_comm: f64) -> Result<(), AeroError> {
        if !(dt_comm.is_finite() && dt_comm > 0.0) {
            return Err(AeroError::CommunicationStep {
                dt_comm,
                dt: self.cfg.step(),
                time: self.time,
            });
        }
        self.evaluate(self.time + dt_comm)
    }

    /// Evaluates the loads at time `t` ≥ 0 \[s\] (the solver's time becomes `t`).
    pub fn advance_to(&mut self, t: f64) -> Result<(), AeroError> {
        if !(t.is_finite() && t >= 0.0) {
            return Err(AeroError::Parameter {
                name: "time",
                value: t,
                why: "must be finite and >= 0 s",
            });
        }
        self.evaluate(t)
    }

    /// Solves the steady system for the onset flow at time t and forms the loads.
    fn evaluate(&mut self, t: f64) -> Result<(), AeroError> {
        let lat = self.sys.lattice();
        for p in 0..lat.panel_count() {
            let w = self.gust.velocity(lat.collocation[p][0], t);
            self.panel_gust[p] = w;
            // b0 + δb, δb = −w n_z: at w = 0 exactly the marching solver's steady right side.
            self.gamma[p] = self.b0[p] + -w * lat.normals[p][2];
        }
        self.sys.solve_in_place(&mut self.gamma);
        let q_speed = self.cfg.dynamic_pressure_speed.unwrap_or(self.cfg.v_inf);
        let st = FlowState {
            rho: self.cfg.rho,
            v_inf: self.cfg.v_inf,
            q_speed,
            dir: self.dir,
            dt: self.cfg.step(),
            gamma: &self.gamma,
            // Steady Bernoulli: no rate term.
            gamma_prev: &self.gamma,
            gust: &self.panel_gust,
        };
        let loads = &mut self.loads;
        let tot = panel_loads(lat, &st, |k, f| {
            loads.fx[k] = f[0];
            loads.fy[k] = f[1];
            loads.fz[k] = f[2];
        });
        loads.lift = tot.lift;
        loads.cl = tot.cl;
        loads.root_bending_moment = tot.root_bending_moment;
        loads.gust_velocity_root_le = self.gust.velocity(lat.x_le_root, t);
        loads.time = t;
        self.time = t;
        let l = &self.loads;
        if !(l.lift.is_finite() && l.fx.iter().chain(&l.fy).chain(&l.fz).all(|v| v.is_finite())) {
            return Err(AeroError::NonFinite {
                what: "loads",
                time: t,
            });
        }
        Ok(())
    }
}
