//! Trapezoidal planform of the half wing (docs/design.md section 4).

use crate::GeometryError;

/// Straight-tapered half wing with leading-edge sweep and dihedral.
///
/// Parameter names match the FMI parameters `wing.semi_span`, `wing.root_chord`,
/// `wing.taper`, `wing.sweep_le_deg`, `wing.dihedral_deg`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planform {
    /// Half span b/2 \[m\].
    pub semi_span: f64,
    /// Root chord c_r \[m\].
    pub root_chord: f64,
    /// Taper ratio λ = c_t / c_r [-].
    pub taper: f64,
    /// Leading-edge sweep Λ_LE \[deg\].
    pub sweep_le_deg: f64,
    /// Dihedral Γ \[deg\].
    pub dihedral_deg: f64,
}

impl Default for Planform {
    /// Lift-Plus-Cruise wing: AR 12.12, S_ref 19.6 m², λ 0.2 (docs/design.md section 4).
    fn default() -> Self {
        Planform {
            semi_span: 7.71,
            root_chord: 2.12,
            taper: 0.2,
            sweep_le_deg: 0.0,
            dihedral_deg: 0.0,
        }
    }
}

impl Planform {
    /// Refuses non-physical values with the parameter named.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let bad = |name, value, why| Err(GeometryError::Parameter { name, value, why });
        if !(self.semi_span.is_finite() && self.semi_span > 0.0) {
            return bad("wing.semi_span", self.semi_span, "must be finite and > 0 m");
        }
        if !(self.root_chord.is_finite() && self.root_chord > 0.0) {
            return bad(
                "wing.root_chord",
                self.root_chord,
                "must be finite and > 0 m",
            );
        }
        if !(self.taper.is_finite() && self.taper > 0.0 && self.taper <= 10.0) {
            return bad("wing.taper", self.taper, "must be in (0, 10]");
        }
        if !(self.sweep_le_deg.is_finite() && self.sweep_le_deg.abs() < 80.0) {
            return bad(
                "wing.sweep_le_deg",
                self.sweep_le_deg,
                "must be within (-80, 80) deg",
            );
        }
        if !(self.dihedral_deg.is_finite() && self.dihedral_deg.abs() < 45.0) {
            return bad(
                "wing.dihedral_deg",
                self.dihedral_deg,
                "must be within (-45, 45) deg",
            );
        }
        Ok(())
    }

    /// Tip chord c_t = λ c_r \[m\].
    pub fn tip_chord(&self) -> f64 {
        self.taper * self.root_chord
    }

    /// Chord at span station y \[m\]: linear from c_r at y = 0 to c_t at y = b/2.
    pub fn chord(&self, y: f64) -> f64 {
        let eta = y / self.semi_span;
        self.root_chord * (1.0 - (1.0 - self.taper) * eta)
    }

    /// Leading-edge x \[m\] at span station y: x_LE = y tan Λ_LE.
    pub fn x_le(&self, y: f64) -> f64 {
        y * self.sweep_le_deg.to_radians().tan()
    }

    /// Leading-edge z \[m\] at span station y: z_LE = y tan Γ.
    pub fn z_le(&self, y: f64) -> f64 {
        y * self.dihedral_deg.to_radians().tan()
    }

    /// Half-wing area S/2 = (b/2) c_r (1 + λ) / 2 \[m²\].
    pub fn half_area(&self) -> f64 {
        0.5 * self.semi_span * self.root_chord * (1.0 + self.taper)
    }

    /// Aspect ratio of the full wing AR = b² / S [-].
    pub fn aspect_ratio(&self) -> f64 {
        let b = 2.0 * self.semi_span;
        b * b / (2.0 * self.half_area())
    }

    /// Mean aerodynamic chord of the trapezoid, (2/3) c_r (1 + λ + λ²)/(1 + λ) \[m\].
    pub fn mean_aerodynamic_chord(&self) -> f64 {
        let l = self.taper;
        2.0 / 3.0 * self.root_chord * (1.0 + l + l * l) / (1.0 + l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_planform_matches_the_study() {
        let p = Planform::default();
        // docs/design.md section 4: AR 12.12, S_ref 19.6 m² for the full wing.
        assert!(
            (p.aspect_ratio() - 12.12).abs() < 0.02,
            "AR {}",
            p.aspect_ratio()
        );
        assert!(
            (2.0 * p.half_area() - 19.6).abs() < 0.05,
            "S {}",
            2.0 * p.half_area()
        );
        assert!((p.tip_chord() - 0.424).abs() < 1e-12);
        assert!((p.chord(p.semi_span) - p.tip_chord()).abs() < 1e-12);
    }

    #[test]
    fn bad_values_are_named() {
        let p = Planform {
            semi_span: -1.0,
            ..Planform::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("wing.semi_span"), "{e}");
        let p = Planform {
            taper: f64::NAN,
            ..Planform::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("wing.taper"));
    }
}
