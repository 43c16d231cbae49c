//! `skillfmu learn dmp`: demonstrations (CSV) → skill model file (docs/methods.md §A–§C, §G).

use crate::cli::{numbers, Numbers};
use crate::demo::{self, Demonstration};
use clap::{Args, ValueEnum};
use controllers::dmp::discrete::Scaling;
use controllers::dmp::gpr::{GprOptions, SupportSpacing};
use controllers::dmp::semg::{self, SemgParams};
use controllers::dmp::skill::{learn, ForcingKind, LearnOptions, OrientationKind, SkillDemo};
use controllers::math::quaternion::Quat;

/// Learn a skill from demonstration CSVs (t, x,y,z, qw,qx,qy,qz, k_* or emg1..emgD, or j1..jn): a DMP with
/// rollout least-squares (default), least-squares, LWR or GPR forcing, quaternion or Riemannian orientation, stiffness from k_* or sEMG columns.
#[derive(Args, Debug)]
pub struct DmpArgs {
    /// A demonstration CSV (repeat the flag for several; aligned by DTW to the medoid, §B.1)
    #[arg(long = "demo", value_name = "CSV", required = true)]
    pub demos: Vec<String>,
    /// Basis functions per DMP dimension (rollout, least-squares and LWR forcing)
    #[arg(long, default_value_t = 50.0, allow_hyphen_values = true)]
    pub basis: f64,
    #[arg(long, value_enum, default_value_t = Forcing::Rollout)]
    pub forcing: Forcing,
    /// Relative ridge of the least-squares fits (rollout, ls): λ = ridge · tr(AᵀA)/N (§A.4; values below 1e-12 act as 1e-12)
    #[arg(long, default_value_t = DEFAULT_RIDGE, allow_hyphen_values = true)]
    pub ridge: f64,
    #[arg(long, value_enum, default_value_t = ScalingArg::Amplitude)]
    pub scaling: ScalingArg,
    #[arg(long, value_enum, default_value_t = Orientation::Quaternion)]
    pub orientation: Orientation,
    /// At most this many GPR support points
    #[arg(long, default_value_t = 500.0, allow_hyphen_values = true)]
    pub gpr_support: f64,
    /// sEMG envelope window (samples, §G)
    #[arg(long, allow_hyphen_values = true)]
    pub emg_window: Option<f64>,
    /// sEMG co-contraction gain η (§G)
    #[arg(long, allow_hyphen_values = true)]
    pub emg_eta: Option<f64>,
    /// Stiffness at rest, x,y,z,rx,ry,rz (§G)
    #[arg(long, value_name = "K1,..,K6", value_parser = numbers, allow_hyphen_values = true)]
    pub emg_kmin: Option<Numbers>,
    /// Stiffness at full co-contraction, x,y,z,rx,ry,rz (§G)
    #[arg(long, value_name = "K1,..,K6", value_parser = numbers, allow_hyphen_values = true)]
    pub emg_kmax: Option<Numbers>,
    /// The model file to write
    #[arg(long, value_name = "JSON")]
    pub out: String,
}

