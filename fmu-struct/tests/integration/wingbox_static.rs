//! Reference wing box: mass, total lift and root moment, and static tip deflection under a
//! uniform lift against a box-beam hand calculation.
//!
//! Hand calculation (Megson, *Aircraft Structures for Engineering Students*, 4th ed., 2007,
//! section 15.1 for thin-walled sections and section 16.1 / Timoshenko & Gere, *Mechanics of
//! Materials*, section 9.4, moment-area method for the deflection):
//!
//! 1. Section at span y: chord c(y) = c_r (1 − (1 − λ) y/(b/2)). The box is the two skins
//!    z_u(ξ) c, z_l(ξ) c for ξ in [x_f, x_r] (NACA 4-digit, thickness applied vertically, the
//!    same mid-surfaces as the shell mesh) with thickness t_s, and two vertical spar webs of
//!    thickness t_w at ξ = x_f and x_r.
//! 2. Thin-walled properties by numerical line integrals along the walls (ds = √(1 + z'²) dx):
//!    A = Σ ∫ t ds, centroid z̄ = Σ ∫ t z ds / A, second moment about the horizontal centroidal
//!    axis I(y) = Σ ∫ t (z − z̄)² ds (+ the webs' t_w h³/12 by the same integral). Spanwise
//!    bending stresses in the skins: EI with E (not the plate modulus), since the skins are
//!    free to contract chordwise.
//! 3. Uniform pressure p over the chord: q(y) = p c(y) [N/m]; moment
//!    M(y) = ∫_y^{b/2} (η − y) q(η) dη; curvature w'' = M/(E I); clamped root w(0) = w'(0) = 0;
//!    tip deflection w(b/2) = ∫_0^{b/2} (b/2 − y) M(y)/(E I(y)) dy (moment-area theorem),
//!    integrated with the trapezoidal rule on 2000 intervals. Shear deflection and shear lag
//!    are neglected (a few per cent for this slender box).

use crate::common::uniform_lift;
use fmu_struct::model::{StructConfig, StructModel, StructuralModel};
use wing::Wing;

/// Second moment of area I [m⁴] of the box section at chord c (step 2 of the module docs).
fn box_inertia(wing: &Wing, c: f64, xf: f64, xr: f64, ts: f64, tw: f64) -> f64 {
    let a = &wing.airfoil;
    let n = 400;
    // Wall pieces as (z [m] at the midpoint, t ds [m²]).
    let mut pieces: Vec<(f64, f64)> = Vec::new();
    for surf in [true, false] {
        let z = |xi: f64| c * if surf { a.upper_z(xi) } else { a.lower_z(xi) };
        for k in 0..n {
            let (x0, x1) = (
                xf + (xr - xf) * k as f64 / n as f64,
                xf + (xr - xf) * (k + 1) as f64 / n as f64,
            );
            let (z0, z1) = (z(x0), z(x1));
            let ds = ((c * (x1 - x0)).powi(2) + (z1 - z0).powi(2)).sqrt();
            pieces.push((0.5 * (z0 + z1), ts * ds));
        }
    }
    for xi in [xf, xr] {
        let (zl, zu) = (c * a.lower_z(xi), c * a.upper_z(xi));
        for k in 0..n {
            let z = zl + (zu - zl) * (k as f64 + 0.5) / n as f64;
            pieces.push((z, tw * (zu - zl) / n as f64));
        }
    }
    let area: f64 = pieces.iter().map(|p| p.1).sum();
    let zbar: f64 = pieces.iter().map(|p| p.0 * p.1).sum::<f64>() / area;
    pieces.iter().map(|(z, da)| da * (z - zbar).powi(2)).sum()
}

