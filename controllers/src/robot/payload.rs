//! A rigid payload (tool, gripped part) merged into the last link of an arm, so that the nominal
//! model's G(q), M(q) and C(q, q̇)q̇ (docs/methods.md §I.4) include it. Used when a controller knows what
//! it carries (a peg, a tube, a bottle of known mass) but the force/torque sensor, mounted between
//! the flange and the tool, does not see the tool's own weight and inertia.
//!
//! Merge (rigid bodies on one link, parallel-axis theorem): with the link (m_l, c_l, I_l) and the
//! payload (m_p, c_p, I_p) in DH frame N, `m = m_l + m_p`, `c = (m_l c_l + m_p c_p)/m`,
//! `I = Σ_b I_b + m_b (‖d_b‖² 𝟙 − d_b d_bᵀ)` with `d_b = c_b − c`.

use super::{Arm, Frame, RobotError};
use nalgebra::{Matrix3, Vector3};

/// A payload given in the tool (flange) frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Payload {
    /// [kg] ≥ 0.
    pub mass: f64,
    /// Centre of mass in the tool frame [m].
    pub com: [f64; 3],
    /// Principal moments about the centre of mass along the tool-frame axes [kg m²] ≥ 0 (a point
    /// mass: zeros).
    pub inertia: [f64; 3],
}

impl Payload {
    pub const NONE: Payload = Payload { mass: 0.0, com: [0.0; 3], inertia: [0.0; 3] };

    pub fn check(&self) -> Result<(), RobotError> {
        if !(self.mass >= 0.0 && self.mass.is_finite()) {
            return Err(RobotError::PayloadMass { mass: self.mass });
        }
        if let Some(c) = self.com.iter().find(|c| !c.is_finite()) {
            return Err(RobotError::PayloadCom { com: self.com, value: *c });
        }
        if let Some(i) = self.inertia.iter().find(|i| !(**i >= 0.0 && i.is_finite())) {
            return Err(RobotError::PayloadInertia { inertia: self.inertia, value: *i });
        }
        let [a, b, c] = self.inertia;
        if a > b + c + 1e-12 || b > a + c + 1e-12 || c > a + b + 1e-12 {
            return Err(RobotError::PayloadTriangle { inertia: self.inertia });
        }
        Ok(())
    }
}

impl<const N: usize> Arm<N> {
    /// This arm with `p` merged into link N (module doc). A zero mass returns the arm unchanged.
    pub fn with_payload(&self, p: &Payload) -> Result<Arm<N>, RobotError> {
        p.check()?;
        let mut arm = self.clone();
        if p.mass == 0.0 {
            return Ok(arm);
        }
        let tool: &Frame = &self.tool;
        let c_p = tool.r * Vector3::from(p.com) + tool.p;
        let i_p = tool.r * Matrix3::from_diagonal(&Vector3::from(p.inertia)) * tool.r.transpose();
        let l = &mut arm.links[N - 1];
        let m = l.mass + p.mass;
        let c = (l.com * l.mass + c_p * p.mass) / m;
        let shift = |d: Vector3<f64>, mass: f64| (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * mass;
        l.inertia = l.inertia + shift(l.com - c, l.mass) + i_p + shift(c_p - c, p.mass);
        l.mass = m;
        l.com = c;
        Ok(arm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LWR4: &str = include_str!("../../../robots/lwr4.json");

    /// The gravity torque a payload adds equals the Jacobian transpose of its weight at its centre of
    /// mass (an independent route: G = Σ J_v(c_b)ᵀ m_b (−g)); its inertia adds J_vᵀ m J_v + J_ωᵀ I J_ω to M.
    #[test]
    fn payload_adds_its_weight_and_inertia_through_the_jacobians() {
        let arm: Arm<7> = Arm::from_json(LWR4, "lwr4").unwrap();
        let p = Payload { mass: 0.7, com: [0.01, -0.02, 0.06], inertia: [2e-3, 3e-3, 1.5e-3] };
        let loaded = arm.with_payload(&p).unwrap();
        for k in 0..20 {
            let q: [f64; 7] = std::array::from_fn(|i| 0.3 * ((k * 7 + i) as f64 * 0.77).sin());
            let frames = arm.frames(&q);
            let flange = frames.links[6].compose(&arm.tool);
            let c = flange.apply(&Vector3::from(p.com));
            let jac = arm.jacobian_of_point(&frames, 7, &c);
            let jv = jac.fixed_rows::<3>(0);
            let jw = jac.fixed_rows::<3>(3);
            let dg = jv.transpose() * (-arm.gravity * p.mass);
            let (g0, g1) = (arm.gravity_torque(&q), loaded.gravity_torque(&q));
            for i in 0..7 {
                assert!((g1[i] - g0[i] - dg[i]).abs() < 1e-10, "G joint {i}: {} vs {}", g1[i] - g0[i], dg[i]);
            }
            let i_world = flange.r * Matrix3::from_diagonal(&Vector3::from(p.inertia)) * flange.r.transpose();
            let dm = jv.transpose() * jv * p.mass + jw.transpose() * i_world * jw;
            let err = (loaded.mass_matrix(&q) - arm.mass_matrix(&q) - dm).abs().max();
            assert!(err < 1e-10, "M: {err}");
        }
        let e = arm.with_payload(&Payload { mass: -1.0, ..Payload::NONE }).unwrap_err();
        assert!(matches!(e, RobotError::PayloadMass { mass: -1.0 }), "{e}");
        let e = arm.with_payload(&Payload { mass: 1.0, com: [0.0; 3], inertia: [1.0, 0.1, 0.1] }).unwrap_err();
        assert!(matches!(e, RobotError::PayloadTriangle { inertia: [1.0, 0.1, 0.1] }), "{e}");
    }
}
