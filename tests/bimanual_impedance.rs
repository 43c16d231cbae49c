//! BimanualImpedance through the packaged FMU: its defaults are the library's, it holds the default
//! pose with the nominal gravity torque, its outputs equal `controllers::bimanual_impedance` driven
//! with the same inputs (torques clamped to the rig's limits), a Σ(x) profile adapts K as §E.5 says,
//! bad parameters and inputs are refused naming variable and value, saturation is logged once per
//! episode, and FMU-state round trips continue bit-identically (the estimator is in the state).

mod common;

use common::*;
use controllers::bimanual_impedance::controller::{BimanualImpedance, BimanualImpedanceParams, StepInput};
use controllers::bimanual_impedance::impedance_law::Nominal;
use controllers::bimanual_impedance::profile::{PhaseProfile, StiffnessProfile};
use controllers::dmp::basis::RbfBasis;
use controllers::dmp::bimanual::{AbsRel, AbsRelRates, Twist};
use controllers::math::quaternion::Quat;
use controllers::robot::Rig;
use importer::ffi::*;
use importer::{Fmu, Instance};
use nalgebra::Vector3;

const H: f64 = 1e-3;

fn fmu() -> Fmu {
    load("BimanualImpedance")
}

fn rig() -> Rig {
    let dir = workspace_root().join("robots");
    let text = std::fs::read_to_string(dir.join("rig_lwr2.json")).unwrap();
    Rig::from_json(&text, "rig_lwr2", |n| {
        std::fs::read_to_string(dir.join(format!("{n}.json"))).map_err(|e| e.to_string())
    })
    .unwrap()
}

fn names(groups: &[(&str, usize)]) -> Vec<String> {
    groups.iter().flat_map(|(g, n)| (1..=*n).map(move |i| format!("{g}[{i}]"))).collect()
}

const INPUTS: &[(&str, usize)] = &[
    ("arm1.q", 7),
    ("arm1.qd", 7),
    ("arm2.q", 7),
    ("arm2.qd", 7),
    ("arm1.f_ext", 3),
    ("arm1.m_ext", 3),
    ("arm2.f_ext", 3),
    ("arm2.m_ext", 3),
    ("abs.p_ref", 3),
    ("abs.quat_ref", 4),
    ("abs.v_ref", 3),
    ("abs.omega_ref", 3),
    ("abs.a_ref", 3),
    ("abs.omegadot_ref", 3),
    ("rel.p_ref", 3),
    ("rel.quat_ref", 4),
    ("rel.v_ref", 3),
    ("rel.omega_ref", 3),
    ("rel.a_ref", 3),
    ("rel.omegadot_ref", 3),
    ("abs.f_ref", 3),
    ("abs.m_ref", 3),
    ("rel.f_ref", 3),
    ("rel.m_ref", 3),
    ("W_a", 6),
];

const OUTPUTS: &[(&str, usize)] = &[
    ("arm1.tau", 7),
    ("arm2.tau", 7),
    ("abs.K", 6),
    ("rel.K", 6),
    ("abs.Sigma", 6),
    ("rel.Sigma", 6),
    ("abs.e", 6),
    ("rel.e", 6),
];

fn vrs(fmu: &Fmu, groups: &[(&str, usize)]) -> Vec<u32> {
    names(groups).iter().map(|n| fmu.md.vr(n).unwrap_or_else(|e| panic!("{e}"))).collect()
}

fn start(fmu: &Fmu, name: &str) -> f64 {
    fmu.md.variable(name).and_then(|v| v.start_f64()).unwrap_or_else(|| panic!("{name} has no start value"))
}

fn q0(fmu: &Fmu) -> [f64; 14] {
    let n = names(&[("arm1.q", 7), ("arm2.q", 7)]);
    std::array::from_fn(|i| start(fmu, &n[i]))
}

