//! The response kernel (docs/design.md section 5, "Response kernel") against the
//! time-marching solver it reformulates: the fast builder equals the plain recursion on the
//! stored wake blocks, a kernel run equals the convected-frame march on the same grid to
//! 1e-12, and its tangents equal central differences of whole kernel runs.

use fmu_aero::{AeroConfig, AeroSolver, GustKernel, KernelSolver, KernelSpec, Loads, Scheme};
use std::sync::Arc;

/// A small tapered, cambered case in the convected frame: 4 x 8 lattice, rows of 0.125 m
/// (internal step 2.5 ms at 50 m/s), 200 rows, gust onset 0.02 s, loads at another speed's
/// dynamic pressure.
fn small(scheme: Scheme) -> AeroConfig {
    let mut c = AeroConfig::reference();
    c.nc = 4;
    c.ns = 8;
    c.alpha_deg = 3.0;
    c.row_length = Some(0.125);
    c.wake_rows = 200;
    c.scheme = scheme;
    c.gust.onset = 0.02;
    c.gust.length = 5.0;
    c.dynamic_pressure_speed = Some(61.25);
    c.wing.airfoil = wing::Section::parse("LS(1)-0417").unwrap();
    c
}

/// Sums fine panel loads onto a `gc` x `gs` grid: [fx.., fy.., fz.., lift, rbm].
fn on_grid(l: &Loads, nc: usize, ns: usize, gc: usize, gs: usize) -> Vec<f64> {
    let cells = gc * gs;
    let mut out = vec![0.0; 3 * cells + 2];
    for p in 0..nc * ns {
        let c = (p / ns) / (nc / gc) * gs + (p % ns) / (ns / gs);
        out[c] += l.fx[p];
        out[cells + c] += l.fy[p];
        out[2 * cells + c] += l.fz[p];
    }
    out[3 * cells] = l.lift;
    out[3 * cells + 1] = l.root_bending_moment;
    out
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt();
    d / b.iter().map(|y| y * y).sum::<f64>().sqrt()
}

#[test]
fn the_fast_kernel_equals_the_plain_recursion_on_the_stored_blocks() {
    for scheme in [Scheme::KATZ_PLOTKIN, Scheme::SECOND_ORDER] {
        let cfg = small(scheme);
        let spec = KernelSpec::of(&cfg, (2, 4)).unwrap();
        let fast = GustKernel::build(&spec).unwrap();
        let slow = GustKernel::build_by_marching(&spec).unwrap();
        assert_eq!(fast.delays(), slow.delays());
        let (a, b) = (fast.linear_kernel(), slow.linear_kernel());
        let e = rel(a, b);
        println!(
            "{scheme:?}: linear kernel {e:.2e}, quadratic {:.2e}",
            rel(fast.quadratic_kernel(), slow.quadratic_kernel())
        );
        assert!(e < 1e-12, "{scheme:?}: {e:e}");
        assert!(rel(fast.quadratic_kernel(), slow.quadratic_kernel()) < 1e-12);
        assert!(rel(fast.steady_circulation(), slow.steady_circulation()) < 1e-14);
    }
}

#[test]
fn a_kernel_run_equals_the_convected_frame_march_on_the_same_grid() {
    for scheme in [Scheme::KATZ_PLOTKIN, Scheme::SECOND_ORDER] {
        let cfg = small(scheme);
        let kernel = Arc::new(GustKernel::build(&KernelSpec::of(&cfg, (2, 4)).unwrap()).unwrap());
        let mut fom = AeroSolver::new(cfg.clone()).unwrap();
        let mut run = KernelSolver::new(cfg.clone(), kernel).unwrap();
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for step in 0..=40 {
            if step > 0 {
                fom.advance(0.01).unwrap();
                run.advance(0.01).unwrap();
            }
            let a = on_grid(fom.loads(), 4, 8, 2, 4);
            let k = run.loads();
            let b: Vec<f64> =
                k.fx.iter()
                    .chain(&k.fy)
                    .chain(&k.fz)
                    .copied()
                    .chain([k.lift, k.root_bending_moment])
                    .collect();
            scale = scale.max(a.iter().fold(0.0, |m, v| m.max(v.abs())));
            worst = worst.max(a.iter().zip(&b).fold(0.0, |m, (x, y)| m.max((x - y).abs())));
            assert!((fom.loads().cl - k.cl).abs() <= 1e-12 * fom.loads().cl.abs());
            let g = fom.loads().gust_velocity_root_le;
            assert!((g - k.gust_velocity_root_le).abs() <= 1e-14 * g.abs().max(1.0));
        }
        println!(
            "{scheme:?}: largest difference {:.2e} of the largest load",
            worst / scale
        );
        assert!(worst <= 1e-12 * scale, "{scheme:?}: {:e}", worst / scale);
    }
}

#[test]
fn kernel_tangents_equal_central_differences_of_whole_kernel_runs() {
    // The kernel does not depend on V_inf, l_g or Vp: one kernel serves every perturbed run.
    let mut cfg = small(Scheme::SECOND_ORDER);
    cfg.tangents = true;
    let kernel = Arc::new(GustKernel::build(&KernelSpec::of(&cfg, (2, 4)).unwrap()).unwrap());
    let history = |c: &AeroConfig| {
        let mut run = KernelSolver::new(c.clone(), kernel.clone()).unwrap();
        let mut h = vec![(
            run.loads().clone(),
            (0..3)
                .map(|k| run.tangent(k).unwrap().clone())
                .collect::<Vec<_>>(),
        )];
        // A step that puts no sample exactly on an end of the gust window, where the profile's
        // second derivative jumps and a central difference is only first order.
        for _ in 0..30 {
            run.advance(0.00973).unwrap();
            h.push((
                run.loads().clone(),
                (0..3).map(|k| run.tangent(k).unwrap().clone()).collect(),
            ));
        }
        h
    };
    let base = history(&cfg);
    let outputs = |l: &Loads| {
        vec![
            l.lift,
            l.root_bending_moment,
            l.cl,
            l.fz[3],
            l.fx[5],
            l.gust_velocity_root_le,
        ]
    };
    let (hv, hl, hp) = (1e-4, 1e-5, 1e-5);
    let mut worst = 0.0f64;
    for (lane, h) in [hv, hl, hp].into_iter().enumerate() {
        let shifted = |d: f64| {
            let mut c = cfg.clone();
            match lane {
                0 => c.v_inf += d,
                1 => c.gust.length += d,
                _ => c.gust.peak += d,
            }
            history(&c)
        };
        let (up, down) = (shifted(h), shifted(-h));
        for s in 0..base.len() {
            let (a, b) = (outputs(&up[s].0), outputs(&down[s].0));
            let t = outputs(&base[s].1[lane]);
            for q in 0..a.len() {
                let fd = (a[q] - b[q]) / (2.0 * h);
                let scale = 1.0 + t[q].abs().max(fd.abs());
                // Truncation (second order) plus the round-off of the difference quotient of
                // a value y, about 1e-16 |y| / h.
                let y = outputs(&base[s].0)[q];
                let tol = 1e-7 * scale + 1e-15 * y.abs() / h;
                worst = worst.max((fd - t[q]).abs() / tol);
                assert!(
                    (fd - t[q]).abs() <= tol,
                    "lane {lane} step {s} output {q}: {} vs {fd}",
                    t[q]
                );
            }
        }
    }
    println!("largest tangent error {worst:.2} of the tolerance");
}
