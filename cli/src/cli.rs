//! The command line (clap derive): one subcommand per module, each module owning its `…Args`.

use clap::{Parser, Subcommand};

/// Learn skills from demonstrations, roll them out, pack them as FMUs, evaluate robot models.
#[derive(Debug, Parser)]
#[command(name = "skillfmu", version, arg_required_else_help = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Learn a model from demonstrations (DMP, bimanual DMP, Σ profile, ProMP, symmetry surface, distance mesh).
    #[command(subcommand)]
    Learn(Learn),
    Rollout(crate::rollout::RolloutArgs),
    Pack(crate::pack::PackArgs),
    /// The Rust robot model from Python (the MuJoCo / Pinocchio cross-checks); URDF import; MuJoCo scenes.
    #[command(subcommand)]
    Robot(Robot),
    /// One step of symmetric bimanual REPS on the two-WAM rig (docs/methods.md §H.5–H.6), orchestrated from
    /// Python (validation/…/symmetric_rl.py).
    #[command(subcommand)]
    Rl(crate::rl::Rl),
    /// One kinesthetic refinement update (docs/methods.md §D.3) of a demonstration table with a recorded pass.
    Refine(crate::refine::RefineArgs),
    // A further command is one variant here and one arm in `run`.
}

#[derive(Debug, Subcommand)]
pub enum Learn {
    Dmp(crate::learn::DmpArgs),
    Bimanual(crate::learn_bimanual::BimanualArgs),
    SigmaProfile(crate::learn_profile::ProfileArgs),
    Promp(crate::learn_promp::PrompArgs),
    Symmetry(crate::learn_symmetry::SymmetryArgs),
    Mesh(crate::learn_mesh::MeshArgs),
}

#[derive(Debug, Subcommand)]
pub enum Robot {
    Eval(crate::robot_eval::EvalArgs),
    Import(crate::robot_import::ImportArgs),
    Mjcf(crate::robot_mjcf::MjcfArgs),
}

impl Command {
    pub fn run(&self) -> Result<(), String> {
        match self {
            Command::Learn(Learn::Dmp(a)) => crate::learn::run(a),
            Command::Learn(Learn::Bimanual(a)) => crate::learn_bimanual::run(a),
            Command::Learn(Learn::SigmaProfile(a)) => crate::learn_profile::run(a),
            Command::Learn(Learn::Promp(a)) => crate::learn_promp::run(a),
            Command::Learn(Learn::Symmetry(a)) => crate::learn_symmetry::run(a),
            Command::Learn(Learn::Mesh(a)) => crate::learn_mesh::run(a),
            Command::Rollout(a) => crate::rollout::run(a),
            Command::Pack(a) => crate::pack::run(a),
            Command::Robot(Robot::Eval(a)) => crate::robot_eval::run(a),
            Command::Robot(Robot::Import(a)) => crate::robot_import::run(a),
            Command::Robot(Robot::Mjcf(a)) => crate::robot_mjcf::run(a),
            Command::Rl(c) => crate::rl::run(c),
            Command::Refine(a) => crate::refine::run(a),
        }
    }
}

/// A comma-separated list of numbers (`--goal 0.4,0.1,0.3`), each parsed by `str::parse::<f64>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers(pub Vec<f64>);

pub fn numbers(text: &str) -> Result<Numbers, String> {
    text.split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|_| format!("'{x}' is not a number")))
        .collect::<Result<_, _>>()
        .map(Numbers)
}

/// The command line as typed, recorded in the files a command writes (`provenance`).
pub fn provenance() -> String {
    format!("skillfmu {}", std::env::args().skip(1).collect::<Vec<_>>().join(" "))
}

#[cfg(test)]
#[path = "cli_tests.rs"]
mod tests;
