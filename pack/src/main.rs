//! `gust-uq-pack` (`cargo xtask package`): builds the workspace's units in release mode and
//! writes each as a standard `.fmu`, for FMI 2.0 and FMI 3.0.

use clap::{Parser, Subcommand};
use pack::UnitKind;
use std::path::PathBuf;
use std::process::ExitCode;

/// Builds the units of the gust-uq workspace and packages each twice from the same library:
/// as an FMI 2.0 `<id>.fmu` (binaries/linux64) and an FMI 3.0 `<id>.fmi3.fmu`
/// (binaries/x86_64-linux, load grids as arrays); each with the modelDescription.xml read
/// back from the built library, resources and documentation.
///
/// Examples:
///   cargo xtask package                          the study's units into target/fmu
///   cargo xtask package --fixtures               the test suite's fixture units too
///   cargo xtask package -p gust-aero-fmu --out /tmp/fmu
#[derive(Parser)]
#[command(name = "gust-uq-pack", version, verbatim_doc_comment)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Build the units (release) and write their .fmu archives into OUT.
    Package {
        /// Folder the .fmu archives are written to.
        #[arg(long, default_value = "target/fmu")]
        out: PathBuf,
        /// Root of the gust-uq workspace whose units are built (the folder of its Cargo.toml).
        #[arg(long, default_value = ".")]
        workspace: PathBuf,
        /// Also package the test fixture units (tests/units/*).
        #[arg(long)]
        fixtures: bool,
        /// Package the libraries as they are, without building.
        #[arg(long)]
        no_build: bool,
        /// Only these unit packages (repeatable; default: the study's units).
        #[arg(short = 'p', long = "package", value_name = "PACKAGE")]
        only: Vec<String>,
    },
}

fn main() -> ExitCode {
    let Cmd::Package {
        out,
        workspace,
        fixtures,
        no_build,
        only,
    } = Cli::parse().command;
    let kinds: &[UnitKind] = if fixtures {
        &[UnitKind::Product, UnitKind::Fixture]
    } else {
        &[UnitKind::Product]
    };
    let r = pack::select(&workspace, kinds, &only)
        .and_then(|units| pack::package(&workspace, &units, &out, !no_build));
    match r {
        Ok(paths) => {
            for p in paths {
                println!("{}", p.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("gust-uq-pack: error: {e}");
            ExitCode::FAILURE
        }
    }
}
