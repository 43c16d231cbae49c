//! Bimanual coordinates (docs/methods.md §E.1), velocity/acceleration maps (§E.2) against finite
//! differences, and the BimanualDmp on one phase (§D.1). Deterministic (xorshift with fixed seeds).
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::math::quaternion::rotation_vector_between;
use std::f64::consts::PI;

use crate::numerics::Rng;

fn random_vec(r: &mut Rng, s: f64) -> Vector3<f64> {
    Vector3::new(r.symmetric(), r.symmetric(), r.symmetric()) * s
}

fn random_quat(r: &mut Rng) -> Quat {
    Quat::new(r.symmetric(), r.symmetric(), r.symmetric(), r.symmetric()).normalized()
}

fn qdist(a: &Quat, b: &Quat) -> f64 {
    // modulo sign
    let d = |x: Quat, y: Quat| (x.w - y.w).abs().max((x.x - y.x).abs()).max((x.y - y.y).abs()).max((x.z - y.z).abs());
    d(*a, *b).min(d(*a, -*b))
}

/// Standard slerp on the shorter arc, independent of §E.1's formula.
fn slerp_half(a: &Quat, b: &Quat) -> Quat {
    let b = if a.dot(b) < 0.0 { -*b } else { *b };
    // Ω = angle between a and b on S³, by the stable 2 atan2(|a − b|, |a + b|) (acos loses digits here).
    let n = |w: f64, x: f64, y: f64, z: f64| (w * w + x * x + y * y + z * z).sqrt();
    let om = 2.0 * n(a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z).atan2(n(a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z));
    if om == 0.0 {
        return *a;
    }
    let (s0, s1) = ((0.5 * om).sin() / om.sin(), (0.5 * om).sin() / om.sin());
    Quat::new(s0 * a.w + s1 * b.w, s0 * a.x + s1 * b.x, s0 * a.y + s1 * b.y, s0 * a.z + s1 * b.z)
}

#[test]
fn coordinates_round_trip_and_q_a_is_the_slerp_midpoint() {
    let mut r = Rng::new(0x5eed_1234_abcd_9876);
    let (mut e_fwd, mut e_inv, mut e_slerp) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..2000 {
        let a1 = ArmPose { p: random_vec(&mut r, 1.0), q: random_quat(&mut r) };
        // Include tiny and near-π relative rotations.
        let q2 = match k % 4 {
            0 => Quat::from_rotation_vector(&random_vec(&mut r, 1e-9)) * a1.q,
            1 => Quat::from_rotation_vector(&(random_vec(&mut r, 1.0).normalize() * (PI - 1e-6))) * a1.q,
            _ => random_quat(&mut r),
        };
        let a2 = ArmPose { p: random_vec(&mut r, 1.0), q: q2 };
        let c = to_abs_rel(&a1, &a2);
        assert!(c.q_r.w >= 0.0);
        let (b1, b2) = from_abs_rel(&c);
        e_fwd =
            e_fwd.max((b1.p - a1.p).norm()).max((b2.p - a2.p).norm()).max(qdist(&b1.q, &a1.q)).max(qdist(&b2.q, &a2.q));
        e_slerp = e_slerp.max(qdist(&c.q_a, &slerp_half(&a1.q, &a2.q)));
        // And the other way: abs/rel → arms → abs/rel (q_r with w ≥ 0 comes back exactly).
        let c2 = AbsRel {
            p_a: random_vec(&mut r, 1.0),
            q_a: random_quat(&mut r),
            p_r: random_vec(&mut r, 0.5),
            q_r: random_quat(&mut r).shortest(),
        };
        let (x1, x2) = from_abs_rel(&c2);
        let c3 = to_abs_rel(&x1, &x2);
        e_inv = e_inv
            .max((c3.p_a - c2.p_a).norm())
            .max((c3.p_r - c2.p_r).norm())
            .max(qdist(&c3.q_a, &c2.q_a))
            .max(qdist(&c3.q_r, &c2.q_r));
    }
    eprintln!("§E.1 round trips: arms→abs/rel→arms {e_fwd:.1e}, abs/rel→arms→abs/rel {e_inv:.1e}, q_a vs slerp(q₁, q₂, ½) {e_slerp:.1e}");
    assert!(e_fwd < 1e-12 && e_inv < 1e-12 && e_slerp < 1e-12);
}

