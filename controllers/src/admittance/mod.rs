//! Variable admittance + adaptive RBF-NN finite-time controller of seed 002 (docs/methods.md §F):
//!
//! ```text
//! DMP (y_d, z_d, K) ─▶ Admittance §F.1 ─(y_r, z_r)─▶ JointCommand §F.2 ─(q_r, q̇_r)─▶ Ftc §F.4–F.8 ─▶ τ
//!                         ▲ wrench on the tool                                  ▲ q, q̇, wrench
//! ```
//! * [`admittance`]: variable admittance, velocity-error form, exact/implicit integration.
//! * [`joint_command`]: closed-loop differential IK on `robot::diff_ik::DiffIk` (QP by default).
//! * [`funnel`]: prescribed-performance funnel and log-barrier terms, with the clamp at (1 − ε)ρ.
//! * [`rbf`]: RBF network, online node placement along the reference, eq. 47 adaptation.
//! * [`ftc`]: the finite-time control law with torque saturation and typed input errors.
//! * [`anti_windup`]: the funnel widening driven by the saturation excess (§F.11).
//! * [`wrench_filter`]: critically damped second-order low-pass of the measured wrench (sensor noise would otherwise
//!   pass straight into the admittance's velocity command).
//! * [`AdmittanceFtc`] (this file): the three stages in one allocation-free `step`, and the flat
//!   f64 state export (`state_len`/`save`/`load`) for FMU-state round trips.
//!
//! Generic over the joint count N (7 by default: the WAM and the LWR-4; 6 for the UR family);
//! all buffers are allocated at construction.

// admittance::admittance: the model file is named after the model, as the module is.
#[allow(clippy::module_inception)]
pub mod admittance;
pub mod anti_windup;
pub mod error;
pub mod ftc;
pub mod funnel;
pub mod joint_command;
pub mod rbf;
pub mod state;
pub mod wrench_filter;

pub use admittance::{Admittance, AdmittanceParams, CartesianTarget, CommandPose};
pub use anti_windup::AntiWindupParams;
pub use error::ConfigError;
pub use ftc::{AlphaDot, Ftc, FtcCounters, FtcOutput, FtcParams};
pub use funnel::FunnelParams;
pub use joint_command::{IkMode, JointCommand, JointCommandParams, JointRef};
pub use rbf::{RbfNet, RbfParams};
pub use state::StateError;
pub use wrench_filter::WrenchFilter;

use crate::math::quaternion::Quat;
use crate::robot::diff_ik::{DiffIkError, DiffIkSettings};
use crate::robot::Arm;
use ftc::{check_bound, check_finite};
use state::{Reader, Writer};

/// Why a step was refused. In every case the controller's state is unchanged (except the
/// `rejected_inputs` counter) and no torque is produced: the caller holds its previous output or
/// uses [`Ftc::hold_torque`] / [`AdmittanceFtc::hold_torque`].
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// An input holds NaN or ±Inf.
    #[error("admittance/FTC: input `{what}` is not finite")]
    NonFinite { what: &'static str },
    /// An input is finite but outside its plausibility bound (ftc.rs notes).
    #[error("admittance/FTC: input `{what}` is out of its plausible range")]
    OutOfRange { what: &'static str },
    /// The reference quaternion's norm is not within 1e-3 of 1.
    #[error("admittance/FTC: reference quaternion is not unit")]
    BadQuaternion,
    /// The differential IK failed (not observed with validated inputs).
    #[error("admittance/FTC: {0}")]
    Ik(DiffIkError),
    /// The law produced a non-finite number (not reachable with validated inputs).
    #[error("admittance/FTC: the control law produced a non-finite value")]
    Numerical,
}

/// All parameters of [`AdmittanceFtc`] (the FMU maps its tunable parameters onto these).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdmittanceFtcParams<const N: usize = 7> {
    /// Control period [s] (the FMU's communication step).
    pub dt: f64,
    /// Rest posture of the IK's null-space task.
    pub rest: [f64; N],
    pub admittance: AdmittanceParams,
    pub joint_command: JointCommandParams,
    pub ftc: FtcParams<N>,
    /// Upper bound of the stiffness inputs [N/m, N m/rad]. Default 1e5.
    pub max_stiffness: f64,
    /// Time constant of the wrench low-pass [s] (wrench_filter.rs); 0 = none. Default 0.01.
    pub wrench_filter_tau: f64,
}

