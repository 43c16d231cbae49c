//! Riemannian-metric DMP on S³ (RM-DMP, seed 002 eq. 24–26; docs/methods.md §C.2) with parallel
//! transport, in the corrected form **[correction]**: the state is η = τ ż (ż = dz/dt in the
//! tangent space at z₀, half-angle coordinates of `Log_Σ(Λ) = log(Λ * Σ̄)`), so that no extra /τ appears:
//! ```text
//! τ η̇ = ν [ α_z(β_z Γ_{z→z₀}(Log_z(g)) − η) + S ⊙ f(x) ],   S = Log_{z₀}(g)  (elementwise, [choice])
//! ż_z = ν Γ_{z₀→z}(η) / τ,   z(t + δt) = Exp_z(ż_z δt) = exp(ż_z δt) * z
//! ```
//! with `Γ³_{Σ→Λ}(Ω) = R(exp(½ log(Λ * Σ̄))) Ω`. Components of S that are ~0 at learning time use
//! scaling 1 (recorded in the spec, reported by the learner). The right-hand side of the shared
//! [`OrientationDmp`] (orientation.rs: state, RKMK4 step).

use super::basis::{RbfBasis, RbfFit, RbfForcing};
use super::canonical::DmpParams;
use super::forcing::{Forcing, ForcingData};
use super::orientation::{
    gradient3, phases, prepare, OrientationDemonstration, OrientationDmp, OrientationRhs, OrientationState,
};
use crate::dmp::error::DmpError;
use crate::math::quaternion::{dexp, dexp_inv, Quat};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A component of `S = Log_{z₀}(g)` below this fraction of ‖S‖ (or ‖S‖ < 1e-9) uses scaling 1.
pub const RM_SCALING_MIN_RATIO: f64 = 0.01;

/// Forcing scaling of the RM-DMP.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum RmScaling {
    /// `Log_{z₀}(g) ⊙ f` (seed 002 eq. 25; docs/methods.md §C.2 **[choice]**).
    Elementwise,
    /// `f` unscaled (like s_o = 1 of §C.1).
    None,
}

/// Start, goal, parameters and scaling of an RM-DMP (serde; part of a model file).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RmSpec {
    pub params: DmpParams,
    pub scaling: RmScaling,
    /// Components that use scaling 1 because `Log_{z₀}(g)` was ~0 there when learning.
    pub unit_scaling: [bool; 3],
    pub start: Quat,
    pub goal: Quat,
}

/// `Log_Σ(Λ) = log(Λ * Σ̄)` with the w < 0 flip (half-angle; docs/methods.md §C.2 and conventions).
pub fn log_at(sigma: &Quat, lambda: &Quat) -> Vector3<f64> {
    (*lambda * sigma.conj()).shortest().log()
}

/// `m = exp(½ Log_{z₀}(z))`: `R(m)` is Γ_{z₀→z} and `R(m)ᵀ` is Γ_{z→z₀} (docs/methods.md §C.2).
fn transport_rotation(z0: &Quat, z: &Quat) -> (Quat, Vector3<f64>) {
    let r = log_at(z0, z);
    (Quat::exp(&(r * 0.5)), r)
}

fn scaling_vector(spec: &RmSpec, start: &Quat, goal: &Quat) -> Vector3<f64> {
    match spec.scaling {
        RmScaling::None => Vector3::repeat(1.0),
        RmScaling::Elementwise => {
            let s = log_at(start, goal);
            Vector3::from_fn(|i, _| if spec.unit_scaling[i] { 1.0 } else { s[i] })
        }
    }
}

/// What learning an RM-DMP found besides the targets: which components fell back to scaling 1.
#[derive(Clone, Debug, PartialEq)]
pub struct RmLearned {
    pub spec: RmSpec,
    pub data: ForcingData,
    /// Human-readable notes (e.g. "component y of Log_{z0}(g) is ~0: scaling 1 used").
    pub notes: Vec<String>,
}

/// Forcing targets of an RM-DMP from one demonstration (docs/methods.md §C.2). The demonstrated
/// velocity at z_k, `ω_k/2` in half-angle coordinates (ω_k base frame, central differences), is
/// transported to z₀: `η_k = τ Γ_{z_k→z₀}(ω_k/2)`; η̇ by central differences in T_{z₀}; then
/// `f_target = (τ η̇ − α_z(β_z Γ_{z→z₀}(Log_z(g)) − η)) ⊘ S`.
pub fn forcing_targets(
    demo: &OrientationDemonstration,
    params: DmpParams,
    scaling: RmScaling,
) -> Result<RmLearned, DmpError> {
    let p = prepare(demo)?;
    let params = DmpParams { tau: p.tau, ..params };
    params.check()?;
    let tau = p.tau;
    let (start, goal) = (p.q[0], p.q[p.q.len() - 1]);
    let mut notes = Vec::new();
    let mut unit_scaling = [false; 3];
    if scaling == RmScaling::Elementwise {
        let s = log_at(&start, &goal);
        for i in 0..3 {
            if !(s[i].abs() >= RM_SCALING_MIN_RATIO * s.norm()) || !(s.norm() > 1e-9) {
                unit_scaling[i] = true;
                notes.push(format!(
                    "RM-DMP: component {} of Log_z0(g) is {:e} (~0 against |Log_z0(g)| = {:e}): scaling 1 used for it",
                    ["x", "y", "z"][i],
                    s[i],
                    s.norm()
                ));
            }
        }
    }
    let spec = RmSpec { params, scaling, unit_scaling, start, goal };
    let sv = scaling_vector(&spec, &start, &goal);
    let n = p.q.len();
    let mut eta = Vec::with_capacity(n);
    let mut attr = Vec::with_capacity(n);
    for k in 0..n {
        let (m, _) = transport_rotation(&start, &p.q[k]);
        let mt = m.conj();
        eta.push(mt.rotate(&(p.omega[k] * (0.5 * tau))));
        attr.push(mt.rotate(&log_at(&p.q[k], &goal)));
    }
    let eta_dot = gradient3(demo.t, &eta);
    let f: Vec<Vector3<f64>> = (0..n)
        .map(|k| (eta_dot[k] * tau - (attr[k] * params.beta_z - eta[k]) * params.alpha_z).component_div(&sv))
        .collect();
    let data = ForcingData {
        phase: phases(demo.t, params.alpha_x, tau),
        target: (0..3).map(|i| f.iter().map(|v| v[i]).collect()).collect(),
    };
    data.check()?;
    Ok(RmLearned { spec, data, notes })
}

