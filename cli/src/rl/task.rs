//! The two tasks of seed 000 §5.3 on the two-WAM rig (robots/rig_wam2.json, bases at y = ±0.4 m,
//! both facing +x): the synthetic demonstrations, the targets of Test 1 (via-points) and Test 2
//! (mid-point path), and the fixed parts of a rollout (time grid, tool orientation, start
//! configuration). Everything here is deterministic.
//!
//! Choices (seed 000 gives no numbers for these; the text of §5.3 is cut off in our copy):
//! - The nominal motion of arm 1 is a reach toward the mid-plane with a lift (a "pick up a box with
//!   both hands" motion): from (0.45, 0.30, 0.00) to (0.55, 0.15, 0.20) m with a minimum-jerk profile
//!   and a 10 cm sin(πs) bump in z; arm 2 does the mirror image about the rig's mid-plane y = 0.
//! - 8 demonstrations per arm, 100 samples each: the nominal motion plus smooth perturbations
//!   Σⱼ aⱼ sin(jπs), j = 1..3, aⱼ ~ N(0, (2 cm)²) per coordinate (this is the exploration the ProMP
//!   learns, §H.1); arm 2's demonstration k is the reflection of arm 1's plus an independent 1 mm
//!   perturbation, so the per-demonstration plane estimates (§H.4) have a non-zero spread. The
//!   demonstrations use one fixed seed: every experiment seed starts from the same initial policy and
//!   the spread across seeds is that of the learning alone.
//! - Both tools point straight down (tool z = −world z, tool x = world x): this orientation is its own
//!   mirror image about y = 0 (H R H = R for H = diag(1, −1, 1)), so a reflected position trajectory
//!   is a complete symmetric pose trajectory. Orientation is not learned (the ProMPs are 3-D, §H.1).

use controllers::numerics::Rng;
use controllers::promp::Surface;
use controllers::robot::{Frame, Rig};
use nalgebra::{Matrix3, Vector3};

/// Rollout time grid: T evenly spaced normalised times s = k/(T − 1) (§H.1). 15 steps keep one
/// rollout (2 × 15 analytic IK solves of ≈ 0.6 ms, §I.2) near 20 ms, so the campaign of
/// 8 cases × 10 seeds × 30 iterations × 26 rollouts fits the time budget on 2 cores.
pub const N_STEPS: usize = 15;
/// Samples per synthetic demonstration.
pub const DEMO_SAMPLES: usize = 100;
pub const N_DEMOS: usize = 8;
/// Seed of the synthetic demonstrations (fixed, see the module comment).
pub const DEMO_SEED: u64 = 0x5EED_0000;
/// Amplitude (std) of the demonstrations' smooth perturbations, arm 1 [m].
pub const DEMO_STD: f64 = 0.02;
/// Independent perturbation of arm 2's demonstrations [m].
pub const DEMO_ASYMMETRY_STD: f64 = 0.001;

const START: [f64; 3] = [0.45, 0.30, 0.00];
const END: [f64; 3] = [0.55, 0.15, 0.20];
const LIFT: f64 = 0.10;

/// Test 1: via-points of arm 1 at grid steps 5 and 10 (s = 5/14 ≈ 0.36, 10/14 ≈ 0.71), as offsets from the nominal
/// motion (4–7 cm, larger than the demonstrations' spread, so the task needs learning); arm 2's are
/// their reflections about y = 0.
pub const VIA_STEPS: [usize; 2] = [5, 10];
const VIA_OFFSETS: [[f64; 3]; 2] = [[0.04, -0.05, 0.06], [-0.03, 0.04, 0.05]];

/// Test 2: the mid-point path is the demonstrations' nominal mid-point path (x(s), 0, z(s)) pushed
/// forward by 6 cm·sin(πs) and up by 8 cm·sin(πs). It lies in y = 0: the mid-point of two points
/// mirrored about y = 0 always does, so Symmetric Learning can solve it exactly.
const PATH_BUMP: [f64; 3] = [0.06, 0.0, 0.08];

