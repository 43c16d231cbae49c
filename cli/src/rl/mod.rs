//! `skillfmu rl …`: Symmetric bimanual reinforcement learning on the two-WAM rig (seed 000 §5.2–5.3,
//! docs/methods.md §H.5–H.6, §I.2), split into steps so that Python orchestrates the loop and Dask
//! distributes the rollouts of one iteration (issue 7 items 5–6):
//!
//! ```text
//! skillfmu rl init --task test1|test2|test1asym --variant dl|sl|rsl|ssl --seed S [--surface estimated|wrong]
//!                  [--k 25] [--mu sard|0..1] [--group K1] [--lambda-rho 2e-4] [--lambda-rho-decay 0.85]
//!                  [--rho-anchored true|false] --out state.json
//! skillfmu rl sample --state state.json --out samples.json          (K samples + the search mean)
//! skillfmu rl evaluate --task test1 --samples samples.json [--range a:b] [--trajectories true] --out returns.json
//! skillfmu rl update --state state.json --samples samples.json --returns returns.json --out state.json
//! ```
//! Every step is deterministic given its inputs (the sampler's seed is derived from the run seed and
//! the iteration).

mod evaluate;
mod files;
mod learning;
mod plane;
mod reward;
mod rollout;
mod soft;
mod task;
#[cfg(test)]
mod tests;

use clap::{Args, Subcommand, ValueEnum};
use files::{Returns, Samples, State, RETURNS_SCHEMA, SAMPLES_SCHEMA, STATE_SCHEMA};

#[derive(Debug, Subcommand)]
pub enum Rl {
    Init(InitArgs),
    Sample(SampleArgs),
    Evaluate(evaluate::EvaluateArgs),
    Update(UpdateArgs),
}