/// An analytic rigid motion: p(t) = p₀ + v₀t + ½a₀t² + c sin(2t), q(t) = Exp(a t) Exp(b t) q₀, with
/// base-frame ω = a + R(Exp(at)) b and ω̇ = a × (R(Exp(at)) b).
#[derive(Clone, Copy)]
struct Motion {
    p0: Vector3<f64>,
    v0: Vector3<f64>,
    a0: Vector3<f64>,
    c: Vector3<f64>,
    a: Vector3<f64>,
    b: Vector3<f64>,
    q0: Quat,
}
impl Motion {
    fn random(r: &mut Rng, rate: f64) -> Self {
        Self {
            p0: random_vec(r, 0.5),
            v0: random_vec(r, 0.3),
            a0: random_vec(r, 0.5),
            c: random_vec(r, 0.1),
            a: random_vec(r, rate),
            b: random_vec(r, rate),
            q0: random_quat(r),
        }
    }
    fn pose(&self, t: f64) -> ArmPose {
        ArmPose {
            p: self.p0 + self.v0 * t + self.a0 * (0.5 * t * t) + self.c * (2.0 * t).sin(),
            q: Quat::from_rotation_vector(&(self.a * t)) * Quat::from_rotation_vector(&(self.b * t)) * self.q0,
        }
    }
    fn vel(&self, t: f64) -> Twist {
        let rb = Quat::from_rotation_vector(&(self.a * t)).rotate(&self.b);
        Twist { linear: self.v0 + self.a0 * t + self.c * (2.0 * (2.0 * t).cos()), angular: self.a + rb }
    }
    fn acc(&self, t: f64) -> Twist {
        let rb = Quat::from_rotation_vector(&(self.a * t)).rotate(&self.b);
        Twist { linear: self.a0 - self.c * (4.0 * (2.0 * t).sin()), angular: self.a.cross(&rb) }
    }
}

fn base_omega(qp: &Quat, qm: &Quat, h: f64) -> Vector3<f64> {
    rotation_vector_between(qp, qm) / (2.0 * h)
}