/// Test 1 with an optimum that is deliberately not symmetric (§K.7 campaign): arm 2's via-points are
/// the mirrors of arm 1's moved up by 6 cm. A mirror-symmetric rollout can only split that
/// difference (each arm 3 cm off in z at each via-point: E ≥ 4 × (0.03 m)² = 3.6e-3 m², against
/// E = 5.3e-2 m² of the initial policy, cli/src/rl/tests.rs), so Symmetric Learning stalls above it
/// and the soft prior must not.
pub const ASYM_SHIFT: [f64; 3] = [0.0, 0.0, 0.06];

/// Which task a run learns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskKind {
    /// Both end effectors pass through their via-points.
    Test1,
    /// The mid-point of the two end effectors follows a path.
    Test2,
    /// Test 1 with arm 2's via-points moved by [`ASYM_SHIFT`]: the optimum is not symmetric.
    Test1Asym,
}

impl TaskKind {
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "test1" => Ok(Self::Test1),
            "test2" => Ok(Self::Test2),
            "test1asym" => Ok(Self::Test1Asym),
            _ => Err(format!("--task {s}: expected test1, test2 or test1asym")),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Self::Test1 => "test1",
            Self::Test2 => "test2",
            Self::Test1Asym => "test1asym",
        }
    }
}

fn min_jerk(s: f64) -> f64 {
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// Arm 1's nominal end-effector position at normalised time s.
pub fn nominal(s: f64) -> Vector3<f64> {
    let (a, b) = (Vector3::from(START), Vector3::from(END));
    a + (b - a) * min_jerk(s) + Vector3::z() * LIFT * (std::f64::consts::PI * s).sin()
}

/// The rig's mid-plane y = 0 with the normal toward arm 1 (the §H.4 sign convention).
pub fn true_plane() -> Surface {
    Surface::Plane { n: [0.0, 1.0, 0.0], d: 0.0 }
}

/// Tilt and shift of the deliberately wrong initial surface (the H.6 prototype's 10°, 5 cm).
pub const WRONG_TILT_DEG: f64 = 10.0;
pub const WRONG_SHIFT_M: f64 = 0.05;

/// The true plane tilted by 10° about the x axis (the direction both arms face) and moved 5 cm
/// along its normal toward arm 1: `n = (0, cos 10°, sin 10°)`, `nᵀx = 0.05`.
pub fn wrong_plane() -> Surface {
    let t = WRONG_TILT_DEG.to_radians();
    Surface::Plane { n: [0.0, t.cos(), t.sin()], d: -WRONG_SHIFT_M }
}

/// Where the robot works: errors of an estimated plane are measured here (see [`plane_error`]).
pub fn workspace_centre() -> Vector3<f64> {
    0.5 * (Vector3::from(START) + Vector3::from(END)).component_mul(&Vector3::new(1.0, 0.0, 1.0))
}

/// (angle between the normals in degrees, distance in m from the workspace centre — a point of the
/// true plane — to the estimated plane). The plane's orientation sign does not matter.
pub fn plane_error(est: &Surface) -> Result<(f64, f64), String> {
    let Surface::Plane { n, d } = *est else {
        return Err(format!("plane error: {est:?} is not a plane"));
    };
    let Surface::Plane { n: n_true, .. } = true_plane() else { unreachable!("the true surface is a plane") };
    let n = Vector3::from(n);
    let angle = n.dot(&Vector3::from(n_true)).abs().min(1.0).acos().to_degrees();
    Ok((angle, (n.dot(&workspace_centre()) + d).abs()))
}

/// Mirror image about y = 0.
pub fn mirror(p: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(p.x, -p.y, p.z)
}

fn perturbation(rng: &mut Rng, std: f64) -> [[f64; 3]; 3] {
    std::array::from_fn(|_| std::array::from_fn(|_| std * rng.normal()))
}

fn perturbed(a: &[[f64; 3]; 3], s: f64) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    for (j, aj) in a.iter().enumerate() {
        v += Vector3::from(*aj) * ((j + 1) as f64 * std::f64::consts::PI * s).sin();
    }
    v
}

