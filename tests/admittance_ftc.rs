//! AdmittanceFtc through the packaged FMU (`cargo xtask fmus`): the life cycle of a sampled
//! controller, its outputs equal the library (`controllers::admittance::AdmittanceFtc`) driven with
//! the same inputs, a static hold with no wrench commands exactly the reference, FMU-state round
//! trips (also serialized into another instance) continue bit-identically, reset + re-init
//! reproduces a fresh run, tunable parameters take effect with the state carried over, bad robot
//! names, parameters, step sizes and inputs are refused with messages that say why, and
//! saturation / funnel episodes are logged once per episode.

mod common;

use common::*;
use controllers::admittance::{AdmittanceFtc, AdmittanceFtcOutput, AdmittanceFtcParams, CartesianInput};
use controllers::robot::Arm;
use importer::ffi::*;
use importer::{Fmu, Instance};

const H: f64 = 1e-3;
/// The default joint input of the modelDescription (WAM home posture).
const Q0: [f64; N] = [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2];

fn fmu() -> Fmu {
    load("AdmittanceFtc")
}

fn arm(robot: &str) -> Arm<N> {
    let path = workspace_root().join("robots").join(format!("{robot}.json"));
    Arm::from_json(&std::fs::read_to_string(&path).unwrap(), robot).unwrap()
}

fn quat_of(m: &nalgebra::Matrix3<f64>) -> [f64; 4] {
    let q = nalgebra::UnitQuaternion::from_matrix(m);
    [q.w, q.i, q.j, q.k]
}

fn vrs(fmu: &Fmu, base: &str, n: usize) -> Vec<u32> {
    (1..=n).map(|i| fmu.md.vr(&format!("{base}[{i}]")).unwrap_or_else(|e| panic!("{e}"))).collect()
}

/// The inputs in the order of `CartesianInput`.
const INPUTS: [(&str, usize); 11] = [
    ("p_ref", 3),
    ("v_ref", 3),
    ("a_ref", 3),
    ("quat_ref", 4),
    ("omega_ref", 3),
    ("omegadot_ref", 3),
    ("K_ref", 6),
    ("f_ext", 3),
    ("m_ext", 3),
    ("q", 7),
    ("qd", 7),
];

/// Real outputs (name, size) in a fixed order.
const REAL_OUTPUTS: [(&str, usize); 14] = [
    ("tau", 7),
    ("tau_unsaturated", 7),
    ("p_cmd", 3),
    ("v_cmd", 3),
    ("quat_cmd", 4),
    ("omega_cmd", 3),
    ("q_cmd", 7),
    ("qd_cmd", 7),
    ("qdd_cmd", 7),
    ("rho", 7),
    ("rho_widened", 7),
    ("e1", 7),
    ("s", 7),
    ("W_norm", 7),
];

/// Index of the first element of a Real output group in the vector of [`outputs`].
fn at(name: &str) -> usize {
    let mut k = 0;
    for (b, n) in REAL_OUTPUTS {
        if b == name {
            return k;
        }
        k += n;
    }
    panic!("no output group {name}")
}

fn group<'a>(o: &'a [f64], name: &str) -> &'a [f64] {
    let n = REAL_OUTPUTS.iter().find(|(b, _)| *b == name).unwrap().1;
    &o[at(name)..at(name) + n]
}

fn input_vrs(fmu: &Fmu) -> Vec<u32> {
    INPUTS.iter().flat_map(|(b, n)| vrs(fmu, b, *n)).collect()
}

fn flat(x: &CartesianInput) -> Vec<f64> {
    [
        &x.p_ref[..],
        &x.v_ref,
        &x.a_ref,
        &x.quat_ref,
        &x.omega_ref,
        &x.omegadot_ref,
        &x.k_ref,
        &x.f_ext,
        &x.m_ext,
        &x.q,
        &x.qd,
    ]
    .concat()
}

