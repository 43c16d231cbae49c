//! `skillfmu`: the project's command-line tool.
//!
//! - `skillfmu learn dmp --demo A.csv … --out model.json`: learn a skill (DMP with LWR or GPR
//!   forcing, quaternion or Riemannian orientation, stiffness from k_* or sEMG columns).
//! - `skillfmu rollout --model model.json --out rollout.csv`: reproduce / generalise it.
//! - `skillfmu learn promp --demo A.csv …` / `skillfmu learn symmetry --arm1 … --arm2 …`: one
//!   arm's ProMP and the symmetry surface of two arms (equations.md §H.1, §H.4).
//! - `skillfmu pack CartesianDmp --model model.json --out my.fmu`: ship it as an FMU
//!   (`pack SymmetricProMp --promp … --surface …` for the symmetric bimanual skill).
//! - `skillfmu robot eval --robot robots/wam.json < states.json > values.json`
//!   evaluates the Rust robot model (FK, Jacobian, J̇q̇, M, C q̇, G) on a batch of states; the
//!   Python cross-checks against MuJoCo and Pinocchio call it, so they test this code and not a
//!   copy of its formulas.
//! - `skillfmu rl init|sample|evaluate|update`: the steps of symmetric bimanual REPS on the two-WAM
//!   rig (equations.md §H.5–H.6), orchestrated from Python (validation/…/symmetric_rl.py).

mod args;
mod demo;
mod learn;
mod learn_bimanual;
mod learn_profile;
mod learn_promp;
mod learn_symmetry;
mod pack;
mod pack_symmetric;
mod promp_demos;
mod refine;
mod rl;
mod robot_eval;
mod rollout;

use std::process::ExitCode;

fn usage() -> String {
    format!(
        "usage:\n  {}\n  {}\n  {}\n  {}\n  {}\n  {}\n  {}\n  {}\n  skillfmu robot eval --robot <description.json>   (states as JSON on stdin, values as JSON on stdout)",
        learn::USAGE,
        learn_bimanual::USAGE,
        learn_profile::USAGE,
        learn_promp::USAGE,
        learn_symmetry::USAGE,
        rollout::USAGE,
        pack::USAGE,
        rl::USAGE
    )
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{}", usage());
        return ExitCode::SUCCESS;
    }
    let result = match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["robot", "eval", rest @ ..] => robot_eval::run(rest),
        ["learn", "dmp", rest @ ..] => learn::run(rest),
        ["learn", "bimanual", rest @ ..] => learn_bimanual::run(rest),
        ["learn", "sigma-profile", rest @ ..] => learn_profile::run(rest),
        ["learn", "promp", rest @ ..] => learn_promp::run(rest),
        ["learn", "symmetry", rest @ ..] => learn_symmetry::run(rest),
        ["rollout", rest @ ..] => rollout::run(rest),
        ["pack", rest @ ..] => pack::run(rest),
        ["rl", rest @ ..] => rl::run(rest),
        ["refine", rest @ ..] => {
            // Interim wiring until the clap subcommand enum takes `refine::RefineArgs`.
            #[derive(clap::Parser)]
            struct Refine {
                #[command(flatten)]
                args: refine::RefineArgs,
            }
            <Refine as clap::Parser>::try_parse_from(std::iter::once("skillfmu refine").chain(rest.iter().copied()))
                .map_err(|e| e.to_string())
                .and_then(|r| refine::run(&r.args))
        }
        [] => {
            println!("{}", usage());
            Ok(())
        }
        _ => Err(format!("unknown command: {}\n{}", args.join(" "), usage())),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("skillfmu: error: {e}");
            ExitCode::FAILURE
        }
    }
}