/// A deterministic input sequence: the arms swing a little about the default posture, arm 1 is
/// pushed (ramp to 12 N, beyond the estimator's contact threshold), the relative reference closes
/// 2 cm with a smooth velocity, W_a = 1 and the flags as given.
fn inputs(fmu: &Fmu, k: usize) -> (Vec<f64>, StepInput) {
    let t = k as f64 * H;
    let q0 = q0(fmu);
    let q: [f64; 14] = std::array::from_fn(|i| q0[i] + 0.01 * (2.0 * t + i as f64).sin());
    let qd: [f64; 14] = std::array::from_fn(|i| 0.02 * (2.0 * t + i as f64).cos());
    let push = 12.0 * (t / 0.2).min(1.0);
    let w1 = [0.0, push, 0.3 * push, 0.1, 0.0, -0.2];
    let w2 = [0.0, -0.5 * push, 0.0, 0.0, 0.05, 0.0];
    let s = |n: &str| start(fmu, n);
    let pa = Vector3::new(s("abs.p_ref[1]"), s("abs.p_ref[2]"), s("abs.p_ref[3]"));
    let qa =
        Quat::new(s("abs.quat_ref[1]"), s("abs.quat_ref[2]"), s("abs.quat_ref[3]"), s("abs.quat_ref[4]")).normalized();
    let (x, xd, xdd) = ((1.0 - (-t).exp()) * 0.02, (-t).exp() * 0.02, -(-t).exp() * 0.02);
    let pr = Vector3::new(s("rel.p_ref[1]"), s("rel.p_ref[2]"), s("rel.p_ref[3]") - x);
    let qr =
        Quat::new(s("rel.quat_ref[1]"), s("rel.quat_ref[2]"), s("rel.quat_ref[3]"), s("rel.quat_ref[4]")).normalized();
    let vel = AbsRelRates {
        abs: Twist::default(),
        rel: Twist { linear: Vector3::new(0.0, 0.0, -xd), angular: Vector3::zeros() },
    };
    let acc = AbsRelRates {
        abs: Twist::default(),
        rel: Twist { linear: Vector3::new(0.0, 0.0, -xdd), angular: Vector3::zeros() },
    };
    let nominal = Nominal { pose: AbsRel { p_a: pa, q_a: qa, p_r: pr, q_r: qr }, velocity: vel, acceleration: acc };
    let u = StepInput {
        q,
        qd,
        wrench: [w1, w2],
        nominal,
        desired_wrench: [0.0; 12],
        w_a: [1.0; 6],
        phase: (-t).exp().max(1e-3),
        adapt: false,
        estimate: true,
        dt: 1e-3,
    };
    let mut flat: Vec<f64> = Vec::new();
    flat.extend(&q[..7]);
    flat.extend(&qd[..7]);
    flat.extend(&q[7..]);
    flat.extend(&qd[7..]);
    flat.extend(w1);
    flat.extend(w2);
    flat.extend(pa.iter());
    flat.extend(qa.to_array());
    flat.extend([0.0; 12]);
    flat.extend(pr.iter());
    flat.extend(qr.to_array());
    flat.extend([0.0, 0.0, -xd, 0.0, 0.0, 0.0, 0.0, 0.0, -xdd, 0.0, 0.0, 0.0]);
    flat.extend([0.0; 12]);
    flat.extend([1.0; 6]);
    (flat, u)
}

fn outputs(fmu: &Fmu, inst: &Instance) -> Vec<f64> {
    let v = vrs(fmu, OUTPUTS);
    let mut out = vec![0.0; v.len()];
    assert_ok(inst.get_real(&v, &mut out), inst, "get outputs");
    out
}

fn set_step_inputs(fmu: &Fmu, inst: &Instance, k: usize, estimate: bool) {
    let (flat, _) = inputs(fmu, k);
    assert_ok(inst.set_real(&vrs(fmu, INPUTS), &flat), inst, "set inputs");
    assert_ok(inst.set_real(&[fmu.md.vr("phase").unwrap()], &[(-(k as f64) * H).exp().max(1e-3)]), inst, "phase");
    assert_ok(inst.set_boolean(&[fmu.md.vr("estimate_stiffness").unwrap()], &[estimate]), inst, "estimate");
}

fn started(fmu: &Fmu, name: &str) -> Instance {
    let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    inst
}