/// Everything the FMU outputs: Reals, then Booleans and Integers as 0/1 and counts.
fn outputs(fmu: &Fmu, inst: &Instance) -> Vec<f64> {
    let reals: Vec<u32> = REAL_OUTPUTS.iter().flat_map(|(b, n)| vrs(fmu, b, *n)).collect();
    let mut v = vec![0.0; reals.len()];
    assert_ok_or_warning(inst.get_real(&reals, &mut v), inst, "get Real outputs");
    let bools: Vec<u32> = ["saturated", "funnel_near", "funnel_violated"].iter().flat_map(|b| vrs(fmu, b, N)).collect();
    let mut b = vec![false; bools.len()];
    assert_ok_or_warning(inst.get_boolean(&bools, &mut b), inst, "get Boolean outputs");
    let ints = [fmu.md.vr("funnel_violations").unwrap(), fmu.md.vr("saturation_episodes").unwrap()];
    let mut k = [0i32; 2];
    assert_ok_or_warning(inst.get_integer(&ints, &mut k), inst, "get Integer outputs");
    v.extend(b.iter().map(|&x| x as u8 as f64));
    v.extend(k.iter().map(|&x| x as f64));
    v
}

/// The same vector from the library's output and counters.
fn library_outputs(ctl: &AdmittanceFtc, o: &AdmittanceFtcOutput) -> Vec<f64> {
    let f = &o.ftc;
    let mut v: Vec<f64> = [
        &f.tau[..],
        &f.tau_unsaturated,
        &o.pose.p,
        &o.pose.v,
        &o.pose.quat,
        &o.pose.omega,
        &o.joint.q,
        &o.joint.qd,
        &o.joint.qdd,
        &f.rho,
        &f.rho_widened,
        &f.e1,
        &f.s,
        &f.weight_norm,
    ]
    .concat();
    for flags in [&f.saturated, &f.near_barrier, &f.violation] {
        v.extend(flags.iter().map(|&x| x as u8 as f64));
    }
    let c = ctl.ftc().counters();
    v.extend([c.violation_episodes as f64, c.saturation_episodes as f64]);
    v
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// A moving scenario around the tool pose of `q0`: a 5 cm circle (period 2 s), stiffness that
/// varies, a 10 N push along x for 0.2 s from t = 0.5 s, and a "measured" q that follows the
/// previous joint command with a small oscillating error.
struct Scenario {
    q0: [f64; N],
    p0: [f64; 3],
    quat0: [f64; 4],
}

impl Scenario {
    fn new(robot: &str, q0: [f64; N]) -> Scenario {
        let pose = arm(robot).tool_pose(&q0);
        Scenario { q0, p0: [pose.p.x, pose.p.y, pose.p.z], quat0: quat_of(&pose.r) }
    }
    fn input(&self, k: usize, q_cmd: &[f64; N]) -> CartesianInput {
        let t = k as f64 * H;
        let w = std::f64::consts::PI;
        let (s, c) = (w * t).sin_cos();
        let push = if (0.5..0.7).contains(&t) { 10.0 } else { 0.0 };
        let q = if k == 0 { self.q0 } else { std::array::from_fn(|i| q_cmd[i] + 2e-3 * (7.0 * t + i as f64).sin()) };
        CartesianInput {
            p_ref: [self.p0[0] + 0.05 * s, self.p0[1] + 0.05 * (c - 1.0), self.p0[2] + 0.05 * s],
            v_ref: [0.05 * w * c, -0.05 * w * s, 0.05 * w * c],
            a_ref: [0.0; 3],
            quat_ref: self.quat0,
            omega_ref: [0.0; 3],
            omegadot_ref: [0.0; 3],
            k_ref: [400.0 + 100.0 * s, 500.0, 600.0, 40.0, 50.0 + 10.0 * c, 60.0],
            f_ext: [push, 0.0, 0.0],
            m_ext: [0.0, 0.5 * push / 10.0, 0.0],
            q,
            qd: std::array::from_fn(|i| 1.4e-2 * (7.0 * t + i as f64).cos()),
        }
    }
}

fn configure(fmu: &Fmu, name: &str, robot: &str, q0: &[f64; N]) -> Instance {
    let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.set_string(&[fmu.md.vr("robot").unwrap()], &[robot]), &inst, "robot");
    // rest_from_q0 (default true): the IK's rest posture is q at exit initialization.
    assert_ok(inst.set_real(&vrs(fmu, "q", N), q0), &inst, "q0");
    inst
}

