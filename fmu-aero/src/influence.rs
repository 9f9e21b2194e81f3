//! Biot-Savart influence of straight vortex segments and of vortex-ring grids, with the
//! symmetry plane y = 0 represented by image rings (Katz & Plotkin, *Low-Speed
//! Aerodynamics*, 2nd ed., section 10.4.5, eq. 10.115, and section 12.3).
//!
//! Image rings: the image of a ring in the plane y = 0 is its mirror image traversed in the
//! opposite sense, so that the mirrored half wing lifts the same way. With M = diag(1, −1, 1)
//! its velocity at p is M v(M p), where v is the velocity of the real ring: the normal
//! influence of the image at (p, n) equals the real ring's influence at (M p, M n). Every
//! influence below is therefore the sum over the two targets (p, n) and (M p, M n).
//!
//! Core cut-off (K&P section 10.4.5): a segment induces nothing at points closer to its line
//! than `CORE_CUTOFF` times its length (this removes the 0/0 of points on the line, where
//! the exact velocity is zero outside the segment and singular on it).

use crate::dual::Real;
use crate::geometry::{cross, dot, mirror, sub, VortexLattice};
use faer::Mat;

/// Relative core radius of the cut-off: h < CORE_CUTOFF · |r0| gives zero velocity [-].
pub const CORE_CUTOFF: f64 = 1e-8;

/// 1/(4π).
pub const INV_FOUR_PI: f64 = 0.25 / std::f64::consts::PI;

/// Velocity [m/s per m²/s of circulation] induced at `p` by a straight vortex segment from
/// `a` to `b` with unit circulation (K&P eq. 10.115):
/// v = (1/4π) (r1 × r2)/|r1 × r2|² · r0·(r1/|r1| − r2/|r2|), r0 = b − a, r1 = p − a, r2 = p − b.
pub fn segment_velocity<S: Real>(p: [S; 3], a: [S; 3], b: [S; 3]) -> [S; 3] {
    let r1 = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let r2 = [p[0] - b[0], p[1] - b[1], p[2] - b[2]];
    let r0 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let c = [
        r1[1] * r2[2] - r1[2] * r2[1],
        r1[2] * r2[0] - r1[0] * r2[2],
        r1[0] * r2[1] - r1[1] * r2[0],
    ];
    let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let l2 = r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2];
    if c2.value() <= CORE_CUTOFF * CORE_CUTOFF * l2.value() * l2.value() {
        return [S::cst(0.0); 3];
    }
    let n1 = (r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]).sqrt();
    let n2 = (r2[0] * r2[0] + r2[1] * r2[1] + r2[2] * r2[2]).sqrt();
    let k = (r0[0] * (r1[0] / n1 - r2[0] / n2)
        + r0[1] * (r1[1] / n1 - r2[1] / n2)
        + r0[2] * (r1[2] / n1 - r2[2] / n2))
        / c2
        * INV_FOUR_PI;
    [c[0] * k, c[1] * k, c[2] * k]
}

/// Normal influence n·v of the segment between two nodes whose position vectors relative to
/// the target are `ra` = p − a and `rb` = p − b, with inverse lengths `ia` = 1/|ra`|,
/// `ib` = 1/|rb| (K&P eq. 10.115, nodes shared between the segments of a grid).
#[inline(always)]
fn segment_normal(ra: [f64; 3], ia: f64, rb: [f64; 3], ib: f64, n: [f64; 3]) -> f64 {
    let c = cross(ra, rb);
    let c2 = dot(c, c);
    let r0 = sub(ra, rb); // = b − a
    let l2 = dot(r0, r0);
    if c2 <= CORE_CUTOFF * CORE_CUTOFF * l2 * l2 {
        return 0.0;
    }
    let k = r0[0] * (ra[0] * ia - rb[0] * ib)
        + r0[1] * (ra[1] * ia - rb[1] * ib)
        + r0[2] * (ra[2] * ia - rb[2] * ib);
    dot(n, c) * k / c2 * INV_FOUR_PI
}