fn run(fmu: &Fmu, inst: &Instance, from: usize, to: usize) -> Vec<Vec<u64>> {
    (from..to)
        .map(|k| {
            set_step_inputs(fmu, inst, k, true);
            assert_ok_or_warning(inst.do_step(k as f64 * H, H), inst, "step");
            outputs(fmu, inst).iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

fn library() -> BimanualImpedance {
    let fmu = fmu();
    let o: [f64; 4] = std::array::from_fn(|i| start(&fmu, &format!("tool_offset[{}]", i + 1)));
    let p = BimanualImpedanceParams { tool_offset: Quat::from_array(o), ..Default::default() };
    BimanualImpedance::new(rig(), p).unwrap()
}

#[test]
fn defaults_are_the_library_defaults_and_the_default_pose_is_held_with_gravity() {
    let fmu = fmu();
    let p = BimanualImpedanceParams::default();
    let s = |n: &str| start(&fmu, n);
    assert_eq!([s("kappa[1]"), s("kappa[2]")], [p.adaptation.kappa.translation, p.adaptation.kappa.rotation]);
    assert_eq!([s("K_min[1]"), s("K_min[2]")], [p.adaptation.k_min.translation, p.adaptation.k_min.rotation]);
    assert_eq!(
        [s("mass[1]"), s("mass[2]"), s("xi")],
        [p.adaptation.mass.translation, p.adaptation.mass.rotation, p.adaptation.xi]
    );
    assert_eq!([s("lambda"), s("K_n"), s("K_f"), s("k_jl")], [p.lambda, p.k_n, p.force_gain, p.joint_limit_gain]);
    assert_eq!(
        [s("alpha_s"), s("contact_threshold"), s("release_threshold")],
        [p.estimator.forgetting, p.estimator.contact_force, p.estimator.release_force]
    );
    assert_eq!([s("estimator_filter"), s("wa_blend_time")], [p.estimator_filter, p.wa_blend_time]);
    // With the joint-limit velocity switched off (k_jl = 0) the null-space term vanishes at rest and
    // the law reduces to h_e = gravity; with it on, the difference is the §E.6 null-space torque.
    let inst = fmu.instantiate("hold").unwrap();
    assert_ok(inst.set_real(&[fmu.md.vr("k_jl").unwrap()], &[0.0]), &inst, "k_jl");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    let g = rig().gravity_torque(&q0(&fmu));
    let before = outputs(&fmu, &inst);
    for k in 0..5 {
        assert_ok(inst.do_step(k as f64 * H, H), &inst, "step");
    }
    let after = outputs(&fmu, &inst);
    let mut worst = 0.0f64;
    for i in 0..14 {
        assert!((before[i] - g[i]).abs() < 1e-12, "pre-step tau[{i}] {} vs gravity {}", before[i], g[i]);
        worst = worst.max((after[i] - g[i]).abs());
    }
    // The default references are the rig's pose at the default q written to 15 digits: the impedance
    // terms K e that are left measured 3.3e-13 N·m.
    eprintln!("hold at the default pose: max |tau - gravity| = {worst:e} N·m");
    assert!(worst < 1e-9, "tau differs from the gravity torque by {worst} N·m");
    let e = &after[14 + 24..14 + 36];
    assert!(e.iter().all(|x| x.abs() < 1e-6), "task error at the default pose {e:?}");
}

#[test]
fn outputs_equal_the_library_driven_with_the_same_inputs() {
    let fmu = fmu();
    let inst = started(&fmu, "lib");
    let mut lib = library();
    let limits: [f64; 14] = std::array::from_fn(|i| rig().arms[i / 7].links[i % 7].torque_limit);
    let mut worst = 0.0f64;
    let mut contact = false;
    for k in 0..400 {
        set_step_inputs(&fmu, &inst, k, true);
        assert_ok_or_warning(inst.do_step(k as f64 * H, H), &inst, "step");
        let got = outputs(&fmu, &inst);
        let (_, u) = inputs(&fmu, k);
        let o = lib.step(&u).unwrap();
        contact |= o.contact[0];
        let mut want: Vec<f64> = (0..14).map(|i| o.law.tau[i].clamp(-limits[i], limits[i])).collect();
        want.extend(o.k);
        want.extend(o.sigma);
        want.extend(o.law.error);
        for (x, y) in got.iter().zip(&want) {
            worst = worst.max((x - y).abs() / (1.0 + y.abs()));
        }
    }
    eprintln!("FMU vs library: worst relative difference {worst:e}");
    assert!(contact, "the push should start a contact in the estimator");
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn a_sigma_profile_adapts_the_stiffness_as_e5_says() {
    let fmu = fmu();
    // Σ_rel,x = 800 N/m everywhere, Σ_rel,z = 2000 N/m (above κ), the rest 0.
    let phase: Vec<f64> = (1..=200).map(|k| k as f64 / 200.0).collect();
    let mut row = [0.0; 12];
    row[6] = 800.0;
    row[8] = 2000.0;
    let values = vec![row; phase.len()];
    let sigma = PhaseProfile::fit(RbfBasis::new(10, 4.0, 0.5).unwrap(), &phase, &values, 1e-9).unwrap();
    let profile = StiffnessProfile { sigma, wrench: None };
    let dir = importer::TempDir::with_prefix("sigma-profile").unwrap();
    let path = dir.path().join("profile.json");
    std::fs::write(&path, profile.to_json()).unwrap();
    let inst = fmu.instantiate("adapt").unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.set_string(&[fmu.md.vr("sigma_profile").unwrap()], &[path.to_str().unwrap()]), &inst, "profile");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    assert_ok(inst.set_boolean(&[fmu.md.vr("adapt_stiffness").unwrap()], &[true]), &inst, "adapt");
    assert_ok(inst.set_real(&[fmu.md.vr("phase").unwrap()], &[0.5]), &inst, "phase");
    assert_ok(inst.do_step(0.0, H), &inst, "step");
    let o = outputs(&fmu, &inst);
    let rel_k = &o[14 + 6..14 + 12];
    let s = profile.sigma_at(0.5);
    // §E.5: K = clip(κ − Σ, K_min, κ)
    assert!((rel_k[0] - (1000.0 - s[6])).abs() < 1e-9 && (rel_k[0] - 200.0).abs() < 1.0, "{rel_k:?}");
    assert_eq!(rel_k[2], 100.0, "Σ above κ clips to K_min: {rel_k:?}");
    assert!((rel_k[1] - 1000.0).abs() < 1.0 && (rel_k[3] - 300.0).abs() < 1e-6, "{rel_k:?}");
}

#[test]
fn adaptation_without_a_profile_warns_once_and_keeps_kappa() {
    let fmu = fmu();
    let inst = started(&fmu, "no-profile");
    assert_ok(inst.set_boolean(&[fmu.md.vr("adapt_stiffness").unwrap()], &[true]), &inst, "adapt");
    assert_eq!(inst.do_step(0.0, H), fmi2Warning);
    assert_ok(inst.do_step(H, H), &inst, "second step: warned once");
    let o = outputs(&fmu, &inst);
    assert_eq!(&o[14..20], &[1000.0, 1000.0, 1000.0, 300.0, 300.0, 300.0]);
    assert_eq!(inst.log().find(Some(fmi2Warning), &["sigma_profile is empty"]).len(), 1, "{}", inst.log().dump());
}

#[test]
fn bad_parameters_and_inputs_are_refused_with_reasons() {
    let fmu = fmu();
    let inst = fmu.instantiate("kappa").unwrap();
    assert_ok(inst.set_real(&[fmu.md.vr("kappa[1]").unwrap()], &[50.0]), &inst, "kappa");
    assert_refused(inst.initialize(0.0, None), &inst, "kappa < K_min", &["kappa[1] = 50", "K_min[1] = 100"]);

    let inst = fmu.instantiate("rig").unwrap();
    assert_ok(inst.set_string(&[fmu.md.vr("rig").unwrap()], &["rig_ur5"]), &inst, "rig");
    assert_refused(inst.initialize(0.0, None), &inst, "unknown rig", &["rig = \"rig_ur5\""]);

    let inst = fmu.instantiate("profile").unwrap();
    assert_ok(inst.set_string(&[fmu.md.vr("sigma_profile").unwrap()], &["/nonexistent/p.json"]), &inst, "profile");
    assert_refused(inst.initialize(0.0, None), &inst, "missing profile", &["sigma_profile", "/nonexistent/p.json"]);

    let inst = fmu.instantiate("offset").unwrap();
    assert_ok(inst.set_real(&vrs(&fmu, &[("tool_offset", 4)]), &[0.5, 0.5, 0.0, 0.0]), &inst, "offset");
    assert_refused(inst.initialize(0.0, None), &inst, "non-unit offset", &["tool_offset"]);

    // A non-unit reference quaternion: refused at fmi2DoStep, the outputs keep their values.
    let inst = started(&fmu, "quat");
    assert_ok(inst.do_step(0.0, H), &inst, "step");
    let before: Vec<u64> = outputs(&fmu, &inst).iter().map(|x| x.to_bits()).collect();
    assert_ok(inst.set_real(&vrs(&fmu, &[("abs.quat_ref", 4)]), &[0.9, 0.0, 0.0, 0.0]), &inst, "quat");
    assert_refused(inst.do_step(H, H), &inst, "non-unit q_a", &["q_a", "unit quaternion"]);
    let after: Vec<u64> = outputs(&fmu, &inst).iter().map(|x| x.to_bits()).collect();
    assert_eq!(before, after);

    // Out of min/max: refused by fmi2SetReal naming the variable.
    for (name, bad) in [("estimator_filter", -0.01), ("wa_blend_time", -1.0)] {
        let inst = started(&fmu, name);
        assert_refused(inst.set_real(&[fmu.md.vr(name).unwrap()], &[bad]), &inst, name, &[name]);
    }
    let inst = started(&fmu, "wa");
    assert_refused(inst.set_real(&[fmu.md.vr("W_a[3]").unwrap()], &[2.0]), &inst, "W_a > 1", &["W_a[3]", "2"]);
    let inst = started(&fmu, "nan"); // (an fmi2Error puts an instance in the Error state)
    assert_refused(
        inst.set_real(&[fmu.md.vr("arm1.qd[2]").unwrap()], &[f64::NAN]),
        &inst,
        "NaN",
        &["arm1.qd[2]", "NaN"],
    );
}

#[test]
fn saturation_is_clamped_counted_and_logged_once_per_episode() {
    let fmu = fmu();
    let inst = fmu.instantiate("sat").unwrap();
    assert_ok(inst.set_real(&[fmu.md.vr("kappa[1]").unwrap()], &[1e5]), &inst, "kappa");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    assert_ok(inst.set_debug_logging(true, &["logStatusWarning"]), &inst, "logging");
    let rel_z = fmu.md.vr("rel.p_ref[3]").unwrap();
    let z0 = start(&fmu, "rel.p_ref[3]");
    let limits: [f64; 14] = std::array::from_fn(|i| rig().arms[i / 7].links[i % 7].torque_limit);
    // κ = 1e5 N/m and a 0.3 m relative error: 3000 m/s² of commanded task acceleration (steps 0-1),
    // back to the reference (steps 2-3: no joint saturated), the error again (step 4: new episodes).
    let mut saturated = Vec::new();
    for (k, dz) in [(0, 0.3), (1, 0.3), (2, 0.0), (3, 0.0), (4, 0.3)] {
        assert_ok(inst.set_real(&[rel_z], &[z0 - dz]), &inst, "rel.p_ref[3]");
        assert_ok_or_warning(inst.do_step(k as f64 * H, H), &inst, "step");
        let o = outputs(&fmu, &inst);
        for i in 0..14 {
            assert!(o[i].is_finite() && o[i].abs() <= limits[i], "tau {i} = {}", o[i]);
        }
        saturated.push((0..14).filter(|&i| o[i].abs() == limits[i]).count() as i32);
    }
    assert!(saturated[0] > 0 && saturated[3] == 0, "saturated joints per step {saturated:?}");
    let mut n = [0i32];
    assert_ok(inst.get_integer(&[fmu.md.vr("saturation_episodes").unwrap()], &mut n), &inst, "episodes");
    let logged = inst.log().find(Some(fmi2Warning), &["saturated"]).len() as i32;
    assert!(n[0] == logged, "episodes {} vs logged {logged}; {}", n[0], inst.log().dump());
    // An episode starts when a joint enters saturation: at step 0 and again at step 4 (steps 1-3 add
    // none if the same joints stay saturated at step 1).
    assert_eq!(n[0], saturated[0] + saturated[4], "episodes vs saturated joints per step {saturated:?}");
}

#[test]
fn fmu_state_round_trip_continues_bit_identically() {
    let fmu = fmu();
    let inst = started(&fmu, "state");
    run(&fmu, &inst, 0, 300);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(inst.get_fmu_state(&mut s), &inst, "get state");
    let bytes = inst.serialize(s).unwrap();
    let first = run(&fmu, &inst, 300, 500);
    let sigma_nonzero = |o: &Vec<u64>| o[14 + 12..14 + 24].iter().any(|&b| f64::from_bits(b) > 0.0);
    assert!(first.iter().any(sigma_nonzero), "Σ should be nonzero after the push (estimator in the state)");
    assert_ok(inst.set_fmu_state(s), &inst, "set state");
    assert_eq!(run(&fmu, &inst, 300, 500), first, "continuation after fmi2SetFMUstate");
    let other = started(&fmu, "other");
    run(&fmu, &other, 0, 50);
    let mut s2: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(other.deserialize_fmu_state(&bytes, &mut s2), &other, "deserialize");
    assert_ok(other.set_fmu_state(s2), &other, "set deserialized state");
    assert_eq!(run(&fmu, &other, 300, 500), first, "continuation in another instance");
    assert_ok(inst.free_fmu_state(&mut s), &inst, "free");
    assert_ok(other.free_fmu_state(&mut s2), &other, "free");
}

#[test]
fn a_declared_payload_is_held_with_its_weight_compensated() {
    let fmu = fmu();
    let inst = fmu.instantiate("payload").unwrap();
    assert_ok(inst.set_real(&[fmu.md.vr("k_jl").unwrap()], &[0.0]), &inst, "k_jl");
    let p = controllers::robot::Payload { mass: 0.3, com: [0.0, 0.01, 0.05], inertia: [2.6e-4, 2.6e-4, 3.4e-5] };
    let vals = [p.mass, p.com[0], p.com[1], p.com[2], p.inertia[0], p.inertia[1], p.inertia[2]];
    let names = [
        "arm1.payload_mass",
        "arm1.payload_com[1]",
        "arm1.payload_com[2]",
        "arm1.payload_com[3]",
        "arm1.payload_inertia[1]",
        "arm1.payload_inertia[2]",
        "arm1.payload_inertia[3]",
    ];
    let v: Vec<u32> = names.iter().map(|n| fmu.md.vr(n).unwrap()).collect();
    assert_ok(inst.set_real(&v, &vals), &inst, "payload");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    assert_ok(inst.do_step(0.0, H), &inst, "step");
    let mut loaded = rig();
    loaded.arms[0] = loaded.arms[0].with_payload(&p).unwrap();
    let (g0, g1) = (rig().gravity_torque(&q0(&fmu)), loaded.gravity_torque(&q0(&fmu)));
    let o = outputs(&fmu, &inst);
    let moved = (0..7).map(|i| (g1[i] - g0[i]).abs()).fold(0.0, f64::max);
    assert!(moved > 0.1, "the payload should change arm 1's gravity torque ({moved})");
    for i in 0..14 {
        assert!((o[i] - g1[i]).abs() < 1e-3, "tau[{i}] = {} vs loaded gravity {}", o[i], g1[i]);
    }
    // A payload that is not a rigid body is refused, naming the arm.
    let inst = fmu.instantiate("bad-payload").unwrap();
    assert_ok(inst.set_real(&v, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.1, 0.1]), &inst, "payload");
    assert_refused(inst.initialize(0.0, None), &inst, "triangle inequality", &["arm1.payload", "triangle"]);
}
