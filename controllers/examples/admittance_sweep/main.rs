//! Gain tuning of the admittance/FTC stack (docs/methods.md §F.10): the 20 s circle on the perturbed
//! arm of the admittance tests for each adaptation gain Γ, printing the tracking metrics.
//!
//! ```text
//! cargo run --release -p controllers --example admittance_sweep -- [--gamma 0,50,100] [--k-inf 0.05]
//!     [--robot wam|lwr4] [--beta B] [--spacing S] [--width-q W]
//! ```

// The closed loop shared with the unit tests; its `crate::admittance`, `crate::math` and
// `crate::robot` paths resolve to the library through these imports.
#[path = "../../src/admittance/closed_loop.rs"]
#[allow(dead_code)]
mod closed_loop;
use controllers::{admittance, math, robot};

use closed_loop::{params, report, run_circle_with};

struct Options {
    gammas: Vec<f64>,
    k_inf: f64,
    robot: String,
    beta: Option<f64>,
    spacing: Option<f64>,
    width_q: Option<f64>,
}

fn number(flag: &str, v: &str) -> Result<f64, String> {
    v.parse().map_err(|_| format!("{flag}: {v:?} is not a number"))
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut o = Options {
        gammas: vec![0.0, 100.0],
        k_inf: 0.05,
        robot: "wam".into(),
        beta: None,
        spacing: None,
        width_q: None,
    };
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let v = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--gamma" => o.gammas = v.split(',').map(|x| number(flag, x)).collect::<Result<_, _>>()?,
            "--k-inf" => o.k_inf = number(flag, v)?,
            "--robot" if v == "wam" || v == "lwr4" => o.robot = v.clone(),
            "--robot" => return Err(format!("--robot: {v:?} is neither wam nor lwr4")),
            "--beta" => o.beta = Some(number(flag, v)?),
            "--spacing" => o.spacing = Some(number(flag, v)?),
            "--width-q" => o.width_q = Some(number(flag, v)?),
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    Ok(o)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let o = match parse(&args) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("admittance_sweep: {e}");
            std::process::exit(2);
        }
    };
    for &gamma in &o.gammas {
        let mut p = params(&o.robot, gamma, o.k_inf);
        if let Some(b) = o.beta {
            p.ftc.beta = [b; 7];
        }
        if let Some(s) = o.spacing {
            p.ftc.rbf.spacing = s;
        }
        if let Some(w) = o.width_q {
            p.ftc.rbf.width_q = w;
        }
        let m = run_circle_with(&o.robot, p, 20.0, |_| {});
        report(&format!("{} Γ={gamma} k∞={}", o.robot, o.k_inf), &m);
    }
}