fn started(fmu: &Fmu, name: &str, robot: &str, q0: &[f64; N]) -> Instance {
    let inst = configure(fmu, name, robot, q0);
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    inst
}

/// Runs steps `from..to` of the scenario, feeding q from the FMU's own q_cmd; returns the outputs
/// after every step.
fn run(fmu: &Fmu, inst: &Instance, sc: &Scenario, from: usize, to: usize) -> Vec<Vec<f64>> {
    let ins = input_vrs(fmu);
    let qc = vrs(fmu, "q_cmd", N);
    (from..to)
        .map(|k| {
            let mut q_cmd = [0.0; N];
            assert_ok(inst.get_real(&qc, &mut q_cmd), inst, "q_cmd");
            assert_ok(inst.set_real(&ins, &flat(&sc.input(k, &q_cmd))), inst, "inputs");
            assert_ok_or_warning(inst.do_step(k as f64 * H, H), inst, "step");
            outputs(fmu, inst)
        })
        .collect()
}

#[test]
fn the_defaults_are_the_seed_and_library_defaults_and_a_consistent_pose() {
    let fmu = fmu();
    let start = |n: &str| fmu.md.variable(n).unwrap_or_else(|| panic!("{n}")).start_f64().unwrap();
    let lib = AdmittanceFtcParams::new(H, Q0);
    let f = &lib.ftc;
    // §F.9 values, and the library's documented choices for what §F.9 leaves open.
    for (n, want) in [
        ("k0", 0.2),
        ("k_inf", 0.05),
        ("a", 1.0),
        ("gamma", 0.6),
        ("c", 2.0),
        ("phi", f.phi),
        ("sigma", f.rbf.sigma),
        ("width_q", f.rbf.width_q),
        ("width_qd", f.rbf.width_qd),
        ("rbf_spacing", f.rbf.spacing),
        ("alpha_dot_tau", f.alpha_dot_tau),
        ("barrier_eps", f.funnel.barrier_eps),
        ("zeta", lib.admittance.zeta),
        ("qdd_filter_tau", lib.joint_command.accel_filter_tau),
        ("aw_gain", f.anti_windup.gain),
        ("aw_tau", f.anti_windup.tau),
        ("dt", 1e-3),
    ] {
        assert_eq!(start(n), want, "{n}");
    }
    for (i, q0) in Q0.iter().enumerate() {
        let j = i + 1;
        for (n, want) in [
            ("k1", 20.0),
            ("k2", 10.0),
            ("h1", 0.01),
            ("h2", 0.01),
            ("mu1", 1.0),
            ("mu2", 1.0),
            ("beta", f.beta[i]),
            ("Gamma_adapt", f.rbf.gain[i]),
            ("tau_max", 0.0),
        ] {
            assert_eq!(start(&format!("{n}[{j}]")), want, "{n}[{j}]");
        }
        assert_eq!(start(&format!("q[{j}]")), *q0);
    }
    assert_eq!([start("clik_gain[1]"), start("clik_gain[2]")], lib.joint_command.clik_gain);
    // The seed's values are also the library's defaults.
    assert_eq!((f.k1, f.k2, f.h1, f.h2, f.gamma, f.c), ([20.0; N], [10.0; N], [0.01; N], [0.01; N], 0.6, 2.0));
    assert_eq!(
        (f.funnel.k0, f.funnel.k_inf, f.funnel.a, f.funnel.mu1, f.funnel.mu2),
        (0.2, 0.05, 1.0, [1.0; N], [1.0; N])
    );
    assert_eq!(fmu.md.variable("L").unwrap().start.as_deref(), Some(f.rbf.capacity.to_string().as_str()));
    assert_eq!(
        fmu.md.variable("rbf_at_reference").unwrap().start.as_deref(),
        Some(f.rbf.at_reference.to_string().as_str())
    );
    // The default reference is the WAM's tool pose at the default q: the standalone run is a hold.
    let sc = Scenario::new("wam", Q0);
    for i in 0..3 {
        assert!((start(&format!("p_ref[{}]", i + 1)) - sc.p0[i]).abs() < 1e-12);
    }
    for i in 0..4 {
        assert!((start(&format!("quat_ref[{}]", i + 1)) - sc.quat0[i]).abs() < 1e-12);
    }
}

