//! `skillfmu learn sigma-profile --samples S.csv --out profile.json`: the effective environment
//! stiffness Σ estimated during a refinement pass (the `abs.Sigma[i]`, `rel.Sigma[i]` outputs of
//! `BimanualImpedance`, recorded against the `phase`) encoded as a phase-dependent RBF profile
//! (docs/methods.md §E.4 [choice, verified]); `BimanualImpedance` loads it as `sigma_profile` and adapts
//! K(x) = clip(κ − Σ(x), K_min, κ) (§E.5).
//!
//! CSV: a header `phase,abs.Sigma[1],…,abs.Sigma[6],rel.Sigma[1],…,rel.Sigma[6]` (column order free,
//! further columns ignored), phase in (0, 1]; optionally the 12 measured task wrenches as
//! `F_e[1]…F_e[12]` ([F_a; M_a; F_r; M_r]), encoded alongside.

use clap::Args;
use controllers::bimanual_impedance::profile::{PhaseProfile, StiffnessProfile};
use controllers::dmp::basis::RbfBasis;

/// Encode the effective environment stiffness Σ recorded during a refinement pass as a phase-dependent
/// RBF profile (CSV: phase,abs.Sigma[1..6],rel.Sigma[1..6][,F_e[1..12]]; docs/methods.md §E.4).
#[derive(Args, Debug)]
pub struct ProfileArgs {
    /// The samples CSV (column order free, further columns ignored)
    #[arg(long, value_name = "CSV")]
    pub samples: String,
    /// RBF basis functions over the phase
    #[arg(long, default_value_t = 30.0, allow_hyphen_values = true)]
    pub basis: f64,
    /// Ridge regularisation of the fit
    #[arg(long, default_value = "1e-6", allow_hyphen_values = true)]
    pub ridge: f64,
    /// The profile file to write
    #[arg(long, value_name = "JSON")]
    pub out: String,
}

#[derive(Debug)]
struct Samples {
    phase: Vec<f64>,
    sigma: Vec<[f64; 12]>,
    wrench: Option<Vec<[f64; 12]>>,
}

fn column(header: &[&str], name: &str) -> Option<usize> {
    header.iter().position(|h| h.trim() == name)
}

fn parse(text: &str, path: &str) -> Result<Samples, String> {
    let mut rows = crate::table::rows(text, path)?.into_iter();
    let (header_line, head) = rows.next().ok_or_else(|| format!("{path}: empty file"))?;
    let header: Vec<&str> = head.iter().collect();
    let need =
        |name: String| column(&header, &name).ok_or_else(|| format!("{path}:{header_line}: column `{name}` missing"));
    let phase_col = need("phase".into())?;
    let sigma_cols: Vec<usize> = ["abs", "rel"]
        .iter()
        .flat_map(|c| (1..=6).map(move |i| format!("{c}.Sigma[{i}]")))
        .map(need)
        .collect::<Result<_, _>>()?;
    let wrench_cols: Option<Vec<usize>> = (1..=12).map(|i| column(&header, &format!("F_e[{i}]"))).collect();
    let mut s = Samples { phase: Vec::new(), sigma: Vec::new(), wrench: wrench_cols.as_ref().map(|_| Vec::new()) };
    for (line, cells) in rows {
        let num = |c: usize| -> Result<f64, String> {
            let cell = cells.get(c).ok_or_else(|| {
                format!("{path}:{line}: {} columns, column {} (`{}`) missing", cells.len(), c + 1, header[c])
            })?;
            let v: f64 = cell.trim().parse().map_err(|_| {
                format!("{path}:{line}:{}: `{}` is not a number (column `{}`)", c + 1, cell.trim(), header[c])
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("{path}:{line}:{}: {v} is not finite (column `{}`)", c + 1, header[c]))
            }
        };
        let x = num(phase_col)?;
        if !(x > 0.0 && x <= 1.0) {
            return Err(format!("{path}:{line}:{}: phase = {x} is not in (0, 1]", phase_col + 1));
        }
        s.phase.push(x);
        let mut row = [0.0; 12];
        for (r, &c) in row.iter_mut().zip(&sigma_cols) {
            *r = num(c)?;
        }
        s.sigma.push(row);
        if let (Some(cols), Some(w)) = (&wrench_cols, s.wrench.as_mut()) {
            let mut row = [0.0; 12];
            for (r, &c) in row.iter_mut().zip(cols) {
                *r = num(c)?;
            }
            w.push(row);
        }
    }
    if s.phase.len() < 2 {
        return Err(format!("{path}: {} samples; a profile needs at least 2", s.phase.len()));
    }
    Ok(s)
}