/// `--ridge` default: the smallest regularisation of §A.4 (see docs/methods.md §A.4 for its measurement).
pub const DEFAULT_RIDGE: f64 = controllers::dmp::skill::learn::DEFAULT_RIDGE;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Forcing {
    /// RBF weights whose rollout from rest is closest to the demonstration, the start pinned (§A.4; the default)
    Rollout,
    /// RBF weights by locally weighted regression (§A.4)
    Lwr,
    /// RBF weights by one ridge least-squares fit of all weights (§A.4)
    Ls,
    /// Gaussian-process regression (§B)
    Gpr,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ScalingArg {
    Amplitude,
    None,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Orientation {
    Quaternion,
    Riemannian,
}

fn six(v: Option<&Numbers>, default: [f64; 6], flag: &str) -> Result<[f64; 6], String> {
    match v {
        None => Ok(default),
        Some(Numbers(v)) => v
            .as_slice()
            .try_into()
            .map_err(|_| format!("learn dmp: --{flag} needs 6 values (x,y,z,rx,ry,rz), got {}", v.len())),
    }
}

/// One CSV demonstration → the learner's input (stiffness from k_* columns or from sEMG, §G).
fn skill_demo(d: &Demonstration, emg: &SemgParams) -> Result<SkillDemo, String> {
    let stiffness = if !d.stiffness.is_empty() {
        if d.stiffness.len() != 6 {
            return Err(format!(
                "{}: {} stiffness columns ({}); a Cartesian skill needs 6 (x, y, z, rx, ry, rz, in that order)",
                d.path,
                d.stiffness.len(),
                d.stiffness.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ")
            ));
        }
        Some((0..d.t.len()).map(|k| std::array::from_fn(|i| d.stiffness[i].1[k])).collect())
    } else if !d.emg.is_empty() {
        Some(semg::stiffness(&d.emg, emg).map_err(|e| format!("{}: {e}", d.path))?.k)
    } else {
        None
    };
    Ok(SkillDemo {
        t: d.t.clone(),
        position: d.position.clone(),
        orientation: d.orientation.as_ref().map(|q| q.iter().map(|&a| Quat::from_array(a)).collect()),
        stiffness,
        joints: (!d.joints.is_empty()).then(|| d.joints.clone()),
    })
}

pub fn run(a: &DmpArgs) -> Result<(), String> {
    let files = &a.demos;
    let out = &a.out;
    let basis = a.basis;
    if !(basis >= 2.0 && basis.fract() == 0.0) {
        return Err(format!("learn dmp: --basis {basis}: expected a whole number ≥ 2"));
    }
    let support = a.gpr_support;
    if !(a.ridge >= 0.0 && a.ridge.is_finite()) {
        return Err(format!("learn dmp: --ridge {}: expected a finite number ≥ 0", a.ridge));
    }
    let forcing = match a.forcing {
        Forcing::Lwr => ForcingKind::Lwr { basis: basis as usize },
        Forcing::Ls => ForcingKind::LeastSquares { basis: basis as usize, ridge: a.ridge },
        Forcing::Rollout => ForcingKind::Rollout { basis: basis as usize, ridge: a.ridge },
        // Support points evenly in time rather than in phase: measured 5× more accurate at the
        // end of the motion, where the phase bins are coarse (docs/methods.md §B.4 says phase).
        Forcing::Gpr => ForcingKind::Gpr(GprOptions {
            max_support: support as usize,
            spacing: SupportSpacing::LogPhase,
            ..GprOptions::default()
        }),
    };
    let scaling = match a.scaling {
        ScalingArg::Amplitude => Scaling::Amplitude,
        ScalingArg::None => Scaling::None,
    };
    let orientation = match a.orientation {
        Orientation::Quaternion => OrientationKind::Quaternion,
        Orientation::Riemannian => OrientationKind::Riemannian,
    };
    let defaults = SemgParams::default();
    let emg = SemgParams {
        window: a.emg_window.map_or(defaults.window, |w| w as usize),
        eta: a.emg_eta.unwrap_or(defaults.eta),
        k_min: six(a.emg_kmin.as_ref(), defaults.k_min, "emg-kmin")?,
        k_max: six(a.emg_kmax.as_ref(), defaults.k_max, "emg-kmax")?,
        ..defaults
    };
    eprintln!("learn dmp: reading {} demonstration(s)", files.len());
    let demos =
        files.iter().map(|f| demo::read(f).and_then(|d| skill_demo(&d, &emg))).collect::<Result<Vec<_>, _>>()?;
    if demos.len() > 1 {
        eprintln!("learn dmp: aligning by DTW to the medoid demonstration (docs/methods.md §B.1)");
    }
    eprintln!(
        "learn dmp: fitting {} forcing terms",
        match &forcing {
            ForcingKind::Lwr { basis } => format!("LWR ({basis} basis functions)"),
            ForcingKind::LeastSquares { basis, ridge } => {
                format!("ridge least squares ({basis} basis functions, ridge {ridge:e})")
            }
            ForcingKind::Rollout { basis, ridge } => {
                format!("rollout least squares ({basis} basis functions, ridge {ridge:e}, start pinned)")
            }
            ForcingKind::Gpr(o) => format!("GPR (marginal likelihood, ≤ {} support points)", o.max_support),
        }
    );
    let opts = LearnOptions { forcing, scaling, orientation, ..LearnOptions::default() };
    let provenance = vec![crate::cli::provenance()];
    let model = learn(&demos, &opts, provenance)?;
    std::fs::write(out, model.to_json()).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("learn dmp: wrote {out} (τ = {:.3} s)", model.params.tau);
    Ok(())
}
