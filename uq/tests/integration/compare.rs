//! `compare`: two studies side by side; the ratios are those of the ground truths.

use uq::analytic::AnalyticModel;
use uq::compare::{compare_markdown, load_results};
use uq::study::Study;

fn study(sobol_runs: usize, seed: u64) -> Study {
    Study::from_toml(&format!("seed = {seed}\ninputs = []\nqois = []\n[ground_truth]\nsobol_runs = {sobol_runs}\nkriging_runs = 0\n")).unwrap()
}

#[test]
fn two_studies_side_by_side() {
    let model = AnalyticModel::from_spec("sum").unwrap();
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for (dir, s) in [(&a, study(256, 1)), (&b, study(1024, 2))] {
        let r = s.run(&model, dir.path(), 1, None).unwrap();
        uq::report::write_report(&r, dir.path()).unwrap();
    }
    let (ra, rb) = (
        load_results(a.path()).unwrap(),
        load_results(b.path()).unwrap(),
    );
    let ratio = rb.truth.sobol[0].std / ra.truth.sobol[0].std;
    let md = compare_markdown(&[("shell".into(), ra), ("beam".into(), rb)]).unwrap();
    assert!(md.contains("| shell |") && md.contains("| beam |"), "{md}");
    assert!(
        md.contains("| 1.0000 | 1.0000 | 1.0000 |"),
        "the first study is its own reference: {md}"
    );
    assert!(
        md.contains(&format!("{ratio:.4}")),
        "std ratio {ratio:.4} missing: {md}"
    );
    assert!(load_results(std::path::Path::new("/nonexistent"))
        .unwrap_err()
        .to_string()
        .contains("results.json"));
}