#[test]
fn life_cycle_of_a_sampled_controller() {
    let fmu = fmu();
    let inst = configure(&fmu, "life", "wam", &Q0);
    assert_ok(inst.setup_experiment(None, 0.0, Some(0.1)), &inst, "setup");
    assert_ok(inst.enter_initialization_mode(), &inst, "enter init");
    assert_ok(inst.exit_initialization_mode(), &inst, "exit init");
    // Before the first step: the hold torque G₀(q0) and the reference as the command.
    let nominal = arm("wam");
    let g = nominal.gravity_torque(&Q0);
    let out = outputs(&fmu, &inst);
    assert_close(group(&out, "tau"), &g, "tau before the first step = G0(q0)");
    let (stat, p_ref) = inst.get_real_by_name(&["p_ref[1]", "p_ref[2]", "p_ref[3]"]);
    assert_ok(stat, &inst, "p_ref");
    assert_eq!(group(&out, "p_cmd"), &p_ref[..]);
    assert_eq!(group(&out, "q_cmd"), &Q0[..]);
    // The outputs change only in fmi2DoStep (sampled controller, no direct feed-through).
    assert_ok(inst.set_real(&vrs(&fmu, "q", N), &[0.0; N]), &inst, "q");
    assert_eq!(bits(&outputs(&fmu, &inst)), bits(&out));
    assert_ok(inst.set_real(&vrs(&fmu, "q", N), &Q0), &inst, "q");
    for k in 0..100 {
        assert_ok(inst.do_step(k as f64 * H, H), &inst, "step");
        let o = outputs(&fmu, &inst);
        assert!(o.iter().all(|x| x.is_finite()));
        assert_eq!(inst.set_real(&vrs(&fmu, "f_ext", 3), &[0.0, 1.0, 0.0]), fmi2OK);
        assert_eq!(bits(&outputs(&fmu, &inst)), bits(&o), "an input changed the held outputs");
    }
    assert_ok(inst.terminate(), &inst, "terminate");
    inst.free();
}

#[test]
fn outputs_equal_the_library_driven_with_the_same_inputs() {
    let fmu = fmu();
    for (robot, q0, steps) in [("wam", Q0, 3000), ("lwr4", [0.2, 0.6, -0.1, -1.4, 0.2, 0.8, 0.1], 800)] {
        let sc = Scenario::new(robot, q0);
        let inst = started(&fmu, robot, robot, &q0);
        let mut lib = AdmittanceFtc::new(&arm(robot), AdmittanceFtcParams::new(H, q0)).unwrap();
        let ins = input_vrs(&fmu);
        let mut q_cmd = q0;
        let mut worst = 0.0f64;
        let mut max_w = 0.0f64;
        for k in 0..steps {
            let x = sc.input(k, &q_cmd);
            assert_ok(inst.set_real(&ins, &flat(&x)), &inst, "inputs");
            assert_ok_or_warning(inst.do_step(k as f64 * H, H), &inst, "step");
            let o = *lib.step(k as f64 * H, &x).unwrap();
            let (a, b) = (outputs(&fmu, &inst), library_outputs(&lib, &o));
            for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{robot} step {k}: output {i}: FMU {x}, library {y}");
                worst = worst.max((x - y).abs());
            }
            q_cmd = o.joint.q;
            max_w = max_w.max(o.ftc.weight_norm.iter().cloned().fold(0.0, f64::max));
        }
        eprintln!("{robot}: FMU vs library over {steps} steps: worst difference {worst:e}; max |W| {max_w:.3}");
        assert!(max_w > 0.0, "the scenario should drive the adaptation");
    }
}

