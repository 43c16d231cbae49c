//! The failures the fuzzer found, each as its minimal sequence (replayed in-process), so that a
//! fix stays fixed.

use super::calls::*;
use super::child::{run_case, unzipped};
use super::fmus::{load_all, MODELS};

fn replay(model: &str, start: u8, calls: Vec<Call>) {
    let models = load_all(unzipped());
    let m = MODELS.iter().position(|&n| n == model).unwrap();
    let c = Case { model: m, start, other: (m + 1) % MODELS.len(), calls };
    if let Err(e) = run_case(&models, &c) {
        panic!("{e}");
    }
}

/// fmi2DoStep(t = inf) in step mode was accepted (|inf − t| ≤ 1e-9 · inf held in the time check).
#[test]
fn do_step_at_an_infinite_communication_point_is_refused() {
    for model in ["MujocoPlant", "PdBaseline"] {
        replay(model, 2, vec![Call::DoStep(Target::Slot(0), Time::Off(f64::INFINITY), Step::Nominal(1), false)]);
    }
}
