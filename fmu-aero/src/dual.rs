//! Forward-mode automatic differentiation: dual numbers with three tangent lanes and with one.
//!
//! The solver's tangents are exact derivatives of the discrete solver with respect to the
//! sensitivity parameters `V_inf`, `gust_length` and `gust_peak` (docs/design.md section 5).
//! Pointwise kernels (Biot-Savart, gust profile, unsteady Bernoulli) are written once,
//! generic over [`Real`], and run either on `f64` (tangents off) or on [`Dual3`] (tangents
//! on); quantities that depend on one parameter only (the frozen-wake geometry, on V_inf)
//! use the single-lane [`Dual1`], which carries no identically-zero lanes. The linear
//! algebra keeps value and tangents in separate lanes instead (see `solver`), so that the
//! value path is plain `f64` and costs nothing extra.
//!
//! Reference: Griewank & Walther, *Evaluating Derivatives* (2nd ed.), ch. 3 (forward mode).

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// Number of tangent lanes: 0 = `V_inf`, 1 = `gust_length`, 2 = `gust_peak`.
pub const TANGENT_LANES: usize = 3;

/// Index of the `V_inf` tangent lane.
pub const LANE_V_INF: usize = 0;
/// Index of the `gust_length` tangent lane.
pub const LANE_GUST_LENGTH: usize = 1;
/// Index of the `gust_peak` tangent lane.
pub const LANE_GUST_PEAK: usize = 2;

/// A real scalar the pointwise kernels can run on: `f64`, or [`Dual3`] carrying tangents.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// A constant (all tangents zero).
    fn cst(x: f64) -> Self;
    /// The value without its tangents (`self` for `f64`).
    fn value(self) -> f64;
    /// Tangent lane `k` (always 0 for `f64`).
    fn tangent(self, k: usize) -> f64;
    /// Square root, d√x = dx / (2√x).
    fn sqrt(self) -> Self;
    /// Cosine, d cos x = −sin x dx.
    fn cos(self) -> Self;
    /// Reciprocal 1/x, d(1/x) = −dx/x².
    fn recip(self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn cst(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn tangent(self, _k: usize) -> f64 {
        0.0
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline(always)]
    fn recip(self) -> Self {
        1.0 / self
    }
}

/// Dual number v + Σ_k d_k ε_k with ε_k ε_l = 0: value and three tangent lanes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dual3 {
    /// Value v of the quantity, the part a plain `f64` run computes.
    pub v: f64,
    /// Tangents ∂v/∂p_k, k = 0..3 (see [`LANE_V_INF`], [`LANE_GUST_LENGTH`], [`LANE_GUST_PEAK`]).
    pub d: [f64; TANGENT_LANES],
}

impl Dual3 {
    /// The independent variable `p_k = v` (seed tangent lane `k` with 1).
    pub fn variable(v: f64, k: usize) -> Self {
        let mut d = [0.0; TANGENT_LANES];
        d[k] = 1.0;
        Dual3 { v, d }
    }

    /// Value with given tangents.
    pub fn new(v: f64, d: [f64; TANGENT_LANES]) -> Self {
        Dual3 { v, d }
    }

    #[inline(always)]
    fn chain(self, f: f64, df: f64) -> Self {
        Dual3 {
            v: f,
            d: [df * self.d[0], df * self.d[1], df * self.d[2]],
        }
    }
}

impl Real for Dual3 {
    #[inline(always)]
    fn cst(x: f64) -> Self {
        Dual3 {
            v: x,
            d: [0.0; TANGENT_LANES],
        }
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self.v
    }
    #[inline(always)]
    fn tangent(self, k: usize) -> f64 {
        self.d[k]
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        self.chain(self.v.cos(), -self.v.sin())
    }
    #[inline(always)]
    fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r)
    }
}

