//! Steady lift slope of flat rectangular wings against the converged lifting-surface values
//! of docs/design.md section 9 (Tuck 1993 fit): AR 4: 3.624, AR 8: 4.586 per radian.

use crate::common;
use common::*;

fn check(ar: f64, reference: f64) {
    let meshes = [(4, 8), (8, 16), (16, 32)];
    let slopes: Vec<f64> = meshes
        .iter()
        .map(|&(nc, ns)| lift_slope(flat_rectangular(ar), nc, ns))
        .collect();
    for (m, s) in meshes.iter().zip(&slopes) {
        println!(
            "AR {ar}: {m:?} lattice: CL_alpha = {s:.4} (reference {reference}, {:+.2} %)",
            100.0 * (s / reference - 1.0)
        );
    }
    let order = ((slopes[0] - reference) / (slopes[1] - reference)).log2();
    println!("AR {ar}: observed convergence order toward the reference {order:.2}");
    // Within 2 % on the finest mesh, approaching from above, monotonically.
    let fine = *slopes.last().unwrap();
    assert!(
        (fine / reference - 1.0).abs() < 0.02,
        "AR {ar}: {fine} vs {reference}"
    );
    for w in slopes.windows(2) {
        assert!(w[1] < w[0], "AR {ar}: not monotone {slopes:?}");
    }
    assert!(
        slopes.iter().all(|&s| s > reference),
        "AR {ar}: not from above {slopes:?}"
    );
}

#[test]
fn lift_slope_ar4() {
    check(4.0, 3.624);
}

#[test]
fn lift_slope_ar8() {
    check(8.0, 4.586);
}