fn default_wrench_filter_tau() -> f64 {
    0.01
}

impl<const N: usize> AdmittanceFtcParams<N> {
    pub fn new(dt: f64, rest: [f64; N]) -> Self {
        AdmittanceFtcParams {
            dt,
            rest,
            admittance: AdmittanceParams::default(),
            joint_command: JointCommandParams::default(),
            ftc: FtcParams::default(),
            max_stiffness: 1e5,
            wrench_filter_tau: default_wrench_filter_tau(),
        }
    }
}

/// Inputs of one step, named as the FMU's variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianInput<const N: usize = 7> {
    pub p_ref: [f64; 3],
    pub v_ref: [f64; 3],
    /// Accepted for the FMU interface; not used by the first-order admittance (the deviation form
    /// of admittance.rs needs no desired acceleration, even with a virtual mass).
    pub a_ref: [f64; 3],
    pub quat_ref: [f64; 4],
    pub omega_ref: [f64; 3],
    /// As `a_ref`.
    pub omegadot_ref: [f64; 3],
    /// Stiffness x, y, z [N/m], rx, ry, rz [N m/rad].
    pub k_ref: [f64; 6],
    /// Wrench applied to the tool, base frame (§F sign convention).
    pub f_ext: [f64; 3],
    pub m_ext: [f64; 3],
    pub q: [f64; N],
    pub qd: [f64; N],
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdmittanceFtcOutput<const N: usize = 7> {
    /// Command pose of the admittance (y_r, ẏ_r, z_r, ω_r).
    pub pose: CommandPose,
    /// Joint command (q_r, q̇_r, q̈_r).
    pub joint: JointRef<N>,
    pub ftc: FtcOutput<N>,
}

impl<const N: usize> Default for AdmittanceFtcOutput<N> {
    fn default() -> Self {
        AdmittanceFtcOutput {
            pose: CommandPose { p: [0.0; 3], v: [0.0; 3], quat: Quat::IDENTITY.to_array(), omega: [0.0; 3] },
            joint: JointRef::default(),
            ftc: FtcOutput::default(),
        }
    }
}

pub struct AdmittanceFtc<const N: usize = 7> {
    params: AdmittanceFtcParams<N>,
    wrench_filter: WrenchFilter,
    adm: Admittance,
    jc: JointCommand<N>,
    ftc: Ftc<N>,
    out: AdmittanceFtcOutput<N>,
}

/// Header of the flat state: format tag, version, RBF capacity (a state only loads into a
/// controller of the same layout).
const STATE_TAG: f64 = 5_002_001.0;
const STATE_VERSION: f64 = 2.0;
const POSE_LEN: usize = 13;

impl<const N: usize> AdmittanceFtc<N> {
    /// The joint command outputs kept in the state: q_r, q̇_r, q̈_r.
    const JOINT_LEN: usize = 3 * N;

    /// `arm` is the nominal model (M₀, C₀, G₀, kinematics for the IK); the IK uses
    /// `DiffIkSettings::new(dt, rest)` (its documented defaults).
    pub fn new(arm: &Arm<N>, params: AdmittanceFtcParams<N>) -> Result<Self, ConfigError> {
        Self::with_ik_settings(arm, params, DiffIkSettings::new(params.dt, params.rest))
    }

    pub fn with_ik_settings(
        arm: &Arm<N>,
        params: AdmittanceFtcParams<N>,
        ik: DiffIkSettings<N>,
    ) -> Result<Self, ConfigError> {
        if ik.dt != params.dt {
            return Err(ConfigError::rule("admittance/FTC", "the IK's dt must equal the controller's dt"));
        }
        if !(params.max_stiffness.is_finite() && params.max_stiffness > 0.0) {
            return Err(ConfigError::rule("admittance/FTC", "max_stiffness must be > 0 and finite"));
        }
        Ok(AdmittanceFtc {
            params,
            wrench_filter: WrenchFilter::new(params.wrench_filter_tau, params.dt)?,
            adm: Admittance::new(params.admittance)?,
            jc: JointCommand::new(arm, ik, params.joint_command)?,
            ftc: Ftc::new(arm, params.ftc, params.dt)?,
            out: AdmittanceFtcOutput::default(),
        })
    }