#[test]
fn velocity_and_acceleration_maps_agree_with_finite_differences() {
    // Central differences with h = 1e-5 have truncation error ~h²·(third derivative) ≈ 1e-10 and
    // rounding ~1e-16/h ≈ 1e-11: stated tolerance 1e-8 (absolute, rates of order 1).
    let h = 1e-5;
    let mut r = Rng::new(42);
    let (mut ev, mut ewr, mut ea, mut einv_v, mut einv_a, mut econv) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut thetas = vec![];
    for k in 0..300 {
        let m1 = Motion::random(&mut r, 1.0);
        let mut m2 = Motion::random(&mut r, 1.0);
        // Relative rotations from tiny to close to π.
        let target = [1e-4, 0.3, 1.5, 2.5, 3.1][k % 5];
        let axis = random_vec(&mut r, 1.0).normalize();
        m2.q0 = Quat::from_rotation_vector(&(axis * target)) * m1.q0;
        m2.a = m1.a + random_vec(&mut r, 0.3);
        m2.b = m1.b + random_vec(&mut r, 0.3);
        let t = 0.0;
        let c = |t: f64| to_abs_rel(&m1.pose(t), &m2.pose(t));
        let c0 = c(t);
        thetas.push(c0.relative_angle());
        let (cp, cm) = (c(t + h), c(t - h));
        let rates = abs_rel_velocity(&c0, &m1.vel(t), &m2.vel(t));
        let fd_pa = (cp.p_a - cm.p_a) / (2.0 * h);
        let fd_wa = base_omega(&cp.q_a, &cm.q_a, h);
        let fd_pr = (cp.p_r - cm.p_r) / (2.0 * h);
        ev = ev
            .max((rates.abs.linear - fd_pa).norm())
            .max((rates.abs.angular - fd_wa).norm())
            .max((rates.rel.linear - fd_pr).norm());
        // ω_r = R_aᵀ(ω₂ − ω₁) is R_hᵀ times the base-frame ω of q_r (checked by FD of q_r).
        let w_qr = base_omega(&cp.q_r, &cm.q_r, h);
        let qh = Quat::exp(&(c0.q_r.log() * 0.5));
        ewr = ewr.max((rates.rel.angular - qh.conj().rotate(&w_qr)).norm());
        // Accelerations: FD of the (validated) velocity map along the motion.
        let acc = abs_rel_acceleration(&c0, &m1.vel(t), &m2.vel(t), &m1.acc(t), &m2.acc(t));
        let rp = abs_rel_velocity(&cp, &m1.vel(t + h), &m2.vel(t + h));
        let rm = abs_rel_velocity(&cm, &m1.vel(t - h), &m2.vel(t - h));
        let fd = |a: Vector3<f64>, b: Vector3<f64>| (a - b) / (2.0 * h);
        ea = ea
            .max((acc.abs.linear - fd(rp.abs.linear, rm.abs.linear)).norm())
            .max((acc.abs.angular - fd(rp.abs.angular, rm.abs.angular)).norm())
            .max((acc.rel.linear - fd(rp.rel.linear, rm.rel.linear)).norm())
            .max((acc.rel.angular - fd(rp.rel.angular, rm.rel.angular)).norm());
        // Inverse maps give the arms' rates back.
        let (v1, v2) = arm_velocities(&c0, &rates);
        let (a1, a2) = arm_accelerations(&c0, &rates, &acc);
        for (x, y) in [(v1, m1.vel(t)), (v2, m2.vel(t))] {
            einv_v = einv_v.max((x.linear - y.linear).norm()).max((x.angular - y.angular).norm());
        }
        for (x, y) in [(a1, m1.acc(t)), (a2, m2.acc(t))] {
            einv_a = einv_a.max((x.linear - y.linear).norm()).max((x.angular - y.angular).norm());
        }
        // The relative DMP's own rates: ω_qr = R₁ᵀ(ω₂ − ω₁) and its derivative (FD) → (ω_r, ω̇_r).
        let w_qr_at = |t: f64| m1.pose(t).q.conj().rotate(&(m2.vel(t).angular - m1.vel(t).angular));
        let wqr_dot = (w_qr_at(t + h) - w_qr_at(t - h)) / (2.0 * h);
        let (wr, wrd) = omega_r_from_qr_rates(&c0, &w_qr_at(t), &wqr_dot);
        econv = econv.max((wr - rates.rel.angular).norm()).max((wrd - acc.rel.angular).norm());
    }
    eprintln!(
        "θ from {:.1e} to {:.3} rad: velocity map vs FD {ev:.1e}, ω_r vs FD of q_r {ewr:.1e}, acceleration map vs FD {ea:.1e}, inverse velocity {einv_v:.1e}, inverse acceleration {einv_a:.1e}, ω_qr → ω_r conversion {econv:.1e}",
        thetas.iter().cloned().fold(f64::INFINITY, f64::min),
        thetas.iter().cloned().fold(0.0, f64::max)
    );
    assert!(ev < 1e-8 && ewr < 1e-8 && ea < 1e-8 && econv < 1e-8);
    assert!(einv_v < 1e-12 && einv_a < 1e-11);
}

