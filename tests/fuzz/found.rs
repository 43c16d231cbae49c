//! The failures the fuzzer found, each as its minimal sequence (replayed in-process), so that a
//! fix stays fixed.

use super::calls::*;
use super::child::{describe, replay_in_child, run_case, unzipped, End};
use super::fmus::{load_all, MODELS};

fn replay(model: &str, start: u8, calls: Vec<Call>) {
    let models = load_all(unzipped());
    let m = MODELS.iter().position(|&n| n == model).unwrap();
    let c = Case { model: m, start, other: (m + 1) % MODELS.len(), calls };
    if let Err(e) = run_case(&models, &c, false) {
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
        match replay_in_child(work.path(), &c, true) {
            End::Exit(s) if s.success() => {}
            end => hung.push(format!("{name}: {}", describe(&end))),
        }
    }
    assert!(hung.is_empty(), "fmi2DoStep(0, 1e300) in step mode:\n{}", hung.join("\n"));
}

/// BimanualImpedance: fmi2SetReal accepts the tunable `lambda` = 0 (its modelDescription minimum),
/// the steps run with it, but a state taken then cannot be restored: fmi2SetFMUstate refuses it
/// ("lambda = 0 refused: must be > 0 (docs/methods.md §E.6)"). The set and the restore must agree
/// (a minimum that excludes 0, or a restore that takes what a step takes). The fuzz cases leave
/// `lambda` alone until then.
#[test]
#[ignore = "open: BimanualImpedance lambda = 0 accepted by fmi2SetReal, refused by fmi2SetFMUstate \
            (fmu-src/models/bimanual_impedance.rs / modelDescription, owned by the models engineer)"]
fn bimanual_impedance_restores_a_state_just_taken() {
    replay(
        "BimanualImpedance",
        2,
        vec![
            Call::SetReal(Target::Slot(0), vec![(Vr::Settable(33293), Num::NearIn(-0.002195958877935538))], false),
            Call::GetFmuState(Target::Slot(0), StateRef::Live(0)),
            Call::SetFmuState(Target::Slot(0), StateRef::Live(0)),
        ],
    );
}

/// A getter whose output evaluation fails (here after `scene` was set to a file that is no scene,
/// in initialization mode) returns fmi2Error: the instance must then be in the Error state, where
/// fmi2SetReal is refused (it stayed in initialization mode: `call` moved to Error only on a
/// refusal, not on an fmi2Error the model returned).
#[test]
fn a_getter_that_returns_error_leaves_the_instance_in_error() {
    for model in ["MujocoPlant", "MujocoPlantBimanual"] {
        replay(
            model,
            1,
            vec![
                Call::SetString(Target::Slot(0), vec![(Vr::Settable(0), Text::Known(8))], false),
                Call::GetReal(Target::Slot(0), vec![], false),
                Call::SetReal(Target::Slot(0), vec![(Vr::Settable(0), Num::Start)], false),
            ],
        );
    }
}
