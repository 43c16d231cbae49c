//! `rl init`, `rl sample`, `rl update`: the REPS loop of seed 000 Algorithm 4 split into steps
//! (docs/methods.md §H.1, §H.4–H.6).

use super::files::{InitInfo, Samples, State, UpdateInfo, SAMPLES_SCHEMA, STATE_SCHEMA};
use super::plane::{self, Anchored};
use super::rollout::Variant;
use super::soft::SoftState;
use super::task::{self, TaskKind};
use controllers::numerics::Rng;
use controllers::promp::{
    estimate_from_promps, reps_weights, surface_statistics, weighted_update, Basis, LearnOptions, ProMp, Reps, Surface,
    SurfaceKind,
};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// Options of `rl init`.
#[derive(Clone, Debug)]
pub struct InitOptions {
    pub task: TaskKind,
    pub variant: Variant,
    pub seed: u64,
    /// Use the deliberately wrong plane (§H.6 prototype: 10°, 5 cm) instead of the §H.4 estimate.
    pub wrong_surface: bool,
    pub k: usize,
    /// M Gaussians per coordinate (§H.1).
    pub n_basis: usize,
    pub epsilon: f64,
    pub lambda: f64,
    pub lambda_rho: f64,
    /// Decay of λ_ρ per iteration (λ_ρ·decay_ρⁱ; the weights keep §H.5's 0.99).
    pub lambda_rho_decay: f64,
    /// RSL: ρ in the anchored form of plane.rs instead of (n, d).
    pub rho_anchored: bool,
    /// SSL: the subgroup and the fixed μ or the SARD search (§K.7).
    pub soft: Option<SoftState>,
}

/// Defaults. M = 8 (24 weights per arm: enough for the 15-step motion with two via-points, small
/// enough for K = 25). ε = 0.5 (§H.5). λ = 1e-4 m² (1 cm exploration per weight, half the
/// demonstrations' spread). RSL (issue 17 item 4, measured on Test 1 with 6 seeds × 30 iterations,
/// docs/methods.md §H.6): ρ anchored at the workspace in metres (plane.rs), λ_ρ = 2e-4 m² (1.4 cm
/// on tilt and offset at the start) decaying by 0.85 per iteration (0.8 mm after 30). The former
/// (n, d) form with a constant λ_ρ = 1e-3 let the plane follow arm 1's early errors and random-walk
/// under the regulariser: 2.5° / 7.8 mm off on a correct plane (4 seeds); from the wrong plane it
/// ended 2.0° / 7.9 mm off. Now 0.85° / 1.4 mm and 0.61° / 1.0 mm (means). A slower decay (0.9)
/// keeps the correct plane better (0.42°) but recovers a wrong one only to 1.3° / 3.5 mm.
pub const DEFAULT_K: usize = 25;
pub const DEFAULT_N_BASIS: usize = 8;
pub const DEFAULT_LAMBDA: f64 = 1e-4;
pub const DEFAULT_LAMBDA_RHO: f64 = 2e-4;
pub const DEFAULT_LAMBDA_RHO_DECAY: f64 = 0.85;
pub const DEFAULT_RHO_ANCHORED: bool = true;

/// Row-major copy of a square matrix given by its size and an entry function (the faer matrices of
/// the library are read through indexing; this crate does not depend on faer itself).
fn row_major(n: usize, at: impl Fn(usize, usize) -> f64) -> Vec<Vec<f64>> {
    (0..n).map(|i| (0..n).map(|j| at(i, j)).collect()).collect()
}

/// Negative eigenvalues down to this fraction of the largest are round-off (clipped to 0), as in
/// the library's `EigenSampler`.
const NEGATIVE_EIGEN_TOLERANCE: f64 = controllers::promp::gaussian::NEGATIVE_EIGEN_TOLERANCE;

/// `μ + U Λ^{1/2} z` through the eigen-decomposition Σ = U Λ Uᵀ (§H.5: works for singular Σ, where
/// Cholesky fails). The same construction as the library's `EigenSampler`, on nalgebra because the
/// library's takes a faer matrix and this crate does not depend on faer.
fn sample_gaussian(
    mean: &[f64],
    cov: &[Vec<f64>],
    rng: &mut Rng,
    count: usize,
    what: &str,
) -> Result<Vec<Vec<f64>>, String> {
    let n = mean.len();
    if cov.len() != n || cov.iter().any(|r| r.len() != n) {
        return Err(format!("{what}: covariance must be {n}x{n} for a mean of {n} entries"));
    }
    if let Some((i, v)) = mean.iter().chain(cov.iter().flatten()).enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(format!("{what}: entry {i} of mean/covariance = {v} is not finite"));
    }
    let m = DMatrix::from_fn(n, n, |i, j| 0.5 * (cov[i][j] + cov[j][i]));
    let e = SymmetricEigen::new(m);
    let max = e.eigenvalues.iter().fold(0.0f64, |a, &v| a.max(v));
    if let Some(v) = e.eigenvalues.iter().find(|&&v| v < -NEGATIVE_EIGEN_TOLERANCE * max) {
        return Err(format!("{what}: covariance has eigenvalue {v:e} < 0 (largest {max:e})"));
    }
    let factor = DMatrix::from_fn(n, n, |i, j| e.eigenvectors[(i, j)] * e.eigenvalues[j].max(0.0).sqrt());
    let mu = DVector::from_column_slice(mean);
    Ok((0..count)
        .map(|_| {
            let z = DVector::from_fn(n, |_, _| rng.normal());
            (&mu + &factor * z).iter().copied().collect()
        })
        .collect())
}

