// Compiles the printf-style FMI logger callback (a C variadic function cannot be defined in stable
// Rust). The shim formats the message with vsnprintf and hands the text to
// `importer_log_record` (Rust, src/log.rs).
fn main() {
    println!("cargo:rerun-if-changed=csrc/logger.c");
    cc::Build::new().file("csrc/logger.c").warnings(true).compile("importer_logger");
}