#[test]
fn a_static_hold_with_no_wrench_commands_exactly_the_reference() {
    let fmu = fmu();
    let inst = started(&fmu, "hold", "wam", &Q0);
    let sc = Scenario::new("wam", Q0);
    let ins = input_vrs(&fmu);
    let x = CartesianInput {
        p_ref: sc.p0,
        v_ref: [0.0; 3],
        a_ref: [0.0; 3],
        quat_ref: sc.quat0,
        omega_ref: [0.0; 3],
        omegadot_ref: [0.0; 3],
        k_ref: [500.0, 500.0, 500.0, 50.0, 50.0, 50.0],
        f_ext: [0.0; 3],
        m_ext: [0.0; 3],
        q: Q0,
        qd: [0.0; N],
    };
    assert_ok(inst.set_real(&ins, &flat(&x)), &inst, "inputs");
    let g = arm("wam").gravity_torque(&Q0);
    for k in 0..2000 {
        assert_ok(inst.do_step(k as f64 * H, H), &inst, "step");
        let (s, v) = inst.get_real_by_name(&[
            "p_cmd[1]",
            "p_cmd[2]",
            "p_cmd[3]",
            "quat_cmd[1]",
            "quat_cmd[2]",
            "quat_cmd[3]",
            "quat_cmd[4]",
        ]);
        assert_ok(s, &inst, "command pose");
        assert_eq!(&v[..3], &sc.p0[..], "step {k}: command position deviates");
        assert_eq!(&v[3..], &sc.quat0[..], "step {k}: command orientation deviates");
    }
    let o = outputs(&fmu, &inst);
    let (tau, q_cmd, e1) = (group(&o, "tau"), group(&o, "q_cmd"), group(&o, "e1"));
    for i in 0..N {
        assert!((q_cmd[i] - Q0[i]).abs() < 1e-9, "q_cmd[{}] = {} drifted from {}", i + 1, q_cmd[i], Q0[i]);
        assert!(e1[i].abs() < 1e-9);
        // The finite-time terms amplify round-off: |e1| ~ 1e-17 gives pow(e1, 2γ−1) ~ 1e-3 and an α̇
        // of that order, so τ equals G₀ to ~1e-3 N·m, not to machine precision.
        assert!((tau[i] - g[i]).abs() < 1e-2, "tau[{}] = {} vs G0 = {}", i + 1, tau[i], g[i]);
    }
}

#[test]
fn fmu_state_round_trip_continues_bit_identically() {
    let fmu = fmu();
    let sc = Scenario::new("wam", Q0);
    let inst = started(&fmu, "state", "wam", &Q0);
    run(&fmu, &inst, &sc, 0, 800);
    let w = outputs(&fmu, &inst);
    assert!(group(&w, "W_norm").iter().any(|&x| x > 0.0), "adaptive weights should be nonzero at the save point");
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(inst.get_fmu_state(&mut s), &inst, "get state");
    let bytes = inst.serialize(s).unwrap();
    let first: Vec<Vec<u64>> = run(&fmu, &inst, &sc, 800, 1600).iter().map(|o| bits(o)).collect();
    assert_ok(inst.set_fmu_state(s), &inst, "set state");
    let again: Vec<Vec<u64>> = run(&fmu, &inst, &sc, 800, 1600).iter().map(|o| bits(o)).collect();
    assert_eq!(again, first, "continuation after fmi2SetFMUstate");
    // Serialized into another instance, which has run a different history.
    let other = started(&fmu, "other", "wam", &Q0);
    run(&fmu, &other, &sc, 0, 100);
    let mut s2: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(other.deserialize_fmu_state(&bytes, &mut s2), &other, "deserialize");
    assert_ok(other.set_fmu_state(s2), &other, "set deserialized state");
    let there: Vec<Vec<u64>> = run(&fmu, &other, &sc, 800, 1600).iter().map(|o| bits(o)).collect();
    assert_eq!(there, first, "continuation in another instance");
    assert_ok(inst.free_fmu_state(&mut s), &inst, "free");
    assert_ok(other.free_fmu_state(&mut s2), &other, "free");
}

