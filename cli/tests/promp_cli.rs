//! `skillfmu learn promp` → `learn symmetry` → `pack SymmetricProMp` on synthetic demonstrations
//! symmetric about a tilted plane (docs/methods.md §H.1, §H.4), written to a temporary directory:
//! the plane is recovered within 0.5° / 1 mm (stated tolerance; measured values are printed), with
//! and without KL refinement; bad input files give errors that name file, line and column.

use controllers::numerics::Rng;
use controllers::promp::{Surface, SurfaceFile, SymmetricProMpFile};
use nalgebra::Vector3;
use std::io::{Read, Write};
use std::path::Path;
use std::process::Command;

fn exe() -> Command {
    Command::new(env!("CARGO_BIN_EXE_skillfmu"))
}

/// Runs the CLI; returns (success, stdout + stderr).
fn run(args: &[&str]) -> (bool, String) {
    let o = exe().args(args).output().unwrap();
    (o.status.success(), format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)))
}

fn ok(args: &[&str]) -> String {
    let (success, text) = run(args);
    assert!(success, "skillfmu {} failed:\n{text}", args.join(" "));
    text
}

fn truth() -> Surface {
    Surface::plane(Vector3::new(0.1, 1.0, 0.05), -0.02).unwrap()
}

/// K pairs of 3 s demos at 100 Hz: arm 1 a reach with a per-demo smooth deformation (≈ 1 cm) and
/// 0.2 mm noise; arm 2 its reflection about [`truth`] with its own 0.2 mm noise.
fn write_demos(dir: &Path, k: usize) -> (Vec<String>, Vec<String>) {
    let mut rng = Rng::new(17);
    let plane = truth();
    let (mut a1, mut a2) = (Vec::new(), Vec::new());
    for d in 0..k {
        let dev = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * 0.01;
        let (mut c1, mut c2) = (String::from("t,x,y,z\n"), String::from("t,x,y,z\n"));
        for i in 0..301 {
            let s = i as f64 / 300.0;
            let p = Vector3::new(0.4 + 0.15 * s, 0.35 - 0.2 * s, 0.3 + 0.1 * (std::f64::consts::PI * s).sin())
                + dev * (std::f64::consts::PI * s).sin();
            let q = plane.reflect_point(&p).unwrap();
            let noise = |rng: &mut Rng| 2e-4 * rng.normal();
            c1 +=
                &format!("{},{},{},{}\n", 3.0 * s, p.x + noise(&mut rng), p.y + noise(&mut rng), p.z + noise(&mut rng));
            c2 +=
                &format!("{},{},{},{}\n", 3.0 * s, q.x + noise(&mut rng), q.y + noise(&mut rng), q.z + noise(&mut rng));
        }
        let (f1, f2) = (dir.join(format!("arm1_{d}.csv")), dir.join(format!("arm2_{d}.csv")));
        std::fs::write(&f1, c1).unwrap();
        std::fs::write(&f2, c2).unwrap();
        a1.push(f1.to_string_lossy().into_owned());
        a2.push(f2.to_string_lossy().into_owned());
    }
    (a1, a2)
}

fn plane_errors(s: &Surface) -> (f64, f64) {
    let (Surface::Plane { n, d }, Surface::Plane { n: n0, d: d0 }) = (s, truth()) else {
        panic!("{s:?} is not a plane")
    };
    (Vector3::from(*n).angle(&Vector3::from(n0)).to_degrees(), (d - d0).abs())
}

