//! Sections given by a coordinate table: the NASA LS(1)-0417 (GA(W)-1) of the paper's wing,
//! interpolated by monotone piecewise-cubic Hermite polynomials.
//!
//! The table gives the upper and lower surface heights z/c at common chord stations x/c. The
//! mean camber line is their average and the half thickness half their difference at each
//! station (the usual definition for tabulated sections, thickness measured vertically);
//! both are interpolated between the stations with the shape-preserving PCHIP of Fritsch and
//! Carlson (*Monotone piecewise cubic interpolation*, SIAM J. Numer. Anal. 17, 1980), with
//! the weighted-harmonic-mean interior slopes of Fritsch and Butland (1984) and the
//! one-sided three-point end slopes (the interpolant SciPy calls `PchipInterpolator`). PCHIP
//! neither overshoots the table between stations nor needs a global solve.

/// A section defined by a coordinate table (all lengths in chords).
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedSection {
    /// Name, e.g. `LS(1)-0417`.
    pub name: &'static str,
    /// Where the coordinates come from.
    pub source: &'static str,
    /// Chord stations x/c, strictly increasing from 0 to 1.
    pub x: Vec<f64>,
    /// Mean camber z_c/c at the stations.
    pub camber: Vec<f64>,
    /// Half thickness y_t/c at the stations.
    pub half_thickness: Vec<f64>,
    camber_slopes: Vec<f64>,
    thickness_slopes: Vec<f64>,
}

/// NASA LS(1)-0417 (GA(W)-1) design coordinates, NASA TN D-7428 (McGhee and Beasley, 1973),
/// table I: x/c, z/c of the upper surface, z/c of the lower surface.
const LS1_0417: [(f64, f64, f64); 38] = [
    (0.0, 0.0, 0.0),
    (0.002, 0.01300, -0.00974),
    (0.005, 0.02035, -0.01444),
    (0.0125, 0.03069, -0.02052),
    (0.025, 0.04165, -0.02691),
    (0.0375, 0.04974, -0.03191),
    (0.05, 0.05600, -0.03569),
    (0.075, 0.06561, -0.04209),
    (0.1, 0.07309, -0.04700),
    (0.125, 0.07909, -0.05087),
    (0.15, 0.08413, -0.05426),
    (0.175, 0.08848, -0.05700),
    (0.2, 0.09209, -0.05926),
    (0.25, 0.09778, -0.06265),
    (0.3, 0.10169, -0.06448),
    (0.35, 0.10409, -0.06517),
    (0.4, 0.10500, -0.06483),
    (0.45, 0.10456, -0.06344),
    (0.5, 0.10269, -0.06091),
    (0.55, 0.09917, -0.05683),
    (0.575, 0.09674, -0.05396),
    (0.6, 0.09374, -0.05061),
    (0.625, 0.09013, -0.04678),
    (0.65, 0.08604, -0.04265),
    (0.675, 0.08144, -0.03830),
    (0.7, 0.07639, -0.03383),
    (0.725, 0.07096, -0.02930),
    (0.75, 0.06517, -0.02461),
    (0.775, 0.05913, -0.02030),
    (0.8, 0.05291, -0.01587),
    (0.825, 0.04644, -0.01191),
    (0.85, 0.03983, -0.00852),
    (0.875, 0.03313, -0.00565),
    (0.9, 0.02639, -0.00352),
    (0.925, 0.01965, -0.00248),
    (0.95, 0.01287, -0.00257),
    (0.975, 0.00604, -0.00396),
    (1.0, -0.00074, -0.00783),
];

impl TabulatedSection {
    /// The NASA LS(1)-0417 (GA(W)-1), 17 % thick, of the paper's Lift-Plus-Cruise wing.
    pub fn ls1_0417() -> Self {
        let x: Vec<f64> = LS1_0417.iter().map(|r| r.0).collect();
        let camber: Vec<f64> = LS1_0417.iter().map(|r| 0.5 * (r.1 + r.2)).collect();
        let half: Vec<f64> = LS1_0417.iter().map(|r| 0.5 * (r.1 - r.2)).collect();
        Self::new(
            "LS(1)-0417",
            "NASA TN D-7428 (McGhee and Beasley 1973), table I",
            x,
            camber,
            half,
        )
    }

    /// A section from its stations, camber and half thickness (lengths in chords).
    ///
    /// # Panics
    /// If the lengths differ, there are fewer than two stations or the stations are not
    /// strictly increasing (built-in tables only).
    pub fn new(
        name: &'static str,
        source: &'static str,
        x: Vec<f64>,
        camber: Vec<f64>,
        half_thickness: Vec<f64>,
    ) -> Self {
        assert!(
            x.len() >= 2 && x.len() == camber.len() && x.len() == half_thickness.len(),
            "table {name}: inconsistent lengths"
        );
        assert!(
            x.windows(2).all(|w| w[1] > w[0]),
            "table {name}: stations must increase"
        );
        let camber_slopes = pchip_slopes(&x, &camber);
        let thickness_slopes = pchip_slopes(&x, &half_thickness);
        TabulatedSection {
            name,
            source,
            x,
            camber,
            half_thickness,
            camber_slopes,
            thickness_slopes,
        }
    }

