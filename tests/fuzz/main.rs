//! Fuzzed FMI 2.0 call sequences through the C API of every FMU (issue 14, item 5), and the
//! resource checks: 5000 instantiate/step/free cycles per FMU in bounded memory, and eight threads
//! with their own instances computing bit for bit what one thread computes.
//!
//! Each batch of cases runs in a child process (this test binary re-executed with
//! SKILLFMU_FUZZ_CHILD set), so that a crash or an abort is caught: the parent then shrinks the
//! crashing case (dropping calls while the child still dies) and prints the minimal sequence. A
//! failed check inside a child is shrunk there by proptest. The default run is bounded (README:
//! "Fuzzing" for the long run, SKILLFMU_FUZZ_CASES); the packaged FMUs in target/fmu provide the
//! resources (and MuJoCo); the calls go to the rlib, or with SKILLFMU_FUZZ_LIBRARY=packaged to each
//! FMU's own library.
//!
//! Needs `target/fmu/*.fmu` (`cargo xtask fmus`).

mod calls;
mod child;
mod driver;
mod fmus;
mod found;
mod memory;
mod model_exchange;
mod standard;
mod threads;

/// Fuzz cases over all models in the default `cargo test` (split evenly over the twelve): measured
/// on the 2-core machine beside this binary's other tests, 600 take 6.3 s in release; a debug
/// build's models are ~15 times slower (240 cases: 57.4 s), so it runs 180.
const DEFAULT_CASES: u64 = if cfg!(debug_assertions) { 180 } else { 600 };

#[test]
fn fuzzed_call_sequences() {
    let cases = std::env::var("SKILLFMU_FUZZ_CASES").map_or(DEFAULT_CASES, |v| v.parse().expect("SKILLFMU_FUZZ_CASES"));
    child::fuzz_all(cases);
}

/// The entry point of the child processes (does nothing in a normal run).
#[test]
fn fuzz_child() {
    child::child_main();
}
