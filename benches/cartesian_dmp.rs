//! CartesianDmp `fmi2DoStep` at 1 ms through the C API (in-process): with the packed example skill
//! (LWR, 50 basis functions per dimension) and with a GPR skill of 500 support points learned from
//! that skill's own rollout (issue 4's targets: ≤ 2 µs and ≤ 20 µs median).

use controllers::dmp::canonical::Speed;
use controllers::dmp::gpr::{GprOptions, SupportSpacing};
use controllers::dmp::skill::{learn, ForcingKind, LearnOptions, Skill, SkillDemo, SkillModel};
use criterion::{criterion_group, criterion_main, Criterion};
use importer::ffi::*;
use std::path::PathBuf;

fn target() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"))
}

/// A GPR skill learned from a 1000-sample rollout of the example skill.
fn gpr_skill(lwr: &SkillModel) -> PathBuf {
    let mut skill = Skill::new(lwr.clone()).unwrap();
    let (n, dt) = (1000, 2.0 / 999.0);
    let mut demo = SkillDemo {
        t: vec![],
        position: Some(vec![]),
        orientation: Some(vec![]),
        stiffness: Some(vec![]),
        joints: None,
    };
    for k in 0..n {
        if k > 0 {
            skill.step(dt, Speed::NOMINAL);
        }
        demo.t.push(k as f64 * dt);
        let p = skill.position.as_ref().unwrap().y();
        demo.position.as_mut().unwrap().push([p[0], p[1], p[2]]);
        demo.orientation.as_mut().unwrap().push(skill.orientation.as_ref().unwrap().q());
        demo.stiffness.as_mut().unwrap().push(skill.stiffness().unwrap().0);
    }
    let gpr = GprOptions { spacing: SupportSpacing::LogPhase, ..GprOptions::default() };
    let opts = LearnOptions { forcing: ForcingKind::Gpr(gpr), ..LearnOptions::default() };
    let model = learn(&[demo], &opts, vec!["bench".into()]).unwrap();
    let path = std::env::temp_dir().join(format!("bench-gpr-{}.json", std::process::id()));
    std::fs::write(&path, model.to_json()).unwrap();
    path
}

fn bench(c: &mut Criterion) {
    let lwr_path = target().join("skills/CartesianDmp.json");
    let lwr = SkillModel::from_json(&std::fs::read_to_string(&lwr_path).expect("run `cargo xtask fmus` first"), "lwr")
        .unwrap();
    let gpr_path = gpr_skill(&lwr);
    let api = unsafe { importer::Fmi2Api::from_lookup(importer::in_process_lookup!(skillfmu)) }.unwrap();
    let md = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/CartesianDmp.xml");
    let fmu = importer::Fmu::in_process(api, std::path::Path::new(md)).unwrap();
    for (name, path) in [("lwr50", &lwr_path), ("gpr500", &gpr_path)] {
        let mut cfg = fmu.config("bench");
        cfg.record_log = false;
        let inst = fmu.instantiate_with(&cfg).unwrap();
        assert_eq!(inst.set_string(&[fmu.md.vr("model").unwrap()], &[path.to_str().unwrap()]), fmi2OK);
        assert_eq!(inst.initialize(0.0, None), fmi2OK);
        let mut k = 0u64;
        // The phase decays: restart every 2 s of model time so that every sample is mid-motion.
        c.bench_function(&format!("CartesianDmp/{name}/doStep_1ms"), |b| {
            b.iter(|| {
                if k == 2000 {
                    assert_eq!(inst.reset(), fmi2OK);
                    assert_eq!(inst.set_string(&[fmu.md.vr("model").unwrap()], &[path.to_str().unwrap()]), fmi2OK);
                    assert_eq!(inst.initialize(0.0, None), fmi2OK);
                    k = 0;
                }
                let s = inst.do_step(k as f64 * 1e-3, 1e-3);
                k += 1;
                s
            })
        });
    }
    let _ = std::fs::remove_file(gpr_path);
}

criterion_group!(benches, bench);
criterion_main!(benches);
