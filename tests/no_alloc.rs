//! Real-time discipline: after instantiation and initialisation, `fmi2SetReal`, `fmi2DoStep` and
//! `fmi2GetReal` of PdBaseline never touch the heap — including steps that saturate and log a
//! warning.
//!
//! A counting global allocator sees only allocations of this process's Rust code, so the FMU is
//! the in-process rlib `skillfmu`, driven through its `fmi2*` exports via the importer's function
//! table (built with `importer::in_process_lookup!`, which also checks every export's signature
//! against the standard header at compile time). The importer's logger is switched to
//! count-only mode, which does not allocate.

// The counting allocator shared by every no-allocation test (alloc-counter/).
#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;
use alloc_counter::count;

use importer::ffi::*;

/// The in-process rlib `skillfmu` as the model `id` (the counting allocator sees its allocations).
fn in_process(id: &str) -> importer::Fmu {
    let api = unsafe { importer::Fmi2Api::from_lookup(importer::in_process_lookup!(skillfmu)) }.unwrap();
    let md = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("modelDescription/{id}.xml"));
    importer::Fmu::in_process(api, &md).unwrap()
}

/// The example skill that `cargo xtask fmus` learns and packs into CartesianDmp.
fn example_skill() -> std::path::PathBuf {
    learned_skill("CartesianDmp")
}

/// The example skill that `cargo xtask fmus` learns and packs into the FMU `id`.
fn learned_skill(id: &str) -> std::path::PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    let skill = target.join(format!("skills/{id}.json"));
    assert!(skill.is_file(), "{} missing: run `cargo xtask fmus`", skill.display());
    skill
}

/// The modelDescription of the build `id` (a source file, or a generated joint build), written
/// to a temporary file for the in-process importer.
fn in_process_build(id: &str) -> (importer::Fmu, tempfile::TempDir) {
    let api = unsafe { importer::Fmi2Api::from_lookup(importer::in_process_lookup!(skillfmu)) }.unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription");
    let (_, text) = model_description::joint_builds::sources(&dir)
        .unwrap()
        .into_iter()
        .find(|(name, _)| *name == format!("{id}.xml"))
        .unwrap_or_else(|| panic!("no modelDescription for {id}"));
    let tmp = tempfile::tempdir().unwrap();
    let md = tmp.path().join(format!("{id}.xml"));
    std::fs::write(&md, text).unwrap();
    (importer::Fmu::in_process(api, &md).unwrap(), tmp)
}

#[test]
fn do_step_set_real_get_real_allocate_nothing() {
    pd_baseline_allocates_nothing::<7>("PdBaseline", &[5.0, 5.0, 5.0, 2.0, 0.5, 0.5, 0.2]);
}

#[test]
fn the_six_joint_build_allocates_nothing() {
    pd_baseline_allocates_nothing::<6>("PdBaseline6", &[5.0, 5.0, 5.0, 0.5, 0.5, 0.2]);
}