pub fn run(a: &ProfileArgs) -> Result<(), String> {
    let path = &a.samples;
    let out = &a.out;
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let s = parse(&text, path)?;
    let n = a.basis;
    if !(n >= 2.0 && n.fract() == 0.0) {
        return Err(format!("learn sigma-profile: --basis {n}: expected a whole number ≥ 2"));
    }
    let ridge = a.ridge;
    // The phase decays like the DMP's (§A.3, α_x = 4 over the motion, overlap 0.5 as the DMP bases).
    let basis = RbfBasis::new(n as usize, 4.0, 0.5)?;
    let sigma = PhaseProfile::fit(basis.clone(), &s.phase, &s.sigma, ridge)?;
    let wrench = s.wrench.as_ref().map(|w| PhaseProfile::fit(basis, &s.phase, w, ridge)).transpose()?;
    let profile = StiffnessProfile { sigma, wrench };
    profile.check()?;
    let mut worst = [0.0f64; 12];
    for (x, y) in s.phase.iter().zip(&s.sigma) {
        let f = profile.sigma_at(*x);
        for i in 0..12 {
            worst[i] = worst[i].max((f[i] - y[i]).abs());
        }
    }
    std::fs::write(out, profile.to_json()).map_err(|e| format!("{out}: {e}"))?;
    eprintln!(
        "learn sigma-profile: {} samples, {} basis functions, ridge {ridge}: wrote {out}; worst |fit − sample| per axis [abs x y z rx ry rz, rel x y z rx ry rz] = {:?}",
        s.phase.len(),
        n,
        worst.map(|w| (w * 100.0).round() / 100.0)
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> String {
        let mut h = vec!["phase".to_string()];
        h.extend(["abs", "rel"].iter().flat_map(|c| (1..=6).map(move |i| format!("{c}.Sigma[{i}]"))));
        h.join(",")
    }

    #[test]
    fn a_bump_of_lateral_stiffness_is_encoded() {
        // Σ_rel,x = 800 N/m between phases 0.3 and 0.6 (the insertion), 0 elsewhere.
        let mut text = header() + "\n";
        for k in 1..=400 {
            let x = k as f64 / 400.0;
            let s = if (0.3..0.6).contains(&x) { 800.0 } else { 0.0 };
            let mut row = vec![format!("{x}")];
            row.extend((0..12).map(|i| if i == 6 { format!("{s}") } else { "0".into() }));
            text += &(row.join(",") + "\n");
        }
        let s = parse(&text, "t.csv").unwrap();
        let basis = RbfBasis::new(30, 4.0, 0.5).unwrap();
        let p = PhaseProfile::fit(basis, &s.phase, &s.sigma, 1e-6).unwrap();
        let prof = StiffnessProfile { sigma: p, wrench: None };
        assert!((prof.sigma_at(0.45)[6] - 800.0).abs() < 40.0, "{:?}", prof.sigma_at(0.45));
        assert!(prof.sigma_at(0.9)[6].abs() < 40.0);
        assert!(prof.sigma_at(0.45)[0].abs() < 1e-9);
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let e = parse("phase,abs.Sigma[1]\n0.5,1\n", "s.csv").unwrap_err();
        assert!(e.contains("s.csv:1") && e.contains("abs.Sigma[2]"), "{e}");
        let text = header() + "\n0.5" + &",1".repeat(11) + ",x\n";
        let e = parse(&text, "s.csv").unwrap_err();
        assert!(e.contains("s.csv:2:13") && e.contains("`x`"), "{e}");
        let text = header() + "\n1.5" + &",1".repeat(12) + "\n";
        let e = parse(&text, "s.csv").unwrap_err();
        assert!(e.contains("phase = 1.5"), "{e}");
    }
}
