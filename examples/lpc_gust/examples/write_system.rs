//! Writes the SSP system files of both cases: the baseline into `examples/lpc_gust/`, the
//! paper case into `examples/lpc_gust/paper/`:
//! `cargo run -p lpc-gust --example write_system`. The files are XML, whose comments cannot
//! hold a double hyphen, so the header they carry points here for the command.
fn main() {
    for (name, text) in lpc_gust::system::files() {
        let path = lpc_gust::system::folder().join(name);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        }
        std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        println!("{}", path.display());
    }
}
