//! The RBE3 map through the load resultants (docs/design.md section 6, load map): G = G_R C
//! and Gᵀ = Cᵀ G_Rᵀ to round-off on the reference box, with 6 resultants per span station of
//! the load grid (144 for the 6 x 24 grid, not its 432 forces).

use fmu_struct::loadmap::LoadMap;
use fmu_struct::wingbox::WingBox;
use struct_interface::WingBoxConfig;
use wing::Wing;

#[test]
fn the_load_map_factors_through_the_resultants_of_each_span_station() {
    let wing = Wing::default();
    let wb = WingBox::new(&wing, &WingBoxConfig::default()).unwrap();
    let lp = wing.lattice(6, 24).unwrap().load_points;
    let g = LoadMap::rbe3(&wb, &lp).unwrap();
    let res = &g.resultants;
    assert_eq!((res.groups, res.dim()), (24, 144));
    let n = g.n_dof;
    // Forces and displacements with every component non-zero.
    let f_lp: Vec<f64> = (0..3 * lp.len())
        .map(|k| ((k * 37) % 101) as f64 - 50.0)
        .collect();
    let u: Vec<f64> = (0..n)
        .map(|k| (((k * 53) % 97) as f64 - 48.0) * 1e-3)
        .collect();
    let (mut direct, mut through) = (vec![0.0; n], vec![0.0; n]);
    g.spread(&f_lp, &mut direct);
    let mut r = vec![0.0; res.dim()];
    res.reduce(&f_lp, &mut r);
    res.spread(&r, &mut through);
    let scale = direct.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let err = direct
        .iter()
        .zip(&through)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(err <= 1e-12 * scale, "G F: {err:e} of {scale:e}");
    let (mut a, mut b) = (vec![0.0; 3 * lp.len()], vec![0.0; 3 * lp.len()]);
    g.gather(&u, &mut a);
    let mut y = vec![0.0; res.dim()];
    res.gather(&u, &mut y);
    res.expand(&y, &mut b);
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let err = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, z)| m.max((x - z).abs()));
    assert!(err <= 1e-12 * scale, "Gᵀ u: {err:e} of {scale:e}");
}