/// The PdBaseline build `id` (`N` joints, its default robot) with the torque limits `limits`.
fn pd_baseline_allocates_nothing<const N: usize>(id: &str, limits: &[f64; N]) {
    let (fmu, _tmp) = in_process_build(id);
    let mut cfg = fmu.config("no-alloc");
    cfg.record_log = false;
    // The workspace root stands in for the unzipped resources/: its robots/ folder is what the
    // FMU packs as resources/robots/, so the nominal model (gravity compensation) runs too.
    cfg.resource_location = Some(format!("file://{}", env!("CARGO_MANIFEST_DIR")));
    let inst = fmu.instantiate_with(&cfg).unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: String| fmu.md.vr(&n).unwrap();
    let groups = ["q", "qd", "q_ref", "qd_ref", "tau_ff"];
    let inputs: Vec<u32> = groups.iter().flat_map(|g| (1..=N).map(move |j| format!("{g}[{j}]"))).map(vr).collect();
    let outputs: Vec<u32> = (1..=N).map(|j| vr(format!("tau[{j}]"))).collect();
    let tau_max: Vec<u32> = (1..=N).map(|j| vr(format!("tau_max[{j}]"))).collect();
    // Small limits so that many steps saturate (and log a warning) in episodes.
    assert_eq!(inst.set_real(&tau_max, limits), fmi2OK);
    // The UR5e's zero pose is horizontal: its shoulder gravity saturates already at initialization.
    let init = inst.initialize(0.0, None);
    assert!(init == fmi2OK || init == fmi2Warning, "initialization: {init}");

    let mut u = vec![0.0f64; 5 * N];
    let mut tau = [0.0f64; N];
    let mut statuses = [0usize; 6];
    let h = 1e-3;
    let steps = 10_000;
    let warnings_before = inst.log().count(fmi2Warning);
    let (n, ()) = count(|| {
        for k in 0..steps {
            let t = k as f64 * h;
            for (i, x) in u.iter_mut().enumerate() {
                // q_ref - q swings through +-0.05 rad: saturation episodes on every joint.
                *x = match i / N {
                    0 => 0.05 * (7.0 * t + i as f64).sin(),
                    1 => 0.1 * (3.0 * t + i as f64).cos(),
                    _ => 0.0,
                };
            }
            let s1 = inst.set_real(&inputs, &u);
            let s2 = inst.do_step(t, h);
            let s3 = inst.get_real(&outputs, &mut tau);
            for s in [s1, s2, s3] {
                statuses[s as usize] += 1;
            }
        }
    });
    let warnings = inst.log().count(fmi2Warning) - warnings_before;
    assert_eq!(statuses[fmi2Error as usize] + statuses[fmi2Fatal as usize], 0, "calls failed: {statuses:?}");
    assert!(warnings > 2, "the loop should have produced saturation warnings, got {warnings}");
    assert_eq!(n, 0, "{n} heap allocations in {steps} set/step/get cycles ({warnings} saturation warnings logged)");

    // Each function separately (the loop above already proves the sum is zero; this names the culprit
    // when it is not).
    let t0 = steps as f64 * h;
    let (a, _) = count(|| inst.set_real(&inputs, &u));
    let (b, _) = count(|| inst.do_step(t0, h));
    let (c, _) = count(|| inst.get_real(&outputs, &mut tau));
    assert_eq!((a, b, c), (0, 0, 0), "allocations: fmi2SetReal {a}, fmi2DoStep {b}, fmi2GetReal {c}");
}

#[test]
fn the_counter_works() {
    let (n, v) = count(|| vec![1u8; 10]);
    assert_eq!(n, 1);
    drop(v);
}

/// CartesianDmp: stepping a learned skill (position, orientation, stiffness; goal override on, so
/// goals are re-applied every step) allocates nothing.
#[test]
fn cartesian_dmp_do_step_allocates_nothing() {
    let fmu = in_process("CartesianDmp");
    let skill = example_skill();
    let mut cfg = fmu.config("no-alloc-dmp");
    cfg.record_log = false;
    let inst = fmu.instantiate_with(&cfg).unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: &str| fmu.md.vr(n).unwrap();
    assert_eq!(inst.set_string(&[vr("model")], &[skill.to_str().unwrap()]), fmi2OK);
    assert_eq!(inst.set_boolean(&[vr("goal_override")], &[true]), fmi2OK);
    let goal = ["goal.p[1]", "goal.p[2]", "goal.p[3]", "goal.quat[1]", "goal.quat[2]", "goal.quat[3]", "goal.quat[4]"];
    let goal_vr: Vec<u32> = goal.iter().map(|n| vr(n)).collect();
    let k_vr: Vec<u32> = (1..=6).map(|i| vr(&format!("goal.K[{i}]"))).collect();
    assert_eq!(inst.set_real(&goal_vr, &[0.6, 0.1, 0.3, 0.9238795, 0.0, 0.3826834, 0.0]), fmi2OK);
    assert_eq!(inst.set_real(&k_vr, &[300.0, 300.0, 400.0, 20.0, 20.0, 20.0]), fmi2OK);
    assert_eq!(inst.initialize(0.0, None), fmi2OK);
    let outputs: Vec<u32> = ["p[1]", "p[2]", "p[3]", "quat[1]", "quat[2]", "quat[3]", "quat[4]", "K[1]", "phase"]
        .iter()
        .map(|n| vr(n))
        .collect();
    let nu = [vr("nu")];
    let mut out = [0.0; 9];
    let (n, ()) = count(|| {
        for k in 0..3000 {
            assert_eq!(inst.set_real(&nu, &[if k % 1000 < 500 { 1.0 } else { 0.5 }]), fmi2OK);
            assert_eq!(inst.do_step(k as f64 * 1e-3, 1e-3), fmi2OK);
            assert_eq!(inst.get_real(&outputs, &mut out), fmi2OK);
        }
    });
    assert_eq!(n, 0, "{n} heap allocations in 3000 CartesianDmp set/step/get cycles");
}

