//! RBE3 load mapping: force and moment equivalence for random loads, and rigid-body motion
//! recovered at the load points through the transpose.

use fmu_struct::loadmap::{LoadMap, LoadMapError};
use fmu_struct::wingbox::{WingBox, WingBoxConfig};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wing::Wing;

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn setup() -> (WingBox, Vec<[f64; 3]>, LoadMap) {
    let wing = Wing::default();
    let wb = WingBox::new(&wing, &WingBoxConfig::default()).unwrap();
    let lp = wing.lattice(6, 24).unwrap().load_points;
    let g = LoadMap::rbe3(&wb, &lp).unwrap();
    (wb, lp, g)
}

#[test]
fn nodal_forces_and_moments_equal_the_applied_ones() {
    let (wb, lp, g) = setup();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let o = [0.3, -1.0, 0.2]; // an arbitrary moment centre
    let mut f = vec![0.0; wb.mesh.dof_count()];
    for trial in 0..5 {
        let loads: Vec<f64> = (0..3 * lp.len())
            .map(|_| rng.random_range(-100.0..100.0))
            .collect();
        g.spread(&loads, &mut f);
        let (mut fa, mut ma, mut fn_, mut mn) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
        for (p, x) in lp.iter().enumerate() {
            let fp = [loads[3 * p], loads[3 * p + 1], loads[3 * p + 2]];
            let m = cross([x[0] - o[0], x[1] - o[1], x[2] - o[2]], fp);
            for d in 0..3 {
                fa[d] += fp[d];
                ma[d] += m[d];
            }
        }
        for (n, x) in wb.mesh.nodes.iter().enumerate() {
            let fi = [f[6 * n], f[6 * n + 1], f[6 * n + 2]];
            assert_eq!(
                [f[6 * n + 3], f[6 * n + 4], f[6 * n + 5]],
                [0.0; 3],
                "no nodal moments"
            );
            let m = cross([x[0] - o[0], x[1] - o[1], x[2] - o[2]], fi);
            for d in 0..3 {
                fn_[d] += fi[d];
                mn[d] += m[d];
            }
        }
        let fscale = fa.iter().map(|v: &f64| v.abs()).fold(0.0, f64::max);
        let mscale = ma.iter().map(|v: &f64| v.abs()).fold(0.0, f64::max);
        let ferr = (0..3).map(|d| (fn_[d] - fa[d]).abs()).fold(0.0, f64::max) / fscale;
        let merr = (0..3).map(|d| (mn[d] - ma[d]).abs()).fold(0.0, f64::max) / mscale;
        println!("trial {trial}: force error {ferr:.2e}, moment error {merr:.2e} (relative)");
        assert!(ferr < 1e-10 && merr < 1e-10, "{ferr} {merr}");
        // Each single load point also has zero moment about itself (docs/design.md section 6).
    }
    let p = 37;
    let mut one = vec![0.0; 3 * lp.len()];
    one[3 * p + 2] = 1.0;
    g.spread(&one, &mut f);
    let mut m = [0.0; 3];
    for (n, x) in wb.mesh.nodes.iter().enumerate() {
        let mi = cross(
            [x[0] - lp[p][0], x[1] - lp[p][1], x[2] - lp[p][2]],
            [f[6 * n], f[6 * n + 1], f[6 * n + 2]],
        );
        (0..3).for_each(|d| m[d] += mi[d]);
    }
    assert!(m.iter().all(|v| v.abs() < 1e-12), "{m:?}");
}

#[test]
fn transpose_recovers_rigid_body_motion() {
    let (wb, lp, g) = setup();
    let t = [0.01, -0.02, 0.03];
    let th = [0.002, -0.001, 0.003];
    let mut u = vec![0.0; wb.mesh.dof_count()];
    for (n, x) in wb.mesh.nodes.iter().enumerate() {
        let r = cross(th, *x);
        for d in 0..3 {
            u[6 * n + d] = t[d] + r[d];
            u[6 * n + 3 + d] = th[d];
        }
    }
    let mut ulp = vec![0.0; 3 * lp.len()];
    g.gather(&u, &mut ulp);
    let mut worst: f64 = 0.0;
    for (p, x) in lp.iter().enumerate() {
        let r = cross(th, *x);
        for d in 0..3 {
            worst = worst.max((ulp[3 * p + d] - (t[d] + r[d])).abs());
        }
    }
    println!("largest rigid-motion error at the load points: {worst:.2e} m (motion ~3e-2 m)");
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn load_points_outside_the_box_are_refused() {
    let (wb, _, _) = setup();
    let e = LoadMap::rbe3(&wb, &[[0.5, 1.0, 0.0], [0.5, 9.0, 0.0]]).unwrap_err();
    assert!(
        matches!(e, LoadMapError::OutsideSpan { index: 1, .. }),
        "{e}"
    );
}
