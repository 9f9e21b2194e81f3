//! The user's paths through `gust-uq study`: their own simulator (`--model command:"..."`
//! with a shell script as the model, inputs and QoIs from the study file), and the models
//! `gust-uq study --help` offers run with the built-in default study.

use std::process::Command;

const STUDY: &str = r#"
title = "sum of two uniforms through an external command"
seed = 1
qois = ["s"]
gradients = false
percentile_samples = 4000
[[inputs]]
name = "a"
distribution = { kind = "uniform", lower = 0.0, upper = 1.0 }
[[inputs]]
name = "b"
distribution = { kind = "uniform", lower = 0.0, upper = 1.0 }
[ground_truth]
sobol_runs = 64
kriging_runs = 0
[nipc]
orders = [2]
[udr]
nodes = [3]
[gudr]
nodes = [3]
"#;

#[test]
fn external_command_model_runs_a_study() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("study.toml"), STUDY).unwrap();
    // The "simulator": reads x from the request file, answers a + b on stdout.
    let script = dir.path().join("sim.sh");
    std::fs::write(
        &script,
        "x=$(sed -e 's/.*\"x\":\\[\\([^]]*\\)\\].*/\\1/' \"$GUST_UQ_INPUT\")\necho \"$x\" | awk -F, '{printf \"{\\\"values\\\":{\\\"s\\\":%.17g}}\", $1+$2}'\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gust-uq"))
        .arg("study")
        .arg(dir.path().join("study.toml"))
        .arg("--model")
        .arg(format!("command:sh {}", script.display()))
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/results.json")).unwrap(),
    )
    .unwrap();
    let methods = r["methods"].as_array().unwrap();
    // NIPC order 2 represents a + b exactly: mean 1, std √(1/6).
    let nipc = methods.iter().find(|m| m["method"] == "nipc").unwrap();
    let mean = nipc["risk"][0]["mean"].as_f64().unwrap();
    let std = nipc["risk"][0]["std"].as_f64().unwrap();
    assert!(
        (mean - 1.0).abs() < 1e-12 && (std - (1.0f64 / 6.0).sqrt()).abs() < 1e-12,
        "mean {mean} std {std}"
    );
    let udr = methods.iter().find(|m| m["method"] == "udr").unwrap();
    assert_eq!(udr["runs"], 5);
    assert!((udr["risk"][0]["std"].as_f64().unwrap() - (1.0f64 / 6.0).sqrt()).abs() < 1e-12);
    // GUDR needs gradients this command does not give: recorded as a failed method, not fatal.
    let gudr = methods.iter().find(|m| m["method"] == "gudr").unwrap();
    assert!(gudr["error"]
        .as_str()
        .unwrap()
        .contains("does not provide gradients"));
}

/// The `analytic:` models `gust-uq study --help` names (`sumN` as `sum5`).
fn analytic_models_of_the_help() -> Vec<String> {
    let out = Command::new(env!("CARGO_BIN_EXE_gust-uq"))
        .args(["study", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8(out.stdout).unwrap();
    let mut names: Vec<String> = help
        .split(|c: char| c.is_whitespace() || c == '|')
        .filter_map(|w| w.strip_prefix("analytic:"))
        .map(|n| n.trim_end_matches(|c: char| !c.is_alphanumeric()))
        .map(|n| {
            if n == "sumN" {
                "sum5".into()
            } else {
                n.to_string()
            }
        })
        .collect();
    names.sort();
    names.dedup();
    names
}

/// Every analytic model the help names builds, and the default study (the paper's, whose
/// thresholds name the paper case's QoIs) keeps only thresholds on QoIs the model has once
/// the others are dropped, as `gust-uq study` drops them.
#[test]
fn the_default_study_fits_every_analytic_model_of_the_help() {
    let names = analytic_models_of_the_help();
    assert_eq!(
        names,
        ["additive", "bilinear", "exp-sum", "ishigami", "sum", "sum5"],
        "the help's analytic models changed: check this test's list"
    );
    for name in &names {
        let study = uq::study::Study::default();
        let (model, _) = uq::models::model_from_spec(&format!("analytic:{name}"), &study).unwrap();
        let mut s = study.clone();
        let dropped = s.drop_thresholds_without(model.qoi_names());
        assert_eq!(dropped.len(), study.thresholds.len(), "{name}");
        assert!(s.thresholds.is_empty(), "{name}");
        s.validate().unwrap();
    }
}

/// `gust-uq study --model analytic:ishigami --out X`, the help's quick start, runs the
/// default study (it failed on the paper case's thresholds before): the thresholds on QoIs
/// Ishigami lacks are dropped with a note, and the truth's mean is the Ishigami function's
/// exact mean a/2 = 3.5 within the truth's interval.
#[test]
fn the_help_quick_start_on_ishigami_runs_the_default_study() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gust-uq"))
        .args([
            "study",
            "--model",
            "analytic:ishigami",
            "--threads",
            "2",
            "--out",
        ])
        .arg(dir.path().join("out"))
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("threshold P(max_tip_displacement > 0.1) is dropped"),
        "{err}"
    );
    let text = std::fs::read_to_string(dir.path().join("out/results.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["qois"], serde_json::json!(["ishigami"]));
    assert!(v["thresholds"].as_array().is_none_or(|t| t.is_empty()));
    let interval = &v["truth"]["sobol_intervals"][0]["mean"];
    let (lo, hi) = (interval[0].as_f64().unwrap(), interval[1].as_f64().unwrap());
    assert!(lo <= 3.5 && 3.5 <= hi, "truth's mean interval [{lo}, {hi}]");
}
