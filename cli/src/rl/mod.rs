//! `skillfmu rl …`: Symmetric bimanual reinforcement learning on the two-WAM rig (seed 000 §5.2–5.3,
//! equations.md §H.5–H.6, §I.2), split into steps so that Python orchestrates the loop and Dask
//! distributes the rollouts of one iteration (issue 7 items 5–6):
//!
//! ```text
//! skillfmu rl init --task test1|test2 --variant dl|sl|rsl --seed S [--surface estimated|wrong] [--k 25] --out state.json
//! skillfmu rl sample --state state.json --out samples.json          (K samples + the search mean)
//! skillfmu rl evaluate --task test1 --samples samples.json [--range a:b] [--trajectories true] --out returns.json
//! skillfmu rl update --state state.json --samples samples.json --returns returns.json --out state.json
//! ```
//! Every step is deterministic given its inputs (the sampler's seed is derived from the run seed and
//! the iteration).

mod evaluate;
mod files;
mod learning;
mod reward;
mod rollout;
mod task;
#[cfg(test)]
mod tests;

use crate::args::Args;
use files::{Returns, Samples, State, RETURNS_SCHEMA, SAMPLES_SCHEMA, STATE_SCHEMA};

pub const USAGE: &str = "skillfmu rl init --task test1|test2 --variant dl|sl|rsl --seed S [--surface estimated|wrong] [--k 25] [--basis 8] [--epsilon 0.5] [--lambda 1e-4] [--lambda-rho 1e-3] --out state.json\n  \
     skillfmu rl sample --state state.json --out samples.json\n  \
     skillfmu rl evaluate --task test1|test2 --samples samples.json [--range a:b] [--trajectories true|false] --out returns.json\n  \
     skillfmu rl update --state state.json --samples samples.json --returns returns.json --out state.json";

fn read_state(path: &str) -> Result<State, String> {
    files::read(path, |s: &State| s.schema.as_str(), STATE_SCHEMA)
}
fn read_samples(path: &str) -> Result<Samples, String> {
    files::read(path, |s: &Samples| s.schema.as_str(), SAMPLES_SCHEMA)
}

fn positive_integer(a: &Args, flag: &str, default: usize) -> Result<usize, String> {
    match a.number(flag)? {
        None => Ok(default),
        Some(v) if v >= 1.0 && v.fract() == 0.0 && v < 1e9 => Ok(v as usize),
        Some(v) => Err(format!("rl: --{flag} {v}: expected a positive integer")),
    }
}

fn init(args: &[&str]) -> Result<(), String> {
    const FLAGS: &[&str] =
        &["task", "variant", "seed", "surface", "k", "basis", "epsilon", "lambda", "lambda-rho", "out"];
    let a = Args::parse("rl init", args, FLAGS)?;
    let seed_text = a.required("seed")?;
    let seed = seed_text
        .parse::<u64>()
        .map_err(|_| format!("rl init: --seed {seed_text}: expected a non-negative integer"))?;
    let wrong_surface = match a.get("surface")?.unwrap_or("estimated") {
        "estimated" => false,
        "wrong" => true,
        s => return Err(format!("rl init: --surface {s}: expected estimated or wrong")),
    };
    let positive = |flag: &str, default: f64| -> Result<f64, String> {
        match a.number(flag)? {
            None => Ok(default),
            Some(v) if v > 0.0 && v.is_finite() => Ok(v),
            Some(v) => Err(format!("rl init: --{flag} {v}: must be positive and finite")),
        }
    };
    let opts = learning::InitOptions {
        task: task::TaskKind::parse(a.required("task")?)?,
        variant: rollout::Variant::parse(a.required("variant")?)?,
        seed,
        wrong_surface,
        k: positive_integer(&a, "k", learning::DEFAULT_K)?,
        n_basis: positive_integer(&a, "basis", learning::DEFAULT_N_BASIS)?,
        epsilon: positive("epsilon", controllers::promp::learning::DEFAULT_EPSILON)?,
        lambda: positive("lambda", learning::DEFAULT_LAMBDA)?,
        lambda_rho: positive("lambda-rho", learning::DEFAULT_LAMBDA_RHO)?,
    };
    files::write(a.required("out")?, &learning::init(&opts)?)
}

fn sample(args: &[&str]) -> Result<(), String> {
    let a = Args::parse("rl sample", args, &["state", "out"])?;
    let state = read_state(a.required("state")?)?;
    files::write(a.required("out")?, &learning::sample(&state)?)
}

fn update(args: &[&str]) -> Result<(), String> {
    let a = Args::parse("rl update", args, &["state", "samples", "returns", "out"])?;
    let (sp, rp) = (a.required("samples")?, a.required("returns")?);
    let state = read_state(a.required("state")?)?;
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
    files::write(a.required("out")?, &next)
}

pub fn run(args: &[&str]) -> Result<(), String> {
    match args {
        ["init", rest @ ..] => init(rest),
        ["sample", rest @ ..] => sample(rest),
        ["evaluate", rest @ ..] => evaluate::run(rest),
        ["update", rest @ ..] => update(rest),
        _ => Err(format!("rl: expected init, sample, evaluate or update\nusage:\n  {USAGE}")),
    }
}