/// Initial ProMPs from the synthetic demonstrations, the surface, and the variant's search
/// distribution. The initial covariance gets the iteration-0 regulariser too (`Σ + diag(reg)`):
/// the 8 demonstrations span only 7 directions of the 24-dimensional weight space, and without it
/// the first iteration could not explore the others (same for every variant).
pub fn init(o: &InitOptions) -> Result<State, String> {
    if o.k < 2 {
        return Err(format!("rl init: --k {} must be at least 2 (REPS needs two returns)", o.k));
    }
    let basis = Basis::with_default_width(o.n_basis)?;
    let (d1, d2) = task::demonstrations();
    let opts = LearnOptions::default();
    let (p1, r1) = ProMp::learn(basis, &d1, &opts).map_err(|e| format!("rl init: arm 1 ProMP: {e}"))?;
    let (p2, r2) = ProMp::learn(basis, &d2, &opts).map_err(|e| format!("rl init: arm 2 ProMP: {e}"))?;
    let estimated = estimate_from_promps(SurfaceKind::Plane, &p1, &p2, 100)?;
    let stats = surface_statistics(SurfaceKind::Plane, &d1, &d2)?;
    let surface = if o.wrong_surface { task::wrong_plane() } else { estimated };
    let reps = match o.variant {
        Variant::Dl | Variant::Ssl => Reps::double_learning(&p1, &p2, o.lambda)?,
        Variant::Sl => Reps::symmetric_learning(&p1, o.lambda)?,
        Variant::Rsl if o.rho_anchored => {
            let a = Anchored::new(&surface)?;
            let j = a.jacobian();
            let c4 = nalgebra::Matrix4::from_fn(|i, k| stats.cov[i][k]);
            let c3 = j * c4 * j.transpose();
            let cov: Vec<Vec<f64>> = (0..3).map(|i| (0..3).map(|k| c3[(i, k)]).collect()).collect();
            Reps::robust_symmetric(&p1, &a.rho_of(&surface)?, &cov, o.lambda, o.lambda_rho)?
        }
        Variant::Rsl => Reps::robust_symmetric(&p1, &surface.params(), &stats.cov, o.lambda, o.lambda_rho)?,
    };
    let n = basis.dim();
    let reg: Vec<f64> = (0..reps.mean().len())
        .map(|i| if o.variant == Variant::Rsl && i >= n { o.lambda_rho } else { o.lambda })
        .collect();
    let c = reps.cov();
    let cov = row_major(reg.len(), |i, j| c[(i, j)] + if i == j { reg[i] } else { 0.0 });
    Ok(State {
        schema: STATE_SCHEMA.into(),
        task: o.task.name().into(),
        variant: o.variant.name().into(),
        seed: o.seed,
        n_basis: basis.n_basis,
        width: basis.width,
        k: o.k,
        epsilon: o.epsilon,
        decay: controllers::promp::learning::DEFAULT_DECAY,
        lambda: o.lambda,
        lambda_rho: o.lambda_rho,
        decay_rho: o.lambda_rho_decay,
        rho_anchored: o.rho_anchored,
        iteration: 0,
        mean: reps.mean().to_vec(),
        cov,
        reg,
        surface,
        init: InitInfo {
            delta: [r1.delta, r2.delta],
            fit_rms_m: [r1.fit_rms, r2.fit_rms],
            estimated_surface: estimated,
            surface_mean: stats.mean,
            surface_cov: stats.cov,
            surface_case: if o.wrong_surface { "wrong" } else { "estimated" }.into(),
        },
        last_update: None,
        policy_surface: surface,
        surface_error: [0.0, 0.0],
        soft: match (o.variant, &o.soft) {
            (Variant::Ssl, Some(s)) => Some(s.clone()),
            (Variant::Ssl, None) => return Err("rl init: --variant ssl needs a group and mu".into()),
            (_, Some(_)) => {
                return Err(format!("rl init: --mu and --group are for --variant ssl, not {}", o.variant.name()))
            }
            (_, None) => None,
        },
    })
    .and_then(with_policy_surface)
}

