//! The closed loop of the admittance tests (docs/methods.md §F.10): the controller on nominal model
//! data drives a **perturbed** arm integrated with RK4 at 1 ms (torque held over the step), the true
//! dynamics `M q̈ + C q̇ + G = u + Jᵀw` (§F.3). Perturbation (stated exactly): every link's mass and
//! inertia ×1.2 (uniform density scaling, COMs unchanged), and a 1.5 kg payload (solid sphere,
//! r = 5 cm) at the flange origin merged into link 7 (parallel-axis theorem). Reference: the §F.10
//! circle (radius 5 cm, period 10 s, `p = p_c + 0.05 [sin ωt, cos ωt − 1, sin ωt]`) shifted so that
//! it starts at the tool pose of the arm's home configuration, constant orientation.
//!
//! Shared by `admittance/tests.rs` and the gain-tuning example `examples/admittance_sweep` (which
//! includes this file by path; `crate::` resolves to the library there through its imports).

use crate::admittance::{AdmittanceFtc, AdmittanceFtcParams, CartesianInput, FtcCounters};
use crate::math::quaternion::Quat;
use crate::robot::Arm;
use nalgebra::{Cholesky, SVector, Vector6};

pub const WAM: &str = include_str!("../../../robots/wam.json");
pub const LWR4: &str = include_str!("../../../robots/lwr4.json");
pub const DT: f64 = 1e-3;

pub fn home(name: &str) -> [f64; 7] {
    match name {
        "wam" => [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2],
        _ => [0.2, 0.6, -0.1, -1.4, 0.2, 0.8, 0.1],
    }
}

pub fn nominal(name: &str) -> Arm<7> {
    Arm::from_json(if name == "wam" { WAM } else { LWR4 }, name).unwrap()
}