#[test]
fn a_state_from_before_initialization_restores_an_uninitialized_controller() {
    let fmu = fmu();
    let fresh = configure(&fmu, "fresh", "wam", &Q0);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(fresh.get_fmu_state(&mut s), &fresh, "get state (instantiated)");
    let sc = Scenario::new("wam", Q0);
    let inst = started(&fmu, "restore", "wam", &Q0);
    run(&fmu, &inst, &sc, 0, 50);
    let bytes = fresh.serialize(s).unwrap();
    let mut s2: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(inst.deserialize_fmu_state(&bytes, &mut s2), &inst, "deserialize");
    assert_ok(inst.set_fmu_state(s2), &inst, "set state");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize after restoring an instantiated state");
    let a: Vec<Vec<u64>> = run(&fmu, &inst, &sc, 0, 200).iter().map(|o| bits(o)).collect();
    let b: Vec<Vec<u64>> = run(&fmu, &started(&fmu, "ref", "wam", &Q0), &sc, 0, 200).iter().map(|o| bits(o)).collect();
    assert_eq!(a, b);
    assert_ok(fresh.free_fmu_state(&mut s), &fresh, "free");
    assert_ok(inst.free_fmu_state(&mut s2), &inst, "free");
}

#[test]
fn reset_and_reinitialization_reproduce_a_fresh_run() {
    let fmu = fmu();
    let sc = Scenario::new("wam", Q0);
    let inst = started(&fmu, "reset", "wam", &Q0);
    run(&fmu, &inst, &sc, 0, 700);
    assert_ok(inst.reset(), &inst, "reset");
    assert_ok(inst.set_string(&[fmu.md.vr("robot").unwrap()], &["wam"]), &inst, "robot");
    assert_ok(inst.set_real(&vrs(&fmu, "q", N), &Q0), &inst, "q0");
    assert_ok(inst.initialize(0.0, None), &inst, "re-initialize");
    let a: Vec<Vec<u64>> = run(&fmu, &inst, &sc, 0, 700).iter().map(|o| bits(o)).collect();
    let b: Vec<Vec<u64>> =
        run(&fmu, &started(&fmu, "fresh", "wam", &Q0), &sc, 0, 700).iter().map(|o| bits(o)).collect();
    assert_eq!(a, b, "reset + re-initialization must reproduce a fresh run");
}

#[test]
fn a_tunable_parameter_change_takes_effect_and_keeps_the_state() {
    let fmu = fmu();
    let sc = Scenario::new("wam", Q0);
    let inst = started(&fmu, "tune", "wam", &Q0);
    let nominal = arm("wam");
    let mut lib = AdmittanceFtc::new(&nominal, AdmittanceFtcParams::new(H, Q0)).unwrap();
    let ins = input_vrs(&fmu);
    let mut q_cmd = Q0;
    let k_change = 600;
    let mut frozen: Vec<f64> = vec![];
    for k in 0..1200 {
        if k == k_change {
            // The FMU: set k_inf = 0.01 and Γ = 0 between steps. The library: a controller with
            // those parameters that continues from the state of the running one.
            assert_ok(inst.set_real(&[fmu.md.vr("k_inf").unwrap()], &[0.01]), &inst, "k_inf");
            assert_ok(inst.set_real(&vrs(&fmu, "Gamma_adapt", N), &[0.0; N]), &inst, "Gamma_adapt");
            let mut p = *lib.params();
            p.ftc.funnel.k_inf = 0.01;
            p.ftc.rbf.gain = [0.0; N];
            let mut next = AdmittanceFtc::new(&nominal, p).unwrap();
            let mut buf = vec![0.0; lib.state_len()];
            lib.save(&mut buf).unwrap();
            next.load(&buf).unwrap();
            lib = next;
        }
        let x = sc.input(k, &q_cmd);
        assert_ok(inst.set_real(&ins, &flat(&x)), &inst, "inputs");
        assert_ok_or_warning(inst.do_step(k as f64 * H, H), &inst, "step");
        let o = *lib.step(k as f64 * H, &x).unwrap();
        let a = outputs(&fmu, &inst);
        assert_eq!(bits(&a), bits(&library_outputs(&lib, &o)), "step {k}");
        q_cmd = o.joint.q;
        let t = k as f64 * H;
        let k_inf = if k >= k_change { 0.01 } else { 0.05 };
        let rho = (0.2 - k_inf) * (-t).exp() + k_inf;
        let rho1 = group(&a, "rho")[0];
        assert!((rho1 - rho).abs() < 1e-12, "step {k}: rho[1] = {rho1}, want {rho}");
        // Γ = 0: dŴ/dt = −Γ(θs + σŴ) = 0, the weights are frozen from the change on.
        let w_now = group(&a, "W_norm").to_vec();
        if k == k_change - 1 {
            assert!(w_now.iter().any(|&w| w > 0.0));
            frozen = w_now;
        } else if k >= k_change {
            assert_eq!(w_now, frozen, "step {k}: weights moved with Gamma_adapt = 0");
        }
    }
    assert!(inst.log().find(None, &["parameters changed"]).len() == 1, "{}", inst.log().dump());
}

