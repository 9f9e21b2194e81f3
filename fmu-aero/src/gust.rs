//! Vertical gust convected with the free stream (docs/design.md section 5; Hoblit, *Gust Loads
//! on Aircraft*, section 2.3; Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, section 5-7
//! for the sharp-edged gust).
//!
//! A point at x sees the gust velocity of the root leading edge delayed by its convection
//! time, Vg(t − (x − x_LE,root)/V_inf). Both profiles are written in terms of the distance
//! the gust front has travelled past the point, ξ = (t − T0) V_inf − (x − x_LE,root) \[m\]:
//!
//! * 1-cos: w = a Vp (1 − cos(2π ξ / l_g)) for 0 < ξ < l_g, else 0, with a = ½ in the
//!   paper's convention and a = 1 in its companion script's ([`GustConvention`]);
//! * step:  w = Vp for ξ > 0, else 0.
//!
//! The functions are generic over [`Real`] so that their derivatives with respect to
//! V_inf, l_g and Vp follow by forward-mode differentiation. The 1-cos profile and its first
//! derivative vanish at both ends of the window, so the window limits need no tangent.

use crate::config::{GustConfig, GustConvention, GustPenetration, GustProfile};
use crate::dual::{Dual3, Real, LANE_GUST_LENGTH, LANE_GUST_PEAK, LANE_V_INF};

/// Gust parameters on scalar type `S` (plain values, or seeded dual numbers).
#[derive(Debug, Clone, Copy)]
pub struct Gust<S> {
    /// Shape of the gust: 1-cos or sharp-edged step (module documentation).
    pub profile: GustProfile,
    /// Amplitude convention of the 1-cos profile.
    pub convention: GustConvention,
    /// Free-stream speed V_inf [m/s] (convection speed of the gust).
    pub v_inf: S,
    /// Gust length l_g \[m\].
    pub length: S,
    /// Peak velocity Vp [m/s].
    pub peak: S,
    /// Onset time T0 at the root leading edge \[s\].
    pub onset: f64,
    /// x of the root leading edge \[m\].
    pub x_le_root: f64,
    /// Convected, or uniform: every point sees the root leading edge's velocity.
    pub penetration: GustPenetration,
}

impl Gust<f64> {
    /// Plain-valued gust.
    pub fn new(g: &GustConfig, v_inf: f64, x_le_root: f64) -> Self {
        Gust {
            profile: g.profile,
            convention: g.convention,
            v_inf,
            length: g.length,
            peak: g.peak,
            onset: g.onset,
            x_le_root,
            penetration: g.penetration,
        }
    }
}

impl Gust<Dual3> {
    /// Gust whose parameters are the independent variables of the tangent lanes
    /// (V_inf: lane 0, l_g: lane 1, Vp: lane 2).
    pub fn seeded(g: &GustConfig, v_inf: f64, x_le_root: f64) -> Self {
        Gust {
            profile: g.profile,
            convention: g.convention,
            v_inf: Dual3::variable(v_inf, LANE_V_INF),
            length: Dual3::variable(g.length, LANE_GUST_LENGTH),
            peak: Dual3::variable(g.peak, LANE_GUST_PEAK),
            onset: g.onset,
            x_le_root,
            penetration: g.penetration,
        }
    }
}

impl<S: Real> Gust<S> {
    /// Vertical gust velocity w [m/s] at streamwise position `x` \[m\] and time `t` \[s\].
    /// With [`GustPenetration::Uniform`] every `x` is read as the root leading edge's.
    pub fn velocity(&self, x: f64, t: f64) -> S {
        let x = match self.penetration {
            GustPenetration::Convected => x,
            GustPenetration::Uniform => self.x_le_root,
        };
        // Distance travelled by the gust front past the point [m].
        let xi = self.v_inf * (t - self.onset) - (x - self.x_le_root);
        match self.profile {
            GustProfile::OneMinusCosine => {
                let phase = xi / self.length;
                let ph = phase.value();
                if ph > 0.0 && ph < 1.0 {
                    let c = (phase * (2.0 * std::f64::consts::PI)).cos();
                    let a = self.convention.amplitude();
                    self.peak * a - self.peak * c * a
                } else {
                    S::cst(0.0)
                }
            }
            GustProfile::Step => {
                if xi.value() > 0.0 {
                    self.peak
                } else {
                    S::cst(0.0)
                }
            }
        }
    }
}

