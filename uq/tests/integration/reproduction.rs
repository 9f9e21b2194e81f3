//! The reproduction checks end to end on a function with known answers, and the randomised
//! QMC ground truth's intervals against the exact values.
//!
//! exp(x1 + x2 + x3) on U(0, 1)^3 is right-tailed (skewness > 0) and its mean is the product
//! of three univariate means, so UDR and GUDR give it exactly the same mean; a left-tail
//! claim about it must fail and a right-tail claim hold.

use uq::analytic::AnalyticModel;
use uq::results::Verdict;
use uq::study::Study;

const STUDY: &str = r#"
seed = 3
inputs = []
qois = []
percentile_samples = 20000
[ground_truth]
sobol_runs = 8192
replicates = 16
kriging_runs = 0
[monte_carlo]
runs = [16, 64, 256]
[nipc]
orders = [2, 4, 6]
[kriging]
runs = [10, 20, 40]
n_start = 2
[udr]
nodes = [3, 5]
[gudr]
nodes = [3, 5]
[[paper_reference]]
qoi = "exp_sum"
mean = 5.073214
std = 2.619673
p95 = 10.283771
[reproduction]
tolerance = 0.01
[reproduction.tails]
exp_sum = "left"
[[reproduction.findings]]
claim = "UDR and GUDR give the same mean"
test = { kind = "same_mean", methods = ["udr", "gudr"] }
[[reproduction.findings]]
claim = "Monte Carlo underperforms"
test = { kind = "worst", method = "monte_carlo" }
[[reproduction.findings]]
claim = "NIPC beats Monte Carlo"
test = { kind = "fewer_runs", better = "nipc", worse = "monte_carlo", qoi = "exp_sum" }
[[reproduction.findings]]
claim = "Monte Carlo beats NIPC"
test = { kind = "fewer_runs", better = "monte_carlo", worse = "nipc", qoi = "exp_sum" }
"#;

#[test]
fn verdicts_follow_the_convergence_data() {
    let study = Study::from_toml(STUDY).unwrap();
    let model = AnalyticModel::from_spec("exp-sum").unwrap();
    let exact = model.exact().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let r = study.run(&model, dir.path(), 2, Some(vec![exact])).unwrap();
    uq::report::write_report(&r, dir.path()).unwrap();

    // The randomised-QMC truth: its 99 % intervals hold the exact values; with 16 x 512
    // runs they are 0.03 % (mean), 0.4 % (std) and 2 % (p95, in the long right tail) wide.
    let (t, ci) = (&r.truth.sobol[0], &r.truth.sobol_intervals[0]);
    for (name, v, (lo, hi), x, width) in [
        ("mean", t.mean, ci.mean, exact.mean, 1e-3),
        ("std", t.std, ci.std, exact.std, 1e-2),
        ("p95", t.p95, ci.p95, exact.p95, 3e-2),
    ] {
        println!("{name}: {v:.6} [{lo:.6}, {hi:.6}], exact {x:.6}");
        assert!(lo <= x && x <= hi, "{name}: exact {x} outside [{lo}, {hi}]");
        assert!(
            (hi - lo) / x < width,
            "{name}: interval {:.2e} wide",
            (hi - lo) / x
        );
    }
    let shape = r.truth.shapes[0];
    assert!(
        shape.skewness > 0.0 && (shape.cov - exact.std / exact.mean).abs() < 1e-3,
        "{shape:?}"
    );

    let rep = r.reproduction.as_ref().expect("reproduction section");
    assert_eq!(
        rep.tails[0].verdict,
        Verdict::DoesNotHold,
        "{:?}",
        rep.tails
    );
    let verdict = |claim: &str| {
        rep.findings
            .iter()
            .find(|f| f.claim == claim)
            .unwrap()
            .verdict
    };
    assert_eq!(verdict("UDR and GUDR give the same mean"), Verdict::Holds);
    assert_eq!(verdict("NIPC beats Monte Carlo"), Verdict::Holds);
    assert_eq!(verdict("Monte Carlo beats NIPC"), Verdict::DoesNotHold);
    assert_eq!(verdict("Monte Carlo underperforms"), Verdict::Holds);
    // NIPC p = 6 on exp-sum is exact to far below the truth's resolution.
    let nipc = rep.runs_to.iter().find(|m| m.method == "nipc").unwrap();
    assert!(nipc.runs[0].iter().all(|v| v.is_some()), "{nipc:?}");

    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    for needle in [
        "## Reproduction of the paper",
        "### Model runs to 1.00 %",
        "| UDR and GUDR give the same mean | **holds** |",
        "< truth",
        "16 independent scramblings",
    ] {
        assert!(md.contains(needle), "report lacks {needle:?}:\n{md}");
    }
}

#[test]
fn a_bad_scrambling_count_is_refused_before_any_run() {
    for (runs, reps) in [(1000, 16), (64, 4), (256, 16)] {
        let text = format!("seed = 1\ninputs = []\nqois = []\n[ground_truth]\nsobol_runs = {runs}\nreplicates = {reps}\n");
        let e = Study::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains("ground_truth.replicates"), "{e}");
    }
}