#[test]
fn a_bad_robot_name_is_refused_naming_the_available_ones() {
    let fmu = fmu();
    let inst = fmu.instantiate("bad-robot").unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.set_string(&[fmu.md.vr("robot").unwrap()], &["ur5"]), &inst, "robot");
    assert_ok(inst.setup_experiment(None, 0.0, None), &inst, "setup");
    let s = inst.enter_initialization_mode();
    assert_refused(s, &inst, "robot = ur5", &["ur5", "wam", "lwr4"]);
    let rec = inst.log().find(Some(fmi2Error), &["ur5"]);
    assert!(!rec[0].message.contains("rig_"), "two-arm rigs are not 7-joint arms: {}", rec[0].message);
}

#[test]
fn bad_parameters_step_sizes_and_inputs_are_refused_with_reasons() {
    let fmu = fmu();
    // gamma = 0.5 is within [min, max] but outside the open interval (0.5, 1).
    let inst = configure(&fmu, "gamma", "wam", &Q0);
    assert_ok(inst.set_real(&[fmu.md.vr("gamma").unwrap()], &[0.5]), &inst, "gamma");
    assert_refused(inst.initialize(0.0, None), &inst, "gamma = 0.5", &["gamma", "0.5", "(0.5, 1)"]);
    // aw_tau = 0 is within [min, max] but the decay time of §F.11 must be > 0.
    let inst = configure(&fmu, "aw_tau", "wam", &Q0);
    assert_ok(inst.set_real(&[fmu.md.vr("aw_tau").unwrap()], &[0.0]), &inst, "aw_tau");
    assert_refused(inst.initialize(0.0, None), &inst, "aw_tau = 0", &["aw_tau", "0", "> 0"]);

    // A step size that is not a whole multiple of dt, and one beyond the sub-step budget.
    let inst = started(&fmu, "h", "wam", &Q0);
    assert_refused(inst.do_step(0.0, 1.5e-3), &inst, "h = 1.5 ms", &["0.0015", "dt = 0.001", "whole multiple"]);
    let inst = started(&fmu, "h-huge", "wam", &Q0);
    assert_refused(inst.do_step(0.0, 1e3), &inst, "h = 1000 s", &["1000", "at most 100000"]);

    // A non-unit reference quaternion: refused by the library at fmi2DoStep, outputs unchanged.
    let inst = started(&fmu, "quat", "wam", &Q0);
    for k in 0..10 {
        assert_ok(inst.do_step(k as f64 * H, H), &inst, "step");
    }
    let before = outputs(&fmu, &inst);
    assert_ok(inst.set_real(&vrs(&fmu, "quat_ref", 4), &[0.9, 0.0, 0.0, 0.0]), &inst, "quat_ref");
    assert_refused(
        inst.do_step(10.0 * H, H),
        &inst,
        "quat_ref not unit",
        &["quaternion", "quat_ref[1] = 0.9", "norm 0.9"],
    );
    assert_eq!(bits(&outputs(&fmu, &inst)), bits(&before), "outputs keep their last valid values");

    // Out-of-range stiffness is refused by fmi2SetReal, naming the variable.
    let inst = started(&fmu, "k", "wam", &Q0);
    assert_refused(inst.set_real(&[fmu.md.vr("K_ref[2]").unwrap()], &[-1.0]), &inst, "K_ref < 0", &["K_ref[2]", "-1"]);
    let inst = started(&fmu, "aw_gain", "wam", &Q0);
    assert_refused(inst.set_real(&[fmu.md.vr("aw_gain").unwrap()], &[-1.0]), &inst, "aw_gain < 0", &["aw_gain", "-1"]);
}

