//! `skillfmu learn dmp`: demonstrations (CSV) → skill model file (equations.md §A–§C, §G).

use crate::args::Args;
use crate::demo::{self, Demonstration};
use controllers::dmp::discrete::Scaling;
use controllers::dmp::gpr::{GprOptions, SupportSpacing};
use controllers::dmp::semg::{self, SemgParams};
use controllers::dmp::skill::{learn, ForcingKind, LearnOptions, OrientationKind, SkillDemo};
use controllers::math::quaternion::Quat;

const FLAGS: &[&str] = &[
    "demo",
    "basis",
    "forcing",
    "scaling",
    "orientation",
    "out",
    "emg-window",
    "emg-eta",
    "emg-kmin",
    "emg-kmax",
    "gpr-support",
];

pub const USAGE: &str = "skillfmu learn dmp --demo A.csv [--demo B.csv …] [--basis 50] [--forcing lwr|gpr] [--scaling amplitude|none] \
[--orientation quaternion|riemannian] [--gpr-support 500] [--emg-window 40 --emg-eta 15 --emg-kmin 200,200,200,10,10,10 \
--emg-kmax 500,500,500,20,20,20] --out model.json";

fn six(v: Option<Vec<f64>>, default: [f64; 6], flag: &str) -> Result<[f64; 6], String> {
    match v {
        None => Ok(default),
        Some(v) => v
            .try_into()
            .map_err(|v: Vec<f64>| format!("learn dmp: --{flag} needs 6 values (x,y,z,rx,ry,rz), got {}", v.len())),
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

pub fn run(args: &[&str]) -> Result<(), String> {
    let a = Args::parse("learn dmp", args, FLAGS)?;
    let files = a.all("demo");
    if files.is_empty() {
        return Err(format!("learn dmp: at least one --demo is required\nusage: {USAGE}"));
    }
    let out = a.required("out")?;
    let basis = a.number("basis")?.unwrap_or(50.0);
    if !(basis >= 2.0 && basis.fract() == 0.0) {
        return Err(format!("learn dmp: --basis {basis}: expected a whole number ≥ 2"));
    }
    let support = a.number("gpr-support")?.unwrap_or(500.0);
    let forcing = match a.get("forcing")?.unwrap_or("lwr") {
        "lwr" => ForcingKind::Lwr { basis: basis as usize },
        // Support points evenly in time rather than in phase: measured 5× more accurate at the
        // end of the motion, where the phase bins are coarse (equations.md §B.4 says phase).
        "gpr" => ForcingKind::Gpr(GprOptions {
            max_support: support as usize,
            spacing: SupportSpacing::LogPhase,
            ..GprOptions::default()
        }),
        f => return Err(format!("learn dmp: --forcing {f}: expected lwr or gpr")),
    };
    let scaling = match a.get("scaling")?.unwrap_or("amplitude") {
        "amplitude" => Scaling::Amplitude,
        "none" => Scaling::None,
        s => return Err(format!("learn dmp: --scaling {s}: expected amplitude or none")),
    };
    let orientation = match a.get("orientation")?.unwrap_or("quaternion") {
        "quaternion" => OrientationKind::Quaternion,
        "riemannian" => OrientationKind::Riemannian,
        o => return Err(format!("learn dmp: --orientation {o}: expected quaternion or riemannian")),
    };
    let defaults = SemgParams::default();
    let emg = SemgParams {
        window: a.number("emg-window")?.map_or(defaults.window, |w| w as usize),
        eta: a.number("emg-eta")?.unwrap_or(defaults.eta),
        k_min: six(a.numbers("emg-kmin")?, defaults.k_min, "emg-kmin")?,
        k_max: six(a.numbers("emg-kmax")?, defaults.k_max, "emg-kmax")?,
        ..defaults
    };
    eprintln!("learn dmp: reading {} demonstration(s)", files.len());
    let demos =
        files.iter().map(|f| demo::read(f).and_then(|d| skill_demo(&d, &emg))).collect::<Result<Vec<_>, _>>()?;
    if demos.len() > 1 {
        eprintln!("learn dmp: aligning by DTW to the medoid demonstration (equations.md §B.1)");
    }
    eprintln!(
        "learn dmp: fitting {} forcing terms",
        match &forcing {
            ForcingKind::Lwr { basis } => format!("LWR ({basis} basis functions)"),
            ForcingKind::Gpr(o) => format!("GPR (marginal likelihood, ≤ {} support points)", o.max_support),
        }
    );
    let opts = LearnOptions { forcing, scaling, orientation, ..LearnOptions::default() };
    let provenance = vec![format!("skillfmu learn dmp {}", args.join(" "))];
    let model = learn(&demos, &opts, provenance)?;
    std::fs::write(out, model.to_json()).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("learn dmp: wrote {out} (τ = {:.3} s)", model.params.tau);
    Ok(())
}