    pub fn params(&self) -> &AdmittanceFtcParams<N> {
        &self.params
    }
    /// The wrench the last step used (filtered, wrench_filter.rs).
    pub fn filtered_wrench(&self) -> &[f64; 6] {
        self.wrench_filter.value()
    }
    pub fn admittance(&self) -> &Admittance {
        &self.adm
    }
    pub fn joint_command(&self) -> &JointCommand<N> {
        &self.jc
    }
    pub fn ftc(&self) -> &Ftc<N> {
        &self.ftc
    }
    #[cfg(test)]
    pub(crate) fn ftc_mut(&mut self) -> &mut Ftc<N> {
        &mut self.ftc
    }
    pub fn output(&self) -> &AdmittanceFtcOutput<N> {
        &self.out
    }
    pub fn hold_torque(&self, q: &[f64; N]) -> [f64; N] {
        self.ftc.hold_torque(q)
    }
    pub fn reset(&mut self) {
        self.wrench_filter.reset();
        self.adm.reset();
        self.jc.reset();
        self.ftc.reset();
        self.out = AdmittanceFtcOutput::default();
    }

    fn validate(&self, t: f64, x: &CartesianInput<N>) -> Result<(), StepError> {
        check_finite(&[t], "t")?;
        for (v, what) in [
            (&x.p_ref, "p_ref"),
            (&x.v_ref, "v_ref"),
            (&x.a_ref, "a_ref"),
            (&x.omega_ref, "omega_ref"),
            (&x.omegadot_ref, "omegadot_ref"),
            (&x.f_ext, "f_ext"),
            (&x.m_ext, "m_ext"),
        ] {
            check_finite(v, what)?;
        }
        check_finite(&x.quat_ref, "quat_ref")?;
        check_finite(&x.k_ref, "K_ref")?;
        check_finite(&x.q, "q")?;
        check_finite(&x.qd, "qd")?;
        // Positions within 1 km, speeds within 100 m/s or rad/s: anything else is garbage.
        check_bound(&x.p_ref, 1e3, "p_ref")?;
        check_bound(&x.v_ref, 1e2, "v_ref")?;
        check_bound(&x.omega_ref, 1e2, "omega_ref")?;
        let mw = self.params.ftc.max_wrench;
        check_bound(&x.f_ext, mw, "f_ext")?;
        check_bound(&x.m_ext, mw, "m_ext")?;
        if !x.k_ref.iter().all(|&k| (0.0..=self.params.max_stiffness).contains(&k)) {
            return Err(StepError::OutOfRange { what: "K_ref" });
        }
        if !((Quat::from_array(x.quat_ref).norm() - 1.0).abs() <= 1e-3) {
            return Err(StepError::BadQuaternion);
        }
        check_bound(&x.q, self.params.ftc.max_abs_q, "q")?;
        check_bound(&x.qd, self.params.ftc.max_abs_qd, "qd")
    }

    /// One control period at time t: admittance → joint command → finite-time law. Allocation-free.
    /// On error no state changes (except `rejected_inputs`).
    pub fn step(&mut self, t: f64, x: &CartesianInput<N>) -> Result<&AdmittanceFtcOutput<N>, StepError> {
        if let Err(e) = self.validate(t, x) {
            self.ftc.note_rejected();
            return Err(e);
        }
        let n = Quat::from_array(x.quat_ref).norm();
        let quat =
            if (n - 1.0).abs() > 1e-12 { Quat::from_array(x.quat_ref).normalized().to_array() } else { x.quat_ref };
        let target = CartesianTarget { p: x.p_ref, v: x.v_ref, quat, omega: x.omega_ref };
        let measured = [x.f_ext[0], x.f_ext[1], x.f_ext[2], x.m_ext[0], x.m_ext[1], x.m_ext[2]];
        let (filter0, adm0, jc0) = (self.wrench_filter, self.adm, *self.jc.state());
        let wrench = self.wrench_filter.step(&measured);
        let pose = self.adm.step(&target, &x.k_ref, &wrench, self.params.dt);
        let joint = match self.jc.step(&x.q, &pose) {
            Ok(j) => j,
            Err(e) => {
                self.wrench_filter = filter0;
                self.adm = adm0;
                self.ftc.note_rejected();
                return Err(StepError::Ik(e));
            }
        };
        match self.ftc.step(t, &x.q, &x.qd, &joint, &wrench) {
            Ok(o) => {
                self.out = AdmittanceFtcOutput { pose, joint, ftc: *o };
                Ok(&self.out)
            }
            Err(e) => {
                self.wrench_filter = filter0;
                self.adm = adm0;
                self.jc.set_state(jc0);
                Err(e)
            }
        }
    }