/// The plant of the module notes, built by editing the description JSON.
pub fn perturbed(name: &str) -> Arm<7> {
    let mut v: serde_json::Value = serde_json::from_str(if name == "wam" { WAM } else { LWR4 }).unwrap();
    let joints = v["joints"].as_array_mut().unwrap();
    for j in joints.iter_mut() {
        let link = &mut j["link"];
        let m = link["mass"].as_f64().unwrap();
        link["mass"] = (1.2 * m).into();
        let inertia: Vec<f64> = link["inertia"].as_array().unwrap().iter().map(|x| 1.2 * x.as_f64().unwrap()).collect();
        link["inertia"] = inertia.into();
    }
    // payload at the flange (flange = DH frame 7, identity offset, on both arms)
    let link = &mut joints[6]["link"];
    let (m7, mp) = (link["mass"].as_f64().unwrap(), 1.5);
    let c7: Vec<f64> = link["com"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let i7: Vec<f64> = link["inertia"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let cp = [0.0; 3];
    let m = m7 + mp;
    let c: Vec<f64> = (0..3).map(|k| (m7 * c7[k] + mp * cp[k]) / m).collect();
    let ip = 0.4 * mp * 0.05 * 0.05;
    let shift = |d: [f64; 3], mass: f64| {
        let n2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        // [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] of mass·(|d|² 1 − d dᵀ)
        [
            mass * (n2 - d[0] * d[0]),
            mass * (n2 - d[1] * d[1]),
            mass * (n2 - d[2] * d[2]),
            -mass * d[0] * d[1],
            -mass * d[0] * d[2],
            -mass * d[1] * d[2],
        ]
    };
    let s7 = shift([c7[0] - c[0], c7[1] - c[1], c7[2] - c[2]], m7);
    let sp = shift([cp[0] - c[0], cp[1] - c[1], cp[2] - c[2]], mp);
    let inertia: Vec<f64> = (0..6).map(|k| i7[k] + s7[k] + sp[k] + if k < 3 { ip } else { 0.0 }).collect();
    link["mass"] = m.into();
    link["com"] = c.into();
    link["inertia"] = inertia.into();
    Arm::from_json(&v.to_string(), "perturbed").unwrap()
}

pub struct Plant {
    pub arm: Arm<7>,
    pub q: [f64; 7],
    pub qd: [f64; 7],
}

impl Plant {
    fn accel(&self, q: &[f64; 7], qd: &[f64; 7], u: &[f64; 7], w: &[f64; 6]) -> SVector<f64, 7> {
        let m = self.arm.mass_matrix(q);
        let h = self.arm.rnea(q, qd, &[0.0; 7], true);
        let jt_w = self.arm.tool_jacobian(q).transpose() * Vector6::from(*w);
        let rhs = SVector::<f64, 7>::from_fn(|i, _| u[i] + jt_w[i] - h[i]);
        Cholesky::new(m).unwrap().solve(&rhs)
    }
    /// RK4 over dt with u and w held.
    pub fn step(&mut self, u: &[f64; 7], w: &[f64; 6], dt: f64) {
        let add = |x: &[f64; 7], k: &SVector<f64, 7>, h: f64| -> [f64; 7] { std::array::from_fn(|i| x[i] + h * k[i]) };
        let (q, qd) = (self.q, self.qd);
        let v = |x: &[f64; 7]| SVector::<f64, 7>::from(*x);
        let k1q = v(&qd);
        let k1v = self.accel(&q, &qd, u, w);
        let (q2, qd2) = (add(&q, &k1q, dt / 2.0), add(&qd, &k1v, dt / 2.0));
        let k2q = v(&qd2);
        let k2v = self.accel(&q2, &qd2, u, w);
        let (q3, qd3) = (add(&q, &k2q, dt / 2.0), add(&qd, &k2v, dt / 2.0));
        let k3q = v(&qd3);
        let k3v = self.accel(&q3, &qd3, u, w);
        let (q4, qd4) = (add(&q, &k3q, dt), add(&qd, &k3v, dt));
        let k4q = v(&qd4);
        let k4v = self.accel(&q4, &qd4, u, w);
        let dq = (k1q + k2q * 2.0 + k3q * 2.0 + k4q) / 6.0;
        let dv = (k1v + k2v * 2.0 + k3v * 2.0 + k4v) / 6.0;
        self.q = add(&q, &dq, dt);
        self.qd = add(&qd, &dv, dt);
    }
}

/// The shifted §F.10 circle: (p, v) at t.
pub fn circle(pc: &[f64; 3], t: f64) -> ([f64; 3], [f64; 3]) {
    let w = 2.0 * std::f64::consts::PI / 10.0;
    let (s, c) = (w * t).sin_cos();
    ([pc[0] + 0.05 * s, pc[1] + 0.05 * (c - 1.0), pc[2] + 0.05 * s], [0.05 * w * c, -0.05 * w * s, 0.05 * w * c])
}

pub fn input(p: [f64; 3], v: [f64; 3], quat: [f64; 4], q: [f64; 7], qd: [f64; 7], f: [f64; 3]) -> CartesianInput {
    CartesianInput {
        p_ref: p,
        v_ref: v,
        a_ref: [0.0; 3],
        quat_ref: quat,
        omega_ref: [0.0; 3],
        omegadot_ref: [0.0; 3],
        k_ref: [500.0, 500.0, 500.0, 50.0, 50.0, 50.0],
        f_ext: f,
        m_ext: [0.0; 3],
        q,
        qd,
    }
}

#[derive(Debug, Default)]
pub struct Metrics {
    pub rmse_joint: [f64; 2],
    pub rmse_cart: [f64; 2],
    pub max_ratio: f64,
    pub max_tau: [f64; 7],
    pub max_tau_raw: f64,
    pub max_alpha_dot: f64,
    pub max_weight: f64,
    pub weight_end: f64,
    pub nodes: usize,
    pub counters: FtcCounters,
    pub max_weight_first_half: f64,
    pub joint_ratio: [f64; 7],
    pub joint_rms2: [f64; 7],
    /// Time of the step the controller refused (the plant ran away), if any.
    pub refused_at: Option<f64>,
}

/// The circle through the whole stack on the perturbed arm, `secs` seconds; `prepare` adjusts the
/// controller before the first step.
pub fn run_circle_with(
    name: &str,
    params: AdmittanceFtcParams,
    secs: f64,
    prepare: impl FnOnce(&mut AdmittanceFtc),
) -> Metrics {
    let nom = nominal(name);
    let mut ctl = AdmittanceFtc::new(&nom, params).unwrap();
    prepare(&mut ctl);
    let q0 = home(name);
    let pose = nom.tool_pose(&q0);
    let quat = Quat::from_rotation_matrix(&pose.r).to_array();
    let pc = [pose.p.x, pose.p.y, pose.p.z];
    let mut plant = Plant { arm: perturbed(name), q: q0, qd: [0.0; 7] };
    let n = (secs / DT).round() as usize;
    let mut m = Metrics::default();
    let (mut sj, mut sc, mut cnt) = ([0.0; 2], [0.0; 2], [0usize; 2]);
    for k in 0..n {
        let t = k as f64 * DT;
        let (p, v) = circle(&pc, t);
        let Ok(o) = ctl.step(t, &input(p, v, quat, plant.q, plant.qd, [0.0; 3])).copied() else {
            // The plant ran away (an input out of its plausible range): the run ends here.
            m.refused_at = Some(t);
            break;
        };
        let half = (2 * k) / n;
        let f = &o.ftc;
        for i in 0..7 {
            assert!(f.tau[i].is_finite() && f.tau[i].abs() <= nom.links[i].torque_limit);
            m.max_ratio = m.max_ratio.max(f.e1[i].abs() / f.rho[i]);
            m.joint_ratio[i] = m.joint_ratio[i].max(f.e1[i].abs() / f.rho[i]);
            if half == 1 {
                m.joint_rms2[i] += f.e1[i] * f.e1[i] / (n as f64 / 2.0);
            }
            m.max_tau[i] = m.max_tau[i].max(f.tau[i].abs());
            m.max_tau_raw = m.max_tau_raw.max(f.tau_unsaturated[i].abs());
            m.max_alpha_dot = m.max_alpha_dot.max(f.alpha_dot[i].abs());
            m.max_weight = m.max_weight.max(f.weight_norm[i]);
            if half == 0 {
                m.max_weight_first_half = m.max_weight;
            }
            sj[half] += f.e1[i] * f.e1[i];
        }
        let tp = plant.arm.tool_pose(&plant.q).p;
        sc[half] += (tp.x - p[0]).powi(2) + (tp.y - p[1]).powi(2) + (tp.z - p[2]).powi(2);
        cnt[half] += 1;
        plant.step(&f.tau, &[0.0; 6], DT);
    }
    for h in 0..2 {
        m.rmse_joint[h] = (sj[h] / (7.0 * cnt[h] as f64)).sqrt();
        m.rmse_cart[h] = (sc[h] / cnt[h] as f64).sqrt();
    }
    m.weight_end = ctl.output().ftc.weight_norm.iter().cloned().fold(0.0, f64::max);
    m.nodes = ctl.ftc().network().count();
    m.counters = *ctl.ftc().counters();
    m
}

pub fn report(label: &str, m: &Metrics) {
    eprintln!(
        "{label}: joint RMSE {:.3e}/{:.3e} rad, Cartesian RMSE {:.3e}/{:.3e} m (1st/2nd half), max|e|/ρ {:.3}, max|τ| {:?} N·m, max|τ_raw| {:.1}, max|α̇| {:.2}, max‖Ŵ‖ {:.2} (1st half {:.2}, end {:.2}), nodes {}, counters {:?}",
        m.rmse_joint[0],
        m.rmse_joint[1],
        m.rmse_cart[0],
        m.rmse_cart[1],
        m.max_ratio,
        m.max_tau.map(|x| (x * 100.0).round() / 100.0),
        m.max_tau_raw,
        m.max_alpha_dot,
        m.max_weight,
        m.max_weight_first_half,
        m.weight_end,
        m.nodes,
        m.counters
    );
    eprintln!(
        "    per joint: max|e|/ρ {:?}, 2nd-half RMS {:?}",
        m.joint_ratio.map(|x| (x * 1000.0).round() / 1000.0),
        m.joint_rms2.map(|x| (x.sqrt() * 1e5).round() / 1e5)
    );
}

pub fn params(name: &str, gamma_nn: f64, k_inf: f64) -> AdmittanceFtcParams {
    let mut p = AdmittanceFtcParams::new(DT, home(name));
    p.ftc.rbf.gain = [gamma_nn; 7];
    p.ftc.funnel.k_inf = k_inf;
    p
}
