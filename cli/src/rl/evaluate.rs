//! `rl evaluate`: the returns of a range of one iteration's rollouts (one Dask task each range).

use super::files::{self, Detail, Returns, Samples, Trajectories, RETURNS_SCHEMA, SAMPLES_SCHEMA};
use super::reward;
use super::rollout::{Executor, Soft, Variant};
use super::task::TaskKind;
use clap::{ArgAction, Args};
use controllers::promp::Basis;
use nalgebra::Vector3;

/// The returns of rollouts [a, b) of one iteration's samples (one Dask task per range).
#[derive(Args, Debug)]
pub struct EvaluateArgs {
    /// test1 or test2: the task the samples were drawn for
    #[arg(long)]
    pub task: String,
    /// The samples file (`rl sample`)
    #[arg(long, value_name = "JSON")]
    pub samples: String,
    /// Half-open range a:b of the rollouts [default: all]
    #[arg(long, value_name = "A:B")]
    pub range: Option<String>,
    /// Also write each rollout's commanded and reached trajectories
    #[arg(long, value_name = "true|false", action = ArgAction::Set, default_value_t = false)]
    pub trajectories: bool,
    /// The returns file to write
    #[arg(long, value_name = "JSON")]
    pub out: String,
}

/// `a:b` → [a, b), within `n` rollouts.
pub fn parse_range(text: &str, n: usize) -> Result<[usize; 2], String> {
    let bad = || format!("rl evaluate: --range {text}: expected a:b with 0 <= a < b <= {n}");
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let (a, b) = (a.trim().parse::<usize>().map_err(|_| bad())?, b.trim().parse::<usize>().map_err(|_| bad())?);
    if a >= b || b > n {
        return Err(bad());
    }
    Ok([a, b])
}

fn points(v: &[Vector3<f64>]) -> Vec<[f64; 3]> {
    v.iter().map(|p| [p.x, p.y, p.z]).collect()
}

/// Rollouts `range` of `samples`, with the trajectories when `trajectories` (for the checks of the
/// reflected rollouts, issue 7 item 5).
pub fn evaluate(task: TaskKind, samples: &Samples, range: [usize; 2], trajectories: bool) -> Result<Returns, String> {
    let start = std::time::Instant::now();
    let variant = Variant::parse(&samples.variant)?;
    let exec = Executor::new(Basis::new(samples.n_basis, samples.width)?)?;
    let mut out = Returns {
        schema: RETURNS_SCHEMA.into(),
        task: task.name().into(),
        variant: samples.variant.clone(),
        iteration: samples.iteration,
        range,
        returns: Vec::new(),
        details: Vec::new(),
        elapsed_s: 0.0,
    };
    let soft = match (&samples.soft_group, samples.mu) {
        (Some(group), Some(mu)) => Some(Soft { group, mu }),
        _ => None,
    };
    for k in range[0]..range[1] {
        let aw = exec
            .arm_weights(variant, &samples.rollouts[k], Some(&samples.surface), soft.as_ref(), samples.rho_anchored)
            .map_err(|e| format!("rollout {k}: {e}"))?;
        let commanded = [exec.trajectory(&aw.w[0]), exec.trajectory(&aw.w[1])];
        let ex = exec.execute(&commanded);
        let parts = reward::evaluate(task, &ex).map_err(|e| format!("rollout {k}: {e}"))?;
        out.returns.push(parts.total);
        out.details.push(Detail {
            task_error: parts.task_error,
            smoothness: parts.smoothness,
            ik_failures: parts.failures,
            surface: aw.surface,
            trajectories: trajectories.then(|| Trajectories {
                commanded: [points(&commanded[0]), points(&commanded[1])],
                reached: [points(&ex.reached[0]), points(&ex.reached[1])],
                joints: ex.joints.clone(),
            }),
        });
    }
    out.elapsed_s = start.elapsed().as_secs_f64();
    Ok(out)
}

pub fn run(a: &EvaluateArgs) -> Result<(), String> {
    let path = &a.samples;
    let samples: Samples = files::read(path, |s: &Samples| s.schema.as_str(), SAMPLES_SCHEMA)?;
    let task = TaskKind::parse(&a.task)?;
    if task.name() != samples.task {
        return Err(format!("rl evaluate: --task {} but {path} holds samples of {}", task.name(), samples.task));
    }
    let n = samples.rollouts.len();
    let range = match &a.range {
        Some(r) => parse_range(r, n)?,
        None => [0, n],
    };
    let returns = evaluate(task, &samples, range, a.trajectories).map_err(|e| format!("{path}: {e}"))?;
    files::write(&a.out, &returns)
}
