//! [`BimanualImpedance`]: the §E.4 estimator, the §E.4 phase profile, the §E.5 adaptation and the
//! §E.6 law in one allocation-free `step`, with the inputs and outputs an FMU adapter maps onto
//! variables.

use super::adaptation::AdaptationParams;
use super::error::BimanualError;
use super::impedance_law::{ImpedanceLaw, LawInput, LawOutput, LawParams, Nominal};
use super::jacobians::PairKinematics;
use super::profile::StiffnessProfile;
use super::stiffness_estimation::{EstimatorParams, StiffnessEstimator};
use super::task_switch::TaskSwitch;
use super::wrench_filter::WrenchFilter;
use crate::math::quaternion::Quat;
use crate::robot::Rig;
use serde::{Deserialize, Serialize};

/// Every parameter of the controller.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BimanualImpedanceParams {
    /// §E.5: κ, K_min, apparent mass, ξ.
    pub adaptation: AdaptationParams,
    /// §E.6: λ, K_n, g_f (K_f = g_f M_d⁻¹), k₀ (the apparent mass is taken from `adaptation`).
    pub lambda: f64,
    pub k_n: f64,
    pub force_gain: f64,
    pub joint_limit_gain: f64,
    /// §E.4: forgetting factor, contact/release thresholds, ridges.
    pub estimator: EstimatorParams,
    /// Time constant τ [s] of the estimator's wrench pre-filter (wrench_filter.rs; 0 = raw wrench).
    pub estimator_filter: f64,
    /// Blend time T [s] of the absolute reference re-anchored at a change of W_a (task_switch.rs; 0 = off).
    pub wa_blend_time: f64,
    /// Arm 2's constant tool offset in §E.1 (identity by default).
    pub tool_offset: Quat,
}

impl Default for BimanualImpedanceParams {
    /// Seed 004's κ = 1000 N/m and K_min = 100 N/m; the rotational and the other choices are stated at
    /// [`AdaptationParams::default`], [`LawParams::default`] and [`EstimatorParams::default`]. Estimator
    /// pre-filter 10 ms and W_a blend 0.5 s: what the peg-in-hole study needed (FINDINGS[3], [4] there).
    fn default() -> Self {
        let l = LawParams::default();
        Self {
            adaptation: AdaptationParams::default(),
            lambda: l.lambda,
            k_n: l.k_n,
            force_gain: l.force_gain,
            joint_limit_gain: l.joint_limit_gain,
            estimator: EstimatorParams::default(),
            estimator_filter: 0.010,
            wa_blend_time: 0.5,
            tool_offset: Quat::IDENTITY,
        }
    }
}

impl BimanualImpedanceParams {
    pub fn law(&self) -> LawParams {
        LawParams {
            lambda: self.lambda,
            k_n: self.k_n,
            force_gain: self.force_gain,
            joint_limit_gain: self.joint_limit_gain,
            mass: self.adaptation.mass,
        }
    }
    pub fn check(&self) -> Result<(), BimanualError> {
        self.adaptation.check()?;
        self.law().check()?;
        for (name, value) in [("estimator_filter", self.estimator_filter), ("wa_blend_time", self.wa_blend_time)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(BimanualError::Param { name, value, rule: "≥ 0" });
            }
        }
        self.estimator.check()
    }
}

/// Per-step inputs (base frame; wrenches `[f; m]` applied to the tools by the environment).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInput {
    pub q: [f64; 14],
    pub qd: [f64; 14],
    pub wrench: [[f64; 6]; 2],
    pub nominal: Nominal,
    /// F_{e,d} = [F_a; M_a; F_r; M_r], applied to the robot (the reading wanted at equilibrium).
    pub desired_wrench: [f64; 12],
    pub w_a: [f64; 6],
    /// Phase x ∈ (0, 1] of the nominal motion (used only with `adapt`).
    pub phase: f64,
    /// §E.5 stiffness adaptation from the loaded profile; otherwise K = κ.
    pub adapt: bool,
    /// §E.4: update the online estimator this step (false: it holds, e.g. outside the refinement pass).
    pub estimate: bool,
    /// The step h [s] (> 0) this output is held over: the wrench pre-filter and the W_a blend.
    pub dt: f64,
}

#[derive(Clone, Copy, Debug)]
pub struct StepOutput {
    pub law: LawOutput,
    /// K and D in use.
    pub k: [f64; 12],
    pub d: [f64; 12],
    /// The online §E.4 estimates (to record during refinement) and the contact flags [abs, rel].
    pub sigma: [f64; 12],
    pub contact: [bool; 2],
    /// The nominal the law used (the absolute part re-anchored while a W_a blend runs).
    pub nominal: Nominal,
}

