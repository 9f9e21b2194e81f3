//! The UQ validation references of docs/design.md section 9, one test per reference.

use uq::analytic::AnalyticModel;
use uq::design::DesignKind;
use uq::engine::Engine;
use uq::gudr::gudr;
use uq::kriging::{kriging, KrigingSettings};
use uq::mc::{monte_carlo, McSettings};
use uq::nipc::{nipc, NipcSettings};
use uq::udr::{udr, UdrSettings};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Monte Carlo (4096 plain random runs) contains the exact values in its own 99 %
/// intervals, for all three analytic references.
#[test]
fn monte_carlo_within_its_99_percent_interval() {
    for spec in ["ishigami", "sum", "exp-sum"] {
        let m = AnalyticModel::from_spec(spec).unwrap();
        let exact = m.exact().unwrap();
        let e = Engine::in_memory(&m, 0).unwrap();
        let r = monte_carlo(
            &e,
            &McSettings {
                runs: 4096,
                design: DesignKind::MonteCarlo,
                confidence: 0.99,
                bootstrap: 500,
                seed: 11,
            },
        )
        .unwrap();
        let (est, ci) = (r.risk[0], r.intervals[0]);
        println!("{spec}: MC {est:?} CI {ci:?} exact {exact:?}");
        assert!(
            ci.mean.0 <= exact.mean && exact.mean <= ci.mean.1,
            "{spec} mean"
        );
        assert!(ci.std.0 <= exact.std && exact.std <= ci.std.1, "{spec} std");
        assert!(ci.p95.0 <= exact.p95 && exact.p95 <= ci.p95.1, "{spec} p95");
        assert_eq!(r.runs, 4096);
    }
}

/// NIPC at total order 8 on exp(x1+x2+x3): mean and std within 1e-6 relative.
#[test]
fn nipc_exp_sum_order_8() {
    let m = AnalyticModel::from_spec("exp-sum").unwrap();
    let exact = m.exact().unwrap();
    let e = Engine::in_memory(&m, 0).unwrap();
    let r = nipc(
        &e,
        &NipcSettings {
            order: 8,
            runs: None,
            design: DesignKind::Sobol,
            percentile_samples: 100_000,
            seed: 5,
        },
    )
    .unwrap();
    let est = r.risk[0];
    println!(
        "NIPC p=8, {} runs: {est:?}; rel err mean {:.3e} std {:.3e} p95 {:.3e}",
        r.runs,
        rel(est.mean, exact.mean),
        rel(est.std, exact.std),
        rel(est.p95, exact.p95)
    );
    assert_eq!(r.runs, 2 * 165);
    assert!(rel(est.mean, exact.mean) < 1e-6);
    assert!(rel(est.std, exact.std) < 1e-6);
    // Percentile from 1e5 samples of the expansion: sampling error, not expansion error.
    assert!(rel(est.p95, exact.p95) < 2e-3);
}

/// Kriging on Ishigami with 200 runs: mean within 2 %.
#[test]
fn kriging_ishigami_200_runs() {
    let m = AnalyticModel::from_spec("ishigami").unwrap();
    let exact = m.exact().unwrap();
    let e = Engine::in_memory(&m, 0).unwrap();
    let r = kriging(
        &e,
        &KrigingSettings {
            runs: 200,
            design: DesignKind::LatinHypercube,
            n_start: 4,
            percentile_samples: 20_000,
            seed: 3,
        },
    )
    .unwrap();
    let est = r.risk[0];
    println!(
        "kriging 200: {est:?}, θ {:?}; rel err mean {:.3e} std {:.3e} p95 {:.3e}",
        r.theta,
        rel(est.mean, exact.mean),
        rel(est.std, exact.std),
        rel(est.p95, exact.p95)
    );
    assert!(rel(est.mean, exact.mean) < 0.02);
}

/// UDR is exact for additive functions, at the cost d(n−1)+1.
#[test]
fn udr_exact_for_additive() {
    let m = AnalyticModel::from_spec("additive").unwrap();
    let exact = m.exact().unwrap();
    let e = Engine::in_memory(&m, 0).unwrap();
    let r = udr(
        &e,
        &UdrSettings {
            nodes: 9,
            percentile_samples: 10_000,
            seed: 1,
        },
    )
    .unwrap();
    println!(
        "UDR n=9 additive: {:?} vs {exact:?}: rel {:.2e} {:.2e}",
        r.risk[0],
        rel(r.risk[0].mean, exact.mean),
        rel(r.risk[0].std, exact.std)
    );
    assert_eq!(r.runs, 3 * 8 + 1);
    assert!(rel(r.risk[0].mean, exact.mean) < 1e-12);
    assert!(rel(r.risk[0].std, exact.std) < 1e-12);
    let r5 = udr(
        &e,
        &UdrSettings {
            nodes: 5,
            percentile_samples: 10_000,
            seed: 1,
        },
    )
    .unwrap();
    assert_eq!(r5.runs, 13);
    // Even n: the mean is not a node, so the centre run is extra: d·n + 1.
    let r4 = udr(
        &e,
        &UdrSettings {
            nodes: 4,
            percentile_samples: 10_000,
            seed: 1,
        },
    )
    .unwrap();
    assert_eq!(r4.runs, 13);
}

/// GUDR is exact when the mixed terms are bilinear (UDR is not), and its mean always
/// equals UDR's.
#[test]
fn gudr_exact_for_bilinear_and_mean_equals_udr() {
    let m = AnalyticModel::from_spec("bilinear").unwrap();
    let exact = m.exact().unwrap();
    let e = Engine::in_memory(&m, 0).unwrap();
    let s = UdrSettings {
        nodes: 9,
        percentile_samples: 10_000,
        seed: 1,
    };
    let g = gudr(&e, &s).unwrap();
    let u = udr(&e, &s).unwrap();
    println!(
        "bilinear: GUDR {:?}, UDR {:?}, exact {exact:?}",
        g.risk[0], u.risk[0]
    );
    assert!(rel(g.risk[0].mean, exact.mean) < 1e-12);
    assert!(
        rel(g.risk[0].std, exact.std) < 1e-12,
        "GUDR std rel {:.3e}",
        rel(g.risk[0].std, exact.std)
    );
    assert!(
        rel(u.risk[0].std, exact.std) > 1e-4,
        "UDR misses the bilinear variance"
    );
    assert_eq!(g.runs, u.runs);
    for spec in ["ishigami", "exp-sum"] {
        let m = AnalyticModel::from_spec(spec).unwrap();
        let e = Engine::in_memory(&m, 0).unwrap();
        for n in [3, 5, 7] {
            let s = UdrSettings {
                nodes: n,
                percentile_samples: 10_000,
                seed: 1,
            };
            let (g, u) = (gudr(&e, &s).unwrap(), udr(&e, &s).unwrap());
            println!("{spec} n={n}: GUDR {:?} UDR {:?}", g.risk[0], u.risk[0]);
            assert!(rel(g.risk[0].mean, u.risk[0].mean) < 1e-12, "{spec} n {n}");
        }
    }
}
