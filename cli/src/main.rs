//! `skillfmu`: the project's command-line tool.
//!
//! - `skillfmu robot eval --robot robots/wam.json < states.json > values.json`
//!   evaluates the Rust robot model (FK, Jacobian, J̇q̇, M, C q̇, G) on a batch of states; the
//!   Python cross-checks against MuJoCo and Pinocchio call it, so they test this code and not a
//!   copy of its formulas.

mod demo;
mod robot_eval;

use std::process::ExitCode;

fn usage() -> &'static str {
    "usage: skillfmu robot eval --robot <description.json>   (states as JSON on stdin, values as JSON on stdout)"
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["robot", "eval", rest @ ..] => robot_eval::run(rest),
        ["--help"] | ["-h"] | [] => {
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
