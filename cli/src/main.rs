//! `skillfmu`: the project's command-line tool.
//!
//! - `skillfmu learn dmp --demo A.csv … --out model.json`: learn a skill (DMP with LWR or GPR
//!   forcing, quaternion or Riemannian orientation, stiffness from k_* or sEMG columns).
//! - `skillfmu rollout --model model.json --out rollout.csv`: reproduce / generalise it.
//! - `skillfmu learn promp --demo A.csv …` / `skillfmu learn symmetry --arm1 … --arm2 …`: one
//!   arm's ProMP and the symmetry surface of two arms (docs/methods.md §H.1, §H.4).
//! - `skillfmu learn mesh --rig rig.json --demo D1.csv --demo D2.csv --objects objects.json --out
//!   mesh.json`: a two-arm motion as a distance mesh learned by GMR (docs/methods.md §J).
//! - `skillfmu pack CartesianDmp --model model.json --out my.fmu`: ship it as an FMU
//!   (`pack SymmetricProMp --promp … --surface …` for the symmetric bimanual skill).
//! - `skillfmu robot eval --robot robots/wam.json < states.json > values.json`
//!   evaluates the Rust robot model (FK, Jacobian, J̇q̇, M, C q̇, G) on a batch of states; the
//!   Python cross-checks against MuJoCo and Pinocchio call it, so they test this code and not a
//!   copy of its formulas.
//! - `skillfmu robot import ARM.urdf --base LINK --tip LINK --out arm.json` (or `--rig --arm1 B:T
//!   --arm2 B:T`): a URDF as a robot description or a two-arm rig (controllers::robot::urdf).
//! - `skillfmu robot mjcf --robot wam --out scene.xml` (or `--rig rig.json`): the MuJoCo scene of an
//!   arm or a rig, as the MujocoPlant FMU loads it (crate::mjcf).
//! - `skillfmu rl init|sample|evaluate|update`: the steps of symmetric bimanual REPS on the two-WAM
//!   rig (docs/methods.md §H.5–H.6), orchestrated from Python (validation/…/symmetric_rl.py).

mod cli;
mod demo;
mod learn;
mod learn_bimanual;
mod learn_mesh;
mod learn_profile;
mod learn_promp;
mod learn_symmetry;
mod mjcf;
mod pack;
mod pack_plant;
mod pack_robot;
mod pack_symmetric;
mod promp_demos;
mod refine;
mod rl;
mod robot_eval;
mod robot_import;
mod robot_mjcf;
mod rollout;
mod table;

use clap::error::ErrorKind;
use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e)
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) =>
        {
            e.exit()
        }
        Err(e) => {
            // clap's message starts with "error: "; usage errors exit 2, as clap's own do.
            eprint!("skillfmu: {}", e.render());
            return ExitCode::from(2);
        }
    };
    match cli.command.run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("skillfmu: error: {e}");
            ExitCode::FAILURE
        }
    }
}