#[test]
fn inverse_maps_are_continuous_through_theta_pi() {
    // An abs/rel trajectory whose sign-continuous q_r passes through θ = π (w(q_r) changes sign): the
    // inverse maps (no canonicalisation) stay exact — FD of from_abs_rel vs arm_velocities, FD of
    // arm_velocities vs arm_accelerations; the hazard flag is raised there.
    let h = 1e-5;
    let mut r = Rng::new(7);
    let ma = Motion::random(&mut r, 0.7);
    let mut mr = Motion::random(&mut r, 0.0);
    mr.q0 = Quat::from_rotation_vector(&(Vector3::new(0.0, 0.0, 1.0) * (PI - 0.2)));
    mr.a = Vector3::new(0.1, 0.0, 0.6);
    mr.b = Vector3::new(0.0, 0.2, 0.0);
    let coords = |t: f64| {
        let (pa, pr) = (ma.pose(t), mr.pose(t));
        AbsRel { p_a: pa.p, q_a: pa.q, p_r: pr.p, q_r: pr.q }
    };
    let rates_at = |t: f64| {
        let c = coords(t);
        let (wr, wrd) = omega_r_from_qr_rates(&c, &mr.vel(t).angular, &mr.acc(t).angular);
        (
            AbsRelRates { abs: ma.vel(t), rel: Twist { linear: mr.vel(t).linear, angular: wr } },
            AbsRelRates { abs: ma.acc(t), rel: Twist { linear: mr.acc(t).linear, angular: wrd } },
        )
    };
    let (mut ev, mut ea) = (0.0f64, 0.0f64);
    let mut flagged = false;
    let mut w_signs = (false, false);
    for k in 0..=100 {
        let t = k as f64 * 0.01;
        let c = coords(t);
        flagged |= c.near_pi();
        if c.q_r.w > 0.0 {
            w_signs.0 = true
        } else {
            w_signs.1 = true
        }
        let (rv, ra) = rates_at(t);
        let (v1, v2) = arm_velocities(&c, &rv);
        let (a1, a2) = arm_accelerations(&c, &rv, &ra);
        let (p1, p2) = from_abs_rel(&coords(t + h));
        let (m1, m2) = from_abs_rel(&coords(t - h));
        ev = ev
            .max((v1.linear - (p1.p - m1.p) / (2.0 * h)).norm())
            .max((v2.linear - (p2.p - m2.p) / (2.0 * h)).norm())
            .max((v1.angular - base_omega(&p1.q, &m1.q, h)).norm())
            .max((v2.angular - base_omega(&p2.q, &m2.q, h)).norm());
        let (vp1, vp2) = arm_velocities(&coords(t + h), &rates_at(t + h).0);
        let (vm1, vm2) = arm_velocities(&coords(t - h), &rates_at(t - h).0);
        let fd = |a: Vector3<f64>, b: Vector3<f64>| (a - b) / (2.0 * h);
        ea = ea
            .max((a1.linear - fd(vp1.linear, vm1.linear)).norm())
            .max((a2.linear - fd(vp2.linear, vm2.linear)).norm())
            .max((a1.angular - fd(vp1.angular, vm1.angular)).norm())
            .max((a2.angular - fd(vp2.angular, vm2.angular)).norm());
    }
    eprintln!("through θ = π: inverse velocity vs FD {ev:.1e}, inverse acceleration vs FD {ea:.1e}; near_pi raised: {flagged}");
    assert!(w_signs.0 && w_signs.1, "the test trajectory must cross θ = π");
    assert!(flagged && ev < 1e-8 && ea < 1e-8);
}

const T: f64 = 2.0;
const DT: f64 = 1e-3;