/// CartesianDmp with nu < 0: the direction switches (phase mirror, state hand-over to the reversed
/// DMPs and back, docs/methods.md §D.1) and the reversed run allocate nothing.
#[test]
fn cartesian_dmp_reversing_allocates_nothing() {
    let fmu = in_process("CartesianDmp");
    let skill = example_skill();
    let mut cfg = fmu.config("no-alloc-dmp-reverse");
    cfg.record_log = false;
    let inst = fmu.instantiate_with(&cfg).unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: &str| fmu.md.vr(n).unwrap();
    assert_eq!(inst.set_string(&[vr("model")], &[skill.to_str().unwrap()]), fmi2OK);
    assert_eq!(inst.set_boolean(&[vr("goal_override")], &[true]), fmi2OK);
    let goal = ["goal.p[1]", "goal.p[2]", "goal.p[3]", "goal.quat[1]", "goal.quat[2]", "goal.quat[3]", "goal.quat[4]"];
    let goal_vr: Vec<u32> = goal.iter().map(|n| vr(n)).collect();
    let k_vr: Vec<u32> = (1..=6).map(|i| vr(&format!("goal.K[{i}]"))).collect();
    assert_eq!(inst.set_real(&k_vr, &[300.0, 300.0, 400.0, 20.0, 20.0, 20.0]), fmi2OK);
    assert_eq!(inst.initialize(0.0, None), fmi2OK);
    let outputs: Vec<u32> = ["p[1]", "p[2]", "p[3]", "quat[1]", "quat[2]", "quat[3]", "quat[4]", "K[1]", "phase"]
        .iter()
        .map(|n| vr(n))
        .collect();
    let nu = [vr("nu")];
    let mut out = [0.0; 9];
    let (n, ()) = count(|| {
        for k in 0..4000 {
            // forward, back (a jump), still, forward again, then a slow ramp through 0 and back;
            // the goal moves while reversed (the reversed DMPs' start follows it).
            let v = match k {
                0..=799 => 1.0,
                800..=1299 => -1.0,
                1300..=1399 => 0.0,
                1400..=2499 => 1.0,
                _ => 1.0 - 2.0 * ((k - 2500) as f64 / 1500.0),
            };
            assert_eq!(inst.set_real(&nu, &[v]), fmi2OK);
            assert_eq!(
                inst.set_real(&goal_vr, &[0.6 + 1e-5 * (k % 7) as f64, 0.1, 0.3, 0.9238795, 0.0, 0.3826834, 0.0]),
                fmi2OK
            );
            assert_eq!(inst.do_step(k as f64 * 1e-3, 1e-3), fmi2OK);
            assert_eq!(inst.get_real(&outputs, &mut out), fmi2OK);
        }
    });
    assert_eq!(n, 0, "{n} heap allocations in 4000 CartesianDmp set/step/get cycles with nu < 0");
}