#[test]
fn saturation_and_funnel_episodes_are_logged_once_per_episode() {
    let fmu = fmu();
    let sc = Scenario::new("wam", Q0);
    // Without the anti-windup widening (aw_gain = 0; with it the funnel in force widens after the first
    // jump's saturation and the second jump stays inside it, docs/methods.md §F.11).
    let inst = configure(&fmu, "events", "wam", &Q0);
    assert_ok(inst.set_real(&[fmu.md.vr("aw_gain").unwrap()], &[0.0]), &inst, "aw_gain");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    let ins = input_vrs(&fmu);
    // Hold the reference, then jump the measured q of joint 4 by 0.3 rad (beyond ρ ≈ 0.2) for 50
    // ms, twice: two violation episodes on joint 4, saturation, all logged once per episode.
    let mut max_tau = [0.0f64; N];
    let limits: Vec<f64> = arm("wam").links.iter().map(|l| l.torque_limit).collect();
    for k in 0..400 {
        let mut x = sc.input(0, &Q0);
        x.p_ref = sc.p0;
        x.v_ref = [0.0; 3];
        x.qd = [0.0; N];
        x.f_ext = [0.0; 3];
        x.m_ext = [0.0; 3];
        if (100..150).contains(&k) || (250..300).contains(&k) {
            x.q[3] += 0.3;
        }
        assert_ok(inst.set_real(&ins, &flat(&x)), &inst, "inputs");
        assert_ok_or_warning(inst.do_step(k as f64 * H, H), &inst, "step");
        let o = outputs(&fmu, &inst);
        for i in 0..N {
            assert!(o[i].is_finite() && o[i].abs() <= limits[i] + 1e-12);
            max_tau[i] = max_tau[i].max(o[i].abs());
        }
    }
    let o = outputs(&fmu, &inst);
    let violations = o[o.len() - 2];
    let log = inst.log();
    let left = log.find(Some(fmi2Warning), &["joint 4 left its funnel"]);
    assert_eq!(left.len(), 2, "{}", log.dump());
    assert_eq!(violations, 2.0, "funnel_violations");
    assert_eq!(log.find(Some(fmi2Warning), &["joint 4 approaches"]).len(), 2, "{}", log.dump());
    let saturations = log.find(Some(fmi2Warning), &["saturated"]).len();
    assert!(saturations >= 1, "a 0.3 rad jump saturates the wrist/elbow: {}", log.dump());
    assert_eq!(o[o.len() - 1], saturations as f64, "saturation_episodes = logged saturation warnings");
    assert!(left[0].message.contains("rho_widened[4]"), "{}", left[0].message);
    eprintln!("max |tau| {max_tau:?}");
}

#[test]
fn a_step_of_n_control_periods_is_n_periods_with_the_inputs_held() {
    // A generic importer's step (the Compliance Checker's 2 ms, a 5 ms master) at dt = 1 ms: the same
    // outputs and state, bit for bit, as n steps of dt with the inputs unchanged in between.
    let fmu = fmu();
    let (a, b) = (started(&fmu, "n-periods", "wam", &Q0), started(&fmu, "one-by-one", "wam", &Q0));
    let mut t = 0.0;
    for n in [2usize, 5, 1, 3] {
        assert_ok(a.do_step(t, n as f64 * H), &a, "multiple step");
        for j in 0..n {
            assert_ok(b.do_step(t + j as f64 * H, H), &b, "period step");
        }
        t += n as f64 * H;
        let (oa, ob) = (outputs(&fmu, &a), outputs(&fmu, &b));
        assert!(oa.iter().zip(&ob).all(|(x, y)| x.to_bits() == y.to_bits()), "after a step of {n} periods");
    }
}