/// Learns an RM-DMP with an RBF forcing term; returns it with the learner's notes.
pub fn learn_rbf(
    demo: &OrientationDemonstration,
    params: DmpParams,
    scaling: RmScaling,
    n_basis: usize,
    overlap: f64,
    fit: RbfFit,
) -> Result<(RmDmp<RbfForcing>, Vec<String>), DmpError> {
    let l = forcing_targets(demo, params, scaling)?;
    let forcing = RbfForcing::fit(RbfBasis::new(n_basis, l.spec.params.alpha_x, overlap)?, &l.data, fit)?;
    Ok((RmDmp::new(l.spec, Box::new(forcing))?, l.notes))
}

/// The right-hand side of §C.2 (corrected), with the current S (from the current start and goal).
#[derive(Clone, Copy, Debug)]
pub struct RmRhs {
    spec: RmSpec,
    s: Vector3<f64>,
}

/// The RM-DMP of docs/methods.md §C.2 (corrected), any [`Forcing`] with 3 dimensions.
pub type RmDmp<F = dyn Forcing> = OrientationDmp<RmRhs, F>;

impl RmRhs {
    /// τ η̇ / ν without ν: `α_z(β_z Γ_{z→z₀}(Log_z(g)) − η) + S ⊙ f`, and m, r of the transport at z.
    #[inline]
    fn accel(
        &self,
        st: &OrientationState,
        z: &Quat,
        eta: &Vector3<f64>,
        f: &[f64; 3],
    ) -> (Vector3<f64>, Quat, Vector3<f64>) {
        let p = &self.spec.params;
        let (m, r) = transport_rotation(&st.start, z);
        let attr = m.conj().rotate(&log_at(z, &st.goal));
        ((attr * p.beta_z - eta) * p.alpha_z + self.s.component_mul(&Vector3::from(*f)), m, r)
    }
}

impl OrientationRhs for RmRhs {
    fn params(&self) -> &DmpParams {
        &self.spec.params
    }
    /// (φ̇, η̇) at `z = Exp(φ) * z_n` (φ a full-angle rotation vector; ω = 2 ż_z).
    #[inline]
    fn rhs(
        &self,
        st: &OrientationState,
        zn: &Quat,
        phi: &Vector3<f64>,
        eta: &Vector3<f64>,
        nu: f64,
        tau: f64,
        f: &[f64; 3],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let z = Quat::from_rotation_vector(phi) * *zn;
        let (acc, m, _) = self.accel(st, &z, eta, f);
        let omega = m.rotate(eta) * (2.0 * nu / tau);
        (dexp_inv(phi, &omega), acc * (nu / tau))
    }
    fn outputs(&self, st: &mut OrientationState, f1: &[f64; 3], nu: f64, nu_dot: f64, tau: f64) {
        // ω = 2ν R(m) η/τ; ω̇ = (2/τ)[ν̇ R(m)η + ν ω_m × R(m)η + ν R(m) η̇], with ω_m the base-frame
        // angular velocity of m = exp(½ r), r = Log_{z₀}(z): ω_m = dexp(r, ½ dexp⁻¹(2r, ω)).
        let eta = Vector3::from(st.eta);
        let (acc, m, r) = self.accel(st, &st.q, &eta, f1);
        let v = m.rotate(&eta);
        let omega = v * (2.0 * nu / tau);
        let omega_m = dexp(&r, &(dexp_inv(&(r * 2.0), &omega) * 0.5));
        let eta_dot = acc * (nu / tau);
        let wd = (v * nu_dot + omega_m.cross(&v) * nu + m.rotate(&eta_dot) * nu) * (2.0 / tau);
        st.omega = omega.into();
        st.omega_dot = wd.into();
    }
    fn changed(&mut self, st: &OrientationState) {
        self.s = scaling_vector(&self.spec, &st.start, &st.goal);
    }
    /// ω = 2ν R(m₀) η/τ with m₀ = exp(½ Log_{z₀}(q)) and η in the tangent space at the DMP's own z₀:
    /// the twin continues with `η' = −R(m₀')ᵀ R(m₀) η` so that ω is continuous (§D.1).
    fn reversed_eta(&self, own: &OrientationState, src: &OrientationState) -> Vector3<f64> {
        let m = |z0: &Quat| Quat::exp(&(log_at(z0, &src.q) * 0.5));
        -m(&own.start).conj().rotate(&m(&src.start).rotate(&Vector3::from(src.eta)))
    }
}

impl<F: ?Sized + Forcing> OrientationDmp<RmRhs, F> {
    /// S follows from the normalised start and goal ([`OrientationRhs::changed`]).
    pub fn new(spec: RmSpec, forcing: Box<F>) -> Result<Self, DmpError> {
        Self::with_rhs("RM-DMP", RmRhs { spec, s: Vector3::zeros() }, spec.start, spec.goal, forcing)
    }
    pub fn spec(&self) -> &RmSpec {
        &self.rhs.spec
    }
}