    /// Mean camber z_c/c at chord fraction `x` (clamped to \[0, 1\]).
    pub fn camber_at(&self, x: f64) -> f64 {
        hermite(&self.x, &self.camber, &self.camber_slopes, x).0
    }

    /// Camber slope dz_c/dx [-] (derivative of the interpolant).
    pub fn camber_slope_at(&self, x: f64) -> f64 {
        hermite(&self.x, &self.camber, &self.camber_slopes, x).1
    }

    /// Half thickness y_t/c at chord fraction `x` (clamped to \[0, 1\]).
    pub fn half_thickness_at(&self, x: f64) -> f64 {
        hermite(&self.x, &self.half_thickness, &self.thickness_slopes, x).0
    }
}

/// PCHIP slopes at the stations (Fritsch and Butland 1984 interior formula; one-sided
/// three-point end formula with the shape-preserving limits of Moler, *Numerical Computing
/// with MATLAB*, section 3.4).
fn pchip_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let delta: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    if n == 2 {
        return vec![delta[0]; 2];
    }
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        let (a, b) = (delta[k - 1], delta[k]);
        if a * b > 0.0 {
            let (w1, w2) = (2.0 * h[k] + h[k - 1], h[k] + 2.0 * h[k - 1]);
            d[k] = (w1 + w2) / (w1 / a + w2 / b);
        }
    }
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
        let s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if s * d0 <= 0.0 {
            0.0
        } else if d0 * d1 <= 0.0 && s.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            s
        }
    };
    d[0] = end(h[0], h[1], delta[0], delta[1]);
    d[n - 1] = end(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
    d
}

/// Value and derivative at `t` of the cubic Hermite interpolant through (x_k, y_k) with
/// slopes d_k; `t` is clamped to the table.
fn hermite(x: &[f64], y: &[f64], d: &[f64], t: f64) -> (f64, f64) {
    let n = x.len();
    let t = t.clamp(x[0], x[n - 1]);
    let k = match x.partition_point(|&v| v <= t) {
        0 => 0,
        p => (p - 1).min(n - 2),
    };
    let h = x[k + 1] - x[k];
    let s = (t - x[k]) / h;
    let (s2, s3) = (s * s, s * s * s);
    let (h00, h10, h01, h11) = (
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    );
    let value = h00 * y[k] + h10 * h * d[k] + h01 * y[k + 1] + h11 * h * d[k + 1];
    let (g00, g10, g01, g11) = (
        6.0 * s2 - 6.0 * s,
        3.0 * s2 - 4.0 * s + 1.0,
        -6.0 * s2 + 6.0 * s,
        3.0 * s2 - 2.0 * s,
    );
    let slope = (g00 * y[k] + g01 * y[k + 1]) / h + g10 * d[k] + g11 * d[k + 1];
    (value, slope)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interpolant_reproduces_the_table_and_its_slope() {
        let s = TabulatedSection::ls1_0417();
        for (k, &x) in s.x.iter().enumerate() {
            assert!((s.camber_at(x) - s.camber[k]).abs() < 1e-15);
            assert!((s.half_thickness_at(x) - s.half_thickness[k]).abs() < 1e-15);
        }
        // 17 % thick at 40 % chord, maximum camber 2.2 % at 65 % chord (the aft-loaded design).
        assert!((2.0 * s.half_thickness_at(0.4) - 0.16983).abs() < 1e-12);
        let (xm, zm) = (0..=1000)
            .map(|k| k as f64 / 1000.0)
            .map(|x| (x, s.camber_at(x)))
            .fold((0.0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
        assert!(
            (0.6..0.7).contains(&xm) && (zm - 0.0217).abs() < 3e-4,
            "max camber {zm} at {xm}"
        );
        let h = 1e-7;
        for x in [0.01, 0.13, 0.42, 0.66, 0.97] {
            let fd = (s.camber_at(x + h) - s.camber_at(x - h)) / (2.0 * h);
            assert!(
                (fd - s.camber_slope_at(x)).abs() < 1e-6,
                "slope at {x}: {fd} vs {}",
                s.camber_slope_at(x)
            );
        }
    }

    #[test]
    fn pchip_does_not_overshoot_monotone_data() {
        let x = vec![0.0, 0.1, 0.2, 0.9, 1.0];
        let y = vec![0.0, 0.0, 1.0, 1.0, 1.0];
        let s = TabulatedSection::new("step", "test", x, y.clone(), y);
        for k in 0..=1000 {
            let v = s.camber_at(k as f64 / 1000.0);
            assert!((-1e-15..=1.0 + 1e-15).contains(&v), "{v}");
        }
    }
}
