//! The wing section: a NACA 4-digit section or a tabulated one (the paper's LS(1)-0417), and
//! its thin-airfoil zero-lift angle.
//!
//! The section enters the model twice: the vortex lattice lies on its mean camber line, and
//! the wing box follows its upper and lower surface between the spars. The FMI parameter
//! `wing.section` names it: `NACA 2417` (any 4-digit code, with or without the space; a bare
//! `2417` is read the same) or `LS(1)-0417` (also `GA(W)-1`).

use crate::airfoil::Naca4;
use crate::tabulated::TabulatedSection;
use crate::GeometryError;

/// A wing section (lengths in chords).
#[derive(Debug, Clone, PartialEq)]
pub enum Section {
    /// NACA 4-digit section.
    Naca4(Naca4),
    /// Section from a coordinate table.
    Tabulated(Box<TabulatedSection>),
}

impl Default for Section {
    /// NACA 2417, the section of the baseline case (docs/design.md section 4).
    fn default() -> Self {
        Section::Naca4(Naca4::parse("2417").expect("valid code"))
    }
}

impl Section {
    /// The sections [`Section::parse`] knows besides the 4-digit family.
    pub const TABULATED: [&'static str; 1] = ["LS(1)-0417"];

    /// Reads a section name: `NACA 2417`, `NACA2417`, `2417`, `LS(1)-0417` or `GA(W)-1`
    /// (case and spaces ignored).
    pub fn parse(name: &str) -> Result<Self, GeometryError> {
        let key: String = name
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect::<String>()
            .to_ascii_uppercase();
        match key.as_str() {
            "LS(1)-0417" | "LS(1)0417" | "GA(W)-1" | "LS0417" => {
                Ok(Section::Tabulated(Box::new(TabulatedSection::ls1_0417())))
            }
            _ => {
                let code = key.strip_prefix("NACA").unwrap_or(&key);
                Naca4::parse(code)
                    .map(Section::Naca4)
                    .map_err(|_| GeometryError::Section(name.to_string()))
            }
        }
    }

    /// The canonical name, which [`Section::parse`] reads back: `NACA 2417`, `LS(1)-0417`.
    pub fn name(&self) -> String {
        match self {
            Section::Naca4(n) => format!("NACA {:04}", n.code()),
            Section::Tabulated(t) => t.name.to_string(),
        }
    }

    /// Mean camber z_c/c at chord fraction `x`.
    pub fn camber(&self, x: f64) -> f64 {
        match self {
            Section::Naca4(n) => n.camber(x),
            Section::Tabulated(t) => t.camber_at(x),
        }
    }

    /// Camber slope dz_c/dx [-].
    pub fn camber_slope(&self, x: f64) -> f64 {
        match self {
            Section::Naca4(n) => n.camber_slope(x),
            Section::Tabulated(t) => t.camber_slope_at(x),
        }
    }

    /// Half thickness y_t/c, measured vertically about the camber line.
    pub fn half_thickness(&self, x: f64) -> f64 {
        match self {
            Section::Naca4(n) => n.half_thickness(x),
            Section::Tabulated(t) => t.half_thickness_at(x),
        }
    }

    /// Upper surface z/c = z_c + y_t.
    pub fn upper_z(&self, x: f64) -> f64 {
        self.camber(x) + self.half_thickness(x)
    }

    /// Lower surface z/c = z_c − y_t.
    pub fn lower_z(&self, x: f64) -> f64 {
        self.camber(x) - self.half_thickness(x)
    }

    /// Chord fractions where the camber slope is not smooth (the NACA camber kink at p, the
    /// table stations), which split the quadrature of [`Section::zero_lift_angle_deg`].
    fn breakpoints(&self) -> Vec<f64> {
        match self {
            Section::Naca4(n) if n.m > 0.0 => vec![0.0, n.p, 1.0],
            Section::Naca4(_) => vec![0.0, 1.0],
            Section::Tabulated(t) => t.x.clone(),
        }
    }

    /// Zero-lift angle of the camber line by thin-airfoil theory \[deg\], relative to the
    /// x axis of the section coordinates (Anderson, *Fundamentals of Aerodynamics*, 6th ed.,
    /// eq. 4.61): α_L0 = −(1/π) ∫₀^π (dz_c/dx)(cos θ₀ − 1) dθ₀ with x = (1 − cos θ₀)/2.
    /// Integrated by 12-point Gauss-Legendre rules on the θ₀ intervals between the
    /// breakpoints of the camber slope.
    pub fn zero_lift_angle_deg(&self) -> f64 {
        let (nodes, weights) = gauss_legendre_12();
        let theta = |x: f64| (1.0 - 2.0 * x).clamp(-1.0, 1.0).acos();
        let bp = self.breakpoints();
        let mut integral = 0.0;
        for w in bp.windows(2) {
            let (a, b) = (theta(w[0]), theta(w[1]));
            let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
            for (t, wt) in nodes.iter().zip(&weights) {
                let th = mid + half * t;
                let x = 0.5 * (1.0 - th.cos());
                integral += wt * half * self.camber_slope(x) * (th.cos() - 1.0);
            }
        }
        (-integral / std::f64::consts::PI).to_degrees()
    }

    /// Numbers that identify the section (for caches keyed by the geometry).
    pub fn fingerprint(&self) -> Vec<u64> {
        match self {
            Section::Naca4(n) => vec![0, n.m.to_bits(), n.p.to_bits(), n.t.to_bits()],
            Section::Tabulated(t) => {
                let mut k = vec![1];
                k.extend(
                    t.x.iter()
                        .chain(&t.camber)
                        .chain(&t.half_thickness)
                        .map(|v| v.to_bits()),
                );
                k
            }
        }
    }
}

/// Nodes and weights of the 12-point Gauss-Legendre rule on [−1, 1], by Newton's method on
/// P₁₂ from the Chebyshev-like first guesses cos(π (k − ¼)/(n + ½)) (Press et al.,
/// *Numerical Recipes*, 3rd ed., section 4.6).
fn gauss_legendre_12() -> ([f64; 12], [f64; 12]) {
    const N: usize = 12;
    let (mut x, mut w) = ([0.0; N], [0.0; N]);
    for k in 0..N {
        let mut z = (std::f64::consts::PI * (k as f64 + 0.75) / (N as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for j in 2..=N {
                let p2 = ((2 * j - 1) as f64 * z * p1 - (j - 1) as f64 * p0) / j as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = N as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[k] = z;
        w[k] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for n in ["NACA 2417", "naca0012", "4417", "LS(1)-0417", "ga(w)-1"] {
            let s = Section::parse(n).unwrap();
            assert_eq!(Section::parse(&s.name()).unwrap(), s, "{n}");
        }
        assert_eq!(Section::parse("2417").unwrap().name(), "NACA 2417");
        assert_eq!(Section::parse("GA(W)-1").unwrap().name(), "LS(1)-0417");
        for bad in ["NACA 24", "LS(1)-0413", "", "2400"] {
            assert!(Section::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn gauss_rule_integrates_polynomials_to_degree_23() {
        let (x, w) = gauss_legendre_12();
        assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14);
        let i22: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(22)).sum();
        assert!((i22 - 2.0 / 23.0).abs() < 1e-14, "{i22}");
    }
}
