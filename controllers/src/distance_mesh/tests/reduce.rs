//! §J.5 on constructed cases: the weight rule keeps the heaviest edges, the spring rule keeps the
//! edges that span the point's displacement space, and both keep the protected edges.

use super::super::reduce::{kept, spring_removal_order, weight_removal_order, Springs};
use nalgebra::Vector3;

/// Point 0 (moving) tied to fixed points 1..=4: edges along x (stiff), x again (stiffer still), y, z
/// (the softest); point 5 is fixed and edge 4 (1–5) is protected.
fn case() -> (Vec<[usize; 2]>, Vec<Vec<f64>>, Vec<Vec<Vector3<f64>>>, Vec<bool>, Vec<bool>) {
    let edges = vec![[0, 1], [0, 2], [0, 3], [0, 4], [1, 5]];
    let dirs = [Vector3::x(), Vector3::x(), Vector3::y(), Vector3::z(), Vector3::y()];
    let stiffness = [2.0, 3.0, 1.0, 0.5, 0.1];
    let times = 3;
    (
        edges,
        stiffness.iter().map(|&k| vec![k; times]).collect(),
        dirs.iter().map(|&d| vec![d; times]).collect(),
        vec![true, false, false, false, false, false],
        vec![false, false, false, false, true],
    )
}

#[test]
fn weight_rule_keeps_the_heaviest_and_the_protected() {
    let (_, stiffness, _, _, protected) = case();
    let mean: Vec<f64> = stiffness.iter().map(|s| s[0]).collect();
    let order = weight_removal_order(&mean, &protected);
    assert_eq!(order, [3, 2, 0, 1]);
    // 3 of 5: the protected edge 4 and the two heaviest (x, x) — z and y are dropped.
    assert_eq!(kept(&protected, &order, 0.6), [0, 1, 4]);
    assert_eq!(kept(&protected, &order, 1.0), [0, 1, 2, 3, 4]);
    assert_eq!(kept(&protected, &order, 0.01), [4]);
}

#[test]
fn spring_rule_keeps_the_edges_that_span_the_displacements() {
    let (edges, stiffness, direction, counted, protected) = case();
    let order = spring_removal_order(&Springs {
        edges: &edges,
        stiffness: &stiffness,
        direction: &direction,
        counted: &counted,
        protected: &protected,
    });
    // Removing one x edge leaves x constrained by the other, so c_r rises least: the softer x (edge 0)
    // goes first; removing y or z would leave the point free along that axis (det → ε).
    assert_eq!(order[0], 0);
    assert_eq!(kept(&protected, &order, 0.8), [1, 2, 3, 4]);
    // The weight rule would have kept both x edges and dropped z at this fraction.
    let mean: Vec<f64> = stiffness.iter().map(|s| s[0]).collect();
    assert_eq!(kept(&protected, &weight_removal_order(&mean, &protected), 0.8), [0, 1, 2, 4]);
}