/// How the collocation points see the gust in the convected-frame discretisation
/// (docs/design.md section 5): the gust is sampled at the root leading edge on the grid of
/// the internal step, w_m(n) = w(x_LE,root, t_n − m Δt), and interpolated to each collocation
/// point by the four-point Lagrange rule in the delay. A point a distance d = (m + φ) Δ
/// downstream of the root leading edge (Δ = V_inf Δt, 0 ≤ φ < 1) sees
///
/// w(n) = Σ_(l = −1..2) L_l(φ) w_(m + l)(n),
///
/// L_−1 = −φ(φ−1)(φ−2)/6, L_0 = (φ+1)(φ−1)(φ−2)/2, L_1 = −(φ+1)φ(φ−2)/2,
/// L_2 = (φ+1)φ(φ−1)/6 (Abramowitz & Stegun 25.2.13). The interpolation error is O(Δ⁴) where
/// the 1-cos profile is smooth and O(Δ²) within Δ of its two ends, where its second
/// derivative jumps; it converges with the step like the rest of the scheme. Because every
/// point sees a weighted sum of delayed copies of one signal, the discrete response to any
/// gust is one convolution per output ([`crate::kernel`]).
#[derive(Debug, Clone)]
pub struct ConvectedSampling {
    /// Delay of the first of the four samples of each collocation point, m − 1.
    first: Vec<i64>,
    /// The four Lagrange weights of each collocation point.
    weights: Vec<[f64; 4]>,
    /// Smallest and largest delay used by any point.
    delays: (i64, i64),
    /// The root signal at the delays `delays.0 ..= delays.1` of the current step [m/s].
    samples: Vec<f64>,
}

impl ConvectedSampling {
    /// The sampling of the collocation points of `lat` on rows of length Δ = `delta` \[m\].
    pub fn new(lat: &crate::geometry::VortexLattice, delta: f64) -> Self {
        let (first, weights): (Vec<i64>, Vec<[f64; 4]>) = lat
            .collocation
            .iter()
            .map(|c| {
                let u = (c[0] - lat.x_le_root) / delta;
                let m = u.floor();
                (m as i64 - 1, lagrange4(u - m))
            })
            .unzip();
        let lo = first.iter().copied().min().unwrap_or(0);
        let hi = first.iter().copied().max().unwrap_or(0) + 3;
        ConvectedSampling {
            first,
            weights,
            delays: (lo, hi),
            samples: vec![0.0; (hi - lo + 1) as usize],
        }
    }

    /// Delay of the first sample and the four weights of collocation point `p`.
    pub fn stencil(&self, p: usize) -> (i64, [f64; 4]) {
        (self.first[p], self.weights[p])
    }

    /// Smallest and largest delay any collocation point uses (the smallest is −1 or less:
    /// a point within Δ of the root leading edge also reads the next step's sample).
    pub fn delays(&self) -> (i64, i64) {
        self.delays
    }

    /// Refuses an onset at which the grid would see the gust at t = 0: the sample of delay
    /// `delays().0` (up to one step ahead) must be gust-free, T0 ≥ −delays().0 · Δt.
    pub fn check_onset(&self, onset: f64, dt: f64) -> Result<(), crate::AeroError> {
        let ahead = (-self.delays.0).max(0) as f64;
        if onset < ahead * dt * (1.0 - 1e-12) {
            return Err(crate::AeroError::Parameter {
                name: "gust_onset",
                value: onset,
                why: "must be at least the internal step (the convected-frame sampling reads one step ahead at the root leading edge; the run must start gust-free)",
            });
        }
        Ok(())
    }

    /// The gust at every collocation point at time `t` \[s\], from the root signal of `gust`
    /// sampled with the internal step `dt` \[s\], into `out` [m/s].
    pub fn panel_gust(&mut self, gust: &Gust<f64>, t: f64, dt: f64, out: &mut [f64]) {
        let lo = self.delays.0;
        for (k, v) in self.samples.iter_mut().enumerate() {
            *v = gust.velocity(gust.x_le_root, t - (lo + k as i64) as f64 * dt);
        }
        for (p, o) in out.iter_mut().enumerate() {
            let base = (self.first[p] - lo) as usize;
            let w = &self.weights[p];
            let s = &self.samples[base..base + 4];
            *o = w[0] * s[0] + w[1] * s[1] + w[2] * s[2] + w[3] * s[3];
        }
    }
}