/// Bound influence matrix A [-]: A[p, q] = normal velocity at collocation point p induced by
/// ring q of unit circulation and by its image (K&P eq. 12.25, section 12.3). Each segment
/// of the ring grid is evaluated once per target and shared by the two rings it bounds.
pub fn bound_influence(lat: &VortexLattice) -> Mat<f64> {
    let (nc, ns) = (lat.nc, lat.ns);
    let n = nc * ns;
    let n1 = ns + 1;
    let nodes = (nc + 1) * n1;
    let mut a = Mat::<f64>::zeros(n, n);
    let mut r = vec![[0.0; 3]; nodes];
    let mut inv = vec![0.0; nodes];
    // Spanwise segments (i, j): node (i, j) -> (i, j+1); streamwise (i, j): (i, j) -> (i+1, j).
    let mut span = vec![0.0; (nc + 1) * ns];
    let mut stream = vec![0.0; nc * n1];
    for p in 0..n {
        for image in [false, true] {
            let (x, nv) = if image {
                (mirror(lat.collocation[p]), mirror(lat.normals[p]))
            } else {
                (lat.collocation[p], lat.normals[p])
            };
            for (k, node) in lat.ring_nodes.iter().enumerate() {
                r[k] = sub(x, *node);
                let l = dot(r[k], r[k]).sqrt();
                inv[k] = if l > 0.0 { 1.0 / l } else { 0.0 };
            }
            for i in 0..=nc {
                for j in 0..ns {
                    let (ka, kb) = (i * n1 + j, i * n1 + j + 1);
                    span[i * ns + j] = segment_normal(r[ka], inv[ka], r[kb], inv[kb], nv);
                }
            }
            for i in 0..nc {
                for j in 0..n1 {
                    let (ka, kb) = (i * n1 + j, (i + 1) * n1 + j);
                    stream[i * n1 + j] = segment_normal(r[ka], inv[ka], r[kb], inv[kb], nv);
                }
            }
            for i in 0..nc {
                for j in 0..ns {
                    // Ring A(i,j) -> B(i,j+1) -> C(i+1,j+1) -> D(i+1,j) -> A.
                    let v = span[i * ns + j] + stream[i * n1 + j + 1]
                        - span[(i + 1) * ns + j]
                        - stream[i * n1 + j];
                    a[(p, i * ns + j)] += v;
                }
            }
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ring influence straight from eq. 10.115, segment by segment, with explicit image rings.
    fn ring_normal_direct(lat: &VortexLattice, p: usize, q: usize) -> f64 {
        let (i, j) = (q / lat.ns, q % lat.ns);
        let c = [
            lat.node(i, j),
            lat.node(i, j + 1),
            lat.node(i + 1, j + 1),
            lat.node(i + 1, j),
        ];
        let x = lat.collocation[p];
        let mut v = [0.0; 3];
        for s in 0..4 {
            let u = segment_velocity(x, c[s], c[(s + 1) % 4]);
            // Image ring: mirrored corners, traversed in the opposite sense.
            let w = segment_velocity(x, mirror(c[(s + 1) % 4]), mirror(c[s]));
            for d in 0..3 {
                v[d] += u[d] + w[d];
            }
        }
        dot(v, lat.normals[p])
    }

    #[test]
    fn shared_segments_and_images_match_direct_rings() {
        let w = wing::Wing::default();
        let lat = VortexLattice::new(&w, 3, 5).unwrap();
        let a = bound_influence(&lat);
        for p in 0..15 {
            for q in 0..15 {
                let d = ring_normal_direct(&lat, p, q);
                assert!(
                    (a[(p, q)] - d).abs() < 1e-12 * (1.0 + d.abs()),
                    "{p} {q} {} {d}",
                    a[(p, q)]
                );
            }
        }
        // A ring induces downwash inside itself: the diagonal is negative.
        assert!((0..15).all(|p| a[(p, p)] < 0.0));
    }

    #[test]
    fn infinite_line_limit() {
        // A long segment approaches the 2-D vortex Γ/(2π h) at its middle.
        let v = segment_velocity([0.0, 0.0, 1.0], [0.0, -1e6, 0.0], [0.0, 1e6, 0.0]);
        assert!(
            (v[0] - 1.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-9,
            "{v:?}"
        );
        // On the line's extension: zero, no NaN.
        let v = segment_velocity([0.0, 2.0, 0.0], [0.0, -1.0, 0.0], [0.0, 1.0, 0.0]);
        assert_eq!(v, [0.0; 3]);
    }
}