#[test]
fn learn_promp_then_symmetry_recovers_the_plane_and_packs() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let (d1, d2) = write_demos(dir, 8);
    let p = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let (p1, p2, s_est, s_ref, model) = (p("arm1.json"), p("arm2.json"), p("est.json"), p("ref.json"), p("model.json"));
    let learn = |demos: &[String], out: &str| {
        let mut args = vec!["learn", "promp", "--basis", "12", "--out", out, "--demo"];
        args.extend(demos.iter().map(String::as_str)); // one --demo with many files (a shell glob)
        ok(&args)
    };
    let report = learn(&d1, &p1);
    assert!(report.contains("delta =") && report.contains("rank") && report.contains("fit RMS"), "{report}");
    learn(&d2, &p2);

    let text = ok(&["learn", "symmetry", "--arm1", &p1, "--arm2", &p2, "--surface", "plane", "--out", &s_est]);
    assert!(text.contains("KL(N2 || N_s1)"), "{text}");
    let mut with_demos = vec![
        "learn",
        "symmetry",
        "--arm1",
        &p1,
        "--arm2",
        &p2,
        "--surface",
        "plane",
        "--refine",
        "--out",
        &s_ref,
        "--demos1",
    ];
    with_demos.extend(d1.iter().map(String::as_str));
    with_demos.push("--demos2");
    with_demos.extend(d2.iter().map(String::as_str));
    let text = ok(&with_demos);
    assert!(text.contains("cov [") && text.contains("refined by Nelder-Mead"), "{text}");

    let read = |f: &str| SurfaceFile::from_json(&std::fs::read_to_string(f).unwrap(), f).unwrap();
    let (est, refined) = (read(&s_est), read(&s_ref));
    let (a0, o0) = plane_errors(&est.surface);
    let (a1, o1) = plane_errors(&refined.surface);
    let cov = refined.params_cov.as_ref().expect("per-demo covariance with --demos1/--demos2");
    let sd: Vec<String> = (0..4).map(|i| format!("{:.2e}", cov[i][i].sqrt())).collect();
    eprintln!(
        "plane from the CLI: estimate {a0:.4}° / {:.4} mm (KL {:.4e}), refined {a1:.4}° / {:.4} mm (KL {:.4e}); per-demo std (nx, ny, nz, d) {sd:?}",
        o0 * 1e3,
        est.kl_final,
        o1 * 1e3,
        refined.kl_final
    );
    assert!(a0 < 0.5 && o0 < 1e-3, "estimate {a0}° {o0} m");
    assert!(a1 < 0.5 && o1 < 1e-3, "refined {a1}° {o1} m");
    assert!(!est.refined && refined.refined && refined.kl_final <= refined.kl_estimated);
    assert!(est.params_cov.is_none() && (0..4).all(|i| cov[i][i] > 0.0 && cov[i][i].sqrt() < 5e-3));

    // pack: the model file, and an FMU built from a base archive (its other entries kept).
    ok(&["pack", "SymmetricProMp", "--promp", &p1, "--surface", &s_ref, "--model-out", &model]);
    let m = SymmetricProMpFile::from_json(&std::fs::read_to_string(&model).unwrap(), &model).unwrap();
    assert_eq!(m.surface, refined.surface);
    assert!((m.duration - 3.0).abs() < 1e-12, "{}", m.duration);
    let base = p("base.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&base).unwrap());
    for (name, data) in [("modelDescription.xml", "<x/>"), ("resources/model.json", "old")] {
        zip.start_file(name, zip::write::SimpleFileOptions::default()).unwrap();
        zip.write_all(data.as_bytes()).unwrap();
    }
    zip.finish().unwrap();
    let fmu = p("mine.fmu");
    ok(&["pack", "SymmetricProMp", "--promp", &p1, "--surface", &s_ref, "--base", &base, "--out", &fmu]);
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    let mut packed = String::new();
    archive.by_name("resources/model.json").unwrap().read_to_string(&mut packed).unwrap();
    // Same content as --model-out (the provenance records the other command line).
    let inside = SymmetricProMpFile::from_json(&packed, "resources/model.json").unwrap();
    assert!(
        inside.surface == m.surface && inside.promp == m.promp && inside.duration == m.duration,
        "packed model differs"
    );
    assert!(archive.by_name("modelDescription.xml").is_ok());
}

#[test]
fn bad_inputs_give_errors_naming_file_line_and_column() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let (d1, d2) = write_demos(dir, 3);
    let bad = dir.join("bad.csv").to_string_lossy().into_owned();
    std::fs::write(&bad, "t,x,y,z\n0,1,2,3\n0.1,1,oops,3\n0.2,1,2,3\n").unwrap();
    let (success, text) = run(&["learn", "promp", "--demo", &d1[0], "--demo", &bad, "--out", "/dev/null"]);
    assert!(!success && text.contains(&format!("{bad}:3:3: column 'y': expected a number, found 'oops'")), "{text}");
    let no_xyz = dir.join("noxyz.csv").to_string_lossy().into_owned();
    std::fs::write(&no_xyz, "t,j1\n0,1\n0.1,2\n0.2,3\n").unwrap();
    let (success, text) = run(&["learn", "promp", "--demo", &d1[0], &no_xyz]);
    assert!(
        !success && text.contains(&format!("{no_xyz}:1: a ProMP demonstration needs the columns t,x,y,z")),
        "{text}"
    );
    let (success, text) = run(&["learn", "promp", "--demo", &d1[0]]);
    assert!(!success && text.contains("at least 2 demonstrations"), "{text}");
    let (success, text) = run(&["learn", "promp", "--demo", &d1[0], &d1[1], "--basis", "1.5"]);
    assert!(!success && text.contains("--basis 1.5"), "{text}");

    let p = |name: &str| dir.join(name).to_string_lossy().into_owned();
    ok(&["learn", "promp", "--demo", &d1[0], &d1[1], &d1[2], "--basis", "8", "--out", &p("a.json")]);
    ok(&["learn", "promp", "--demo", &d2[0], &d2[1], &d2[2], "--basis", "10", "--out", &p("b.json")]);
    let (success, text) =
        run(&["learn", "symmetry", "--arm1", &p("a.json"), "--arm2", &p("b.json"), "--surface", "plane"]);
    assert!(!success && text.contains("same --basis"), "{text}");
    let (success, text) =
        run(&["learn", "symmetry", "--arm1", &p("a.json"), "--arm2", &p("a.json"), "--surface", "torus"]);
    assert!(!success && text.contains("surface kind 'torus'"), "{text}");
    let (success, text) = run(&["learn", "symmetry", "--arm1", &bad, "--arm2", &p("a.json"), "--surface", "plane"]);
    assert!(!success && text.contains(&format!("{bad}:1:2: not JSON")), "{text}");
    let (success, text) = run(&[
        "learn",
        "symmetry",
        "--arm1",
        &p("a.json"),
        "--arm2",
        &p("a.json"),
        "--surface",
        "plane",
        "--demos1",
        &d1[0],
    ]);
    assert!(!success && text.contains("1 --demos1 and 0 --demos2"), "{text}");
    let (success, text) = run(&[
        "pack",
        "SymmetricProMp",
        "--promp",
        &p("a.json"),
        "--surface",
        &p("a.json"),
        "--model-out",
        &p("m.json"),
    ]);
    assert!(!success && text.contains("not a symmetry-surface file"), "{text}");
}
