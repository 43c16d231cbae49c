//! The learned model: learning on the synthetic two-WAM demonstrations (edge counts, grasp interval,
//! hand–box edges protected), the JSON round trip, and the refusals (too few demonstrations, short
//! demonstrations, wrong object count, another rig, a corrupted file).

use super::super::controller::{DistanceMesh, Settings};
use super::super::error::MeshError;
use super::super::learn::learn;
use super::super::model::{MeshModel, Reduction, ReductionDefault};
use super::{box_and_table, demos, learned, options, wam_rig, GRASP};

#[test]
fn learning_finds_the_edges_the_grasp_and_the_protected_edges() {
    let (model, report) = learned();
    eprintln!("learned: {report:?}, grasp {:?}", model.grasp);
    // 26 points, 325 pairs; constant: per arm base–o3 (a sphere about the shoulder) and the edges
    // within the hand (flange, TCP, finger, o5 on one rigid body... fixed lengths), box–box, table–table,
    // table–base: counted, not guessed, so only their total is checked against the pairs.
    assert_eq!(report.points, 26);
    assert_eq!(report.edges + report.constant_edges, 325);
    assert_eq!(model.edges.len(), report.edges);
    // Box corner–corner (28), table–table (6), base–table (8), base–base (1) are constant at least.
    assert!(report.constant_edges >= 43, "{}", report.constant_edges);
    let g = model.grasp.expect("the box moves in the demonstrations");
    // Detected where the box has moved 1 mm: measured 0.40 / 0.69 against the demonstrations' 0.35 /
    // 0.75 (the quintic lift needs ≈ 8 % of the hold to reach 1 mm; the grid is 1/39).
    assert!(g.start > GRASP.0 && g.start < GRASP.0 + 0.08 && g.end < GRASP.1 && g.end > GRASP.1 - 0.08, "{g:?}");
    // Hand (3 per arm) × box corner (8) edges are protected.
    assert_eq!(model.edges.iter().filter(|e| e.protected).count(), 48);
    let back = MeshModel::from_json(&model.to_json(), "round trip").unwrap();
    assert_eq!(&back, model);
}

#[test]
fn learning_refuses_bad_demonstrations_by_name() {
    let rig = wam_rig();
    let objects = box_and_table();
    let o = options();
    let d = demos(&rig, 2, 30, 1);
    let e = learn(&rig, "rig_wam2", &objects, &d[..1], &o, vec![]).unwrap_err();
    assert_eq!(e, MeshError::TooFewDemos { count: 1, needed: 2 });
    let mut short = d.clone();
    short[1].t.truncate(4);
    short[1].q.truncate(4);
    short[1].objects.truncate(4);
    let e = learn(&rig, "rig_wam2", &objects, &short, &o, vec![]).unwrap_err();
    assert_eq!(e, MeshError::DemoTooShort { demo: 1, found: 4, needed: 6 });
    let mut two_objects = d.clone();
    let extra = two_objects[0].objects[3][0];
    two_objects[0].objects[3].push(extra);
    let e = learn(&rig, "rig_wam2", &objects, &two_objects, &o, vec![]).unwrap_err();
    assert_eq!(e, MeshError::ObjectCount { demo: 0, found: 2, expected: 1 });
    let mut nan = d.clone();
    nan[1].q[5][9] = f64::NAN;
    let e = learn(&rig, "rig_wam2", &objects, &nan, &o, vec![]).unwrap_err();
    assert!(e.to_string().contains("demonstration 1: sample 5: joint 10"), "{e}");
}

#[test]
fn the_controller_refuses_another_rig_and_a_corrupted_model() {
    let (model, _) = learned();
    let e = DistanceMesh::new(model.clone(), wam_rig(), "rig_lwr2", Settings::default()).unwrap_err();
    assert!(matches!(e, MeshError::RigMismatch { .. }), "{e}");
    let mut bad = model.clone();
    bad.edges[3].states[0].s_tt = -1.0;
    let e = MeshModel::from_json(&bad.to_json(), "bad.json").unwrap_err();
    assert!(e.to_string().contains("bad.json") && e.to_string().contains("edge 3 state 0"), "{e}");
    let reduced = Settings {
        reduction: Some(ReductionDefault { criterion: Reduction::Spring, fraction: 0.2 }),
        ..Settings::default()
    };
    let c = DistanceMesh::new(model.clone(), wam_rig(), "rig_wam2", reduced).unwrap();
    assert_eq!(c.edges(), (0.2 * model.edges.len() as f64).round() as usize);
    let e = DistanceMesh::new(
        model.clone(),
        wam_rig(),
        "rig_wam2",
        Settings {
            reduction: Some(ReductionDefault { criterion: Reduction::Weight, fraction: 0.0 }),
            ..Settings::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, MeshError::Param { name: "edge fraction", .. }), "{e}");
}
