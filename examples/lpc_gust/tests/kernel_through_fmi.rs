//! The response-kernel solver and the structural substeps through FMI: the packaged units,
//! set to the kernel (`aero.solver = kernel`, convected frame, second-order scheme) and to
//! Newmark substeps with the load interpolated linearly, stepped by the master, give the same
//! histories bit for bit as the same solvers called in-process, with and without tangents.

use fmu_aero::Scheme;
use lpc_gust::system::Case;
use lpc_gust::{run_in_process, AeroStep, CaseOptions, CoSimCase, FlightPoint, Numerics};
use struct_interface::{LoadInterpolation, Substeps};

fn options(tangents: bool) -> CaseOptions {
    let case = Case::paper();
    CaseOptions {
        stop_time: 0.3,
        mesh_cells: Some((4, 2, 2)),
        modes: 20,
        tangents,
        setup: case.setup.clone(),
        numerics: Numerics {
            refine: (2, 1),
            // 24 m of wake: 0.3 s of travel at 60 m/s and the lattice.
            aero: AeroStep::Convected {
                row_length: 0.25,
                rows: 96,
            },
            scheme: Scheme::SECOND_ORDER,
            kernel: true,
            substeps: Substeps {
                count: 3,
                loads: LoadInterpolation::Linear,
            },
        },
        ..CaseOptions::default()
    }
}

#[test]
fn kernel_and_substeps_through_the_master_equal_the_in_process_run_bit_for_bit() {
    let point = FlightPoint {
        v_inf: 57.0,
        gust_length: 4.4,
        gust_peak: 14.0,
    };
    for (file, tangents) in [("system.ssd", false), ("system_gradients.ssd", true)] {
        let opts = options(tangents);
        let sim = CoSimCase::load(&Case::paper().file(file), &opts)
            .expect("packaged units: run `cargo xtask package --fixtures` first");
        let a = sim.run(point).unwrap();
        let b = run_in_process(point, &opts).unwrap();
        assert_eq!(a.trajectories.time, b.trajectories.time);
        assert_eq!(a.trajectories.lift, b.trajectories.lift, "{file}: lift");
        assert_eq!(a.trajectories.tip_dz, b.trajectories.tip_dz, "{file}: tip");
        assert_eq!(
            a.trajectories.strain_energy, b.trajectories.strain_energy,
            "{file}: strain energy"
        );
        assert_eq!(a.qois, b.qois, "{file}: QoIs and their gradients");
        if tangents {
            assert_eq!(
                a.trajectories.tip_dz_tangent, b.trajectories.tip_dz_tangent,
                "{file}: tip tangents"
            );
            let g = a.qois.max_tip_dz_gradient.expect("gradient");
            assert!(g.iter().all(|v| v.is_finite() && *v != 0.0), "{g:?}");
        }
        // The gust moves the wing: the run is not trivially equal.
        let peak = a.trajectories.tip_dz.iter().fold(0.0f64, |m, x| m.max(*x));
        assert!(peak > a.trajectories.tip_dz[0], "no response: {peak}");
        println!(
            "{file}: {} points equal, max tip {peak:.6} m",
            a.trajectories.time.len()
        );
    }
}

/// The companion script's maximum displacement (the KS aggregate of every degree of freedom,
/// `struct.ks_rho` = 300, reduced over the communication points by `ks`) through the master
/// equals the in-process run's bit for bit, with the modal model rebuilding the full
/// displacement at each step and gravity on (the constant load's static correction); it
/// bounds the tip rib's maximum from above.
#[test]
fn the_ks_displacement_through_the_master_equals_the_in_process_run() {
    let mut opts = options(false);
    opts.setup.ks_max_displacement = true;
    opts.setup.gravity = lpc_gust::setup::STANDARD_GRAVITY;
    let point = FlightPoint::NOMINAL;
    let sim = CoSimCase::load(&Case::paper().file("system.ssd"), &opts)
        .expect("packaged units: run `cargo xtask package --fixtures` first");
    let (a, b) = (
        sim.run(point).unwrap(),
        run_in_process(point, &opts).unwrap(),
    );
    assert_eq!(
        a.trajectories.ks_displacement,
        b.trajectories.ks_displacement
    );
    assert_eq!(a.qois, b.qois);
    let ks = a.qois.ks_max_displacement.expect("ks on");
    assert!(ks > a.qois.max_tip_dz, "{ks} vs {}", a.qois.max_tip_dz);
    println!(
        "KS max displacement {ks:.6} m against the tip rib's maximum {:.6} m",
        a.qois.max_tip_dz
    );
}
