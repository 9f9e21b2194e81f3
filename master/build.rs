//! Compiles the C shim that receives the FMUs' variadic logger calls (`csrc/logger.c`).

fn main() {
    println!("cargo:rerun-if-changed=csrc/logger.c");
    cc::Build::new()
        .file("csrc/logger.c")
        .warnings(true)
        .compile("gust_master_logger");
}
