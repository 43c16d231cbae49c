//! `skillfmu learn mesh` (docs/methods.md §J) on synthetic two-WAM lift demonstrations written as CSV
//! (controllers::distance_mesh::synthetic): the model file it writes, and its refusals — too few
//! demonstrations, demonstrations that disagree with the objects (points), with the rig, too short
//! for the states (length), a degenerate GMM, a ragged row — each naming the file and the element.

use controllers::distance_mesh::synthetic::lift_demos;
use controllers::distance_mesh::{MeshModel, Reduction};
use controllers::math::quaternion::Quat;
use controllers::robot::Rig;
use std::path::Path;
use std::process::Command;

const RIG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/rig_wam2.json");

fn run(args: &[&str]) -> (bool, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_skillfmu")).args(args).output().unwrap();
    (o.status.success(), format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)))
}

fn rig() -> Rig {
    let robot = |_: &str| Ok(include_str!("../../robots/wam.json").to_string());
    Rig::from_json(include_str!("../../robots/rig_wam2.json"), "rig_wam2", robot).unwrap()
}

const OBJECTS: &str = r#"{"schema": "skillfmu-mesh-objects/1",
  "objects": [{"name": "box", "points": [[-0.15, -0.1, -0.1], [0.15, -0.1, -0.1], [-0.15, 0.1, -0.1], [0.15, 0.1, -0.1],
                                          [-0.15, -0.1, 0.1], [0.15, -0.1, 0.1], [-0.15, 0.1, 0.1], [0.15, 0.1, 0.1]]}],
  "environment": [{"name": "table", "points": [[0.3, 0.6, 0.0], [0.9, 0.6, 0.0], [0.9, -0.6, 0.0], [0.3, -0.6, 0.0]]}]}"#;

/// Writes `count` demonstrations of `samples` rows; `header` rewrites the header row.
fn write_demos(dir: &Path, count: usize, samples: usize, header: impl Fn(String) -> String) -> Vec<String> {
    let mut names = vec!["t".to_string()];
    for p in ["arm1.", "arm2."] {
        names.extend((1..=7).map(|j| format!("{p}q{j}")));
    }
    names.extend(["x", "y", "z", "qw", "qx", "qy", "qz"].iter().map(|f| format!("box.{f}")));
    lift_demos(&rig(), count, samples, 21)
        .unwrap()
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let mut text = header(names.join(",")) + "\n";
            for i in 0..d.t.len() {
                let f = d.objects[i][0];
                let q = Quat::from_rotation_matrix(&f.r);
                let mut row = vec![d.t[i]];
                row.extend(d.q[i]);
                row.extend([f.p.x, f.p.y, f.p.z, q.w, q.x, q.y, q.z]);
                text += &row.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(",");
                text += "\n";
            }
            let path = dir.join(format!("demo{k}.csv"));
            std::fs::write(&path, text).unwrap();
            path.to_string_lossy().into_owned()
        })
        .collect()
}

fn args<'a>(demos: &'a [String], objects: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec!["learn", "mesh", "--rig", RIG, "--objects", objects, "--out", out];
    for d in demos {
        a.extend(["--demo", d.as_str()]);
    }
    a.extend(extra);
    a
}

#[test]
fn learns_a_model_file_with_its_reduction() {
    let dir = tempfile::tempdir().unwrap();
    let objects = dir.path().join("objects.json");
    std::fs::write(&objects, OBJECTS).unwrap();
    let demos = write_demos(dir.path(), 2, 40, |h| h);
    let out = dir.path().join("mesh.json");
    let (o, out_s) = (objects.to_str().unwrap(), out.to_str().unwrap());
    let (ok, text) =
        run(&args(&demos, o, out_s, &["--states", "4", "--grid", "30", "--edges", "0.2", "--reduce", "spring"]));
    assert!(ok, "{text}");
    let model = MeshModel::from_json(&std::fs::read_to_string(&out).unwrap(), "mesh.json").unwrap();
    assert_eq!((model.rig.as_str(), model.states, model.points.len()), ("rig_wam2", 4, 26));
    assert!(model.grasp.is_some(), "{text}");
    let r = model.reduction.unwrap();
    assert_eq!((r.criterion, r.fraction), (Reduction::Spring, 0.2));
    assert!(text.contains("keeps") && text.contains("is held from phase"), "{text}");
    // --edges and --reduce come together.
    let (ok, text) = run(&args(&demos, o, out_s, &["--edges", "0.2"]));
    assert!(!ok && text.contains("--reduce"), "{text}");
}

#[test]
fn refusals_name_the_file_and_the_element() {
    let dir = tempfile::tempdir().unwrap();
    let objects = dir.path().join("objects.json");
    std::fs::write(&objects, OBJECTS).unwrap();
    let out = dir.path().join("mesh.json");
    let (o, out_s) = (objects.to_str().unwrap(), out.to_str().unwrap());
    let small = ["--states", "4", "--grid", "30"];
    let check = |demos: &[String], extra: &[&str], expect: &[&str]| {
        let (ok, text) = run(&args(demos, o, out_s, extra));
        assert!(!ok, "accepted {extra:?}");
        for e in expect {
            assert!(text.contains(e), "missing '{e}' in: {text}");
        }
    };
    // Too few demonstrations.
    let one = write_demos(&dir.path().join("."), 1, 40, |h| h);
    check(&one, &small, &["1 demonstration(s); at least 2"]);
    // Points: a demonstration of another object (its columns name 'crate').
    let sub = |name: &str| {
        let d = dir.path().join(name);
        std::fs::create_dir(&d).unwrap();
        d
    };
    let other = write_demos(&sub("points"), 2, 40, |h| h.replace("box.", "crate."));
    check(&other, &small, &["demo0.csv:1:16", "no object 'crate'", "box"]);
    // Rig: recorded with other arm prefixes.
    let left = write_demos(&sub("rig"), 2, 40, |h| h.replace("arm1.", "left."));
    check(&left, &small, &["demo0.csv:1:2", "'left.q1'", "rig 'rig_wam2'", "arm1.q1..q7"]);
    // Length: fewer samples than GMM states.
    let short = write_demos(&sub("short"), 2, 5, |h| h);
    check(&short, &["--states", "6", "--grid", "30"], &["demo0.csv", "has 5 samples; at least 6"]);
    // A degenerate GMM: more states than the grid has distinct times.
    let fine = write_demos(&sub("gmm"), 2, 40, |h| h);
    check(
        &fine,
        &["--states", "35", "--grid", "30"],
        &["GMM with 35 states on 30 distinct times is degenerate", "edge 0"],
    );
    // A ragged row.
    let ragged = fine[0].replace("demo0", "ragged");
    let text = std::fs::read_to_string(&fine[0]).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    let cut = lines[5].rsplit_once(',').unwrap().0.to_string();
    lines[5] = &cut;
    std::fs::write(&ragged, lines.join("\n")).unwrap();
    check(&[ragged, fine[1].clone()], &small, &["ragged.csv:6: 21 fields, the header has 22"]);
}
