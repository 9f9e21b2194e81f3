//! Outside check with FMPy (schema validation against the official FMI 2.0 XSD plus FMPy's
//! own rule checks, variable names and model structure included): what we write, FMPy
//! accepts; and over all 120 cells of the causality table, FMPy's verdict agrees with ours
//! except where FMPy is knowingly more lenient.
//!
//! The FMI 3.0 checks are in the submodule [`fmi3`].
//!
//! Needs Python with `fmpy` and `lxml`, so it is ignored by default. Run with
//! `cargo test --release -p model-description --test integration fmpy_interop:: -- --ignored`;
//! the interpreter is `$FMPY_PYTHON`, else the workspace's `.venv/bin/python`, else `python3`.

use crate::common;
#[path = "fmpy_interop/fmi3.rs"]
mod fmi3;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{around, data, rich_description};
use model_description::*;

const SCRIPT: &str = r#"
import sys, glob, os
import fmpy
from fmpy.validation import validate_model_description
for f in sorted(glob.glob(os.path.join(sys.argv[1], '*.xml'))):
    name = os.path.basename(f)[:-4]
    try:
        md = fmpy.read_model_description(f, validate=True)
        problems = validate_model_description(md, validate_variable_names=True, validate_model_structure=True)
    except Exception as e:
        problems = [str(e).replace('\n', ' ')]
    print(name, 'OK' if not problems else 'REJECTED ' + ' | '.join(problems).replace('\n', ' '))
"#;

fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("FMPY_PYTHON") {
        return p.into();
    }
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python");
    if venv.exists() {
        venv
    } else {
        "python3".into()
    }
}

/// FMPy's verdict per file name ("OK" or "REJECTED ...").
fn fmpy_verdicts(dir: &Path) -> Vec<(String, String)> {
    let out = Command::new(python())
        .arg("-c")
        .arg(SCRIPT)
        .arg(dir)
        .output()
        .expect("run Python (set FMPY_PYTHON)");
    assert!(
        out.status.success(),
        "FMPy script failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| {
            l.split_once(' ')
                .map(|(n, v)| (n.to_string(), v.to_string()))
        })
        .collect()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("md-fmpy-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
#[ignore = "needs Python with fmpy and lxml; run with --ignored"]
fn fmpy_accepts_what_we_write() {
    let dir = scratch("accept");
    let mut samples = vec![("rich".to_string(), rich_description())];
    for name in [
        "full",
        "bouncing_ball",
        "dahlquist",
        "feedthrough",
        "openmodelica_style",
    ] {
        samples.push((
            name.to_string(),
            ModelDescription::from_xml(&data(&format!("{name}.xml"))).unwrap(),
        ));
    }
    let files: Vec<(String, String)> = samples
        .iter()
        .map(|(name, md)| {
            assert_eq!(md.validate(), Ok(()), "{name}");
            (name.clone(), md.to_xml())
        })
        .collect();
    assert_fmpy_accepts(&dir, &files);
}

/// Writes each (name, XML) into `dir` and asserts that FMPy accepts every one.
fn assert_fmpy_accepts(dir: &Path, files: &[(String, String)]) {
    for (name, xml) in files {
        std::fs::write(dir.join(format!("{name}.xml")), xml).unwrap();
    }
    let verdicts = fmpy_verdicts(dir);
    assert_eq!(verdicts.len(), files.len(), "{verdicts:?}");
    for (name, verdict) in verdicts {
        assert_eq!(verdict, "OK", "FMPy on our {name}.xml");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
#[ignore = "needs Python with fmpy and lxml; run with --ignored"]
fn fmpy_agrees_on_the_causality_table() {
    let dir = scratch("table");
    let causalities = [
        Causality::Parameter,
        Causality::CalculatedParameter,
        Causality::Input,
        Causality::Output,
        Causality::Local,
        Causality::Independent,
    ];
    let variabilities = [
        Variability::Constant,
        Variability::Fixed,
        Variability::Tunable,
        Variability::Discrete,
        Variability::Continuous,
    ];
    let initials = [
        None,
        Some(Initial::Exact),
        Some(Initial::Approx),
        Some(Initial::Calculated),
    ];
    let mut ours = std::collections::BTreeMap::new();
    for c in causalities {
        for v in variabilities {
            for (k, i) in initials.iter().enumerate() {
                let name = format!("c{}_v{}_i{k}", c as u8, v as u8);
                let mut var = ScalarVariable::new(name.clone(), 1, common::real(None))
                    .with(c, v)
                    .with_initial(*i);
                let in_force = var.effective_initial();
                if matches!(in_force, Some(Initial::Exact | Initial::Approx))
                    || c == Causality::Input
                {
                    var.kind = common::real(Some(0.5));
                }
                let md = around(vec![var]);
                ours.insert(name.clone(), md.validate().is_ok());
                std::fs::write(dir.join(format!("{name}.xml")), md.to_xml()).unwrap();
            }
        }
    }
    let verdicts = fmpy_verdicts(&dir);
    assert_eq!(verdicts.len(), 120);
    let mut disagreements = Vec::new();
    for (name, verdict) in verdicts {
        let fmpy_ok = verdict == "OK";
        if fmpy_ok != ours[&name] {
            disagreements.push(format!("{name}: ours {} / FMPy {verdict}", ours[&name]));
        }
    }
    // FMPy shares one table between FMI 2 and 3 and accepts initial="exact" on inputs, which
    // FMI 2.0 (case D) does not allow; those two cells are the only expected differences.
    let input = Causality::Input as u8;
    let unexpected: Vec<String> = disagreements
        .iter()
        .filter(|d| {
            !(d.starts_with(&format!("c{input}_v{}_i1", Variability::Discrete as u8))
                || d.starts_with(&format!("c{input}_v{}_i1", Variability::Continuous as u8)))
        })
        .cloned()
        .collect();
    eprintln!("cells where FMPy and we disagree: {disagreements:#?}");
    assert_eq!(
        disagreements.len(),
        2,
        "the two input cells with initial=\"exact\" are expected: {disagreements:#?}"
    );
    assert!(
        unexpected.is_empty(),
        "unexpected disagreements with FMPy: {unexpected:#?}\nall: {disagreements:#?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
