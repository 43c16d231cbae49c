//! Arm–arm clearance for the §J.4 primary rows (docs/methods.md §J.4 (a)): each arm is a chain of
//! capsules along its robot points (base → … → TCP); between the two closest points `c_a`, `c_b` of a
//! segment pair, `g = ‖c_b − c_a‖ − d_safe`, row `n̂ᵀ(J_{c_b} − J_{c_a})` with `n̂ = (c_b − c_a)/‖·‖` and
//! `J_c = (1−u) J_{p_i} + u J_{p_j}` at the closest point's parameter u (the derivative with respect to u
//! vanishes at an interior minimum, and u is fixed at an end).

use super::mesh::{Mesh, Row14};
use nalgebra::Vector3;

/// Closest points of segments `p0 + u (p1 − p0)` and `q0 + v (q1 − q0)`, u, v ∈ [0, 1] (Ericson,
/// *Real-Time Collision Detection*, 2005, §5.1.9): `(u, v)`.
pub fn closest_parameters(p0: &Vector3<f64>, p1: &Vector3<f64>, q0: &Vector3<f64>, q1: &Vector3<f64>) -> (f64, f64) {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    const EPS: f64 = 1e-18;
    if a <= EPS && e <= EPS {
        return (0.0, 0.0);
    }
    if a <= EPS {
        return (0.0, (f / e).clamp(0.0, 1.0));
    }
    let c = d1.dot(&r);
    if e <= EPS {
        return ((-c / a).clamp(0.0, 1.0), 0.0);
    }
    let b = d1.dot(&d2);
    let denom = a * e - b * b;
    let mut s = if denom > EPS { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    (s, t)
}

/// One candidate inequality `row · θ̇ ≥ −K_g g`, `g = distance − d_safe`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clearance {
    pub distance: f64,
    pub row: Row14,
}

/// Every segment pair of arm 1 × arm 2 whose distance is below `active_within`, into `out`
/// (cleared first; its capacity is the number of pairs, so pushing does not allocate).
pub fn candidates(mesh: &Mesh, active_within: f64, out: &mut Vec<Clearance>) {
    out.clear();
    for &[i0, i1] in &mesh.segments[0] {
        for &[j0, j1] in &mesh.segments[1] {
            let (p0, p1, q0, q1) = (&mesh.p[i0], &mesh.p[i1], &mesh.p[j0], &mesh.p[j1]);
            let (u, v) = closest_parameters(p0, p1, q0, q1);
            let (ca, cb) = (p0 + (p1 - p0) * u, q0 + (q1 - q0) * v);
            let diff = cb - ca;
            let distance = diff.norm();
            if distance >= active_within || distance == 0.0 {
                continue;
            }
            let n = diff / distance;
            let ja = mesh.jp[i0] * (1.0 - u) + mesh.jp[i1] * u;
            let jb = mesh.jp[j0] * (1.0 - v) + mesh.jp[j1] * v;
            out.push(Clearance { distance, row: (jb - ja).transpose() * n });
        }
    }
}
