//! BimanualDmp through the packaged FMU: outputs equal the library (controllers::dmp::bimanual) on
//! the packed model, the trajectory does not depend on the communication step, ν < 0 retraces the
//! path continuously, the goal override is reached, FMU-state round trips continue bit-identically,
//! a change of the input `nu` is in the streamed accelerations (docs/methods.md §D.1, `nu_filter`).

mod common;

use common::*;
use controllers::dmp::bimanual_file::BimanualFile;
use controllers::dmp::canonical::Speed;
use importer::ffi::*;
use importer::{Fmu, Instance};

fn names() -> Vec<String> {
    let mut n = Vec::new();
    for c in ["arm1", "arm2", "abs", "rel"] {
        for (key, k) in [("p", 3), ("quat", 4), ("v", 3), ("omega", 3), ("a", 3), ("omegadot", 3)] {
            n.extend((1..=k).map(|i| format!("{c}.{key}[{i}]")));
        }
    }
    n.push("phase".into());
    n
}

fn outputs(fmu: &Fmu, inst: &Instance) -> Vec<f64> {
    let vrs: Vec<u32> = names().iter().map(|n| fmu.md.vr(n).unwrap()).collect();
    let mut v = vec![0.0; vrs.len()];
    assert_ok_or_warning(inst.get_real(&vrs, &mut v), inst, "get outputs");
    v
}

fn started(fmu: &Fmu, name: &str) -> Instance {
    let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    inst
}