fn min_jerk(s: f64) -> f64 {
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// Two arms carrying a box: a common translation and tilt (absolute) while the grippers close in and
/// the relative rotation (about 100° about y, grippers tilted towards each other) changes by 30°.
fn bimanual_demo() -> (Vec<f64>, Vec<ArmPose>, Vec<ArmPose>) {
    let t: Vec<f64> = (0..=2000).map(|k| k as f64 * DT).collect();
    let (mut a1, mut a2) = (vec![], vec![]);
    for tk in &t {
        let m = min_jerk(tk / T);
        let c = AbsRel {
            p_a: Vector3::new(0.5 + 0.2 * m, 0.1 * (PI * m).sin(), 0.3 + 0.15 * m),
            q_a: Quat::from_rotation_vector(&Vector3::new(0.1, 0.6 * m, 0.4 * (PI * m).sin())),
            p_r: Vector3::new(0.0, 0.4 - 0.1 * m, 0.02 * (PI * m).sin()),
            q_r: Quat::from_rotation_vector(&Vector3::new(0.1 * m, (100.0 + 30.0 * m).to_radians(), 0.0)),
        };
        let (x, y) = from_abs_rel(&c);
        a1.push(x);
        a2.push(y);
    }
    (t, a1, a2)
}

#[test]
fn bimanual_dmp_reproduces_both_arms_and_streams_consistent_rates() {
    let (t, a1, a2) = bimanual_demo();
    let (mut dmp, report) = BimanualDmp::learn(&t, &a1, &a2, SsConfig::default(), Quat::IDENTITY).unwrap();
    eprintln!(
        "learn report: max relative angle {:.1}°, near π: {}",
        report.max_relative_angle.to_degrees(),
        report.near_pi
    );
    assert!(!report.near_pi);
    dmp.reset();
    let mut rec: Vec<[ArmReference; 2]> = vec![*dmp.arms()];
    for _ in 0..2000 {
        dmp.step(DT, Speed::NOMINAL);
        rec.push(*dmp.arms());
    }
    let (mut ep, mut eq) = (0.0f64, 0.0f64);
    for k in 0..t.len() {
        for (arm, demo) in [(0, &a1), (1, &a2)] {
            ep = ep.max((rec[k][arm].pose.p - demo[k].p).norm());
            eq = eq.max(rotation_vector_between(&rec[k][arm].pose.q, &demo[k].q).norm());
        }
    }
    // Streamed velocities/accelerations are the derivatives of the streamed poses (central FD at 1 ms:
    // O(dt²) ≈ 1e-6 relative — stated tolerance 1e-4 m/s, 1e-4 rad/s, 5e-3 m/s², 5e-3 rad/s²).
    let (mut ev, mut ew, mut ea, mut ewd) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 1..rec.len() - 1 {
        for arm in 0..2 {
            let (p, c, n) = (&rec[k - 1][arm], &rec[k][arm], &rec[k + 1][arm]);
            ev = ev.max((c.velocity.linear - (n.pose.p - p.pose.p) / (2.0 * DT)).norm());
            ew = ew.max((c.velocity.angular - base_omega(&n.pose.q, &p.pose.q, DT)).norm());
            ea = ea.max((c.acceleration.linear - (n.velocity.linear - p.velocity.linear) / (2.0 * DT)).norm());
            ewd = ewd.max((c.acceleration.angular - (n.velocity.angular - p.velocity.angular) / (2.0 * DT)).norm());
        }
    }
    eprintln!("BimanualDmp: arm reproduction {ep:.1e} m / {eq:.1e} rad; streamed rates vs FD of the stream: v {ev:.1e}, ω {ew:.1e}, a {ea:.1e}, ω̇ {ewd:.1e}");
    assert!(ep < 1e-4 && eq < 1e-4);
    assert!(ev < 1e-4 && ew < 1e-4 && ea < 5e-3 && ewd < 5e-3);
    // One ν for both: going back retraces both arms (phase-indexed comparison with the forward run).
    dmp.reset();
    for _ in 0..1200 {
        dmp.step(DT, Speed::NOMINAL);
    }
    let mut worst = 0.0f64;
    let mut tt = 1.2;
    for _ in 0..900 {
        dmp.step(DT, Speed::constant(-1.0));
        tt -= DT;
        let k = (dmp.phase().forward_phase().ln() / -dmp.phase().alpha_x() * T / DT).round() as usize;
        for arm in 0..2 {
            worst = worst.max((dmp.arms()[arm].pose.p - rec[k][arm].pose.p).norm());
        }
    }
    eprintln!("BimanualDmp backwards: arms vs forward run at the same phase (nearest 1 ms sample) ≤ {worst:.1e} m");
    // Nearest-sample quantisation: |v| dt/2 ≲ 2e-4 m at these speeds.
    assert!(dmp.phase().reversed() && worst < 5e-4 && (tt - 0.3).abs() < 1e-9);
    // Model and state round trips.
    let s = dmp.state();
    let m: BimanualModel = serde_json::from_str(&serde_json::to_string(&dmp.model()).unwrap()).unwrap();
    let mut other = BimanualDmp::from_model(&m).unwrap();
    other.set_state(&s).unwrap();
    for _ in 0..100 {
        dmp.step(DT, Speed::constant(0.7));
        other.step(DT, Speed::constant(0.7));
    }
    assert_eq!(dmp.arms(), other.arms());
}

#[test]
fn a_demonstration_through_180_degrees_is_refused_and_an_offset_fixes_it() {
    // Relative rotation about z from 170° to 190°: passes θ = π.
    let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 2e-3).collect();
    let (mut a1, mut a2) = (vec![], vec![]);
    for tk in &t {
        let m = min_jerk(tk / T);
        let q1 = Quat::from_rotation_vector(&Vector3::new(0.1, 0.2 * m, 0.0));
        a1.push(ArmPose { p: Vector3::new(0.5, -0.2, 0.3 + 0.1 * m), q: q1 });
        a2.push(ArmPose {
            p: Vector3::new(0.5, 0.2, 0.3 + 0.1 * m),
            q: q1 * Quat::from_rotation_vector(&Vector3::new(0.0, 0.0, (170.0 + 20.0 * m).to_radians())),
        });
    }
    let e = BimanualDmp::learn(&t, &a1, &a2, SsConfig::default(), Quat::IDENTITY).unwrap_err().to_string();
    assert!(e.contains("180°") && e.contains("offset"), "{e}");
    // A constant offset of −90° about z keeps the relative angle at 80°…100°.
    let off = Quat::from_rotation_vector(&Vector3::new(0.0, 0.0, -PI / 2.0));
    let (mut dmp, rep) = BimanualDmp::learn(&t, &a1, &a2, SsConfig::default(), off).unwrap();
    assert!(!rep.near_pi && rep.max_relative_angle < 1.8);
    dmp.reset();
    let mut worst = 0.0f64;
    for k in 0..1000 {
        worst = worst.max(rotation_vector_between(&dmp.arms()[1].pose.q, &a2[k].q).norm());
        dmp.step(2e-3, Speed::NOMINAL);
    }
    eprintln!("through-180° demonstration with a tool offset: arm-2 orientation error {worst:.1e} rad");
    assert!(worst < 1e-4);
}

