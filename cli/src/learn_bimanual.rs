//! `skillfmu learn bimanual --left L.csv --right R.csv --out model.json`: two time-synchronous arm
//! demonstrations → absolute/relative speed-scaled DMPs (docs/methods.md §D.1, §E.1).

use crate::cli::{numbers, Numbers};
use crate::demo::{self, Demonstration};
use clap::Args;
use controllers::dmp::bimanual::{ArmPose, BimanualDmp};
use controllers::dmp::bimanual_file::BimanualFile;
use controllers::dmp::pose_pair::SsConfig;
use controllers::math::quaternion::Quat;
use nalgebra::Vector3;

/// Learn a bimanual skill from two time-synchronous arm demonstrations (CSV t,x,y,z,qw,qx,qy,qz each):
/// absolute/relative speed-scaled DMPs (docs/methods.md §D.1, §E.1).
#[derive(Args, Debug)]
pub struct BimanualArgs {
    /// Left arm's demonstration CSV
    #[arg(long, value_name = "CSV")]
    pub left: String,
    /// Right arm's demonstration CSV, sampled at the same times
    #[arg(long, value_name = "CSV")]
    pub right: String,
    /// Basis functions per DMP dimension
    #[arg(long, default_value_t = 50.0, allow_hyphen_values = true)]
    pub basis: f64,
    /// Rotation offset of the relative frame, away from 180° relative rotations
    #[arg(long, value_name = "QW,QX,QY,QZ", value_parser = numbers, allow_hyphen_values = true)]
    pub offset: Option<Numbers>,
    /// The model file to write
    #[arg(long, value_name = "JSON")]
    pub out: String,
}

fn poses(d: &Demonstration) -> Result<Vec<ArmPose>, String> {
    let (Some(p), Some(q)) = (&d.position, &d.orientation) else {
        return Err(format!("{}: a bimanual demonstration needs x,y,z and qw,qx,qy,qz columns", d.path));
    };
    Ok(p.iter().zip(q).map(|(p, q)| ArmPose { p: Vector3::from(*p), q: Quat::from_array(*q) }).collect())
}

pub fn run(a: &BimanualArgs) -> Result<(), String> {
    let (left, right) = (demo::read(&a.left)?, demo::read(&a.right)?);
    let out = &a.out;
    if left.t.len() != right.t.len() || left.t.iter().zip(&right.t).any(|(x, y)| (x - y).abs() > 1e-9 * (1.0 + x.abs()))
    {
        return Err(format!(
            "learn bimanual: {} and {} must be sampled at the same times (arm demonstrations are recorded together)",
            left.path, right.path
        ));
    }
    let basis = a.basis;
    if !(basis >= 2.0 && basis.fract() == 0.0) {
        return Err(format!("learn bimanual: --basis {basis}: expected a whole number ≥ 2"));
    }
    let offset = match a.offset.as_ref().map(|n| &n.0) {
        None => Quat::IDENTITY,
        Some(v) if v.len() == 4 => Quat::from_array([v[0], v[1], v[2], v[3]]).normalized(),
        Some(v) => return Err(format!("learn bimanual: --offset needs 4 values (qw,qx,qy,qz), got {}", v.len())),
    };
    eprintln!("learn bimanual: absolute/relative coordinates of {} samples (docs/methods.md §E.1)", left.t.len());
    let config = SsConfig { n_basis: basis as usize, ..SsConfig::default() };
    let (dmp, report) = BimanualDmp::learn(&left.t, &poses(&left)?, &poses(&right)?, config, offset)?;
    if report.near_pi {
        eprintln!(
            "learn bimanual: warning: the relative rotation reaches {:.1}°, near 180° where the absolute orientation is ill-defined; consider --offset",
            report.max_relative_angle.to_degrees()
        );
    }
    let file = BimanualFile::new(dmp.model(), vec![crate::cli::provenance()]);
    std::fs::write(out, file.to_json()).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("learn bimanual: wrote {out}");
    Ok(())
}
