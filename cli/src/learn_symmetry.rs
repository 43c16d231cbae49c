//! `skillfmu learn symmetry --arm1 P1.json --arm2 P2.json --surface plane|sphere|cylinder [--refine]
//! [--demos1 A1.csv … --demos2 A2.csv …] [--out surface.json]`: the symmetry surface of two arms'
//! ProMPs (docs/methods.md §H.4): estimated from the mean trajectories, its parameter covariance from
//! the per-demonstration estimates, optionally refined by minimising `KL(N₂ ‖ N_s1(surface))`.

use crate::promp_demos;
use clap::Args;
use controllers::promp::files::{parse_kind, SURFACE_FORMAT, VERSION};
use controllers::promp::{
    estimate_from_promps, kl_to_symmetric, refine_surface, surface_statistics, ProMpFile, RefineOptions, Surface,
    SurfaceFile, SymmetriseOptions, Symmetriser,
};

/// The symmetry surface of two arms' ProMPs (docs/methods.md §H.4): estimated from the mean trajectories, its
/// parameter covariance from per-demonstration estimates, optionally refined by minimising KL(N₂ ‖ N_s1).
#[derive(Args, Debug)]
pub struct SymmetryArgs {
    /// Arm 1's ProMP file (`learn promp`)
    #[arg(long, value_name = "JSON")]
    pub arm1: String,
    /// Arm 2's ProMP file, learned with the same --basis
    #[arg(long, value_name = "JSON")]
    pub arm2: String,
    /// plane, sphere or cylinder
    #[arg(long)]
    pub surface: String,
    /// Refine the estimate by Nelder-Mead on the KL divergence
    #[arg(long)]
    pub refine: bool,
    /// Arm 1's demonstration CSVs (pair k = the k-th of each list): the parameter covariance
    #[arg(long, value_name = "CSV", num_args = 1..)]
    pub demos1: Vec<String>,
    /// Arm 2's demonstration CSVs, as many as --demos1
    #[arg(long, value_name = "CSV", num_args = 1..)]
    pub demos2: Vec<String>,
    /// Evenly spaced times the trajectories are compared at (≥ the ProMPs' basis size)
    #[arg(long, default_value_t = 100.0, allow_hyphen_values = true)]
    pub times: f64,
    /// The surface file to write
    #[arg(long, value_name = "JSON", default_value = "surface.json")]
    pub out: String,
}

fn load(path: &str) -> Result<ProMpFile, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    Ok(ProMpFile::from_json(&text, path)?)
}

fn describe(s: &Surface) -> String {
    match s {
        Surface::Plane { n, d } => format!("plane n = [{:.6}, {:.6}, {:.6}], d = {:.6} m", n[0], n[1], n[2], d),
        Surface::Sphere { c, r } => format!("sphere c = [{:.6}, {:.6}, {:.6}] m, r = {:.6} m", c[0], c[1], c[2], r),
        Surface::Cylinder { c_xy, r } => {
            format!("cylinder (vertical axis) c = [{:.6}, {:.6}] m, r = {:.6} m", c_xy[0], c_xy[1], r)
        }
    }
}

fn param_names(s: &Surface) -> &'static [&'static str] {
    match s {
        Surface::Plane { .. } => &["n_x", "n_y", "n_z", "d"],
        Surface::Sphere { .. } => &["c_x", "c_y", "c_z", "r"],
        Surface::Cylinder { .. } => &["c_x", "c_y", "r"],
    }
}

