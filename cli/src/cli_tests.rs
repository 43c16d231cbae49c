//! Every command line the repository runs (xtask/src/pack.rs, validation/, tests/python/,
//! cli/tests/, README.md) parses, to the values the command bodies read.

use super::{Cli, Command, Learn, Numbers, Robot};
use crate::rl::{Rl, SurfaceCase};
use clap::error::ErrorKind;
use clap::Parser;

fn parse(line: &[&str]) -> Command {
    let argv = std::iter::once("skillfmu").chain(line.iter().copied());
    match Cli::try_parse_from(argv) {
        Ok(cli) => cli.command,
        Err(e) => panic!("skillfmu {}: {e}", line.join(" ")),
    }
}

fn error(line: &[&str]) -> ErrorKind {
    let argv = std::iter::once("skillfmu").chain(line.iter().copied());
    Cli::try_parse_from(argv).map(|c| panic!("skillfmu {} parsed: {c:?}", line.join(" "))).unwrap_err().kind()
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

#[test]
fn xtask_default_skills() {
    let Command::Learn(Learn::Dmp(a)) =
        parse(&["learn", "dmp", "--demo", "examples/demos/reach_and_tilt.csv", "--out", "target/skills/C.json"])
    else {
        panic!()
    };
    assert_eq!(
        (a.demos, a.out.as_str(), a.basis),
        (strings(&["examples/demos/reach_and_tilt.csv"]), "target/skills/C.json", 50.0)
    );
    let Command::Learn(Learn::Bimanual(a)) = parse(&[
        "learn",
        "bimanual",
        "--left",
        "examples/demos/bimanual_left.csv",
        "--right",
        "examples/demos/bimanual_right.csv",
        "--out",
        "b.json",
    ]) else {
        panic!()
    };
    assert_eq!(
        (a.left.as_str(), a.right.as_str(), a.offset, a.basis),
        ("examples/demos/bimanual_left.csv", "examples/demos/bimanual_right.csv", None, 50.0)
    );
    let arm1: Vec<String> = (1..=8).map(|k| format!("arm1_{k:02}.csv")).collect();
    let arm2: Vec<String> = (1..=8).map(|k| format!("arm2_{k:02}.csv")).collect();
    let mut line = vec!["learn", "promp", "--demo"];
    line.extend(arm1.iter().map(String::as_str));
    line.extend(["--out", "d/arm1.json"]);
    let Command::Learn(Learn::Promp(a)) = parse(&line) else { panic!() };
    assert_eq!((&a.demos, a.out.as_str(), a.basis), (&arm1, "d/arm1.json", 15.0));
    let mut line = vec!["learn", "symmetry", "--arm1", "d/arm1.json", "--arm2", "d/arm2.json", "--surface", "plane"];
    line.extend(["--refine", "--demos1"]);
    line.extend(arm1.iter().map(String::as_str));
    line.push("--demos2");
    line.extend(arm2.iter().map(String::as_str));
    line.extend(["--out", "d/surface.json"]);
    let Command::Learn(Learn::Symmetry(a)) = parse(&line) else { panic!() };
    assert!(a.refine && a.demos1 == arm1 && a.demos2 == arm2 && a.surface == "plane" && a.times == 100.0);
    assert_eq!((a.arm1.as_str(), a.arm2.as_str(), a.out.as_str()), ("d/arm1.json", "d/arm2.json", "d/surface.json"));
    let Command::Pack(a) = parse(&[
        "pack",
        "SymmetricProMp",
        "--promp",
        "d/arm1.json",
        "--surface",
        "d/surface.json",
        "--model-out",
        "m.json",
    ]) else {
        panic!()
    };
    assert_eq!(a.id, "SymmetricProMp");
    assert_eq!(
        (a.promp.as_deref(), a.surface.as_deref(), a.model_out.as_deref()),
        (Some("d/arm1.json"), Some("d/surface.json"), Some("m.json"))
    );
    assert!(a.out.is_none() && a.model.is_none() && a.base.is_none() && a.arm2_base.is_none());
}

/// validation/skillfmu_validation/skills.py (`learn`, `rollout`, every option), as lasa.py,
/// pouring_skill.py and admittance_contact.py call them.
#[test]
fn python_skills_module() {
    let Command::Learn(Learn::Dmp(a)) = parse(&[
        "learn",
        "dmp",
        "--demo",
        "a.csv",
        "--demo",
        "b.csv",
        "--forcing",
        "gpr",
        "--basis",
        "40",
        "--scaling",
        "none",
        "--orientation",
        "riemannian",
        "--gpr-support",
        "300",
        "--emg-window",
        "40",
        "--emg-eta",
        "15",
        "--emg-kmin",
        "200,200,200,10,10,10",
        "--emg-kmax",
        "500,500,500,20,20,20",
        "--out",
        "m.json",
    ]) else {
        panic!()
    };
    assert_eq!(a.demos, strings(&["a.csv", "b.csv"]));
    assert!(matches!(a.forcing, crate::learn::Forcing::Gpr) && matches!(a.scaling, crate::learn::ScalingArg::None));
    assert!(matches!(a.orientation, crate::learn::Orientation::Riemannian));
    assert_eq!((a.basis, a.gpr_support, a.emg_window, a.emg_eta), (40.0, 300.0, Some(40.0), Some(15.0)));
    assert_eq!(a.emg_kmin, Some(Numbers(vec![200.0, 200.0, 200.0, 10.0, 10.0, 10.0])));
    assert_eq!(a.emg_kmax, Some(Numbers(vec![500.0, 500.0, 500.0, 20.0, 20.0, 20.0])));
    let Command::Learn(Learn::Dmp(a)) =
        parse(&["learn", "dmp", "--demo", "c.csv", "--scaling", "none", "--out", "m.json"])
    else {
        panic!()
    };
    assert!(
        matches!(a.forcing, crate::learn::Forcing::Rollout)
            && matches!(a.orientation, crate::learn::Orientation::Quaternion)
    );

    // Values as Python's f"{v:.17g}" writes them, negative ones included.
    let Command::Rollout(a) = parse(&[
        "rollout",
        "--model",
        "m.json",
        "--dt",
        "0.002",
        "--goal",
        "-0.10000000000000001,0.5,0.29999999999999999,1,0,0,-0",
        "--tau",
        "2.5",
        "--duration",
        "3.6000000000000001",
        "--out",
        "r.csv",
    ]) else {
        panic!()
    };
    assert_eq!(a.goal, Some(Numbers(vec![-0.1, 0.5, 0.3, 1.0, 0.0, 0.0, -0.0])));
    assert_eq!(
        (a.dt, a.tau, a.duration, a.model.as_str(), a.out.as_str()),
        (0.002, Some(2.5), Some(3.6), "m.json", "r.csv")
    );
    let Command::Rollout(a) = parse(&["rollout", "--model", "m.json", "--out", "r.csv"]) else { panic!() };
    assert_eq!((a.dt, a.goal, a.tau, a.duration), (1e-3, None, None, None));

    let Command::Pack(a) = parse(&["pack", "CartesianDmp", "--model", "m.json", "--out", "c.fmu"]) else { panic!() };
    assert_eq!((a.id.as_str(), a.model.as_deref(), a.out.as_deref()), ("CartesianDmp", Some("m.json"), Some("c.fmu")));
}

/// peg_in_hole_assembly.py and kinesthetic_refinement.py.
#[test]
fn python_bimanual_experiments() {
    let Command::Learn(Learn::SigmaProfile(a)) =
        parse(&["learn", "sigma-profile", "--samples", "s.csv", "--basis", "30", "--out", "p.json"])
    else {
        panic!()
    };
    assert_eq!((a.samples.as_str(), a.basis, a.ridge, a.out.as_str()), ("s.csv", 30.0, 1e-6, "p.json"));
    let Command::Learn(Learn::Bimanual(a)) =
        parse(&["learn", "bimanual", "--left", "L.csv", "--right", "R.csv", "--offset", "0,1,0,0", "--out", "m.json"])
    else {
        panic!()
    };
    assert_eq!(a.offset, Some(Numbers(vec![0.0, 1.0, 0.0, 0.0])));
}

/// symmetric_rl.py, tests/python/test_symmetric_rl.py, rust_model.py.
#[test]
fn python_rl_and_robot_model() {
    let Command::Rl(Rl::Init(a)) = parse(&[
        "rl",
        "init",
        "--task",
        "test1",
        "--variant",
        "rsl",
        "--seed",
        "3",
        "--surface",
        "wrong",
        "--k",
        "25",
        "--out",
        "state.json",
    ]) else {
        panic!()
    };
    assert_eq!(
        (a.task.as_str(), a.variant.as_str(), a.seed, a.k, a.out.as_str()),
        ("test1", "rsl", 3, Some(25.0), "state.json")
    );
    assert!(matches!(a.surface, SurfaceCase::Wrong) && a.basis.is_none() && a.epsilon.is_none());
    let Command::Rl(Rl::Init(a)) =
        parse(&["rl", "init", "--task", "test1", "--variant", "dl", "--seed", "0", "--k", "8", "--out", "s.json"])
    else {
        panic!()
    };
    assert!(matches!(a.surface, SurfaceCase::Estimated) && a.lambda.is_none() && a.lambda_rho.is_none());
    let Command::Rl(Rl::Sample(a)) = parse(&["rl", "sample", "--state", "s.json", "--out", "x.json"]) else { panic!() };
    assert_eq!((a.state.as_str(), a.out.as_str()), ("s.json", "x.json"));
    let Command::Rl(Rl::Evaluate(a)) =
        parse(&["rl", "evaluate", "--task", "test1", "--samples", "x.json", "--range", "0:7", "--out", "r.json"])
    else {
        panic!()
    };
    assert_eq!((a.range.as_deref(), a.trajectories), (Some("0:7"), false));
    let Command::Rl(Rl::Evaluate(a)) = parse(&[
        "rl",
        "evaluate",
        "--task",
        "test1",
        "--samples",
        "x.json",
        "--trajectories",
        "true",
        "--out",
        "t.json",
    ]) else {
        panic!()
    };
    assert!(a.trajectories && a.range.is_none());
    let Command::Rl(Rl::Update(a)) =
        parse(&["rl", "update", "--state", "s.json", "--samples", "x.json", "--returns", "r.json", "--out", "s.json"])
    else {
        panic!()
    };
    assert_eq!([a.state, a.samples, a.returns, a.out], ["s.json", "x.json", "r.json", "s.json"]);
    let Command::Robot(Robot::Eval(a)) = parse(&["robot", "eval", "--robot", "robots/wam.json"]) else { panic!() };
    assert_eq!(a.robot, "robots/wam.json");
}

/// cli/tests/promp_cli.rs and the README's usage block.
#[test]
fn cli_tests_and_readme() {
    let Command::Refine(a) =
        parse(&["refine", "--table", "T.csv", "--pass", "P.csv", "--zeta", "0.8", "--out", "T2.csv"])
    else {
        panic!()
    };
    assert_eq!((a.zeta, a.orthogonal, a.nu_min), (0.8, false, controllers::dmp::refinement::NU_UPDATE_MIN));
    let Command::Refine(a) = parse(&[
        "refine",
        "--table",
        "T.csv",
        "--pass",
        "P.csv",
        "--zeta",
        "1",
        "--orthogonal",
        "--nu-min",
        "0.1",
        "--out",
        "o.csv",
    ]) else {
        panic!()
    };
    assert!(a.orthogonal && a.nu_min == 0.1 && a.out == std::path::Path::new("o.csv"));
    let Command::Learn(Learn::Promp(a)) =
        parse(&["learn", "promp", "--basis", "12", "--out", "a.json", "--demo", "1.csv", "2.csv", "3.csv"])
    else {
        panic!()
    };
    assert_eq!((a.demos, a.basis), (strings(&["1.csv", "2.csv", "3.csv"]), 12.0));
    let Command::Learn(Learn::Promp(a)) =
        parse(&["learn", "promp", "--demo", "1.csv", "--demo", "bad.csv", "--out", "/dev/null"])
    else {
        panic!()
    };
    assert_eq!(a.demos, strings(&["1.csv", "bad.csv"]));
    // Bodies check what clap cannot say as well: too few demos, a fractional --basis, the surface kind.
    let Command::Learn(Learn::Promp(a)) = parse(&["learn", "promp", "--demo", "1.csv"]) else { panic!() };
    assert_eq!((a.demos.len(), a.out.as_str()), (1, "promp.json"));
    let Command::Learn(Learn::Promp(a)) = parse(&["learn", "promp", "--demo", "1.csv", "2.csv", "--basis", "1.5"])
    else {
        panic!()
    };
    assert_eq!(a.basis, 1.5);
    let Command::Learn(Learn::Symmetry(a)) = parse(&[
        "learn",
        "symmetry",
        "--arm1",
        "a.json",
        "--arm2",
        "a.json",
        "--surface",
        "torus",
        "--demos1",
        "1.csv",
    ]) else {
        panic!()
    };
    assert!(a.surface == "torus" && a.demos1.len() == 1 && a.demos2.is_empty() && !a.refine && a.out == "surface.json");
    let Command::Pack(a) = parse(&[
        "pack",
        "SymmetricProMp",
        "--promp",
        "p.json",
        "--surface",
        "s.json",
        "--base",
        "b.fmu",
        "--out",
        "m.fmu",
        "--arm2-base",
        "1,0,0,0,1,0,0,0,1,0,-0.8,0",
    ]) else {
        panic!()
    };
    assert_eq!(a.arm2_base.map(|n| n.0.len()), Some(12));
    assert_eq!((a.base.as_deref(), a.out.as_deref()), (Some("b.fmu"), Some("m.fmu")));
    let Command::Pack(a) = parse(&["pack", "BimanualDmp", "--model", "bimanual.json", "--out", "my.fmu"]) else {
        panic!()
    };
    assert_eq!(a.id, "BimanualDmp");
}

/// `skillfmu robot import` as the README and the cross-checks (validation/…) run it.
#[test]
fn robot_import() {
    let Command::Robot(Robot::Import(a)) = parse(&[
        "robot",
        "import",
        "panda.urdf",
        "--base",
        "panda_link0",
        "--tip",
        "panda_hand",
        "--out",
        "panda.json",
    ]) else {
        panic!()
    };
    assert_eq!(
        (a.urdf.as_str(), a.base.as_deref(), a.tip.as_deref()),
        ("panda.urdf", Some("panda_link0"), Some("panda_hand"))
    );
    assert_eq!((a.out.as_str(), a.name.as_deref(), a.rig, a.arm1.is_none()), ("panda.json", None, false, true));
    let Command::Robot(Robot::Import(a)) = parse(&[
        "robot",
        "import",
        "baxter.urdf",
        "--rig",
        "--arm1",
        "right_arm_mount:right_gripper",
        "--arm2",
        "left_arm_mount:left_gripper",
        "--name",
        "baxter",
        "--out",
        "rig.json",
    ]) else {
        panic!()
    };
    let pair = |a: &str, b: &str| Some((a.to_string(), b.to_string()));
    assert!(a.rig && a.base.is_none() && a.tip.is_none() && a.name.as_deref() == Some("baxter"));
    assert_eq!((a.arm1, a.arm2), (pair("right_arm_mount", "right_gripper"), pair("left_arm_mount", "left_gripper")));
    // --base/--tip and --rig exclude each other; --rig needs both arms; BASE:TIP is one colon.
    assert_eq!(error(&["robot", "import", "a.urdf", "--base", "b", "--out", "o"]), ErrorKind::MissingRequiredArgument);
    assert_eq!(
        error(&["robot", "import", "a.urdf", "--rig", "--arm1", "a:b", "--out", "o"]),
        ErrorKind::MissingRequiredArgument
    );
    assert_eq!(
        error(&["robot", "import", "a.urdf", "--rig", "--arm1", "a:b", "--arm2", "c:d", "--base", "b", "--out", "o"]),
        ErrorKind::ArgumentConflict
    );
    for bad in ["ab", "a:", ":b", "a:b:c"] {
        assert_eq!(
            error(&["robot", "import", "a.urdf", "--rig", "--arm1", bad, "--arm2", "c:d", "--out", "o"]),
            ErrorKind::ValueValidation,
            "{bad}"
        );
    }
    assert_eq!(
        error(&["robot", "import", "a.urdf", "--arm1", "a:b", "--tip", "t", "--base", "b", "--out", "o"]),
        ErrorKind::MissingRequiredArgument
    );
}

#[test]
fn help_is_per_subcommand_and_bad_lines_are_usage_errors() {
    for line in [&["learn", "dmp", "--help"][..], &["rl", "evaluate", "-h"], &["pack", "--help"], &["--help"]] {
        assert_eq!(error(line), ErrorKind::DisplayHelp, "{line:?}");
    }
    let help = Cli::try_parse_from(["skillfmu", "learn", "promp", "--help"]).unwrap_err().to_string();
    assert!(help.contains("--demo <CSV>") && !help.contains("--emg-kmin"), "{help}");
    assert_eq!(error(&["learn", "dmp", "--demo", "a.csv"]), ErrorKind::MissingRequiredArgument);
    assert_eq!(error(&["learn", "dmp", "--demo", "a.csv", "--out", "m", "--speed", "2"]), ErrorKind::UnknownArgument);
    assert_eq!(error(&["learn", "dmp", "--demo", "a.csv", "--out", "m", "--out", "n"]), ErrorKind::ArgumentConflict);
    assert_eq!(error(&["learn", "dmp", "--demo", "a.csv", "--forcing", "rbf", "--out", "m"]), ErrorKind::InvalidValue);
    assert_eq!(error(&["rollout", "--model", "m", "--goal", "0.1,x", "--out", "r"]), ErrorKind::ValueValidation);
    assert_eq!(
        error(&["rl", "evaluate", "--task", "test1", "--samples", "s", "--trajectories", "yes", "--out", "r"]),
        ErrorKind::InvalidValue
    );
    assert_eq!(error(&["learn", "fly"]), ErrorKind::InvalidSubcommand);
}

/// tests/python/test_mjcf_scene.py's `skillfmu robot mjcf` lines.
#[test]
fn robot_mjcf_lines() {
    let Command::Robot(Robot::Mjcf(a)) = parse(&[
        "robot",
        "mjcf",
        "--robot",
        "robots/wam.json",
        "--timestep",
        "0.0005",
        "--frictionloss",
        "0.5",
        "--out",
        "s.xml",
    ]) else {
        panic!()
    };
    assert_eq!(
        (a.robot.as_deref(), a.rig, a.timestep, a.out.as_str()),
        (Some("robots/wam.json"), None, 0.0005, "s.xml")
    );
    assert_eq!(a.frictionloss, Some(Numbers(vec![0.5])));
    let Command::Robot(Robot::Mjcf(a)) = parse(&["robot", "mjcf", "--rig", "rig_lwr2", "--contact", "--out", "s.xml"])
    else {
        panic!()
    };
    assert_eq!(
        (a.rig.as_deref(), a.timestep, a.contact, a.description_dynamics),
        (Some("rig_lwr2"), 0.001, true, false)
    );
    assert_eq!(error(&["robot", "mjcf", "--out", "s.xml"]), ErrorKind::MissingRequiredArgument);
    assert_eq!(
        error(&["robot", "mjcf", "--robot", "wam", "--rig", "r", "--out", "s.xml"]),
        ErrorKind::ArgumentConflict
    );
    let conflict = ["robot", "mjcf", "--robot", "wam", "--frictionloss", "1", "--description-dynamics", "--out", "s"];
    assert_eq!(error(&conflict), ErrorKind::ArgumentConflict);
}

#[test]
fn learn_least_squares_and_its_ridge() {
    let Command::Learn(Learn::Dmp(a)) =
        parse(&["learn", "dmp", "--demo", "a.csv", "--forcing", "ls", "--ridge", "1e-6", "--out", "m.json"])
    else {
        panic!()
    };
    assert!(matches!(a.forcing, crate::learn::Forcing::Ls) && a.ridge == 1e-6);
    let Command::Learn(Learn::Dmp(a)) = parse(&["learn", "dmp", "--demo", "a.csv", "--out", "m.json"]) else {
        panic!()
    };
    assert_eq!(a.ridge, crate::learn::DEFAULT_RIDGE);
    // The default fit is the rollout least squares (docs/methods.md §A.4); LWR stays selectable.
    assert!(
        matches!(a.forcing, crate::learn::Forcing::Rollout) && matches!(a.scaling, crate::learn::ScalingArg::Amplitude)
    );
    let Command::Learn(Learn::Dmp(a)) =
        parse(&["learn", "dmp", "--demo", "a.csv", "--forcing", "lwr", "--out", "m.json"])
    else {
        panic!()
    };
    assert!(matches!(a.forcing, crate::learn::Forcing::Lwr));
    for bad in ["-1e-3", "inf", "NaN"] {
        let Command::Learn(Learn::Dmp(a)) =
            parse(&["learn", "dmp", "--demo", "missing.csv", "--forcing", "ls", "--ridge", bad, "--out", "m.json"])
        else {
            panic!()
        };
        let e = crate::learn::run(&a).unwrap_err();
        assert!(e.contains("--ridge") && e.contains("finite number ≥ 0"), "{bad}: {e}");
    }
}
