//! The user's path for their own simulator: `gust-uq study --model command:"..."` with a
//! shell script as the model (inputs and QoIs from the study file).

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
