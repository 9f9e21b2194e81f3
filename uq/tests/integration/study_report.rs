//! A small study end to end in-process: ground truth, all five methods, report, figures.

use uq::analytic::AnalyticModel;
use uq::study::{Study, TruthChoice};

#[test]
fn small_study_writes_a_complete_report() {
    let text = r#"
seed = 9
inputs = []
qois = []
percentile_samples = 5000
[ground_truth]
sobol_runs = 512
kriging_runs = 60
reference = "exact"
[monte_carlo]
runs = [32, 128]
[nipc]
orders = [2, 5]
[kriging]
runs = [20, 40]
n_start = 2
[udr]
nodes = [3, 5]
[gudr]
nodes = [3, 5]
"#;
    let study = Study::from_toml(text).unwrap();
    let model = AnalyticModel::from_spec("exp-sum").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let r = study
        .run(&model, dir.path(), 2, model.exact().map(|e| vec![e]))
        .unwrap();
    uq::report::write_report(&r, dir.path()).unwrap();
    assert_eq!(r.truth.used, TruthChoice::Exact);
    assert_eq!(r.methods.len(), 10);
    assert!(
        r.methods.iter().all(|m| m.error.is_none()),
        "{:?}",
        r.methods
            .iter()
            .filter_map(|m| m.error.clone())
            .collect::<Vec<_>>()
    );
    // NIPC order 5 on exp(x1+x2+x3): mean and std to about 1e-4 or better.
    let p5 = r
        .methods
        .iter()
        .find(|m| m.method == "nipc" && m.budget == "p=5")
        .unwrap();
    assert_eq!(p5.runs, 112);
    assert!(
        p5.relative_error[0].mean < 1e-4 && p5.relative_error[0].std < 1e-3,
        "{:?}",
        p5.relative_error
    );
    let u5 = r
        .methods
        .iter()
        .find(|m| m.method == "udr" && m.budget == "n=5")
        .unwrap();
    assert_eq!(u5.runs, 13);
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    for needle in [
        "## Ground truth",
        "## Methods: exp_sum",
        "| gudr | n=5 | 13 |",
        "Study wall time",
        "figures/convergence_exp_sum.png",
    ] {
        assert!(md.contains(needle), "report lacks {needle}:\n{md}");
    }
    for f in [
        "densities.png",
        "densities.svg",
        "convergence_exp_sum.png",
        "convergence_exp_sum.svg",
    ] {
        let len = std::fs::metadata(dir.path().join("figures").join(f))
            .unwrap()
            .len();
        assert!(len > 1000, "{f} is {len} bytes");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("results.json")).unwrap())
            .unwrap();
    assert_eq!(json["methods"].as_array().unwrap().len(), 10);
}