/// BimanualDmp: both arms' pose pairs on one phase, forward, reversed (ν < 0: the phase mirror and the
/// state hand-over of docs/methods.md §D.1 for both pairs), standing still and forward again, with the
/// goal override on: nothing allocates.
#[test]
fn bimanual_dmp_do_step_and_reversal_allocate_nothing() {
    let fmu = in_process("BimanualDmp");
    let skill = learned_skill("BimanualDmp");
    let mut cfg = fmu.config("no-alloc-bimanual-dmp");
    cfg.record_log = false;
    let inst = fmu.instantiate_with(&cfg).unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: &str| fmu.md.vr(n).unwrap();
    assert_eq!(inst.set_string(&[vr("model")], &[skill.to_str().unwrap()]), fmi2OK);
    assert_eq!(inst.initialize(0.0, None), fmi2OK);
    let mut outputs: Vec<u32> = Vec::new();
    for part in ["arm1", "arm2", "abs", "rel"] {
        outputs.extend((1..=3).map(|i| vr(&format!("{part}.p[{i}]"))));
        outputs.extend((1..=4).map(|i| vr(&format!("{part}.quat[{i}]"))));
    }
    outputs.push(vr("phase"));
    let nu = [vr("nu")];
    let mut out = vec![0.0; outputs.len()];
    let (n, ()) = count(|| {
        for k in 0..4000 {
            let v = match k {
                0..=899 => 1.0,
                900..=1499 => -1.0,
                1500..=1599 => 0.0,
                1600..=2599 => 1.0,
                _ => 1.0 - 2.0 * ((k - 2600) as f64 / 1400.0),
            };
            assert_eq!(inst.set_real(&nu, &[v]), fmi2OK);
            assert!(inst.do_step(k as f64 * 1e-3, 1e-3) <= fmi2Warning);
            assert_eq!(inst.get_real(&outputs, &mut out), fmi2OK);
        }
    });
    assert_eq!(n, 0, "{n} heap allocations in 4000 BimanualDmp set/step/get cycles with nu < 0");
}

/// AdmittanceFtc: a moving reference with a varying stiffness, a push on the tool and torque limits
/// small enough that joints saturate and warnings are logged; the measured q follows the joint
/// command with an error that leaves the funnel from time to time (violation warnings). Neither
/// fmi2SetReal, fmi2DoStep (admittance, QP differential IK, finite-time law, RBF adaptation and node
/// placement) nor fmi2GetReal allocates. (A tunable-parameter change rebuilds the controller and
/// does allocate; it is not part of this loop.)
#[test]
fn admittance_ftc_do_step_allocates_nothing() {
    admittance_ftc_allocates_nothing::<7>("AdmittanceFtc", &[20.0, 20.0, 10.0, 5.0, 1.0, 1.0, 0.5], None);
}

#[test]
fn the_six_joint_admittance_ftc_allocates_nothing() {
    // The UR5e (the build's default robot) from an elbow-up pose, the reference at its tool.
    let q0 = [0.0, -1.2, 1.5, -1.9, -1.57, 0.3];
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/ur5e.json");
    let arm: controllers::robot::Arm<6> =
        controllers::robot::Arm::from_json(&std::fs::read_to_string(file).unwrap(), file).unwrap();
    let tool = arm.tool_pose(&q0);
    let quat = controllers::math::Quat::from_rotation_matrix(&tool.r).to_array();
    admittance_ftc_allocates_nothing::<6>(
        "AdmittanceFtc6",
        &[40.0, 40.0, 20.0, 2.0, 1.0, 0.5],
        Some((q0, [tool.p[0], tool.p[1], tool.p[2]], quat)),
    );
}