/// The initial REPS search distribution, from the task's synthetic demonstrations.
#[derive(Args, Debug)]
pub struct InitArgs {
    /// test1 (via-points), test2 (mid-point path) or test1asym (via-points whose optimum is not symmetric)
    #[arg(long)]
    pub task: String,
    /// dl (double), sl (symmetric), rsl (robust symmetric) or ssl (soft-symmetric learning)
    #[arg(long)]
    pub variant: String,
    /// SSL: sard (search μ ∈ {1, 2/3, 1/3, 0}) or a fixed μ in [0, 1] [default: sard]
    #[arg(long)]
    pub mu: Option<String>,
    /// SSL: the subgroup of Dih₂ (H1, K0, K1, H1,0) [default: K1, the bilateral mirror]
    #[arg(long)]
    pub group: Option<String>,
    /// The run's seed
    #[arg(long)]
    pub seed: u64,
    /// The §H.4 estimate of the symmetry plane, or the deliberately wrong one (10°, 5 cm)
    #[arg(long, value_enum, default_value_t = SurfaceCase::Estimated)]
    pub surface: SurfaceCase,
    /// Rollouts per iteration [default: 25]
    #[arg(long, allow_hyphen_values = true)]
    pub k: Option<f64>,
    /// Gaussian basis functions per coordinate [default: 8]
    #[arg(long, allow_hyphen_values = true)]
    pub basis: Option<f64>,
    /// REPS KL bound ε [default: 0.5]
    #[arg(long, allow_hyphen_values = true)]
    pub epsilon: Option<f64>,
    /// Regulariser of the weights (m²) [default: 1e-4]
    #[arg(long, allow_hyphen_values = true)]
    pub lambda: Option<f64>,
    /// Regulariser of the surface parameters ρ [default: 1e-3]
    #[arg(long, allow_hyphen_values = true)]
    pub lambda_rho: Option<f64>,
    /// Decay of λ_ρ per iteration [default: see learning.rs]
    #[arg(long, allow_hyphen_values = true)]
    pub lambda_rho_decay: Option<f64>,
    /// RSL: the plane parameters anchored at the workspace, ρ = (a, b, o) in metres
    #[arg(long, value_name = "true|false", action = clap::ArgAction::Set)]
    pub rho_anchored: Option<bool>,
    /// The state file to write
    #[arg(long, value_name = "JSON")]
    pub out: String,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum SurfaceCase {
    Estimated,
    Wrong,
}

/// One iteration's K samples of the search distribution, plus its mean.
#[derive(Args, Debug)]
pub struct SampleArgs {
    /// The state file (`rl init` or `rl update`)
    #[arg(long, value_name = "JSON")]
    pub state: String,
    /// The samples file to write
    #[arg(long, value_name = "JSON")]
    pub out: String,
}

/// The REPS update of the search distribution from one iteration's returns (every range merged).
#[derive(Args, Debug)]
pub struct UpdateArgs {
    #[arg(long, value_name = "JSON")]
    pub state: String,
    #[arg(long, value_name = "JSON")]
    pub samples: String,
    #[arg(long, value_name = "JSON")]
    pub returns: String,
    /// The next state file to write
    #[arg(long, value_name = "JSON")]
    pub out: String,
}

fn read_state(path: &str) -> Result<State, String> {
    files::read(path, |s: &State| s.schema.as_str(), STATE_SCHEMA)
}
fn read_samples(path: &str) -> Result<Samples, String> {
    files::read(path, |s: &Samples| s.schema.as_str(), SAMPLES_SCHEMA)
}

fn positive_integer(value: Option<f64>, flag: &str, default: usize) -> Result<usize, String> {
    match value {
        None => Ok(default),
        Some(v) if v >= 1.0 && v.fract() == 0.0 && v < 1e9 => Ok(v as usize),
        Some(v) => Err(format!("rl: --{flag} {v}: expected a positive integer")),
    }
}

fn init(a: &InitArgs) -> Result<(), String> {
    let seed = a.seed;
    let wrong_surface = matches!(a.surface, SurfaceCase::Wrong);
    let positive = |value: Option<f64>, flag: &str, default: f64| -> Result<f64, String> {
        match value {
            None => Ok(default),
            Some(v) if v > 0.0 && v.is_finite() => Ok(v),
            Some(v) => Err(format!("rl init: --{flag} {v}: must be positive and finite")),
        }
    };
    let opts = learning::InitOptions {
        task: task::TaskKind::parse(&a.task)?,
        variant: rollout::Variant::parse(&a.variant)?,
        seed,
        wrong_surface,
        k: positive_integer(a.k, "k", learning::DEFAULT_K)?,
        n_basis: positive_integer(a.basis, "basis", learning::DEFAULT_N_BASIS)?,
        epsilon: positive(a.epsilon, "epsilon", controllers::promp::learning::DEFAULT_EPSILON)?,
        lambda: positive(a.lambda, "lambda", learning::DEFAULT_LAMBDA)?,
        lambda_rho: positive(a.lambda_rho, "lambda-rho", learning::DEFAULT_LAMBDA_RHO)?,
        lambda_rho_decay: match a.lambda_rho_decay {
            None => learning::DEFAULT_LAMBDA_RHO_DECAY,
            Some(v) if v > 0.0 && v <= 1.0 => v,
            Some(v) => return Err(format!("rl init: --lambda-rho-decay {v}: must be in (0, 1]")),
        },
        rho_anchored: a.rho_anchored.unwrap_or(learning::DEFAULT_RHO_ANCHORED),
        soft: match (a.variant.as_str(), &a.mu, &a.group) {
            ("ssl", mu, group) => Some(soft::SoftState::new(
                group.as_deref().unwrap_or(soft::DEFAULT_GROUP),
                mu.as_deref().unwrap_or("sard"),
            )?),
            (_, None, None) => None,
            (v, _, _) => return Err(format!("rl init: --mu and --group are for --variant ssl, not {v}")),
        },
    };
    files::write(&a.out, &learning::init(&opts)?)
}

fn sample(a: &SampleArgs) -> Result<(), String> {
    let state = read_state(&a.state)?;
    files::write(&a.out, &learning::sample(&state)?)
}

fn update(a: &UpdateArgs) -> Result<(), String> {
    let (sp, rp) = (&a.samples, &a.returns);
    let state = read_state(&a.state)?;
    let samples = read_samples(sp)?;
    let returns: Returns = files::read(rp, |r: &Returns| r.schema.as_str(), RETURNS_SCHEMA)?;
    if returns.range != [0, samples.rollouts.len()]
        || returns.iteration != samples.iteration
        || returns.variant != samples.variant
    {
        return Err(format!(
            "rl update: {rp} holds rollouts {:?} of {} iteration {}, {sp} has {} rollouts of {} iteration {} (merge every range first)",
            returns.range,
            returns.variant,
            returns.iteration,
            samples.rollouts.len(),
            samples.variant,
            samples.iteration
        ));
    }
    let next = learning::update(&state, &samples, &returns.returns).map_err(|e| format!("{rp}: {e}"))?;
    files::write(&a.out, &next)
}

pub fn run(command: &Rl) -> Result<(), String> {
    match command {
        Rl::Init(a) => init(a),
        Rl::Sample(a) => sample(a),
        Rl::Evaluate(a) => evaluate::run(a),
        Rl::Update(a) => update(a),
    }
}
