//! Probability distributions of the uncertain inputs.
//!
//! Each distribution also defines its *standard variable* ξ, on which the orthonormal
//! polynomials of [`crate::poly`] and the Gauss rules of [`crate::quadrature`] live:
//! ξ ∈ [−1, 1] for a uniform (Legendre family), ξ ~ N(0, 1) for a normal (Hermite family)
//! (Xiu & Karniadakis 2002, Wiener–Askey scheme, table 4.1).

use crate::error::UqError;
use serde::{Deserialize, Serialize};

/// A univariate distribution, in the units of its input.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on [lower, upper].
    Uniform {
        /// Lower bound, in the input's unit.
        lower: f64,
        /// Upper bound (> lower), in the input's unit.
        upper: f64,
    },
    /// Normal with the given mean and standard deviation.
    Normal {
        /// Mean μ, in the input's unit.
        mean: f64,
        /// Standard deviation σ (> 0), in the input's unit.
        std: f64,
    },
}

/// A named uncertain input of a model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Input {
    /// Name, as the model knows it (for example `V_inf`).
    pub name: String,
    /// Probability distribution of the input, in the input's unit.
    pub distribution: Distribution,
    /// Unit, for reports (for example `m/s`).
    #[serde(default)]
    pub unit: Option<String>,
}

impl Input {
    /// A named input with a validated distribution.
    pub fn new(
        name: &str,
        distribution: Distribution,
        unit: Option<&str>,
    ) -> Result<Self, UqError> {
        distribution.validate(name)?;
        Ok(Input {
            name: name.into(),
            distribution,
            unit: unit.map(str::to_string),
        })
    }
}

/// The polynomial family orthonormal under a distribution's standard variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Legendre polynomials, ξ uniform on [−1, 1].
    Legendre,
    /// Probabilists' Hermite polynomials, ξ standard normal.
    Hermite,
}

impl Distribution {
    /// Checks the parameters; `what` names the input for the error message.
    pub fn validate(&self, what: &str) -> Result<(), UqError> {
        let bad = |reason: String| {
            Err(UqError::Distribution {
                what: what.into(),
                reason,
            })
        };
        match *self {
            Distribution::Uniform { lower, upper } => {
                if !(lower.is_finite() && upper.is_finite()) {
                    return bad(format!(
                        "uniform bounds must be finite, got [{lower}, {upper}]"
                    ));
                }
                if lower >= upper {
                    return bad(format!(
                        "uniform needs lower < upper, got [{lower}, {upper}]"
                    ));
                }
            }
            Distribution::Normal { mean, std } => {
                if !mean.is_finite() {
                    return bad(format!("normal mean must be finite, got {mean}"));
                }
                if !(std.is_finite() && std > 0.0) {
                    return bad(format!("normal std must be positive and finite, got {std}"));
                }
            }
        }
        Ok(())
    }

    /// Mean of the distribution.
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Uniform { lower, upper } => 0.5 * (lower + upper),
            Distribution::Normal { mean, .. } => mean,
        }
    }

    /// Standard deviation: (b − a)/√12 for a uniform, σ for a normal.
    pub fn std(&self) -> f64 {
        match *self {
            Distribution::Uniform { lower, upper } => (upper - lower) / 12f64.sqrt(),
            Distribution::Normal { std, .. } => std,
        }
    }

    /// Probability density at `x` (1/unit of the input).
    pub fn pdf(&self, x: f64) -> f64 {
        match *self {
            Distribution::Uniform { lower, upper } => {
                if x >= lower && x <= upper {
                    1.0 / (upper - lower)
                } else {
                    0.0
                }
            }
            Distribution::Normal { mean, std } => {
                let z = (x - mean) / std;
                (-0.5 * z * z).exp() / (std * (2.0 * std::f64::consts::PI).sqrt())
            }
        }
    }

    /// Cumulative distribution function at `x`.
    pub fn cdf(&self, x: f64) -> f64 {
        match *self {
            Distribution::Uniform { lower, upper } => {
                ((x - lower) / (upper - lower)).clamp(0.0, 1.0)
            }
            Distribution::Normal { mean, std } => standard_normal_cdf((x - mean) / std),
        }
    }

    /// Inverse CDF at probability `u` ∈ [0, 1]. For a normal, `u` is clamped to
    /// [2⁻⁵³, 1 − 2⁻⁵³] so that design points stay finite.
    pub fn inv_cdf(&self, u: f64) -> f64 {
        match *self {
            Distribution::Uniform { lower, upper } => lower + u.clamp(0.0, 1.0) * (upper - lower),
            Distribution::Normal { mean, std } => {
                let eps = f64::EPSILON / 2.0;
                mean + std * standard_normal_inv_cdf(u.clamp(eps, 1.0 - eps))
            }
        }
    }

    /// The orthonormal polynomial family of this distribution.
    pub fn family(&self) -> Family {
        match self {
            Distribution::Uniform { .. } => Family::Legendre,
            Distribution::Normal { .. } => Family::Hermite,
        }
    }

    /// Standard variable ξ of `x`: ξ = (2x − a − b)/(b − a) (uniform), (x − μ)/σ (normal).
    pub fn to_standard(&self, x: f64) -> f64 {
        match *self {
            Distribution::Uniform { lower, upper } => (2.0 * x - lower - upper) / (upper - lower),
            Distribution::Normal { mean, std } => (x - mean) / std,
        }
    }

    /// Inverse of [`Distribution::to_standard`].
    pub fn from_standard(&self, xi: f64) -> f64 {
        match *self {
            Distribution::Uniform { lower, upper } => {
                0.5 * (lower + upper) + 0.5 * (upper - lower) * xi
            }
            Distribution::Normal { mean, std } => mean + std * xi,
        }
    }
}

