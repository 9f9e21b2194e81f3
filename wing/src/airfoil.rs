//! NACA 4-digit section: mean camber line and thickness (Abbott & von Doenhoff,
//! *Theory of Wing Sections*, section 6.4).

use crate::GeometryError;

/// NACA 4-digit section `MPTT`: maximum camber m = M/100 at p = P/10 of the chord,
/// thickness t = TT/100. All lengths in chords.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Naca4 {
    /// Maximum camber m \[chords\].
    pub m: f64,
    /// Chordwise position of maximum camber p \[chords\].
    pub p: f64,
    /// Maximum thickness t \[chords\].
    pub t: f64,
}

impl Naca4 {
    /// Parses a 4-digit code such as `"2417"` (also accepts `2417` written as a number).
    pub fn parse(code: &str) -> Result<Self, GeometryError> {
        let s = code.trim();
        let digits: Vec<u32> = s.chars().filter_map(|c| c.to_digit(10)).collect();
        if s.len() != 4 || digits.len() != 4 {
            return Err(GeometryError::Naca(code.to_string()));
        }
        let (m, p, t) = (
            digits[0] as f64 / 100.0,
            digits[1] as f64 / 10.0,
            (digits[2] * 10 + digits[3]) as f64 / 100.0,
        );
        if t <= 0.0 || (m > 0.0 && p == 0.0) {
            return Err(GeometryError::Naca(code.to_string()));
        }
        Ok(Naca4 { m, p, t })
    }

    /// Code as an integer, e.g. 2417.
    pub fn code(&self) -> i32 {
        ((self.m * 100.0).round() * 1000.0
            + (self.p * 10.0).round() * 100.0
            + (self.t * 100.0).round()) as i32
    }

    /// From an integer code, e.g. 2417 (0 to 9999).
    pub fn from_code(code: i32) -> Result<Self, GeometryError> {
        if !(0..=9999).contains(&code) {
            return Err(GeometryError::Naca(code.to_string()));
        }
        Self::parse(&format!("{code:04}"))
    }

    /// Mean camber line z_c/c at chord fraction x (Abbott & von Doenhoff eq. 6.6):
    /// m/p² (2 p x − x²) for x < p, m/(1−p)² ((1 − 2p) + 2 p x − x²) otherwise.
    pub fn camber(&self, x: f64) -> f64 {
        let (m, p) = (self.m, self.p);
        if m == 0.0 {
            0.0
        } else if x < p {
            m / (p * p) * (2.0 * p * x - x * x)
        } else {
            m / ((1.0 - p) * (1.0 - p)) * ((1.0 - 2.0 * p) + 2.0 * p * x - x * x)
        }
    }

    /// Camber slope dz_c/dx [-] (derivative of [`Naca4::camber`]).
    pub fn camber_slope(&self, x: f64) -> f64 {
        let (m, p) = (self.m, self.p);
        if m == 0.0 {
            0.0
        } else if x < p {
            2.0 * m / (p * p) * (p - x)
        } else {
            2.0 * m / ((1.0 - p) * (1.0 - p)) * (p - x)
        }
    }

    /// Half thickness y_t/c (Abbott & von Doenhoff eq. 6.2) with the closed-trailing-edge
    /// coefficient −0.1036 on x⁴, so the section closes at x = 1.
    pub fn half_thickness(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        5.0 * self.t
            * (0.2969 * x.sqrt() - 0.1260 * x - 0.3516 * x * x + 0.2843 * x.powi(3)
                - 0.1036 * x.powi(4))
    }

    /// Upper skin height z/c = z_c + y_t (thickness applied vertically).
    pub fn upper_z(&self, x: f64) -> f64 {
        self.camber(x) + self.half_thickness(x)
    }

    /// Lower skin height z/c = z_c − y_t (thickness applied vertically).
    pub fn lower_z(&self, x: f64) -> f64 {
        self.camber(x) - self.half_thickness(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn naca2417_shape() {
        let a = Naca4::parse("2417").unwrap();
        assert_eq!(a.code(), 2417);
        assert_eq!(Naca4::from_code(12).unwrap().t, 0.12);
        // Maximum thickness 17 % near x = 0.3; closed trailing edge.
        let tmax = (0..=1000)
            .map(|k| 2.0 * a.half_thickness(k as f64 / 1000.0))
            .fold(0.0, f64::max);
        assert!((tmax - 0.17).abs() < 5e-4, "{tmax}");
        assert!(a.half_thickness(1.0).abs() < 1e-4);
        // Maximum camber 2 % at 40 % chord, zero at both ends, slope zero there.
        assert!((a.camber(0.4) - 0.02).abs() < 1e-15);
        assert!(a.camber(0.0).abs() < 1e-15 && a.camber(1.0).abs() < 1e-15);
        assert!(a.camber_slope(0.4).abs() < 1e-15);
        let h = 1e-6;
        for x in [0.1, 0.3, 0.5, 0.9] {
            let fd = (a.camber(x + h) - a.camber(x - h)) / (2.0 * h);
            assert!((fd - a.camber_slope(x)).abs() < 1e-8);
        }
    }

    #[test]
    fn bad_codes_are_refused() {
        for c in ["241", "24a7", "2400", "2017", ""] {
            assert!(Naca4::parse(c).is_err(), "{c}");
        }
        assert!(Naca4::from_code(-5).is_err());
    }
}