#[derive(Clone, Debug)]
pub struct BimanualImpedance {
    law: ImpedanceLaw,
    params: BimanualImpedanceParams,
    estimator: StiffnessEstimator,
    profile: Option<StiffnessProfile>,
    filter: WrenchFilter,
    switch: TaskSwitch,
}

impl BimanualImpedance {
    pub fn new(rig: Rig, params: BimanualImpedanceParams) -> Result<Self, BimanualError> {
        params.check()?;
        Ok(Self {
            law: ImpedanceLaw::new(rig, params.law(), params.tool_offset)?,
            params,
            estimator: StiffnessEstimator::new(params.estimator)?,
            profile: None,
            filter: WrenchFilter::default(),
            switch: TaskSwitch::default(),
        })
    }
    pub fn params(&self) -> &BimanualImpedanceParams {
        &self.params
    }
    pub fn law(&self) -> &ImpedanceLaw {
        &self.law
    }
    /// Loads (validated) or removes the §E.4 profile used by `adapt`.
    pub fn set_profile(&mut self, profile: Option<StiffnessProfile>) -> Result<(), BimanualError> {
        if let Some(p) = &profile {
            p.check()?;
        }
        self.profile = profile;
        Ok(())
    }
    pub fn profile(&self) -> Option<&StiffnessProfile> {
        self.profile.as_ref()
    }
    /// The estimator (Copy + serde: FMU state) and its restore.
    pub fn estimator(&self) -> &StiffnessEstimator {
        &self.estimator
    }
    pub fn set_estimator(&mut self, e: StiffnessEstimator) -> Result<(), BimanualError> {
        e.params().check()?;
        self.estimator = e;
        Ok(())
    }
    /// The wrench pre-filter and W_a switch states (Copy + serde: FMU state) and their restore.
    pub fn filters(&self) -> (WrenchFilter, TaskSwitch) {
        (self.filter, self.switch)
    }
    pub fn set_filters(&mut self, filter: WrenchFilter, switch: TaskSwitch) -> Result<(), BimanualError> {
        if !filter.is_finite() || !switch.is_finite() {
            return Err(BimanualError::Param { name: "saved filter state", value: f64::NAN, rule: "finite" });
        }
        (self.filter, self.switch) = (filter, switch);
        Ok(())
    }
    pub fn reset(&mut self) {
        self.estimator.reset();
        self.filter = WrenchFilter::default();
        self.switch = TaskSwitch::default();
    }

    /// The K, D of this step: §E.5 from Σ(x) of the profile, or K = κ.
    pub fn gains(&self, adapt: bool, phase: f64) -> Result<([f64; 12], [f64; 12]), BimanualError> {
        let a = &self.params.adaptation;
        if !adapt {
            return Ok(a.nominal());
        }
        let Some(p) = &self.profile else {
            return Err(BimanualError::NoProfile);
        };
        if !(phase > 0.0 && phase <= 1.0) {
            return Err(BimanualError::Phase { phase });
        }
        let k = a.stiffness(&p.sigma_at(phase))?;
        Ok((k, a.damping(&k)))
    }

    /// One control step (allocation-free). The states (estimator, pre-filter, W_a switch) advance only
    /// when the law succeeded.
    pub fn step(&mut self, u: &StepInput) -> Result<StepOutput, BimanualError> {
        if !(u.dt > 0.0 && u.dt.is_finite()) {
            return Err(BimanualError::Param { name: "step size h", value: u.dt, rule: "> 0" });
        }
        let (k, d) = self.gains(u.adapt, u.phase)?;
        let mut switch = self.switch;
        let law_ref = &self.law;
        let nominal = switch.reference(
            &u.nominal,
            &u.w_a,
            || PairKinematics::new(law_ref.rig(), &u.q, &u.qd, &law_ref.offset()).geometry.coords,
            self.params.wa_blend_time,
            u.dt,
        );
        let law = self.law.compute(&LawInput {
            q: u.q,
            qd: u.qd,
            wrench: u.wrench,
            nominal,
            desired_wrench: u.desired_wrench,
            w_a: u.w_a,
            k,
            d,
        })?;
        self.switch = switch;
        let f = self.filter.apply(&law.wrench, self.params.estimator_filter, u.dt);
        let sigma = if u.estimate { *self.estimator.update(&law.geometry, &f) } else { *self.estimator.sigma() };
        Ok(StepOutput { law, k, d, sigma, contact: self.estimator.contact(), nominal })
    }
}
