//! §J.1: the mesh's points on both rigs, and J_d against central differences, with the box static
//! and held (attached to the §E.1 absolute frame); §J.3's gradient (eq. 8) against its cost (eq. 6).

use super::super::mesh::{robot_points, Attach, HandPoints, Mesh, Role};
use super::{absolute_frame, box_and_table, lwr_rig, wam_rig, OFFSET, Q_START};
use crate::numerics::Rng;
use crate::robot::Rig;

#[test]
fn robot_points_are_the_distinct_frame_origins_flange_tcp_and_finger() {
    let names = |rig: &Rig| robot_points(rig, HandPoints::default()).iter().map(|p| p.name.clone()).collect::<Vec<_>>();
    // §J.1: WAM o₃, o₄, o₅; LWR-4 o₃, o₅ (o₄ coincides with o₃).
    let wam = names(&wam_rig());
    assert_eq!(&wam[..7], ["arm1.base", "arm1.o3", "arm1.o4", "arm1.o5", "arm1.flange", "arm1.tcp", "arm1.finger"]);
    assert_eq!(wam.len(), 14);
    let lwr = names(&lwr_rig());
    assert_eq!(&lwr[..6], ["arm1.base", "arm1.o3", "arm1.o5", "arm1.flange", "arm1.tcp", "arm1.finger"]);
    // With the box and the table: 26 points, 325 edges (§J.1).
    let mut points = robot_points(&wam_rig(), HandPoints::default());
    points.extend(box_and_table().points());
    assert_eq!((points.len(), Mesh::all_pairs(points.len()).len()), (26, 325));
    assert!(points.iter().filter(|p| matches!(p.attach, Attach::Robot { role: Role::Finger, .. })).count() == 2);
}

/// Largest |J_d − central difference| over all edges and joints at `q`.
fn fd_error(rig: &Rig, mesh: &mut Mesh, q: &[f64; 14], objects: &[crate::robot::Frame]) -> f64 {
    mesh.eval(rig, q, objects);
    let jd = mesh.jd.clone();
    let h = 1e-6;
    let mut worst = 0.0f64;
    for i in 0..14 {
        let (mut qp, mut qm) = (*q, *q);
        qp[i] += h;
        qm[i] -= h;
        mesh.eval(rig, &qp, objects);
        let dp = mesh.d.clone();
        mesh.eval(rig, &qm, objects);
        for (e, row) in jd.iter().enumerate() {
            worst = worst.max((row[i] - (dp[e] - mesh.d[e]) / (2.0 * h)).abs());
        }
    }
    worst
}

#[test]
fn mesh_jacobian_matches_central_differences_static_and_held() {
    let rig = wam_rig();
    let mut points = robot_points(&rig, HandPoints::default());
    points.extend(box_and_table().points());
    let n = points.len();
    let mut mesh = Mesh::new(points, Mesh::all_pairs(n), OFFSET).unwrap();
    let mut rng = Rng::new(3);
    let (mut free, mut held) = (0.0f64, 0.0f64);
    for _ in 0..5 {
        let q: [f64; 14] = std::array::from_fn(|i| Q_START[i] + 0.4 * rng.symmetric());
        let grasp = absolute_frame(&rig, &Q_START);
        mesh.release(0);
        free = free.max(fd_error(&rig, &mut mesh, &q, &[grasp]));
        // Held: attach at Q_START, then differentiate elsewhere.
        mesh.eval(&rig, &Q_START, &[grasp]);
        mesh.grasp(0, &grasp);
        assert!(mesh.is_held(0));
        held = held.max(fd_error(&rig, &mut mesh, &q, &[grasp]));
    }
    eprintln!("J_d vs central differences (h = 1e-6), 325 edges: static box {free:.2e}, held box {held:.2e}");
    // Measured 2.8e-10 / 3.6e-10 (central-difference truncation and rounding at h = 1e-6).
    assert!(free < 1e-8 && held < 1e-8, "static {free:e}, held {held:e}");
}

#[test]
fn static_points_have_zero_rows_and_the_held_box_moves_with_the_hands() {
    let rig = wam_rig();
    let mut points = robot_points(&rig, HandPoints::default());
    points.extend(box_and_table().points());
    let n = points.len();
    let mut mesh = Mesh::new(points, Mesh::all_pairs(n), OFFSET).unwrap();
    let grasp = absolute_frame(&rig, &Q_START);
    mesh.eval(&rig, &Q_START, &[grasp]);
    for (e, &[i, j]) in mesh.edges.iter().enumerate() {
        let both_static = !mesh.moving[i] && !mesh.moving[j];
        assert_eq!(!mesh.edge_moving[e], both_static);
        if both_static {
            assert_eq!(mesh.jd[e].norm(), 0.0, "edge {} – {}", mesh.points[i].name, mesh.points[j].name);
        }
    }
    // Held: at the grasp posture the box points are where the object pose puts them.
    let before = mesh.p.clone();
    mesh.grasp(0, &grasp);
    mesh.eval(&rig, &Q_START, &[grasp]);
    let moved = before.iter().zip(&mesh.p).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    // Measured 1.1e-16 (rounding of R_aᵀ then R_a).
    assert!(moved < 1e-12, "{moved:e}");
}

#[test]
fn cost_gradient_eq_8_matches_central_differences_of_eq_6() {
    use super::super::weights::{cost, cost_gradient, D0};
    let rig = wam_rig();
    let mut points = robot_points(&rig, HandPoints::default());
    points.extend(box_and_table().points());
    let n = points.len();
    let mut mesh = Mesh::new(points, Mesh::all_pairs(n), OFFSET).unwrap();
    let objects = [absolute_frame(&rig, &Q_START)];
    let mut rng = Rng::new(9);
    // Targets d̂ 0–3 cm off the lengths at Q_START (some below D₀), weights in (0, 1].
    mesh.eval(&rig, &Q_START, &objects);
    let d_hat: Vec<f64> = mesh.d.iter().map(|d| (d + 0.03 * rng.symmetric()).max(0.01)).collect();
    let w: Vec<f64> = mesh.d.iter().map(|_| rng.uniform()).collect();
    let q: [f64; 14] = std::array::from_fn(|i| Q_START[i] + 0.1 * rng.symmetric());
    let c_at = |mesh: &mut Mesh, q: &[f64; 14]| {
        mesh.eval(&rig, q, &objects);
        cost(mesh.d.iter().zip(&d_hat).zip(&w).map(|((&d, &dh), &w)| (w, d, dh)), D0)
    };
    mesh.eval(&rig, &q, &objects);
    let g = cost_gradient(
        mesh.d.iter().zip(&d_hat).zip(&w).zip(&mesh.jd).map(|(((&d, &dh), &w), row)| (w, d, dh, row)),
        D0,
    );
    let h = 1e-6;
    let mut worst = 0.0f64;
    for i in 0..14 {
        let (mut qp, mut qm) = (q, q);
        qp[i] += h;
        qm[i] -= h;
        let fd = (c_at(&mut mesh, &qp) - c_at(&mut mesh, &qm)) / (2.0 * h);
        worst = worst.max((g[i] - fd).abs() / (1.0 + fd.abs()));
    }
    eprintln!("J_cf (eq. 8) vs central differences of c_cf (eq. 6): {worst:.2e} (relative)");
    // Measured 3.5e-10 (relative to 1 + |∂c/∂θᵢ|).
    assert!(worst < 1e-8, "{worst:e}");
}