/// The AdmittanceFtc build `id` (`N` joints, its default robot) with torque limits `limits`, from
/// the modelDescription's start pose or from `(q0, p_ref, quat_ref)`.
fn admittance_ftc_allocates_nothing<const N: usize>(
    id: &str,
    limits: &[f64; N],
    pose: Option<([f64; N], [f64; 3], [f64; 4])>,
) {
    let (fmu, _tmp) = in_process_build(id);
    let mut cfg = fmu.config("no-alloc-ftc");
    cfg.record_log = false;
    // The workspace root stands in for the unzipped resources/ (robots/wam.json, ur5e.json).
    cfg.resource_location = Some(format!("file://{}", env!("CARGO_MANIFEST_DIR")));
    let inst = fmu.instantiate_with(&cfg).unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: String| fmu.md.vr(&n).unwrap();
    let group = |g: &str, n: usize| -> Vec<u32> { (1..=n).map(|j| vr(format!("{g}[{j}]"))).collect() };
    let tau_max = group("tau_max", N);
    assert_eq!(inst.set_real(&tau_max, limits), fmi2OK);
    if let Some((q, p, quat)) = pose {
        assert_eq!(
            inst.set_real(
                &[group("q", N), group("p_ref", 3), group("quat_ref", 4)].concat(),
                &[&q[..], &p, &quat].concat()
            ),
            fmi2OK
        );
    }
    assert_eq!(inst.initialize(0.0, None), fmi2OK);
    let start = |n: String| fmu.md.variable(&n).unwrap().start_f64().unwrap();
    let p0: Vec<f64> =
        pose.map_or_else(|| (1..=3).map(|i| start(format!("p_ref[{i}]"))).collect(), |(_, p, _)| p.to_vec());
    let q0: Vec<f64> = pose.map_or_else(|| (1..=N).map(|i| start(format!("q[{i}]"))).collect(), |(q, _, _)| q.to_vec());
    let inputs: Vec<u32> =
        [group("p_ref", 3), group("v_ref", 3), group("K_ref", 6), group("f_ext", 3), group("q", N), group("qd", N)]
            .concat();
    let outputs: Vec<u32> =
        [group("tau", N), group("q_cmd", N), group("rho", N), group("e1", N), group("W_norm", N)].concat();
    let mut u = vec![0.0f64; 15 + 2 * N];
    let mut out = vec![0.0f64; 5 * N];
    out[N..2 * N].copy_from_slice(&q0);
    let mut statuses = [0usize; 6];
    let h = 1e-3;
    let steps = 5000;
    let warnings_before = inst.log().count(fmi2Warning);
    let cycle = |k: usize, u: &mut [f64], out: &mut [f64]| -> [fmi2Status; 3] {
        let t = k as f64 * h;
        let w = std::f64::consts::PI;
        let (s, c) = (w * t).sin_cos();
        u[..3].copy_from_slice(&[p0[0] + 0.05 * s, p0[1] + 0.05 * (c - 1.0), p0[2] + 0.05 * s]);
        u[3..6].copy_from_slice(&[0.05 * w * c, -0.05 * w * s, 0.05 * w * c]);
        u[6..12].copy_from_slice(&[400.0 + 100.0 * s, 500.0, 600.0, 40.0, 50.0, 60.0]);
        u[12] = if (t % 1.0) < 0.2 { 10.0 } else { 0.0 };
        for i in 0..N {
            // q follows the command with an error that grows beyond the funnel every 2 s.
            let burst = if (t % 2.0) > 1.8 { 0.25 } else { 0.0 };
            u[15 + i] = out[N + i] + (2e-3 + burst) * (7.0 * t + i as f64).sin();
            u[15 + N + i] = 1.4e-2 * (7.0 * t + i as f64).cos();
        }
        let s1 = inst.set_real(&inputs, u);
        let s2 = inst.do_step(t, h);
        let s3 = inst.get_real(&outputs, out);
        [s1, s2, s3]
    };
    let (n, ()) = count(|| {
        for k in 0..steps {
            for s in cycle(k, &mut u, &mut out) {
                statuses[s as usize] += 1;
            }
        }
    });
    let warnings = inst.log().count(fmi2Warning) - warnings_before;
    assert_eq!(statuses[fmi2Error as usize] + statuses[fmi2Fatal as usize], 0, "calls failed: {statuses:?}");
    assert!(warnings > 2, "the loop should have logged saturation / funnel warnings, got {warnings}");
    assert!(out.iter().all(|x| x.is_finite()));
    assert_eq!(n, 0, "{n} heap allocations in {steps} {id} set/step/get cycles ({warnings} warnings logged)");
}