impl std::fmt::Display for Distribution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Distribution::Uniform { lower, upper } => write!(f, "U({lower:.6}, {upper:.6})"),
            Distribution::Normal { mean, std } => write!(f, "N({mean:.6}, {std:.6}²)"),
        }
    }
}

/// Φ(z), the standard normal CDF, via erfc (accurate in both tails).
pub fn standard_normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// Φ⁻¹(p) for p ∈ (0, 1): Acklam's rational approximation (relative error 1.15e−9)
/// refined by one Halley step on Φ, giving full double precision.
pub fn standard_normal_inv_cdf(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969683028665376e+01,
        2.209460984245205e+02,
        -2.759285104469687e+02,
        1.38357751867269e+02,
        -3.066479806614716e+01,
        2.506628277459239e+00,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e+01,
        1.615858368580409e+02,
        -1.556989798598866e+02,
        6.680131188771972e+01,
        -1.328068155288572e+01,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-03,
        -3.223964580411365e-01,
        -2.400758277161838e+00,
        -2.549732539343734e+00,
        4.374664141464968e+00,
        2.938163982698783e+00,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-03,
        3.224671290700398e-01,
        2.445134137142996e+00,
        3.754408661907416e+00,
    ];
    let p_low = 0.02425;
    let x = if p < p_low {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - p_low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    // One Halley step: e = Φ(x) − p, u = e·√(2π)·exp(x²/2).
    let e = standard_normal_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (0.5 * x * x).exp();
    x - u / (1.0 + 0.5 * x * u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantiles_match_tables() {
        // Abramowitz & Stegun table 26.5: z_{0.975} = 1.959963984540054, z_{0.95} = 1.644853626951472.
        assert!((standard_normal_inv_cdf(0.975) - 1.959963984540054).abs() < 1e-13);
        assert!((standard_normal_inv_cdf(0.95) - 1.644853626951472).abs() < 1e-13);
        assert!((standard_normal_inv_cdf(0.995) - 2.5758293035489004).abs() < 1e-12);
        for &p in &[1e-10, 1e-3, 0.2, 0.5, 0.7, 0.999999] {
            let z = standard_normal_inv_cdf(p);
            assert!(
                (standard_normal_cdf(z) - p).abs() < 1e-14 * p.max(1e-3),
                "p {p}"
            );
        }
    }

    #[test]
    fn uniform_round_trip_and_moments() {
        let d = Distribution::Uniform {
            lower: 40.0,
            upper: 60.0,
        };
        assert_eq!(d.inv_cdf(0.25), 45.0);
        assert!((d.cdf(45.0) - 0.25).abs() < 1e-15);
        assert!((d.std() - 20.0 / 12f64.sqrt()).abs() < 1e-14);
        assert!((d.to_standard(60.0) - 1.0).abs() < 1e-15);
        assert!(Distribution::Uniform {
            lower: 1.0,
            upper: 1.0
        }
        .validate("x")
        .is_err());
        assert!(Distribution::Normal {
            mean: 0.0,
            std: -1.0
        }
        .validate("x")
        .is_err());
    }
}