#[test]
fn static_tip_deflection_matches_box_beam_theory() {
    let cfg = StructConfig::default();
    let wing = cfg.wing.clone();
    let b = &cfg.wing_box;
    let p = 1000.0;
    let lift = uniform_lift(&wing, cfg.nc, cfg.ns, p);
    let mut model = StructModel::new(cfg.clone()).unwrap();
    model.initialize(&lift, &[]).unwrap();
    let fe = model.outputs().tip_dz;

    let pl = &wing.planform;
    let half = pl.semi_span;
    let n = 2000;
    let h = half / n as f64;
    let ys: Vec<f64> = (0..=n).map(|k| k as f64 * h).collect();
    let q: Vec<f64> = ys.iter().map(|&y| p * pl.chord(y)).collect();
    // M(y) = ∫_y^{b/2} (η − y) q(η) dη, trapezoidal.
    let moment = |k0: usize| -> f64 {
        (k0..n)
            .map(|k| 0.5 * h * ((ys[k] - ys[k0]) * q[k] + (ys[k + 1] - ys[k0]) * q[k + 1]))
            .sum()
    };
    let kappa: Vec<f64> = (0..=n)
        .map(|k| {
            let i = box_inertia(
                &wing,
                pl.chord(ys[k]),
                b.front_spar,
                b.rear_spar,
                b.skin_thickness,
                b.spar_thickness,
            );
            moment(k) / (b.material.e * i)
        })
        .collect();
    let hand: f64 = (0..n)
        .map(|k| 0.5 * h * ((half - ys[k]) * kappa[k] + (half - ys[k + 1]) * kappa[k + 1]))
        .sum();
    let i_root = box_inertia(
        &wing,
        pl.root_chord,
        b.front_spar,
        b.rear_spar,
        b.skin_thickness,
        b.spar_thickness,
    );
    let total: f64 = lift.fz.iter().sum();
    let rbm_hand = moment(0);
    println!(
        "reference wing box: mass {:.2} kg (shell mesh {} cells)",
        model.mass(),
        model.prepared().wing_box.mesh.quads.len()
    );
    println!(
        "uniform lift {p} Pa: total {total:.1} N (exact p S/2 = {:.1} N)",
        p * pl.half_area()
    );
    println!(
        "root I = {i_root:.4e} m^4; hand tip deflection {hand:.5} m, shell {fe:.5} m, ratio {:.4}",
        fe / hand
    );
    println!(
        "root bending moment: shell {:.1} N·m, hand ∫ y q dy {rbm_hand:.1} N·m",
        model.outputs().root_bending_moment
    );
    // Measured ratio 1.0346 (shear deflection and shear lag, left out of the hand
    // calculation, soften the box); bound three times the measured 3.5 %.
    assert!((fe / hand - 1.0).abs() < 0.10, "shell {fe} vs hand {hand}");
    // The panels tile the planform: the total lift is p S/2 to round-off.
    let exact_lift = p * pl.half_area();
    println!(
        "total lift relative to p S/2: {:.1e}",
        total / exact_lift - 1.0
    );
    assert!(
        // Measured 5.6e-16; bound three times that.
        (total / exact_lift - 1.0).abs() < 1.7e-15,
        "{total} vs {exact_lift}"
    );
    // In static equilibrium the root moment is the moment of the panel loads at their load
    // points, Σ y F_z, to round-off; and that discrete moment is the hand integral ∫ y q dy up
    // to the lumping of the pressure onto 24 spanwise load points.
    let lp = &model.prepared().load_points;
    let discrete: f64 = lp.iter().zip(&lift.fz).map(|(x, f)| x[1] * f).sum();
    let rbm = model.outputs().root_bending_moment;
    println!(
        "root moment: shell - sum y Fz {:.1e} relative; sum y Fz - hand {:.2e} relative",
        rbm / discrete - 1.0,
        discrete / rbm_hand - 1.0
    );
    // Measured 2.0e-11 (the root reaction from K u) and 8.2e-4; bounds three times those.
    assert!((rbm / discrete - 1.0).abs() < 6e-11, "{rbm} vs {discrete}");
    assert!(
        (discrete / rbm_hand - 1.0).abs() < 2.5e-3,
        "{discrete} vs {rbm_hand}"
    );
    // Mass: aluminium box of the reference (mesh geometry Σ ρ h A), 1ᵀM1 of the assembled M.
    let mesh_mass = model.prepared().wing_box.mesh_mass();
    assert!(
        (model.mass() / mesh_mass - 1.0).abs() < 1e-10,
        "{} vs {mesh_mass}",
        model.mass()
    );
}
