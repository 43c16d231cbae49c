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

/// fmi2DoStep(t, h = 1e300) must end (refused, or computed). Found: the DMP adapters integrated h in
/// internal steps of at most their `dt_internal` without a bound on their number, so the call never
/// returned; they now refuse a step beyond the MAX_SUB_STEPS budget (models::internal_steps), as
/// MujocoPlant and AdmittanceFtc do (models::sub_steps).
#[test]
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

/// A state taken after a setter accepted a parameter value the model had not checked yet could not
/// be restored: the adapters rebuilt from the state's values and refused what the model would check
/// only at the next initialization call or step. Found: BimanualImpedance `lambda` = 0 and
/// `kappa[1]` = 0 in step mode (their modelDescription minima; "must be > 0", "must exceed
/// K_min[1]"), MujocoPlant `scene` = "" in initialization mode, PdBaseline6 `robot` = "wam" (7
/// joints) before initialization. A state now carries the values the model last took in, and the
/// model restores from those (fmu-src/fmu_state.rs); the pending setting is checked where the saved
/// instance would have checked it (found::a_restored_pending_setting_is_checked_where_it_was_due).
#[test]
fn a_state_with_accepted_parameters_is_restored() {
    let get_set = || {
        vec![
            Call::GetFmuState(Target::Slot(0), StateRef::Live(0)),
            Call::SetFmuState(Target::Slot(0), StateRef::Live(0)),
        ]
    };
    let cases: [(&str, u8, Call); 4] = [
        (
            "BimanualImpedance",
            2,
            Call::SetReal(Target::Slot(0), vec![(Vr::Settable(33293), Num::NearIn(-0.002195958877935538))], false),
        ),
        ("BimanualImpedance", 2, Call::SetReal(Target::Slot(0), vec![(Vr::Settable(38836), Num::Min)], false)),
        ("MujocoPlant", 1, Call::SetString(Target::Slot(0), vec![(Vr::Settable(0), Text::Known(0))], false)),
        ("PdBaseline6", 0, Call::SetString(Target::Slot(0), vec![(Vr::Settable(0), Text::Known(26))], false)),
    ];
    for (model, start, set) in cases {
        let mut calls = vec![set];
        calls.extend(get_set());
        replay(model, start, calls);
    }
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