impl Add for Dual3 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Dual3 {
            v: self.v + o.v,
            d: [self.d[0] + o.d[0], self.d[1] + o.d[1], self.d[2] + o.d[2]],
        }
    }
}
impl Sub for Dual3 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Dual3 {
            v: self.v - o.v,
            d: [self.d[0] - o.d[0], self.d[1] - o.d[1], self.d[2] - o.d[2]],
        }
    }
}
impl Mul for Dual3 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Dual3 {
            v: self.v * o.v,
            d: [
                self.d[0] * o.v + self.v * o.d[0],
                self.d[1] * o.v + self.v * o.d[1],
                self.d[2] * o.v + self.v * o.d[2],
            ],
        }
    }
}
impl Div for Dual3 {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let r = 1.0 / o.v;
        let q = self.v * r;
        Dual3 {
            v: q,
            d: [
                (self.d[0] - q * o.d[0]) * r,
                (self.d[1] - q * o.d[1]) * r,
                (self.d[2] - q * o.d[2]) * r,
            ],
        }
    }
}
impl Neg for Dual3 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Dual3 {
            v: -self.v,
            d: [-self.d[0], -self.d[1], -self.d[2]],
        }
    }
}
impl Add<f64> for Dual3 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: f64) -> Self {
        Dual3 {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl Sub<f64> for Dual3 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: f64) -> Self {
        Dual3 {
            v: self.v - o,
            d: self.d,
        }
    }
}
impl Mul<f64> for Dual3 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        Dual3 {
            v: self.v * o,
            d: [self.d[0] * o, self.d[1] * o, self.d[2] * o],
        }
    }
}
impl Div<f64> for Dual3 {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: f64) -> Self {
        self * (1.0 / o)
    }
}
impl AddAssign for Dual3 {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for Dual3 {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl MulAssign for Dual3 {
    #[inline(always)]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

/// Dual number v + d ε with ε² = 0: value and ONE tangent lane, for quantities that
/// depend on a single parameter (the frozen-wake geometry depends on V_inf only), so that
/// no identically-zero lanes are carried (Griewank & Walther, ch. 3).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dual1 {
    /// Value v of the quantity, the part a plain `f64` run computes.
    pub v: f64,
    /// Tangent ∂v/∂p for the one parameter p.
    pub d: f64,
}

impl Dual1 {
    /// Value `v` with tangent `d`.
    pub fn new(v: f64, d: f64) -> Self {
        Dual1 { v, d }
    }

    #[inline(always)]
    fn chain(self, f: f64, df: f64) -> Self {
        Dual1 {
            v: f,
            d: df * self.d,
        }
    }
}

impl Real for Dual1 {
    #[inline(always)]
    fn cst(x: f64) -> Self {
        Dual1 { v: x, d: 0.0 }
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self.v
    }
    /// The single lane for every `k` (the caller knows which parameter it carries).
    #[inline(always)]
    fn tangent(self, _k: usize) -> f64 {
        self.d
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        self.chain(self.v.cos(), -self.v.sin())
    }
    #[inline(always)]
    fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r)
    }
}

impl Add for Dual1 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Dual1 {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}
impl Sub for Dual1 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Dual1 {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}
impl Mul for Dual1 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Dual1 {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}
impl Div for Dual1 {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let r = 1.0 / o.v;
        let q = self.v * r;
        Dual1 {
            v: q,
            d: (self.d - q * o.d) * r,
        }
    }
}
impl Neg for Dual1 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Dual1 {
            v: -self.v,
            d: -self.d,
        }
    }
}
impl Add<f64> for Dual1 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: f64) -> Self {
        Dual1 {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl Sub<f64> for Dual1 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: f64) -> Self {
        Dual1 {
            v: self.v - o,
            d: self.d,
        }
    }
}
impl Mul<f64> for Dual1 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        Dual1 {
            v: self.v * o,
            d: self.d * o,
        }
    }
}
impl Div<f64> for Dual1 {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: f64) -> Self {
        self * (1.0 / o)
    }
}
impl AddAssign for Dual1 {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for Dual1 {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl MulAssign for Dual1 {
    #[inline(always)]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<S: Real>(x: S, y: S) -> S {
        (x * x + y).sqrt() / (x * 3.0 + 1.0) + (x * y).cos() - y.recip()
    }

    #[test]
    fn dual_matches_finite_differences() {
        let (x0, y0) = (0.7, 1.3);
        let r = f(
            Dual3::variable(x0, 0),
            Dual3 {
                v: y0,
                d: [0.0, 1.0, 0.0],
            },
        );
        assert!((r.v - f(x0, y0)).abs() < 1e-15);
        let h = 1e-6;
        let fx = (f(x0 + h, y0) - f(x0 - h, y0)) / (2.0 * h);
        let fy = (f(x0, y0 + h) - f(x0, y0 - h)) / (2.0 * h);
        assert!((r.d[0] - fx).abs() < 1e-8, "{} {fx}", r.d[0]);
        assert!((r.d[1] - fy).abs() < 1e-8, "{} {fy}", r.d[1]);
        assert_eq!(r.d[2], 0.0);
    }

    #[test]
    fn single_lane_dual_matches_three_lane_dual() {
        // The same kernel on Dual1 (seeded in x) reproduces value and lane 0 of Dual3 exactly.
        let (x0, y0) = (0.7, 1.3);
        let r3 = f(Dual3::variable(x0, 0), Dual3::cst(y0));
        let r1 = f(Dual1::new(x0, 1.0), Dual1::cst(y0));
        assert_eq!(r1.v, r3.v);
        assert_eq!(r1.v, f(x0, y0));
        assert_eq!(r1.d, r3.d[0]);
        assert_eq!(r1.tangent(2), r1.d);
    }
}
