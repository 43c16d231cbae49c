//! §D.3 update (docs/methods.md §D.3): the limits ζ = 0 and ζ = 1, the half-way update, the ν window,
//! the orthogonal projection and the errors.

use super::*;
use std::f64::consts::PI;

/// A 1-arm table on 0 … 2 s (1 ms) along x with a slow rotation about z.
fn table() -> PoseTable {
    let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-3).collect();
    let arm = t
        .iter()
        .map(|t| ArmPose {
            p: Vector3::new(0.1 * t, 0.2, 0.3),
            q: Quat::from_rotation_vector(&Vector3::new(0.0, 0.0, 0.3 * t)),
        })
        .collect();
    PoseTable { t, arms: vec![arm] }
}

/// A person pushes during 0.6 … 1.0 s: a 2 cm bump (y, z) and a 10° tilt about x, every other
/// executed quaternion on the other hemisphere (the sign must not matter).
fn pass(table: &PoseTable) -> Pass {
    let bump = |t: f64| if (0.6..=1.0).contains(&t) { (PI * (t - 0.6) / 0.4).sin().powi(4) } else { 0.0 };
    let cmd = table.arms[0].clone();
    let ex = cmd
        .iter()
        .zip(&table.t)
        .enumerate()
        .map(|(k, (c, &t))| {
            let q = Quat::from_rotation_vector(&(Vector3::x() * 10f64.to_radians() * bump(t))) * c.q;
            ArmPose { p: c.p + Vector3::new(0.0, 0.02, -0.01) * bump(t), q: if k % 2 == 1 { -q } else { q } }
        })
        .collect();
    Pass { te: table.t.clone(), executed: vec![ex], commanded: vec![cmd], ..Pass::default() }
}

fn sign_free(a: &Quat, b: &Quat) -> f64 {
    (a.dot(b).abs() - 1.0).abs()
}

fn opts(zeta: f64) -> Refinement {
    Refinement { zeta, orthogonal: false, nu_min: NU_UPDATE_MIN }
}

#[test]
fn zeta_one_gives_the_execution_and_zeta_zero_the_table() {
    let tab = table();
    let ps = pass(&tab);
    let (one, mask) = d3_update(&tab, &ps, &opts(1.0)).unwrap();
    assert!(mask.iter().all(|&m| m));
    let e1 = (0..tab.t.len())
        .map(|k| {
            (one.arms[0][k].p - ps.executed[0][k].p).norm().max(sign_free(&one.arms[0][k].q, &ps.executed[0][k].q))
        })
        .fold(0.0, f64::max);
    let (zero, _) = d3_update(&tab, &ps, &opts(0.0)).unwrap();
    let e0 = (0..tab.t.len())
        .map(|k| (zero.arms[0][k].p - tab.arms[0][k].p).norm().max(sign_free(&zero.arms[0][k].q, &tab.arms[0][k].q)))
        .fold(0.0, f64::max);
    eprintln!("ζ = 1 vs execution {e1:.1e}, ζ = 0 vs table {e0:.1e}");
    // Rounding of a few quaternion products and one exp/log pair.
    assert!(e1 < 1e-14 && e0 < 1e-14);
    assert!(one.arms[0].windows(2).all(|w| w[0].q.dot(&w[1].q) > 0.0), "sign continuity");
}

#[test]
fn zeta_half_moves_half_way_inside_the_push_only() {
    let tab = table();
    let ps = pass(&tab);
    let (h, _) = d3_update(&tab, &ps, &opts(0.5)).unwrap();
    let (mut out, mut inside) = (0.0f64, 0.0f64);
    for k in 0..tab.t.len() {
        let (a, e, n) = (&h.arms[0][k], &ps.executed[0][k], &tab.arms[0][k]);
        let half_q = Quat::exp(&((e.q * n.q.conj()).shortest().log() * 0.5)) * n.q;
        let err = (a.p - (n.p + (e.p - n.p) * 0.5)).norm().max(sign_free(&a.q, &half_q));
        if e.p == n.p {
            out = out.max((a.p - n.p).norm().max(sign_free(&a.q, &n.q)));
        } else {
            inside = inside.max(err);
        }
    }
    eprintln!("ζ = ½: outside the push {out:.1e}, inside vs half-way {inside:.1e}");
    assert!(out < 1e-14 && inside < 1e-14);
}

#[test]
fn only_samples_with_enough_nu_define_the_window() {
    let tab = table();
    let mut ps = pass(&tab);
    // ν ≥ ν_min only on 0.5 … 1.2 s of the pass: the table is updated on exactly that span.
    ps.nu = Some(tab.t.iter().map(|&t| if (0.5..=1.2).contains(&t) { 0.5 } else { 0.1 }).collect());
    let (_, mask) = d3_update(&tab, &ps, &opts(1.0)).unwrap();
    let span: Vec<f64> = tab.t.iter().zip(&mask).filter(|(_, m)| **m).map(|(t, _)| *t).collect();
    assert!((span[0] - 0.5).abs() < 1e-12 && (span[span.len() - 1] - 1.2).abs() < 1e-12);
    // The validity mask removes samples too; none left: nothing changes.
    ps.valid = Some(vec![false; tab.t.len()]);
    let (same, mask) = d3_update(&tab, &ps, &opts(1.0)).unwrap();
    assert!(!mask.iter().any(|&m| m) && same == tab);
}

#[test]
fn the_orthogonal_update_drops_the_along_path_deviation() {
    let tab = table();
    let mut ps = pass(&tab);
    // Path along +x (the tangent, with flipped signs that must be aligned), deviation with an x part.
    for (k, e) in ps.executed[0].iter_mut().enumerate() {
        e.p.x += 0.01 * (k as f64 * 1e-3).sin();
    }
    ps.tangent = Some((0..tab.t.len()).map(|k| Vector3::x() * if k % 3 == 0 { -2.0 } else { 1.0 }).collect());
    let o = Refinement { orthogonal: true, ..opts(1.0) };
    let (new, _) = d3_update(&tab, &ps, &o).unwrap();
    let along = (0..tab.t.len()).map(|k| (new.arms[0][k].p.x - tab.arms[0][k].p.x).abs()).fold(0.0, f64::max);
    let across =
        (0..tab.t.len()).map(|k| (new.arms[0][k].p.yz() - ps.executed[0][k].p.yz()).norm()).fold(0.0, f64::max);
    eprintln!("orthogonal: along-path change {along:.1e}, across vs execution {across:.1e}");
    assert!(along < 1e-15 && across < 1e-15);
}

#[test]
fn bad_input_is_refused_with_its_name() {
    let tab = table();
    let mut ps = pass(&tab);
    assert!(matches!(d3_update(&tab, &ps, &opts(1.5)), Err(DmpError::OutOfRange { name: "zeta", .. })));
    let o = Refinement { orthogonal: true, ..opts(1.0) };
    assert!(matches!(d3_update(&tab, &ps, &o), Err(DmpError::Invalid { .. })));
    ps.te.pop();
    assert!(matches!(d3_update(&tab, &ps, &opts(1.0)), Err(DmpError::Length { .. })));
}
