//! The JSON files `skillfmu rl` passes between its steps (Python only moves them around):
//! state (the REPS search distribution, §H.5–H.6), samples (one iteration's K rollouts plus the
//! search mean), returns (one per rollout of a range).

use super::soft::SoftState;
use controllers::promp::Surface;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

pub const STATE_SCHEMA: &str = "skillfmu-rl-state/1";
pub const SAMPLES_SCHEMA: &str = "skillfmu-rl-samples/1";
pub const RETURNS_SCHEMA: &str = "skillfmu-rl-returns/1";

/// What `rl init` learned from the demonstrations (kept for the report).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct InitInfo {
    /// δ of each arm's ProMP (§H.1: KL values depend strongly on it, so it is reported).
    pub delta: [f64; 2],
    pub fit_rms_m: [f64; 2],
    /// §H.4 PCA plane of the two ProMP mean trajectories.
    pub estimated_surface: Surface,
    /// Mean and covariance of the per-demonstration plane estimates ([n_x, n_y, n_z, d]).
    pub surface_mean: Vec<f64>,
    pub surface_cov: Vec<Vec<f64>>,
    /// "estimated" or "wrong" (the 10°, 5 cm plane instead of the estimate).
    pub surface_case: String,
}

/// The last REPS step (§H.5).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct UpdateInfo {
    pub eta: f64,
    pub sample_kl: f64,
    pub solved: bool,
    pub reg_factor: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    pub schema: String,
    pub task: String,
    pub variant: String,
    pub seed: u64,
    pub n_basis: usize,
    pub width: f64,
    /// K rollouts per iteration.
    pub k: usize,
    pub epsilon: f64,
    pub decay: f64,
    pub lambda: f64,
    pub lambda_rho: f64,
    /// Decay of λ_ρ (λ_ρ·decay_ρⁱ); files without it used `decay` for every block.
    #[serde(default = "default_decay")]
    pub decay_rho: f64,
    /// RSL: ρ = (a, b, o) anchored at the workspace (plane.rs) instead of (n, d).
    #[serde(default)]
    pub rho_anchored: bool,
    /// Number of updates done so far (i of λ·0.99ⁱ).
    pub iteration: usize,
    pub mean: Vec<f64>,
    /// Row-major.
    pub cov: Vec<Vec<f64>>,
    /// Base regulariser per coordinate (λ on w blocks, λ_ρ on ρ).
    pub reg: Vec<f64>,
    /// SL: the fixed surface arm 2 is reflected about; RSL: the initial ρ; DL: unused (reference).
    pub surface: Surface,
    pub init: InitInfo,
    pub last_update: Option<UpdateInfo>,
    /// The surface arm 2 is reflected about by the current policy: SL the fixed one, RSL the plane
    /// of the search mean's ρ, DL the estimate (unused by DL).
    pub policy_surface: Surface,
    /// Its error against the true mid-plane y = 0: [angle between normals (°), distance from the
    /// workspace centre to the plane (m)].
    pub surface_error: [f64; 2],
    /// SSL: the subgroup and μ (fixed or the SARD search, §K.7).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soft: Option<SoftState>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Samples {
    pub schema: String,
    pub task: String,
    pub variant: String,
    pub seed: u64,
    pub iteration: usize,
    pub n_basis: usize,
    pub width: f64,
    pub surface: Surface,
    /// K: `rollouts[..k]` are the samples REPS updates with; `rollouts[k]` is the search mean
    /// (the current policy, evaluated for the learning curve).
    pub k: usize,
    pub rollouts: Vec<Vec<f64>>,
    /// RSL: ρ in the anchored form (plane.rs), about `surface`.
    #[serde(default)]
    pub rho_anchored: bool,
    /// SSL: the subgroup of Dih₂ and the μ every rollout executes F_μ θ with (§K.7).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soft_group: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Trajectories {
    /// Commanded end-effector positions per arm (before IK), world frame.
    pub commanded: [Vec<[f64; 3]>; 2],
    /// Positions reached (FK of the joints).
    pub reached: [Vec<[f64; 3]>; 2],
    pub joints: [Vec<[f64; 7]>; 2],
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Detail {
    pub task_error: f64,
    pub smoothness: f64,
    pub ik_failures: usize,
    /// The surface arm 2 was reflected about (SL, RSL), normalised.
    pub surface: Option<Surface>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub trajectories: Option<Trajectories>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Returns {
    pub schema: String,
    pub task: String,
    pub variant: String,
    pub iteration: usize,
    /// Half-open range [a, b) of `Samples::rollouts`.
    pub range: [usize; 2],
    pub returns: Vec<f64>,
    pub details: Vec<Detail>,
    pub elapsed_s: f64,
}

fn default_decay() -> f64 {
    controllers::promp::learning::DEFAULT_DECAY
}

pub fn read<T: DeserializeOwned>(path: &str, schema_of: impl Fn(&T) -> &str, schema: &str) -> Result<T, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let v: T = serde_json::from_str(&text).map_err(|e| format!("{path}:{}:{}: {e}", e.line(), e.column()))?;
    if schema_of(&v) != schema {
        return Err(format!("{path}: schema \"{}\" is not {schema}", schema_of(&v)));
    }
    Ok(v)
}

pub fn write<T: Serialize>(path: &str, v: &T) -> Result<(), String> {
    let text = serde_json::to_string(v).map_err(|e| format!("{path}: {e}"))?;
    std::fs::write(path, text).map_err(|e| format!("{path}: {e}"))
}
