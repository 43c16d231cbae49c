//! `skillfmu learn bimanual --left L.csv --right R.csv --out model.json`: two time-synchronous arm
//! demonstrations → absolute/relative speed-scaled DMPs (equations.md §D.1, §E.1).

use crate::args::Args;
use crate::demo::{self, Demonstration};
use controllers::dmp::bimanual::{ArmPose, BimanualDmp};
use controllers::dmp::bimanual_file::BimanualFile;
use controllers::dmp::pose_pair::SsConfig;
use controllers::math::quaternion::Quat;
use nalgebra::Vector3;

const FLAGS: &[&str] = &["left", "right", "basis", "out", "offset"];

pub const USAGE: &str =
    "skillfmu learn bimanual --left L.csv --right R.csv [--basis 50] [--offset qw,qx,qy,qz] --out model.json   (CSV: t,x,y,z,qw,qx,qy,qz)";

fn poses(d: &Demonstration) -> Result<Vec<ArmPose>, String> {
    let (Some(p), Some(q)) = (&d.position, &d.orientation) else {
        return Err(format!("{}: a bimanual demonstration needs x,y,z and qw,qx,qy,qz columns", d.path));
    };
    Ok(p.iter().zip(q).map(|(p, q)| ArmPose { p: Vector3::from(*p), q: Quat::from_array(*q) }).collect())
}

pub fn run(args: &[&str]) -> Result<(), String> {
    let a = Args::parse("learn bimanual", args, FLAGS)?;
    let (left, right) = (demo::read(a.required("left")?)?, demo::read(a.required("right")?)?);
    let out = a.required("out")?;
    if left.t.len() != right.t.len() || left.t.iter().zip(&right.t).any(|(x, y)| (x - y).abs() > 1e-9 * (1.0 + x.abs()))
    {
        return Err(format!(
            "learn bimanual: {} and {} must be sampled at the same times (arm demonstrations are recorded together)",
            left.path, right.path
        ));
    }
    let basis = a.number("basis")?.unwrap_or(50.0);
    if !(basis >= 2.0 && basis.fract() == 0.0) {
        return Err(format!("learn bimanual: --basis {basis}: expected a whole number ≥ 2"));
    }
    let offset = match a.numbers("offset")? {
        None => Quat::IDENTITY,
        Some(v) if v.len() == 4 => Quat::from_array([v[0], v[1], v[2], v[3]]).normalized(),
        Some(v) => return Err(format!("learn bimanual: --offset needs 4 values (qw,qx,qy,qz), got {}", v.len())),
    };
    eprintln!("learn bimanual: absolute/relative coordinates of {} samples (equations.md §E.1)", left.t.len());
    let config = SsConfig { n_basis: basis as usize, ..SsConfig::default() };
    let (dmp, report) = BimanualDmp::learn(&left.t, &poses(&left)?, &poses(&right)?, config, offset)?;
    if report.near_pi {
        eprintln!(
            "learn bimanual: warning: the relative rotation reaches {:.1}°, near 180° where the absolute orientation is ill-defined; consider --offset",
            report.max_relative_angle.to_degrees()
        );
    }
    let file = BimanualFile::new(dmp.model(), vec![format!("skillfmu learn bimanual {}", args.join(" "))]);
    std::fs::write(out, file.to_json()).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("learn bimanual: wrote {out}");
    Ok(())
}