pub fn run(a: &SymmetryArgs) -> Result<(), String> {
    let (path1, path2) = (&a.arm1, &a.arm2);
    let kind = parse_kind(&a.surface).map_err(|e| format!("learn symmetry: --surface {e}"))?;
    let out = &a.out;
    let times = a.times;
    let (f1, f2) = (load(path1)?, load(path2)?);
    if !(times >= 2.0 && times.fract() == 0.0 && times as usize >= f1.promp.basis().n_basis) {
        return Err(format!(
            "learn symmetry: --times {times}: expected a whole number ≥ n_basis = {}",
            f1.promp.basis().n_basis
        ));
    }
    let n_times = times as usize;
    if f1.promp.basis() != f2.promp.basis() {
        return Err(format!(
            "learn symmetry: {path1} has basis {:?} but {path2} has {:?}; learn both arms with the same --basis",
            f1.promp.basis(),
            f2.promp.basis()
        ));
    }
    let (p1, p2) = (&f1.promp, &f2.promp);
    let estimated = estimate_from_promps(kind, p1, p2, n_times).map_err(|e| format!("learn symmetry: {e}"))?;
    eprintln!("learn symmetry: estimated from the mean trajectories (docs/methods.md §H.4): {}", describe(&estimated));

    let (d1, d2) = (&a.demos1, &a.demos2);
    let stats = match (d1.is_empty(), d2.is_empty()) {
        (true, true) => None,
        (false, false) if d1.len() == d2.len() => {
            let read = |fs: &[String]| {
                fs.iter()
                    .map(|f| promp_demos::read(f, Some(n_times)).map(|d| d.positions))
                    .collect::<Result<Vec<_>, _>>()
            };
            Some(surface_statistics(kind, &read(d1)?, &read(d2)?).map_err(|e| format!("learn symmetry: {e}"))?)
        }
        _ => {
            return Err(format!(
                "learn symmetry: {} --demos1 and {} --demos2 files; give equally many (pair k = k-th of each)",
                d1.len(),
                d2.len()
            ))
        }
    };
    if let Some(s) = &stats {
        let names = param_names(&estimated);
        eprintln!("learn symmetry: per-demonstration parameter mean and covariance ({} pairs):", s.estimates.len());
        for (i, row) in s.cov.iter().enumerate() {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:11.3e}")).collect();
            eprintln!(
                "  {:>4} = {:10.6} ± {:9.3e}   cov [{}]",
                names[i],
                s.mean[i],
                s.cov[i][i].sqrt(),
                cells.join(" ")
            );
        }
    }

    let sym = Symmetriser::new(p1.basis(), SymmetriseOptions { n_times, ..SymmetriseOptions::default() })?;
    let kl_estimated =
        kl_to_symmetric(p1, p2, &estimated, &sym).map_err(|e| format!("learn symmetry: KL of the estimate: {e}"))?;
    let (surface, kl_final) = if a.refine {
        let opts = RefineOptions {
            symmetrise: SymmetriseOptions { n_times, ..SymmetriseOptions::default() },
            ..RefineOptions::default()
        };
        let r = refine_surface(p1, p2, &estimated, &opts).map_err(|e| format!("learn symmetry: refinement: {e}"))?;
        eprintln!(
            "learn symmetry: refined by Nelder-Mead on KL (docs/methods.md §H.4): {} ({} evaluations{})",
            describe(&r.surface),
            r.evaluations,
            if r.converged { "" } else { ", NOT converged" }
        );
        (r.surface, r.kl_final)
    } else {
        (estimated, kl_estimated)
    };
    eprintln!("learn symmetry: KL(N2 || N_s1) estimated {kl_estimated:.6e}, final {kl_final:.6e} (delta arm 1 {:.3e}, arm 2 {:.3e} m²)", f1.report.delta, f2.report.delta);
    println!("{}", describe(&surface));
    let file = SurfaceFile {
        format: SURFACE_FORMAT.into(),
        version: VERSION,
        surface,
        estimated,
        params_mean: stats.as_ref().map(|s| s.mean.clone()),
        params_cov: stats.map(|s| s.cov),
        kl_estimated,
        kl_final,
        refined: a.refine,
        provenance: vec![crate::cli::provenance()],
    };
    std::fs::write(out, file.to_json()).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("learn symmetry: wrote {out}");
    Ok(())
}