#[test]
fn bimanual_impedance_do_step_allocates_nothing() {
    let fmu = in_process("BimanualImpedance");
    let mut cfg = fmu.config("no-alloc-bimp");
    cfg.record_log = false;
    // The workspace root stands in for the unzipped resources/ (robots/rig_lwr2.json, lwr4.json).
    cfg.resource_location = Some(format!("file://{}", env!("CARGO_MANIFEST_DIR")));
    let inst = fmu.instantiate_with(&cfg).unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: String| fmu.md.vr(&n).unwrap();
    let group = |g: &str, n: usize| -> Vec<u32> { (1..=n).map(|j| vr(format!("{g}[{j}]"))).collect() };
    // A stiff target so that some steps saturate (and log a warning).
    assert_eq!(inst.set_real(&[vr("kappa[1]".into())], &[2e4]), fmi2OK);
    assert_eq!(inst.initialize(0.0, None), fmi2OK);
    assert_eq!(inst.set_boolean(&[vr("estimate_stiffness".into())], &[true]), fmi2OK);
    let start = |n: String| fmu.md.variable(&n).unwrap().start_f64().unwrap();
    let q0: Vec<f64> = [group("arm1.q", 7), group("arm2.q", 7)]
        .concat()
        .iter()
        .map(|&v| start(fmu.md.variable_by_vr(importer::md::VarType::Real, v).unwrap().name.clone()))
        .collect();
    let z0 = start("rel.p_ref[3]".into());
    let inputs: Vec<u32> =
        [group("arm1.q", 7), group("arm2.q", 7), group("arm1.f_ext", 3), vec![vr("rel.p_ref[3]".into())]].concat();
    let outputs: Vec<u32> =
        [group("arm1.tau", 7), group("arm2.tau", 7), group("rel.K", 6), group("rel.Sigma", 6), group("rel.e", 6)]
            .concat();
    let mut u = [0.0f64; 18];
    let mut out = [0.0f64; 32];
    let mut statuses = [0usize; 6];
    let h = 1e-3;
    let steps = 3000;
    let warnings_before = inst.log().count(fmi2Warning);
    let mut sigma_max = 0.0f64;
    let (n, ()) = count(|| {
        for k in 0..steps {
            let t = k as f64 * h;
            for i in 0..14 {
                u[i] = q0[i] + 0.01 * (3.0 * t + i as f64).sin();
            }
            // a 15 N push for 0.4 s of every second (contact episodes), a relative target jump
            // every 1.5 s (saturation episodes)
            u[15] = if (t % 1.0) < 0.4 { 15.0 } else { 0.0 };
            u[17] = if (t % 1.5) > 1.3 { z0 - 0.2 } else { z0 };
            for s in [inst.set_real(&inputs, &u[..]), inst.do_step(t, h), inst.get_real(&outputs, &mut out[..])] {
                statuses[s as usize] += 1;
            }
            sigma_max = out[20..26].iter().fold(sigma_max, |m, &s| m.max(s));
        }
    });
    let warnings = inst.log().count(fmi2Warning) - warnings_before;
    assert_eq!(statuses[fmi2Error as usize] + statuses[fmi2Fatal as usize], 0, "calls failed: {statuses:?}");
    assert!(warnings > 0, "the loop should have logged saturation warnings");
    assert!(out.iter().all(|x| x.is_finite()));
    assert!(sigma_max > 0.0, "the estimator should have run (relative Σ stayed 0)");
    assert_eq!(
        n, 0,
        "{n} heap allocations in {steps} BimanualImpedance set/step/get cycles ({warnings} warnings logged)"
    );
}