/// The synthetic demonstrations (arm 1, arm 2), [`N_DEMOS`] each, [`DEMO_SAMPLES`] samples.
pub fn demonstrations() -> (Vec<Vec<[f64; 3]>>, Vec<Vec<[f64; 3]>>) {
    let mut rng = Rng::new(DEMO_SEED);
    let times = controllers::promp::normalised_times(DEMO_SAMPLES);
    let (mut d1, mut d2) = (Vec::new(), Vec::new());
    for _ in 0..N_DEMOS {
        let (a, b) = (perturbation(&mut rng, DEMO_STD), perturbation(&mut rng, DEMO_ASYMMETRY_STD));
        let arm1: Vec<Vector3<f64>> = times.iter().map(|&s| nominal(s) + perturbed(&a, s)).collect();
        d2.push(arm1.iter().zip(&times).map(|(p, &s)| (mirror(p) + perturbed(&b, s)).into()).collect());
        d1.push(arm1.iter().map(|p| (*p).into()).collect());
    }
    (d1, d2)
}

/// Test 1's via-points per arm: `[arm][k]` at grid step [`VIA_STEPS`]`[k]`.
pub fn via_points() -> [[Vector3<f64>; 2]; 2] {
    let arm1: [Vector3<f64>; 2] =
        std::array::from_fn(|k| nominal(VIA_STEPS[k] as f64 / (N_STEPS - 1) as f64) + Vector3::from(VIA_OFFSETS[k]));
    [arm1, arm1.map(|p| mirror(&p))]
}

/// The via-points of a via-point task ([`via_points`], arm 2's moved by [`ASYM_SHIFT`] for Test1Asym).
pub fn via_points_of(task: TaskKind) -> [[Vector3<f64>; 2]; 2] {
    let [a1, a2] = via_points();
    match task {
        TaskKind::Test1Asym => [a1, a2.map(|p| p + Vector3::from(ASYM_SHIFT))],
        _ => [a1, a2],
    }
}

/// Test 2's mid-point path at normalised time s.
pub fn mid_path(s: f64) -> Vector3<f64> {
    let m = nominal(s);
    Vector3::new(m.x, 0.0, m.z) + Vector3::from(PATH_BUMP) * (std::f64::consts::PI * s).sin()
}

/// Tool orientation of both arms (pointing down, see the module comment).
pub fn tool_rotation() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0))
}

pub fn target_frame(p: &Vector3<f64>) -> Frame {
    Frame { r: tool_rotation(), p: *p }
}

/// Start configurations that warm-start each arm's first IK solve. Each is the IK solution of the
/// arm's nominal start pose chosen (among those reached from 128 sign patterns of a ready pose) for a
/// smooth nominal motion (joint second differences < 0.005 rad² on a 21-step grid, 0.011 on the
/// 15-step one) with the largest distance to the
/// joint limits along it (arm 1: 0.26 rad, arm 2: 0.69 rad; the limits of joint 5, [−4.76, 1.24], are
/// not symmetric, so the arms do not use mirrored configurations). A generic ready pose put joint 6
/// at its limit and made step 1 jump 0.7 rad across the swivel.
pub const HOME: [[f64; 7]; 2] =
    [[-0.99, 1.74, 1.79, 2.33, -0.79, 0.36, -2.3], [-0.42, 1.12, 0.9, 2.41, -1.28, -0.83, -1.9]];

/// The rig, from the repository's description (compiled in, so the CLI works from any directory).
pub fn rig() -> Result<Rig, String> {
    let robot = |name: &str| match name {
        "wam" => Ok(include_str!("../../../robots/wam.json").to_string()),
        _ => Err(format!("rig_wam2.json: robot '{name}' is not compiled into skillfmu rl")),
    };
    Rig::from_json(include_str!("../../../robots/rig_wam2.json"), "robots/rig_wam2.json", robot).map_err(String::from)
}
