//! Writes sample model descriptions (the rich test description, a unit-sized one, the
//! Reference-FMU-style files re-written by this crate) into a folder, for checking them
//! with outside tools, e.g. FMPy:
//!
//! `cargo run --release -p model-description --example write_samples -- /tmp/md-samples`
//! then `python -c "import fmpy; fmpy.read_model_description('/tmp/md-samples/rich.xml', validate=True)"`.

#[path = "../tests/integration/common/mod.rs"]
mod common;

use model_description::ModelDescription;

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "md-samples".into());
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("{dir}: {e}");
        std::process::exit(1);
    }
    let mut samples = vec![("rich".to_string(), common::rich_description())];
    for name in [
        "full",
        "bouncing_ball",
        "dahlquist",
        "feedthrough",
        "openmodelica_style",
    ] {
        match ModelDescription::from_xml(&common::data(&format!("{name}.xml"))) {
            Ok(md) => samples.push((format!("{name}_rewritten"), md)),
            Err(e) => {
                eprintln!("{name}.xml: {e}");
                std::process::exit(1);
            }
        }
    }
    for (name, md) in samples {
        let path = format!("{dir}/{name}.xml");
        if let Err(e) = std::fs::write(&path, md.to_xml()) {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
        println!("{path}");
    }
}
