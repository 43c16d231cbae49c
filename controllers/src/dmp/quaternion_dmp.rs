//! Cartesian quaternion DMP (Ude et al. 2014; docs/methods.md §C.1), ω in the base frame, η = τ ω:
//! `τ η̇ = ν [α_z(β_z · 2 log(g * q̄) − η) + s_o f(x)]`, `τ q̇ = ν · ½ η * q`, s_o = 1 **[choice]**.
//! The right-hand side of the shared [`OrientationDmp`] (orientation.rs: state, RKMK4 step).

use super::basis::{RbfBasis, RbfFit, RbfForcing};
use super::canonical::DmpParams;
use super::forcing::{Forcing, ForcingData};
use super::orientation::{
    gradient3, phases, prepare, OrientationDemonstration, OrientationDmp, OrientationRhs, OrientationState,
};
use crate::dmp::error::DmpError;
use crate::math::quaternion::{dexp_inv, rotation_vector_between, Quat};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Start, goal and parameters of a quaternion DMP (serde; part of a model file).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuaternionSpec {
    pub params: DmpParams,
    pub start: Quat,
    pub goal: Quat,
}

/// Forcing targets of a quaternion DMP from one demonstration (docs/methods.md §C.1):
/// `η = τ ω_demo`, `f_target = τ η̇ − α_z(β_z 2 log(g * q̄) − η)` (s_o = 1), τ = duration, g = last sample.
pub fn forcing_targets(
    demo: &OrientationDemonstration,
    params: DmpParams,
) -> Result<(QuaternionSpec, ForcingData), DmpError> {
    let p = prepare(demo)?;
    let params = DmpParams { tau: p.tau, ..params };
    params.check()?;
    let tau = p.tau;
    let (start, goal) = (p.q[0], p.q[p.q.len() - 1]);
    let eta: Vec<Vector3<f64>> = p.omega.iter().map(|w| w * tau).collect();
    let eta_dot = gradient3(demo.t, &eta);
    let f: Vec<Vector3<f64>> = (0..eta.len())
        .map(|k| eta_dot[k] * tau - (rotation_vector_between(&goal, &p.q[k]) * params.beta_z - eta[k]) * params.alpha_z)
        .collect();
    let data = ForcingData {
        phase: phases(demo.t, params.alpha_x, tau),
        target: (0..3).map(|i| f.iter().map(|v| v[i]).collect()).collect(),
    };
    data.check()?;
    Ok((QuaternionSpec { params, start, goal }, data))
}

/// Learns a quaternion DMP with an RBF forcing term (docs/methods.md §C.1, §A.3–A.4).
pub fn learn_rbf(
    demo: &OrientationDemonstration,
    params: DmpParams,
    n_basis: usize,
    overlap: f64,
    fit: RbfFit,
) -> Result<QuaternionDmp<RbfForcing>, DmpError> {
    let (spec, data) = forcing_targets(demo, params)?;
    let forcing = RbfForcing::fit(RbfBasis::new(n_basis, spec.params.alpha_x, overlap)?, &data, fit)?;
    QuaternionDmp::new(spec, Box::new(forcing))
}

/// The right-hand side of §C.1.
#[derive(Clone, Copy, Debug)]
pub struct QuaternionRhs {
    spec: QuaternionSpec,
}

/// The Cartesian quaternion DMP of docs/methods.md §C.1 (any [`Forcing`] with 3 dimensions).
pub type QuaternionDmp<F = dyn Forcing> = OrientationDmp<QuaternionRhs, F>;

impl OrientationRhs for QuaternionRhs {
    fn params(&self) -> &DmpParams {
        &self.spec.params
    }
    /// (φ̇, η̇) of §C.1 at `q = Exp(φ) * q_n`.
    #[inline]
    fn rhs(
        &self,
        st: &OrientationState,
        qn: &Quat,
        phi: &Vector3<f64>,
        eta: &Vector3<f64>,
        nu: f64,
        tau: f64,
        f: &[f64; 3],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let p = &self.spec.params;
        let q = Quat::from_rotation_vector(phi) * *qn;
        let e = rotation_vector_between(&st.goal, &q);
        let eta_dot = ((e * p.beta_z - eta) * p.alpha_z + Vector3::from(*f)) * (nu / tau);
        (dexp_inv(phi, &(eta * (nu / tau))), eta_dot)
    }
    fn outputs(&self, st: &mut OrientationState, f1: &[f64; 3], nu: f64, nu_dot: f64, tau: f64) {
        // ω = ν η/τ, ω̇ = ν² [α_z(β_z e − η) + f]/τ² + ν̇ η/τ (docs/methods.md §D.1 applied to §C.1).
        let p = &self.spec.params;
        let eta = Vector3::from(st.eta);
        let e = rotation_vector_between(&st.goal, &st.q);
        let acc = (e * p.beta_z - eta) * p.alpha_z + Vector3::from(*f1);
        st.omega = (eta * (nu / tau)).into();
        st.omega_dot = (acc * (nu * nu / (tau * tau)) + eta * (nu_dot / tau)).into();
    }
    /// ω = ν η/τ (§C.1): the twin running the other way continues with `η → −η` (§D.1).
    fn reversed_eta(&self, _own: &OrientationState, src: &OrientationState) -> Vector3<f64> {
        -Vector3::from(src.eta)
    }
}

impl<F: ?Sized + Forcing> OrientationDmp<QuaternionRhs, F> {
    pub fn new(spec: QuaternionSpec, forcing: Box<F>) -> Result<Self, DmpError> {
        Self::with_rhs("quaternion DMP", QuaternionRhs { spec }, spec.start, spec.goal, forcing)
    }
    pub fn spec(&self) -> &QuaternionSpec {
        &self.rhs.spec
    }
}