/// Four-point Lagrange weights at φ for the nodes −1, 0, 1, 2.
pub fn lagrange4(phi: f64) -> [f64; 4] {
    let (a, b, c, d) = (phi + 1.0, phi, phi - 1.0, phi - 2.0);
    [
        -b * c * d / 6.0,
        a * c * d / 2.0,
        -a * b * d / 2.0,
        a * b * c / 6.0,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lagrange_weights_reproduce_cubics() {
        for phi in [0.0, 0.13, 0.5, 0.97] {
            let w = lagrange4(phi);
            for (k, f) in [
                |u: f64| 1.0 + 0.0 * u,
                |u: f64| u,
                |u: f64| u * u * u - 2.0 * u,
            ]
            .iter()
            .enumerate()
            {
                let s: f64 = (0..4).map(|l| w[l] * f(l as f64 - 1.0)).sum();
                assert!((s - f(phi)).abs() < 1e-14, "degree {k} at {phi}");
            }
        }
        assert_eq!(lagrange4(0.0), [0.0, 1.0, 0.0, 0.0]);
    }

    #[test]
    fn one_minus_cosine_shape_and_convection() {
        let cfg = GustConfig::default();
        let g = Gust::new(&cfg, 50.0, 0.0);
        // Peak at the middle of the window, zero outside, delayed by x / V_inf.
        assert!((g.velocity(0.0, 0.05 + 3.0 / 50.0) - 10.0).abs() < 1e-12);
        assert_eq!(g.velocity(0.0, 0.04), 0.0);
        assert_eq!(g.velocity(0.0, 0.05 + 6.0 / 50.0 + 1e-9), 0.0);
        assert!((g.velocity(1.0, 0.07 + 0.02) - g.velocity(0.0, 0.07)).abs() < 1e-12);
    }

    #[test]
    fn the_convention_sets_the_peak_to_vp_or_twice_vp() {
        // Peak of Vg at the middle of the window: Vp for ½ Vp (1 − cos), 2 Vp for Vp (1 − cos);
        // the cosine term's amplitude is Vp/2 or Vp.
        for (convention, peak) in [
            (GustConvention::Paper, 10.0),
            (GustConvention::Script, 20.0),
        ] {
            let cfg = GustConfig {
                convention,
                ..GustConfig::default()
            };
            let g = Gust::new(&cfg, 50.0, 0.0);
            let samples: Vec<f64> = (0..=12_000)
                .map(|k| g.velocity(0.0, 0.05 + k as f64 * 1e-5))
                .collect();
            let max = samples.iter().cloned().fold(0.0, f64::max);
            assert!((max - peak).abs() < 1e-12, "{convention:?}: max {max}");
            assert_eq!(convention.amplitude() * cfg.peak, peak / 2.0);
            assert!(samples.iter().all(|v| *v >= 0.0));
        }
        assert_eq!(
            GustConvention::parse("script"),
            Some(GustConvention::Script)
        );
        assert_eq!(GustConvention::parse("half"), None);
    }

    #[test]
    // k is the tangent lane (V_inf, gust_length, gust_peak) of both the dual number and the
    // difference quotients, and names the failing lane.
    #[allow(clippy::needless_range_loop)]
    fn seeded_tangents_match_finite_differences() {
        let cfg = GustConfig::default();
        let (x, t) = (0.8, 0.1);
        let d = Gust::seeded(&cfg, 50.0, 0.0).velocity(x, t);
        let h = 1e-6;
        let f = |v: f64, l: f64, p: f64| {
            Gust::new(
                &GustConfig {
                    length: l,
                    peak: p,
                    ..cfg
                },
                v,
                0.0,
            )
            .velocity(x, t)
        };
        let fd = [
            (f(50.0 + h, 6.0, 10.0) - f(50.0 - h, 6.0, 10.0)) / (2.0 * h),
            (f(50.0, 6.0 + h, 10.0) - f(50.0, 6.0 - h, 10.0)) / (2.0 * h),
            (f(50.0, 6.0, 10.0 + h) - f(50.0, 6.0, 10.0 - h)) / (2.0 * h),
        ];
        for k in 0..3 {
            assert!(
                (d.d[k] - fd[k]).abs() < 1e-6 * (1.0 + fd[k].abs()),
                "{k}: {} {}",
                d.d[k],
                fd[k]
            );
        }
    }

    /// The sharp-edged gust is Vp strictly behind its front and 0 up to and at it
    /// (ξ = 0 exactly at x = x_LE,root, t = T0), and the front starts at the root leading
    /// edge wherever that is: the same gust with x_LE,root = 2 m is the one at 0 moved 2 m aft.
    #[test]
    fn step_front_and_the_root_leading_edge() {
        let cfg = GustConfig {
            profile: GustProfile::Step,
            ..GustConfig::default()
        };
        let g = Gust::new(&cfg, 50.0, 2.0);
        assert_eq!(g.velocity(2.0, 0.05), 0.0);
        assert_eq!(g.velocity(2.0, 0.05 + 1e-9), 10.0);
        assert_eq!(g.velocity(2.0, 0.04), 0.0);
        assert_eq!(g.velocity(3.0, 0.05 + 0.5 / 50.0), 0.0);
        assert_eq!(g.velocity(3.0, 0.05 + 1.5 / 50.0), 10.0);
        let at_origin = Gust::new(&GustConfig::default(), 50.0, 0.0);
        let moved = Gust::new(&GustConfig::default(), 50.0, 2.0);
        for k in 0..=40 {
            let t = 0.05 + k as f64 * 0.003;
            for x in [0.0, 0.7, 1.9] {
                let (a, b) = (at_origin.velocity(x, t), moved.velocity(x + 2.0, t));
                assert!((a - b).abs() < 1e-12, "x {x}, t {t}: {a} vs {b}");
            }
        }
        assert!(moved.velocity(2.0 + 3.0, 0.05 + 6.0 / 50.0) > 9.9);
    }
}