/// The arms after every step of `n` steps of `h` with the sampled speed input `u(t)` (held over each
/// step) through the §D.1 filter of time constant `t_c`; index 0 is the start.
fn run_sampled(dmp: &mut BimanualDmp, n: usize, h: f64, t_c: f64, u: impl Fn(f64) -> f64) -> Vec<[ArmReference; 2]> {
    dmp.reset();
    let mut input = SpeedInput::new(u(0.0));
    let mut rec = vec![*dmp.arms()];
    for k in 0..n {
        dmp.step_input(h, u(k as f64 * h), t_c, &mut input);
        rec.push(*dmp.arms());
    }
    rec
}

/// Largest |streamed acceleration − central difference of the streamed velocity| over steps `range`
/// (both arms, linear [m/s²] and angular [rad/s²], the larger), and the largest |acceleration|.
fn fd_mismatch(rec: &[[ArmReference; 2]], h: f64, range: std::ops::Range<usize>) -> (f64, f64) {
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for k in range {
        for arm in 0..2 {
            let (p, c, n) = (&rec[k - 1][arm], &rec[k][arm], &rec[k + 1][arm]);
            let fd_l = (n.velocity.linear - p.velocity.linear) / (2.0 * h);
            let fd_a = (n.velocity.angular - p.velocity.angular) / (2.0 * h);
            worst = worst.max((c.acceleration.linear - fd_l).norm()).max((c.acceleration.angular - fd_a).norm());
            peak = peak.max(c.acceleration.linear.norm()).max(c.acceleration.angular.norm());
        }
    }
    (worst, peak)
}

