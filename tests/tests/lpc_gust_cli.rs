//! The main case from the command line: `master run examples/lpc_gust/system.ssd` writes the
//! trajectories, prints both QoIs and draws the gust-response figure (PNG and SVG).

use gust_uq_tests::{target_dir, workspace};
use std::process::Command;

#[test]
fn master_run_writes_csv_qois_and_the_gust_response_figure() {
    let master = target_dir().join("release").join("master");
    assert!(
        master.exists(),
        "{} is missing: run `cargo build --release -p master`",
        master.display()
    );
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("trajectories.csv");
    let out = Command::new(&master)
        .current_dir(workspace())
        .args([
            "run",
            "examples/lpc_gust/system.ssd",
            "--set",
            "struct.modes=20",
            "--stop",
            "0.3",
            "--out",
        ])
        .arg(&csv)
        .args(["--record", "aero.lift"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("QoI max_tip_displacement") && stdout.contains("QoI avg_strain_energy"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    for col in [
        "time",
        "aero.lift",
        "aero.gust_velocity",
        "struct.tip_dz",
        "struct.strain_energy",
    ] {
        assert!(
            header.split(',').any(|h| h == col),
            "{col} missing in {header}"
        );
    }
    assert_eq!(text.lines().count(), 1 + 31);
    let png = std::fs::read(dir.path().join("gust_response.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG") && png.len() > 20_000,
        "PNG of {} bytes",
        png.len()
    );
    let svg = std::fs::read_to_string(dir.path().join("gust_response.svg")).unwrap();
    // Three panels, each with a drawn curve and its axis label.
    assert!(
        svg.matches("<polyline").count() >= 3,
        "no curves in the SVG"
    );
    for label in [
        "aero.gust_velocity",
        "struct.tip_dz",
        "struct.strain_energy",
        "time [s]",
    ] {
        assert!(svg.contains(label), "{label} missing in the SVG");
    }
}