/// SymmetricProMp: a seeded sample, the surface inputs switching between plane (non-unit normal,
/// normalised every step), sphere and cylinder, `duration` changing, and steps past the end of the
/// movement: neither fmi2SetReal / fmi2SetInteger, fmi2DoStep (ProMP motion, reflection of
/// position, velocity and acceleration) nor fmi2GetReal allocates.
#[test]
fn symmetric_promp_do_step_allocates_nothing() {
    let fmu = in_process("SymmetricProMp");
    let model = example_skill().with_file_name("SymmetricProMp.json");
    let mut cfg = fmu.config("no-alloc-symmetric");
    cfg.record_log = false;
    let inst = fmu.instantiate_with(&cfg).unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: &str| fmu.md.vr(n).unwrap();
    assert_eq!(inst.set_string(&[vr("model")], &[model.to_str().unwrap()]), fmi2OK);
    assert_eq!(inst.set_boolean(&[vr("sample"), vr("surface_override")], &[true, true]), fmi2OK);
    assert_eq!(inst.set_integer(&[vr("seed")], &[11]), fmi2OK);
    assert_eq!(inst.initialize(0.0, None), fmi2OK);
    let surface: Vec<u32> = [
        "surface.n[1]",
        "surface.n[2]",
        "surface.n[3]",
        "surface.d",
        "surface.c[1]",
        "surface.c[2]",
        "surface.c[3]",
        "surface.r",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    let (kind, duration) = ([vr("surface_kind")], [vr("duration")]);
    let outputs: Vec<u32> = ["arm1.p[1]", "arm1.v[2]", "arm1.a[3]", "arm2.p[1]", "arm2.v[2]", "arm2.a[3]", "phase"]
        .iter()
        .map(|n| vr(n))
        .collect();
    let mut out = [0.0; 7];
    let (n, ()) = count(|| {
        for k in 0..6000 {
            assert_eq!(inst.set_integer(&kind, &[1 + k / 500 % 3]), fmi2OK);
            assert_eq!(inst.set_real(&surface, &[0.01 * (k % 5) as f64, 2.0, 0.0, 0.01, 0.5, 0.0, 0.4, 0.3]), fmi2OK);
            assert_eq!(inst.set_real(&duration, &[if k < 3000 { 0.0 } else { 2.0 }]), fmi2OK);
            assert_eq!(inst.do_step(k as f64 * 1e-3, 1e-3), fmi2OK);
            assert_eq!(inst.get_real(&outputs, &mut out), fmi2OK);
        }
    });
    assert!(out.iter().all(|x| x.is_finite()) && out[6] == 1.0, "{out:?}");
    assert_eq!(n, 0, "{n} heap allocations in 6000 SymmetricProMp set/step/get cycles");
}

/// The MujocoPlant's files as an unzipped FMU would hold them: `resources/scene.xml` (the default scene
/// `cargo xtask fmus` generated) and `binaries/linux64/libmujoco.so*` (the pinned wheel's, linked).
fn plant_dir() -> tempfile::TempDir {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map(std::path::PathBuf::from).unwrap_or_else(|| root.join("target"));
    let scene = target.join("scenes/MujocoPlant/scene.xml");
    assert!(scene.is_file(), "{} missing: run `cargo xtask fmus`", scene.display());
    let site = std::fs::read_dir(root.join(".venv/lib"))
        .unwrap()
        .flatten()
        .next()
        .unwrap()
        .path()
        .join("site-packages/mujoco");
    let lib = std::fs::read_dir(&site)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.file_name().unwrap().to_string_lossy().starts_with("libmujoco.so"))
        .expect("the mujoco wheel in .venv (cargo xtask venv)");
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("resources")).unwrap();
    std::fs::create_dir_all(dir.path().join("binaries/linux64")).unwrap();
    std::fs::copy(&scene, dir.path().join("resources/scene.xml")).unwrap();
    std::os::unix::fs::symlink(&lib, dir.path().join("binaries/linux64").join(lib.file_name().unwrap())).unwrap();
    dir
}

#[test]
fn mujoco_plant_do_step_allocates_nothing() {
    let fmu = in_process("MujocoPlant");
    let files = plant_dir();
    let mut cfg = fmu.config("no-alloc");
    cfg.record_log = false;
    cfg.resource_location = Some(format!("file://{}/resources", files.path().display()));
    let inst = fmu.instantiate_with(&cfg).unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: &str| fmu.md.vr(n).unwrap();
    assert_eq!(inst.set_real(&[vr("f_ext_filter")], &[0.01]), fmi2OK);
    assert_eq!(inst.initialize(0.0, None), fmi2OK);
    let inputs: Vec<u32> = (1..=7).map(|j| vr(&format!("tau[{j}]"))).chain([vr("push.f[3]")]).collect();
    let outputs: Vec<u32> = ["q[1]", "qd[7]", "p[1]", "quat[1]", "v[2]", "omega[3]", "f_ext[3]", "m_ext[1]"]
        .iter()
        .map(|n| vr(n))
        .collect();
    let mut out = [0.0; 8];
    let (n, ()) = count(|| {
        for k in 0..3000 {
            let t = k as f64 * 2e-3;
            let tau = [2.0 * t.sin(), 1.0, 0.5, 0.2, 0.1, 0.05, 0.01, 3.0 * (5.0 * t).cos()];
            assert_eq!(inst.set_real(&inputs, &tau), fmi2OK);
            assert_eq!(inst.do_step(t, 2e-3), fmi2OK); // two physics sub-steps
            assert_eq!(inst.get_real(&outputs, &mut out), fmi2OK);
        }
    });
    assert!(out.iter().all(|x| x.is_finite()), "{out:?}");
    assert_eq!(n, 0, "{n} heap allocations in 3000 MujocoPlant set/step/get cycles");
}