/// Salt of the SARD move's random stream.
const SOFT_STREAM: u64 = 0x50F7_5A4D;

/// The seed of iteration i's sampler: SplitMix64 of (seed, i), so iterations and seeds draw
/// unrelated streams (consecutive raw seeds would give shifted copies of one SplitMix stream).
pub fn iteration_seed(seed: u64, iteration: usize) -> u64 {
    let mut r = Rng::new(seed ^ 0xA076_1D64_78BD_642F);
    let a = r.next_u64();
    Rng::new(a ^ (iteration as u64).wrapping_mul(0xE703_7ED1_A0B4_28DB)).next_u64()
}

/// K samples of the search distribution (eigen-decomposition sampler, §H.5) and its mean.
pub fn sample(state: &State) -> Result<Samples, String> {
    let mut rng = Rng::new(iteration_seed(state.seed, state.iteration));
    let mut rollouts = sample_gaussian(&state.mean, &state.cov, &mut rng, state.k, "rl sample: state")?;
    rollouts.push(state.mean.clone());
    Ok(Samples {
        schema: SAMPLES_SCHEMA.into(),
        task: state.task.clone(),
        variant: state.variant.clone(),
        seed: state.seed,
        iteration: state.iteration,
        n_basis: state.n_basis,
        width: state.width,
        surface: state.surface,
        k: state.k,
        rollouts,
        rho_anchored: state.rho_anchored,
        soft_group: state.soft.as_ref().map(|s| s.group.clone()),
        mu: state.soft.as_ref().map(|s| s.mu),
    })
}

/// REPS weights (§H.5 dual, ε) and the normalised weighted ML update with `reg · decayⁱ`.
pub fn update(state: &State, samples: &Samples, returns: &[f64]) -> Result<State, String> {
    if samples.iteration != state.iteration
        || samples.seed != state.seed
        || samples.variant != state.variant
        || samples.task != state.task
    {
        return Err(format!(
            "rl update: samples are of {} {} seed {} iteration {}, the state is {} {} seed {} iteration {}",
            samples.task,
            samples.variant,
            samples.seed,
            samples.iteration,
            state.task,
            state.variant,
            state.seed,
            state.iteration
        ));
    }
    if returns.len() < samples.k || samples.rollouts.len() < samples.k {
        return Err(format!(
            "rl update: {} returns for {} samples (K = {})",
            returns.len(),
            samples.rollouts.len(),
            samples.k
        ));
    }
    let (s, r) = (&samples.rollouts[..samples.k], &returns[..samples.k]);
    let weights = reps_weights(r, state.epsilon)?;
    let i = state.iteration as i32;
    let (factor, factor_rho) = (state.decay.powi(i), state.decay_rho.powi(i));
    let n_rho = match (state.variant.as_str(), state.rho_anchored) {
        ("rsl", true) => plane::N_PARAMS,
        ("rsl", false) => SurfaceKind::Plane.n_params(),
        _ => 0,
    };
    let n_w = state.reg.len() - n_rho;
    let reg: Vec<f64> =
        state.reg.iter().enumerate().map(|(j, l)| l * if j < n_w { factor } else { factor_rho }).collect();
    let (mean, cov) = weighted_update(s, &weights.weights, &reg)?;
    let cov = row_major(reg.len(), |i, j| cov[(i, j)]);
    let mut next = State { mean, cov, iteration: state.iteration + 1, ..state.clone() };
    if let Some(soft) = &state.soft {
        if samples.mu != Some(soft.mu) {
            return Err(format!("rl update: samples executed mu = {:?}, the state's mu is {}", samples.mu, soft.mu));
        }
        // A stream unrelated to the sampler's (§K.5: the ε-greedy move).
        let mut rng = Rng::new(iteration_seed(state.seed ^ SOFT_STREAM, state.iteration));
        next.soft = Some(soft.step(r.iter().sum::<f64>() / r.len() as f64, &mut rng));
    }
    next.last_update =
        Some(UpdateInfo { eta: weights.eta, sample_kl: weights.sample_kl, solved: weights.solved, reg_factor: factor });
    with_policy_surface(next)
}

/// The policy's surface (RSL: the plane of the search mean's ρ, normalised) and its error.
fn with_policy_surface(mut state: State) -> Result<State, String> {
    let nr = SurfaceKind::Plane.n_params();
    state.policy_surface = match state.variant.as_str() {
        "rsl" if state.rho_anchored => {
            Anchored::new(&state.surface)?.plane(&state.mean[state.mean.len() - plane::N_PARAMS..])?
        }
        "rsl" => Surface::from_params(SurfaceKind::Plane, &state.mean[state.mean.len() - nr..])?,
        _ => state.surface,
    };
    let (angle, offset) = task::plane_error(&state.policy_surface)?;
    state.surface_error = [angle, offset];
    Ok(state)
}
