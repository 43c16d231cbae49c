//! `skillfmu learn promp --demo A.csv [--demo B.csv …] [--basis M] [--out promp.json]`: one arm's
//! end-effector demonstrations (CSV t,x,y,z) → ProMP file (docs/methods.md §H.1).

use crate::promp_demos;
use clap::Args;
use controllers::promp::{Basis, LearnOptions, ProMp, ProMpFile};

/// Learn one arm's ProMP from end-effector demonstrations (CSV t,x,y,z; at least 2; docs/methods.md §H.1).
#[derive(Args, Debug)]
pub struct PrompArgs {
    /// Demonstration CSVs: one or more after each --demo (a shell glob works)
    #[arg(long = "demo", value_name = "CSV", num_args = 1..)]
    pub demos: Vec<String>,
    /// Gaussian basis functions per coordinate
    #[arg(long, default_value_t = DEFAULT_BASIS, allow_hyphen_values = true)]
    pub basis: f64,
    /// The ProMP file to write
    #[arg(long, value_name = "JSON", default_value = "promp.json")]
    pub out: String,
}

/// Default number of basis functions: enough for a reach with one via-point at the 0.1 mm level
/// on the example demos, few enough that 6–10 demos give a usable covariance.
const DEFAULT_BASIS: f64 = 15.0;

pub fn run(a: &PrompArgs) -> Result<(), String> {
    let files = &a.demos;
    if files.len() < 2 {
        return Err(format!(
            "learn promp: {} --demo given; a ProMP needs at least 2 demonstrations (for its covariance)",
            files.len()
        ));
    }
    let out = &a.out;
    let m = a.basis;
    if !(m >= 2.0 && m.fract() == 0.0 && m <= 1000.0) {
        return Err(format!("learn promp: --basis {m}: expected a whole number in [2, 1000]"));
    }
    let demos = files.iter().map(|f| promp_demos::read(f, None)).collect::<Result<Vec<_>, _>>()?;
    if let Some(d) = demos.iter().find(|d| d.positions.len() < m as usize) {
        return Err(format!("{}: {} samples, fewer than --basis {m}", d.path, d.positions.len()));
    }
    let basis = Basis::with_default_width(m as usize)?;
    let positions: Vec<Vec<[f64; 3]>> = demos.iter().map(|d| d.positions.clone()).collect();
    let (promp, report) =
        ProMp::learn(basis, &positions, &LearnOptions::default()).map_err(|e| format!("learn promp: {e}"))?;
    let duration = demos.iter().map(|d| d.duration).sum::<f64>() / demos.len() as f64;
    eprintln!(
        "learn promp: {} demos, {} basis functions (width {:.4}), mean duration {duration:.3} s",
        report.n_demos, basis.n_basis, basis.width
    );
    eprintln!(
        "learn promp: covariance rank {} of {}, eigenvalues {:.3e} .. {:.3e} m², delta = {:.3e} m² (docs/methods.md §H.1), fit RMS {:.3e} m",
        report.rank,
        basis.dim(),
        report.smallest_eigenvalue,
        report.largest_eigenvalue,
        report.delta,
        report.fit_rms
    );
    let file = ProMpFile::new(promp, duration, report, vec![crate::cli::provenance()]);
    std::fs::write(out, file.to_json()).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("learn promp: wrote {out}");
    Ok(())
}
