//! Returns of Test 1 and Test 2 (seed 000 §5.3; maximised by REPS, docs/methods.md §H.5), computed from
//! what the robots reached (forward kinematics of the IK joint trajectories), not from the commanded
//! positions: a rollout is judged by what the arms do.
//!
//! `R = −E − α S − P F` with
//! - E, the task error [m²]: Test 1 `Σ_arm Σ_v ‖p_arm(s_v) − v_arm,v‖²` over the via-points;
//!   (Test1Asym: arm 2's via-points moved up 4 cm, task.rs); Test 2 `Σ_t ‖(p₁,t + p₂,t)/2 − c(s_t)‖²` over the time grid;
//! - S, the smoothness/effort term [rad²]: `Σ_arm Σ_t ‖q_{t+1} − 2q_t + q_{t−1}‖²` (joint second
//!   differences: large for jerky motions and IK branch jumps), weight α = 1e-3 m²/rad² (≈ 3e-5 for
//!   the demonstrated motion, small next to the initial E ≈ 1e-2 but it rules out wild joint motion
//!   once E is small);
//! - F, the number of time steps at which the IK failed (unreachable or only outside the joint
//!   limits, §I.2), penalty P = 0.1 m² each (more than the initial task error of a whole rollout).

use super::task::{mid_path, via_points_of, TaskKind, N_STEPS, VIA_STEPS};
use nalgebra::Vector3;

pub const SMOOTHNESS_WEIGHT: f64 = 1e-3;
pub const FAILURE_PENALTY: f64 = 0.1;

/// What one rollout did, per arm: reached end-effector positions and joint trajectory on the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Executed {
    pub reached: [Vec<Vector3<f64>>; 2],
    pub joints: [Vec<[f64; 7]>; 2],
    pub failures: [usize; 2],
}

/// The parts of a return.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReturnParts {
    pub total: f64,
    pub task_error: f64,
    pub smoothness: f64,
    pub failures: usize,
}

pub fn smoothness(joints: &[[f64; 7]]) -> f64 {
    joints.windows(3).map(|w| (0..7).map(|j| (w[2][j] - 2.0 * w[1][j] + w[0][j]).powi(2)).sum::<f64>()).sum()
}

pub fn task_error(task: TaskKind, reached: &[Vec<Vector3<f64>>; 2]) -> Result<f64, String> {
    if reached.iter().any(|r| r.len() != N_STEPS) {
        return Err(format!(
            "reward: trajectories of {} and {} steps, {N_STEPS} expected",
            reached[0].len(),
            reached[1].len()
        ));
    }
    Ok(match task {
        TaskKind::Test1 | TaskKind::Test1Asym => {
            let via = via_points_of(task);
            (0..2)
                .map(|a| VIA_STEPS.iter().zip(&via[a]).map(|(&t, v)| (reached[a][t] - v).norm_squared()).sum::<f64>())
                .sum()
        }
        TaskKind::Test2 => (0..N_STEPS)
            .map(|t| {
                let s = t as f64 / (N_STEPS - 1) as f64;
                (0.5 * (reached[0][t] + reached[1][t]) - mid_path(s)).norm_squared()
            })
            .sum(),
    })
}

pub fn evaluate(task: TaskKind, ex: &Executed) -> Result<ReturnParts, String> {
    let task_error = task_error(task, &ex.reached)?;
    let smooth = smoothness(&ex.joints[0]) + smoothness(&ex.joints[1]);
    let failures = ex.failures[0] + ex.failures[1];
    let total = -task_error - SMOOTHNESS_WEIGHT * smooth - FAILURE_PENALTY * failures as f64;
    if !total.is_finite() {
        return Err(format!("reward: return {total} is not finite (task error {task_error}, smoothness {smooth})"));
    }
    Ok(ReturnParts { total, task_error, smoothness: smooth, failures })
}
