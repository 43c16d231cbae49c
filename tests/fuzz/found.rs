//! The failures the fuzzer found, each as its minimal sequence (replayed in-process), so that a
//! fix stays fixed.

use super::calls::*;
use super::child::{describe, replay_in_child, run_case, unzipped, End};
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

/// fmi2DoStep(t, h = 1e300) must end (refused, or computed): the DMP adapters integrate h in
/// internal steps of at most their `dt_internal` without a bound on their number
/// (controllers/src/dmp/canonical.rs, speed_scaled.rs: `(dt / max_step).ceil() as usize`), so the call
/// never returns. MujocoPlant and AdmittanceFtc refuse such a step (models::sub_steps, MAX_SUB_STEPS).
#[test]
#[ignore = "open: the DMP adapters hang on a huge step (fmu-src/models/{cartesian_dmp,bimanual_dmp}.rs \
            and controllers/src/dmp; owned by the models engineer): bound the internal steps as models::sub_steps does"]
fn a_huge_step_ends() {
    let work = tempfile::TempDir::with_prefix("skillfmu-found-").unwrap();
    let mut hung = Vec::new();
    for (m, name) in MODELS.iter().enumerate() {
        let calls = vec![Call::DoStep(Target::Slot(0), Time::Current, Step::Raw(1e300), false)];
        let c = Case { model: m, start: 2, other: (m + 1) % MODELS.len(), calls };
        match replay_in_child(work.path(), &c) {
            End::Exit(s) if s.success() => {}
            end => hung.push(format!("{name}: {}", describe(&end))),
        }
    }
    assert!(hung.is_empty(), "fmi2DoStep(0, 1e300) in step mode:\n{}", hung.join("\n"));
}
