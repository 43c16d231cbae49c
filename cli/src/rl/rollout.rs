//! One rollout: a sampled parameter vector → both arms' end-effector trajectories → WAM IK per time
//! step → forward kinematics → return (seed 000 §5.2–5.3, docs/methods.md §H.1, §H.6, §I.2).

use super::plane::{self, Anchored};
use super::reward::Executed;
use super::soft::SoftPrior;
use super::task::{self, N_STEPS};
use controllers::promp::{
    split_robust_sample, Basis, Surface, SurfaceKind, SymmetrisationMethod, SymmetriseOptions, Symmetriser,
};
use controllers::robot::wam_ik::WamIk;
use controllers::robot::Rig;
use nalgebra::Vector3;

/// The learning variant (§H.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// Double Learning: REPS over [w₁; w₂].
    Dl,
    /// Symmetric Learning: REPS over w₁, arm 2 executes the reflection of each sampled w₁.
    Sl,
    /// Robust Symmetric Learning: REPS over [w₁; ρ], arm 2 executes w₁ reflected about the sampled ρ.
    Rsl,
    /// Soft-Symmetric Learning (§K.7): REPS over [w₁; w₂], each rollout executes F_μ [w₁; w₂].
    Ssl,
}

impl Variant {
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "dl" => Ok(Self::Dl),
            "sl" => Ok(Self::Sl),
            "rsl" => Ok(Self::Rsl),
            "ssl" => Ok(Self::Ssl),
            _ => Err(format!("--variant {s}: expected dl, sl, rsl or ssl")),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Self::Dl => "dl",
            Self::Sl => "sl",
            Self::Rsl => "rsl",
            Self::Ssl => "ssl",
        }
    }
}

/// The reflection grid: 100 normalised times (the §H.3 default) with ridge 0 — T = 100 ≫ M makes
/// BᵀB well conditioned, and without the ridge the reflection of a plane (an affine map, exactly
/// representable by the normalised basis, §H.1) is reproduced to round-off (1e-15 m, not the 1e-10 m
/// a 1e-12 ridge would leave).
pub fn symmetriser(basis: Basis) -> Result<Symmetriser, String> {
    Ok(Symmetriser::new(
        basis,
        SymmetriseOptions { n_times: 100, ridge: 0.0, method: SymmetrisationMethod::Propagate, base_change: None },
    )?)
}

/// Everything a batch of rollouts shares: rig IK solvers, basis, reflection grid.
pub struct Executor {
    pub rig: Rig,
    ik: [WamIk; 2],
    pub basis: Basis,
    sym: Symmetriser,
    basis_rows: Vec<Vec<f64>>,
}

/// The middle point of an SSL rollout: the subgroup of Dih₂ and μ (§K.7).
#[derive(Clone, Debug, PartialEq)]
pub struct Soft<'a> {
    pub group: &'a str,
    pub mu: f64,
}

/// Arm 1 and arm 2 weights of one rollout, and the surface used (SL, RSL, SSL).
pub struct ArmWeights {
    pub w: [Vec<f64>; 2],
    pub surface: Option<Surface>,
}

impl Executor {
    pub fn new(basis: Basis) -> Result<Self, String> {
        let rig = task::rig()?;
        let ik = [WamIk::new(&rig.arms[0])?, WamIk::new(&rig.arms[1])?];
        let basis_rows =
            controllers::promp::normalised_times(N_STEPS).iter().map(|&s| basis.values(s)).collect::<Result<_, _>>()?;
        Ok(Self { rig, ik, basis, sym: symmetriser(basis)?, basis_rows })
    }

    /// §H.6: DL splits [w₁; w₂]; SL reflects w₁ about the fixed surface; RSL reflects w₁ about the
    /// sampled ρ ([`split_robust_sample`], the plane's (n, d) normalised by ‖n‖); SSL executes
    /// F_μ [w₁; w₂] about the fixed surface (§K.7).
    pub fn arm_weights(
        &self,
        variant: Variant,
        sample: &[f64],
        surface: Option<&Surface>,
        soft: Option<&Soft>,
        rho_anchored: bool,
    ) -> Result<ArmWeights, String> {
        let n = self.basis.dim();
        let want = match variant {
            Variant::Dl | Variant::Ssl => 2 * n,
            Variant::Sl => n,
            Variant::Rsl if rho_anchored => n + plane::N_PARAMS,
            Variant::Rsl => n + SurfaceKind::Plane.n_params(),
        };
        if sample.len() != want {
            return Err(format!("rollout ({}): sample has {} entries, {want} expected", variant.name(), sample.len()));
        }
        Ok(match variant {
            Variant::Dl => ArmWeights { w: [sample[..n].to_vec(), sample[n..].to_vec()], surface: None },
            Variant::Sl => {
                let s = surface.ok_or("rollout (sl): the samples file has no surface")?;
                ArmWeights { w: [sample.to_vec(), self.sym.weights(sample, s)?], surface: Some(*s) }
            }
            Variant::Rsl if rho_anchored => {
                let reference = surface.ok_or("rollout (rsl): the samples file has no reference surface")?;
                let s = Anchored::new(reference)?.plane(&sample[n..])?;
                ArmWeights { w: [sample[..n].to_vec(), self.sym.weights(&sample[..n], &s)?], surface: Some(s) }
            }
            Variant::Rsl => {
                let (w1, s, w2) = split_robust_sample(sample, SurfaceKind::Plane, &self.sym)?;
                ArmWeights { w: [w1, w2], surface: Some(s) }
            }
            Variant::Ssl => {
                let s = surface.ok_or("rollout (ssl): the samples file has no surface")?;
                let soft = soft.ok_or("rollout (ssl): the samples file has no group and mu")?;
                let centre = 0.5 * (self.rig.arms[0].base.p + self.rig.arms[1].base.p);
                let prior = SoftPrior::new(soft.group, s, centre, self.basis.n_basis)?;
                let theta = prior.executed(sample, soft.mu)?;
                ArmWeights { w: [theta[..n].to_vec(), theta[n..].to_vec()], surface: Some(*s) }
            }
        })
    }

    /// `y_t = Φ_tᵀ w` on the rollout grid (§H.1).
    pub fn trajectory(&self, w: &[f64]) -> Vec<Vector3<f64>> {
        let m = self.basis.n_basis;
        self.basis_rows.iter().map(|b| Vector3::from_fn(|d, _| (0..m).map(|i| b[i] * w[d * m + i]).sum())).collect()
    }

    /// IK per time step, warm-started from the previous solution (§I.2: the solution nearest the
    /// previous configuration). A failed step (unreachable, or only outside the limits) is counted and
    /// the arm holds its last configuration, so what it reached is still defined.
    pub fn execute(&self, commanded: &[Vec<Vector3<f64>>; 2]) -> Executed {
        let mut ex = Executed { reached: [Vec::new(), Vec::new()], joints: [Vec::new(), Vec::new()], failures: [0, 0] };
        for a in 0..2 {
            let mut q = task::HOME[a];
            for p in &commanded[a] {
                match self.ik[a].solve(&task::target_frame(p), &q) {
                    Ok(sol) => q = sol,
                    Err(_) => ex.failures[a] += 1,
                }
                ex.joints[a].push(q);
                ex.reached[a].push(self.rig.arms[a].tool_pose(&q).p);
            }
        }
        ex
    }
}