    /// Length of the flat state (header, wrench filter, admittance, joint command, controller incl. network,
    /// last pose and joint outputs).
    pub fn state_len(&self) -> usize {
        3 + WrenchFilter::STATE_LEN
            + Admittance::STATE_LEN
            + JointCommand::<N>::STATE_LEN
            + self.ftc.state_len()
            + POSE_LEN
            + Self::JOINT_LEN
    }

    /// Writes the state into `buf` (length `state_len()`). No allocation.
    pub fn save(&self, buf: &mut [f64]) -> Result<(), StateError> {
        if buf.len() != self.state_len() {
            return Err(StateError::Length { expected: self.state_len(), got: buf.len() });
        }
        let mut w = Writer::new(buf);
        w.put(&[STATE_TAG, STATE_VERSION, self.params.ftc.rbf.capacity as f64])?;
        self.wrench_filter.save(&mut w)?;
        self.adm.save(&mut w)?;
        self.jc.save(&mut w)?;
        self.ftc.save(&mut w)?;
        let p = &self.out.pose;
        w.put(&p.p)?;
        w.put(&p.v)?;
        w.put(&p.quat)?;
        w.put(&p.omega)?;
        let j = &self.out.joint;
        w.put(&j.q)?;
        w.put(&j.qd)?;
        w.put(&j.qdd)?;
        debug_assert_eq!(w.pos(), self.state_len());
        Ok(())
    }

    /// Restores a state written by `save` of a controller with the same layout. All-or-nothing:
    /// on error the controller is unchanged. (Allocates a scratch copy of the network: FMU-state
    /// restore is not a per-step path.)
    pub fn load(&mut self, buf: &[f64]) -> Result<(), StateError> {
        if buf.len() != self.state_len() {
            return Err(StateError::Length { expected: self.state_len(), got: buf.len() });
        }
        if buf[0] != STATE_TAG || buf[1] != STATE_VERSION || buf[2] != self.params.ftc.rbf.capacity as f64 {
            return Err(StateError::Header);
        }
        let mut r = Reader::new(&buf[3..]);
        let mut filter = self.wrench_filter;
        filter.load(&mut r)?;
        let mut adm = self.adm;
        adm.load(&mut r)?;
        let jc0 = *self.jc.state();
        self.jc.load(&mut r)?;
        let mut out = AdmittanceFtcOutput::default();
        let res = (|| {
            // The controller's own load is all-or-nothing; the outputs are read first.
            let mut tail = Reader::new(
                &buf[3
                    + WrenchFilter::STATE_LEN
                    + Admittance::STATE_LEN
                    + JointCommand::<N>::STATE_LEN
                    + self.ftc.state_len()..],
            );
            tail.get(&mut out.pose.p)?;
            tail.get(&mut out.pose.v)?;
            tail.get(&mut out.pose.quat)?;
            tail.get(&mut out.pose.omega)?;
            tail.get(&mut out.joint.q)?;
            tail.get(&mut out.joint.qd)?;
            tail.get(&mut out.joint.qdd)?;
            self.ftc.load(&mut r)
        })();
        if let Err(e) = res {
            self.jc.set_state(jc0);
            return Err(e);
        }
        out.ftc = *self.ftc.output();
        self.wrench_filter = filter;
        self.adm = adm;
        self.out = out;
        Ok(())
    }
}

#[cfg(test)]
mod closed_loop;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_anti_windup;
