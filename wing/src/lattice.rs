//! The vortex-lattice grid and its load points (docs/design.md sections 3-4).
//!
//! Panels are indexed (i, j): i = 0..nc chordwise from the leading edge, j = 0..ns
//! spanwise from the root. Chordwise spacing is uniform; spanwise spacing is
//! cosine-clustered toward the tip, y_j = (b/2) sin(π j / (2 ns)), which resolves the tip
//! vortex while keeping the root (a symmetry plane) coarse.

use crate::{GeometryError, Wing};

/// Corner grid of the lattice on the mean camber surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Lattice {
    /// Chordwise panel count.
    pub nc: usize,
    /// Spanwise panel count.
    pub ns: usize,
    /// Chord fractions of the (nc+1) chordwise grid lines, 0 at the LE, 1 at the TE.
    pub xc: Vec<f64>,
    /// Span stations of the (ns+1) spanwise grid lines \[m\], 0 at the root.
    pub y: Vec<f64>,
    /// Panel corners \[m\], `(nc+1) x (ns+1)`, row-major in i: `corners[i * (ns + 1) + j]`.
    pub corners: Vec<[f64; 3]>,
    /// Load point of panel (i, j) \[m\]: midpoint of its bound vortex segment, which lies on
    /// the panel's quarter-chord line (docs/design.md section 3). Row-major: `i * ns + j`.
    pub load_points: Vec<[f64; 3]>,
}

impl Lattice {
    /// Builds the `nc` x `ns` lattice of `wing`.
    pub fn new(wing: &Wing, nc: usize, ns: usize) -> Result<Self, GeometryError> {
        if nc == 0 || ns == 0 {
            return Err(GeometryError::Lattice { nc, ns });
        }
        wing.validate()?;
        let half = wing.planform.semi_span;
        let xc: Vec<f64> = (0..=nc).map(|i| i as f64 / nc as f64).collect();
        let y: Vec<f64> = (0..=ns)
            .map(|j| {
                if j == ns {
                    half
                } else {
                    half * (std::f64::consts::FRAC_PI_2 * j as f64 / ns as f64).sin()
                }
            })
            .collect();
        let mut corners = Vec::with_capacity((nc + 1) * (ns + 1));
        for &x in &xc {
            for &yy in &y {
                corners.push(wing.camber_point(x, yy));
            }
        }
        let mut load_points = Vec::with_capacity(nc * ns);
        for i in 0..nc {
            let xq = xc[i] + 0.25 * (xc[i + 1] - xc[i]);
            for j in 0..ns {
                let a = wing.camber_point(xq, y[j]);
                let b = wing.camber_point(xq, y[j + 1]);
                load_points.push([
                    0.5 * (a[0] + b[0]),
                    0.5 * (a[1] + b[1]),
                    0.5 * (a[2] + b[2]),
                ]);
            }
        }
        Ok(Lattice {
            nc,
            ns,
            xc,
            y,
            corners,
            load_points,
        })
    }

    /// Corner (i, j), i in 0..=nc, j in 0..=ns \[m\].
    pub fn corner(&self, i: usize, j: usize) -> [f64; 3] {
        self.corners[i * (self.ns + 1) + j]
    }

    /// Flat index of panel (i, j) in the per-panel arrays (`load_points`, loads).
    pub fn panel_index(&self, i: usize, j: usize) -> usize {
        i * self.ns + j
    }

    /// Number of panels nc * ns.
    pub fn panel_count(&self) -> usize {
        self.nc * self.ns
    }
}

/// FMI structured name of a per-panel variable, with 1-based indices as the FMI
/// structured naming convention writes arrays: `panel_var("Fz", 0, 11)` is `"Fz[1,12]"`.
pub fn panel_var(prefix: &str, i: usize, j: usize) -> String {
    format!("{prefix}[{},{}]", i + 1, j + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_shape_and_load_points() {
        let w = Wing::default();
        let l = w.lattice(6, 24).unwrap();
        assert_eq!(l.corners.len(), 7 * 25);
        assert_eq!(l.load_points.len(), 144);
        assert_eq!(l.y[0], 0.0);
        assert_eq!(l.y[24], w.planform.semi_span);
        // Clustered toward the tip: the last strip is narrower than the first.
        assert!(l.y[24] - l.y[23] < l.y[1] - l.y[0]);
        // Load point of the first panel lies at 1/4 of the first panel's chord.
        let p = l.load_points[l.panel_index(0, 0)];
        let ym = 0.5 * (l.y[0] + l.y[1]);
        let c = w.planform.chord(ym);
        assert!((p[0] - 0.25 / 6.0 * c).abs() < 1e-12);
        assert!((p[1] - ym).abs() < 1e-12);
        assert_eq!(panel_var("Fz", 0, 11), "Fz[1,12]");
        assert!(w.lattice(0, 3).is_err());
    }
}