/// §D.1: a ramp of the sampled input ν (1 → −0.5 over 0.5 s, through the reversal) appears as ν̇ in the
/// streamed accelerations: they are the time derivative of the streamed velocities (up to the kink of
/// ν̇_ext, |Δu|/T = 3 h/T per step, at each step boundary: O(h)); without the filter (t_c = 0, ν held,
/// no ν̇) they are not. A jump of ν (1 → −1) gives an acceleration bounded by |Δν|/T times the largest
/// nominal speed, and a continuous velocity.
#[test]
fn the_sampled_speed_input_is_in_the_streamed_acceleration() {
    let (t, a1, a2) = bimanual_demo();
    let (mut dmp, _) = BimanualDmp::learn(&t, &a1, &a2, SsConfig::default(), Quat::IDENTITY).unwrap();
    let ramp = |s: f64| {
        if s < 0.8 {
            1.0
        } else if s < 1.3 {
            1.0 - 3.0 * (s - 0.8)
        } else {
            -0.5
        }
    };
    let ramp_mismatch = |dmp: &mut BimanualDmp, h: f64, t_c: f64| {
        let rec = run_sampled(dmp, (1.6 / h).round() as usize, h, t_c, ramp);
        let (worst, peak) = fd_mismatch(&rec, h, (0.7 / h) as usize..(1.5 / h) as usize);
        eprintln!("ramp, h = {h:e} s, T = {t_c} s: |a − d/dt v| ≤ {worst:.3e} (peak |a| {peak:.3e})");
        worst
    };
    // Measured 0.137 at 1 ms, 0.0141 at 0.1 ms (O(h)); held ν without ν̇: 2.84.
    assert!(ramp_mismatch(&mut dmp, 1e-3, 0.01) < 0.2);
    assert!(ramp_mismatch(&mut dmp, 1e-4, 0.01) < 0.02);
    assert!(ramp_mismatch(&mut dmp, 1e-3, 0.0) > 2.0);

    let nominal = run_sampled(&mut dmp, 2000, 1e-3, 0.01, |_| 1.0);
    let (_, nominal_peak) = fd_mismatch(&nominal, 1e-3, 1..2000);
    let speed = |a: &ArmReference| a.velocity.linear.norm().max(a.velocity.angular.norm());
    let v_max = nominal.iter().flatten().map(speed).fold(0.0, f64::max);
    let mut jump = |t_c: f64| {
        let rec = run_sampled(&mut dmp, 1500, 1e-3, t_c, |s| if s < 1.0 { 1.0 } else { -1.0 });
        let (_, peak) = fd_mismatch(&rec, 1e-3, 990..1100);
        let mut dv = 0.0f64;
        for w in rec.windows(2) {
            for a in 0..2 {
                dv = dv.max((w[1][a].velocity.linear - w[0][a].velocity.linear).norm());
            }
        }
        eprintln!(
            "jump, T = {t_c} s: peak |a| {peak:.3e} (nominal {nominal_peak:.3e}), largest velocity step {dv:.3e}"
        );
        (peak, dv)
    };
    // Measured: peak 146 (bound 2/T · v_max + nominal peak = 197 + 3.4), velocity step 0.051 m/s per
    // 1 ms; held ν: a velocity step of 0.536 m/s (and no acceleration at all).
    let (peak, dv) = jump(0.01);
    assert!(peak <= 2.0 / 0.01 * v_max + nominal_peak, "{peak} vs {v_max}");
    assert!(dv < 0.06, "{dv}");
    assert!(jump(0.0).1 > 0.5);
}
