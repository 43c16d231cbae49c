//! `skillfmu rollout`: a skill model → a sampled trajectory (CSV: the demonstration columns plus
//! velocities and accelerations).

use crate::cli::{numbers, Numbers};
use clap::Args;
use controllers::dmp::canonical::Speed;
use controllers::dmp::skill::{Skill, SkillModel};
use controllers::math::quaternion::Quat;
use std::fmt::Write;

/// Reproduce or generalise a learned skill (`learn dmp` or `learn bimanual`): a sampled trajectory as CSV
/// (the demonstration columns plus velocities, accelerations and the phase).
#[derive(Args, Debug)]
pub struct RolloutArgs {
    /// The model file
    #[arg(long, value_name = "JSON")]
    pub model: String,
    /// Sample period (s)
    #[arg(long, default_value = "0.001", allow_hyphen_values = true)]
    pub dt: f64,
    /// A new goal: x,y,z[,qw,qx,qy,qz], or j1,…,jn for a joint skill
    #[arg(long, value_name = "X,Y,Z[,QW,QX,QY,QZ]", value_parser = numbers, allow_hyphen_values = true)]
    pub goal: Option<Numbers>,
    /// Temporal scaling: the motion's duration τ (s; docs/methods.md §A.6)
    #[arg(long, allow_hyphen_values = true)]
    pub tau: Option<f64>,
    /// Rollout length (s; default 1.2 τ)
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// The CSV to write
    #[arg(long, value_name = "CSV")]
    pub out: String,
}

pub fn run(a: &RolloutArgs) -> Result<(), String> {
    let path = &a.model;
    let out = &a.out;
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let dt = a.dt;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(format!("rollout: --dt {dt} must be > 0"));
    }
    if text.contains(controllers::dmp::bimanual_file::BIMANUAL_FORMAT) {
        return bimanual(&text, path, a, dt, out);
    }
    let mut skill = Skill::new(SkillModel::from_json(&text, path)?)?;
    if let Some(tau) = a.tau {
        if !(tau > 0.0 && tau.is_finite()) {
            return Err(format!("rollout: --tau {tau} must be > 0"));
        }
        skill.canonical_mut().tau = tau; // temporal scaling (docs/methods.md §A.6)
    }
    if let Some(Numbers(goal)) = &a.goal {
        set_goal(&mut skill, goal)?;
    }
    skill.refresh(Speed::NOMINAL);
    // Long enough for the phase to decay and the motion to settle unless told otherwise.
    let duration = a.duration.unwrap_or(1.2 * skill.canonical().tau);
    let steps = (duration / dt).round() as usize;
    let mut csv = header(&skill);
    for k in 0..=steps {
        if k > 0 {
            skill.step(dt, Speed::NOMINAL);
        }
        row(&mut csv, k as f64 * dt, &skill);
    }
    std::fs::write(out, csv).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("rollout: wrote {out} ({} samples, dt = {dt} s)", steps + 1);
    Ok(())
}

fn set_goal(skill: &mut Skill, goal: &[f64]) -> Result<(), String> {
    if let Some(j) = skill.joints.as_mut() {
        return j.set_goal(goal).map_err(|e| e.to_string());
    }
    match goal.len() {
        3 | 7 => {
            if let Some(p) = skill.position.as_mut() {
                p.set_goal(&goal[..3])?;
            }
            if goal.len() == 7 {
                let o =
                    skill.orientation.as_mut().ok_or("rollout: --goal has an orientation but the model has none")?;
                o.set_goal(Quat::from_array([goal[3], goal[4], goal[5], goal[6]]))?;
            }
            Ok(())
        }
        n => Err(format!("rollout: --goal has {n} values; expected x,y,z or x,y,z,qw,qx,qy,qz")),
    }
}

fn header(s: &Skill) -> String {
    let mut h = vec!["t".to_string()];
    if s.position.is_some() {
        h.extend(["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"].map(String::from));
    }
    if s.orientation.is_some() {
        h.extend(["qw", "qx", "qy", "qz", "wx", "wy", "wz", "dwx", "dwy", "dwz"].map(String::from));
    }
    if s.stiffness.is_some() {
        h.extend(["k_x", "k_y", "k_z", "k_rx", "k_ry", "k_rz"].map(String::from));
    }
    if let Some(j) = &s.joints {
        for prefix in ["j", "jd", "jdd"] {
            h.extend((1..=j.dims()).map(|i| format!("{prefix}{i}")));
        }
    }
    h.push("phase".into());
    h.join(",") + "\n"
}

fn row(csv: &mut String, t: f64, s: &Skill) {
    let mut v: Vec<f64> = vec![t];
    if let Some(p) = &s.position {
        v.extend(p.y().iter().chain(p.yd()).chain(p.ydd()));
    }
    if let Some(o) = &s.orientation {
        let q = o.q();
        v.extend([q.w, q.x, q.y, q.z]);
        v.extend(o.omega().iter().chain(o.omega_dot().iter()));
    }
    if let Some((k, _, _)) = s.stiffness() {
        v.extend(k);
    }
    if let Some(j) = &s.joints {
        v.extend(j.y().iter().chain(j.yd()).chain(j.ydd()));
    }
    v.push(s.phase());
    let fields: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    let _ = writeln!(csv, "{}", fields.join(","));
}

/// A bimanual model: both arms and the absolute/relative coordinates (pose, velocity, acceleration).
fn bimanual(text: &str, path: &str, a: &RolloutArgs, dt: f64, out: &str) -> Result<(), String> {
    let (_, mut dmp) = controllers::dmp::bimanual_file::BimanualFile::from_json(text, path)?;
    if let Some(tau) = a.tau {
        dmp.phase_mut().set_tau(tau)?;
    }
    if a.goal.is_some() {
        return Err("rollout: --goal is not supported for bimanual models yet (use the FMU's goal inputs)".into());
    }
    let duration = a.duration.unwrap_or(1.2 * dmp.phase().tau());
    let mut header = vec!["t".to_string()];
    for c in ["arm1", "arm2", "abs", "rel"] {
        for k in [
            "x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz", "ax", "ay", "az", "dwx", "dwy",
            "dwz",
        ] {
            header.push(format!("{c}.{k}"));
        }
    }
    header.push("phase".into());
    let mut csv = header.join(",") + "\n";
    let steps = (duration / dt).round() as usize;
    for k in 0..=steps {
        if k > 0 {
            dmp.step(dt, Speed::NOMINAL);
        }
        let mut v = vec![k as f64 * dt];
        let push = |v: &mut Vec<f64>,
                    p: &nalgebra::Vector3<f64>,
                    q: &Quat,
                    vel: &controllers::dmp::bimanual::Twist,
                    acc: &controllers::dmp::bimanual::Twist| {
            v.extend(p.iter());
            v.extend([q.w, q.x, q.y, q.z]);
            v.extend(vel.linear.iter().chain(vel.angular.iter()).chain(acc.linear.iter()).chain(acc.angular.iter()));
        };
        for arm in dmp.arms() {
            push(&mut v, &arm.pose.p, &arm.pose.q, &arm.velocity, &arm.acceleration);
        }
        let (c, r, acc) = dmp.coordinates();
        push(&mut v, &c.p_a, &c.q_a, &r.abs, &acc.abs);
        push(&mut v, &c.p_r, &c.q_r, &r.rel, &acc.rel);
        v.push(dmp.phase().forward_phase());
        let fields: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        let _ = writeln!(csv, "{}", fields.join(","));
    }
    std::fs::write(out, csv).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("rollout: wrote {out} ({} samples, dt = {dt} s, bimanual)", steps + 1);
    Ok(())
}