#[test]
fn outputs_equal_the_library() {
    let fmu = load("BimanualDmp");
    let text = String::from_utf8(fmu_file(&fmu, "resources/model.json").unwrap()).unwrap();
    let (_, mut dmp) = BimanualFile::from_json(&text, "model.json").unwrap();
    let inst = started(&fmu, "lib");
    let mut worst = 0.0f64;
    for k in 0..3500 {
        let got = outputs(&fmu, &inst);
        let arms = dmp.arms();
        let mut want = Vec::new();
        for a in arms {
            want.extend(a.pose.p.iter());
            want.extend([a.pose.q.w, a.pose.q.x, a.pose.q.y, a.pose.q.z]);
            want.extend(a.velocity.linear.iter().chain(a.velocity.angular.iter()));
            want.extend(a.acceleration.linear.iter().chain(a.acceleration.angular.iter()));
        }
        for (x, y) in got.iter().take(want.len()).zip(&want) {
            worst = worst.max((x - y).abs() / (1.0 + y.abs()));
        }
        assert_ok(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "step");
        dmp.step(1e-3, Speed::NOMINAL);
    }
    eprintln!("FMU vs library: worst relative difference {worst:e}");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn the_trajectory_does_not_depend_on_the_communication_step() {
    let fmu = load("BimanualDmp");
    let (fine, coarse) = (started(&fmu, "1ms"), started(&fmu, "10ms"));
    let mut worst = 0.0f64;
    for k in 0..350 {
        for j in 0..10 {
            assert_ok(fine.do_step((10 * k + j) as f64 * 1e-3, 1e-3), &fine, "1 ms");
        }
        assert_ok(coarse.do_step(k as f64 * 1e-2, 1e-2), &coarse, "10 ms");
        for (x, y) in outputs(&fmu, &fine).iter().zip(outputs(&fmu, &coarse)) {
            worst = worst.max((x - y).abs());
        }
    }
    eprintln!("1 ms vs 10 ms: worst difference {worst:e}");
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn negative_speed_retraces_the_path_continuously() {
    let fmu = load("BimanualDmp");
    let inst = fmu.instantiate("back").unwrap_or_else(|e| panic!("{e}"));
    // The input held (no filter): the step-indexed comparison below assumes the reversal at the step
    // itself; the 10 ms filter shifts the retraced path by 2 T (tested in the ν-change test below).
    assert_ok(inst.set_real(&[fmu.md.vr("nu_filter").unwrap()], &[0.0]), &inst, "nu_filter");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    let nu = [fmu.md.vr("nu").unwrap()];
    let (p1, p2) = (fmu.md.vr("arm1.p[1]").unwrap(), fmu.md.vr("arm1.p[2]").unwrap());
    let pos = |i: &Instance| {
        let mut v = [0.0; 2];
        assert_ok_or_warning(i.get_real(&[p1, p2], &mut v), i, "p");
        v
    };
    let mut forward = Vec::new();
    for k in 0..1500 {
        forward.push(pos(&inst));
        assert_ok(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "forward");
    }
    assert_ok(inst.set_real(&nu, &[-1.0]), &inst, "nu = -1");
    let mut largest_jump = 0.0f64;
    let mut last = pos(&inst);
    let mut worst_retrace = 0.0f64;
    for k in 0..1500 {
        assert_ok(inst.do_step((1500 + k) as f64 * 1e-3, 1e-3), &inst, "backward");
        let p = pos(&inst);
        largest_jump = largest_jump.max(((p[0] - last[0]).powi(2) + (p[1] - last[1]).powi(2)).sqrt());
        let f = forward[1499 - k];
        worst_retrace = worst_retrace.max(((p[0] - f[0]).powi(2) + (p[1] - f[1]).powi(2)).sqrt());
        last = p;
    }
    eprintln!("backwards: largest step {largest_jump:e} m, worst distance to the forward path {worst_retrace:e} m");
    // At most ~0.25 m/s × 1 ms per step: no jump at the switch; the retraced path is the forward one.
    assert!(largest_jump < 5e-4 && worst_retrace < 1e-3, "{largest_jump} {worst_retrace}");
}

#[test]
fn the_goal_override_is_reached_and_state_round_trips_continue_bit_identically() {
    let fmu = load("BimanualDmp");
    let inst = fmu.instantiate("goal").unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: &str| fmu.md.vr(n).unwrap();
    assert_ok(inst.set_boolean(&[vr("goal_override")], &[true]), &inst, "goal_override");
    let goal = [
        "goal.abs.p[1]",
        "goal.abs.p[2]",
        "goal.abs.p[3]",
        "goal.abs.quat[1]",
        "goal.abs.quat[4]",
        "goal.rel.p[1]",
        "goal.rel.p[2]",
        "goal.rel.p[3]",
        "goal.rel.quat[1]",
        "goal.rel.quat[2]",
    ];
    let half = (75f64.to_radians()).cos(); // keep the demonstrated 150° relative rotation about x
    let values = [0.6, 0.1, 0.35, 1.0, 0.0, 0.0, 0.3, 0.0, half, -(1.0 - half * half).sqrt()];
    assert_ok(inst.set_real(&goal.iter().map(|n| vr(n)).collect::<Vec<_>>(), &values), &inst, "goals");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    for k in 0..2000 {
        assert_ok(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "step");
    }
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(inst.get_fmu_state(&mut s), &inst, "get state");
    let run = |i: &Instance| -> Vec<u64> {
        (2000..4000)
            .flat_map(|k| {
                assert_ok(i.do_step(k as f64 * 1e-3, 1e-3), i, "step");
                outputs(&fmu, i).into_iter().map(f64::to_bits).collect::<Vec<_>>()
            })
            .collect()
    };
    let first = run(&inst);
    let end = outputs(&fmu, &inst);
    let p_abs = &end[names().iter().position(|n| n == "abs.p[1]").unwrap()..][..3];
    let p_rel = &end[names().iter().position(|n| n == "rel.p[1]").unwrap()..][..3];
    eprintln!("goal override: abs.p {p_abs:?}, rel.p {p_rel:?}");
    for (got, want) in p_abs.iter().chain(p_rel).zip([0.6, 0.1, 0.35, 0.0, 0.3, 0.0]) {
        assert!((got - want).abs() < 2e-3, "{got} vs {want}");
    }
    assert_ok(inst.set_fmu_state(s), &inst, "set state");
    assert_eq!(run(&inst), first, "continuation after fmi2SetFMUstate");
    assert_ok(inst.free_fmu_state(&mut s), &inst, "free");
}

/// The velocity and acceleration outputs of all four streams ([v, ω] and [a, ω̇] triples).
fn rates(fmu: &Fmu, inst: &Instance) -> (Vec<f64>, Vec<f64>) {
    let n = names();
    let out = outputs(fmu, inst);
    let pick = |keys: [&str; 2]| {
        n.iter()
            .zip(&out)
            .filter(|(name, _)| keys.iter().any(|k| name.contains(&format!(".{k}["))))
            .map(|(_, v)| *v)
            .collect::<Vec<_>>()
    };
    (pick(["v", "omega"]), pick(["a", "omegadot"]))
}

/// Runs `n` steps of 1 ms from step `k0` with `nu(t)` set before each step; the rates before every
/// step and after the last.
fn sampled(fmu: &Fmu, inst: &Instance, k0: usize, n: usize, nu: impl Fn(f64) -> f64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let vr = [fmu.md.vr("nu").unwrap()];
    let mut rec = vec![rates(fmu, inst)];
    for k in k0..k0 + n {
        let t = k as f64 * 1e-3;
        assert_ok(inst.set_real(&vr, &[nu(t)]), inst, "nu");
        assert_ok_or_warning(inst.do_step(t, 1e-3), inst, "step");
        rec.push(rates(fmu, inst));
    }
    rec
}

/// Largest |streamed acceleration − central difference of the streamed velocity| (per component) over
/// the records `range`, and the largest |acceleration| component.
fn fd_mismatch(rec: &[(Vec<f64>, Vec<f64>)], range: std::ops::Range<usize>) -> (f64, f64) {
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for k in range {
        for i in 0..rec[k].1.len() {
            let fd = (rec[k + 1].0[i] - rec[k - 1].0[i]) / 2e-3;
            worst = worst.max((rec[k].1[i] - fd).abs());
            peak = peak.max(rec[k].1[i].abs());
        }
    }
    (worst, peak)
}

/// §D.1 through the FMU: over a ramp of `nu` (1 → −0.5 in 0.5 s from 1 s: through the reversal) the
/// streamed a / omegadot are the time derivative of the streamed v / omega; with `nu_filter` = 0 (the
/// input held, no ν̇) they are not. A jump 1 → −1 gives accelerations bounded by |Δν|/T times the
/// largest nominal speed and continuous velocities. An FMU state taken mid-ramp continues bit-identically
/// (the filter's state is part of it).
#[test]
fn a_change_of_nu_is_in_the_streamed_acceleration_and_a_jump_is_bounded() {
    let fmu = load("BimanualDmp");
    let filter = fmu.md.vr("nu_filter").unwrap();
    let ramp = |t: f64| {
        if t < 1.0 {
            1.0
        } else if t < 1.5 {
            1.0 - 3.0 * (t - 1.0)
        } else {
            -0.5
        }
    };
    let with = |t_c: f64, name: &str| {
        let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
        assert_ok(inst.set_real(&[filter], &[t_c]), &inst, "nu_filter");
        assert_ok(inst.initialize(0.0, None), &inst, "initialize");
        inst
    };
    let mut mismatch = [0.0; 2];
    for (j, t_c) in [0.01, 0.0].into_iter().enumerate() {
        let rec = sampled(&fmu, &with(t_c, "ramp"), 0, 1700, ramp);
        let (worst, peak) = fd_mismatch(&rec, 900..1600);
        eprintln!("ramp, nu_filter = {t_c} s: |a − d/dt v| ≤ {worst:.3e} (peak |a| {peak:.3e})");
        mismatch[j] = worst;
    }
    // Measured 6.74e-3 with the filter (the ν̇ kink of 3 h/T per step, O(h)), 0.142 with the input held.
    assert!(mismatch[0] < 0.01 && mismatch[1] > 0.1, "{mismatch:?}");

    let nominal = sampled(&fmu, &with(0.01, "nominal"), 0, 2000, |_| 1.0);
    let (_, nominal_peak) = fd_mismatch(&nominal, 1..2000);
    let v_max = nominal.iter().flat_map(|r| r.0.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
    let jump = |t_c: f64| {
        let rec = sampled(&fmu, &with(t_c, "jump"), 0, 1800, |t| if t < 1.5 { 1.0 } else { -1.0 });
        let (_, peak) = fd_mismatch(&rec, 1400..1700);
        let dv = rec[1400..1700]
            .windows(2)
            .flat_map(|w| w[0].0.iter().zip(&w[1].0).map(|(a, b)| (b - a).abs()))
            .fold(0.0, f64::max);
        eprintln!("jump 1 → −1 at 1.5 s, nu_filter = {t_c}: peak |a| {peak:.3e} (nominal {nominal_peak:.3e}, v_max {v_max:.3e}), largest velocity step {dv:.3e}");
        (peak, dv)
    };
    let ((peak, dv), (_, dv_held)) = (jump(0.01), jump(0.0));
    // Bound |Δν|/T · v_max + the nominal peak (a = ν²(…) + ν̇ v/ν, |ν| ≤ 1) = 107; measured 30.0. The
    // velocity changes by at most the acceleration × 1 ms per step (continuous): measured 0.0314, held
    // 0.336 (2 |v|, against 2 |v| (1 − e^(−h/T)) = 0.095 × that with the filter: ratio 10.5).
    assert!(peak <= 2.0 / 0.01 * v_max + nominal_peak, "{peak}");
    assert!(dv <= peak * 1e-3 * 1.05, "velocity step {dv} vs peak acceleration {peak} × 1 ms");
    assert!(dv_held > 8.0 * dv, "{dv_held} vs {dv}");

    let inst = with(0.01, "state");
    sampled(&fmu, &inst, 0, 1200, ramp);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(inst.get_fmu_state(&mut s), &inst, "get state");
    let first = sampled(&fmu, &inst, 1200, 200, ramp);
    assert_ok(inst.set_fmu_state(s), &inst, "set state");
    assert_eq!(sampled(&fmu, &inst, 1200, 200, ramp), first, "continuation after fmi2SetFMUstate mid-ramp");
    assert_ok(inst.free_fmu_state(&mut s), &inst, "free");
}
