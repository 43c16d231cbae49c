//! `skillfmu refine`: one kinesthetic refinement update (docs/methods.md §D.3) of a demonstration table
//! with a recorded pass, `controllers::dmp::refinement::d3_update`.
//!
//! Table CSV (the nominal trajectory, one row per demonstration sample): `t` and per arm `armN.x,
//! armN.y, armN.z, armN.qw, armN.qx, armN.qy, armN.qz` (N = 1, 2, …; one arm for a CartesianDmp skill,
//! two for a bimanual one). Pass CSV (one row per sample of the pass): `te` (the sample's demonstration
//! time), optional `nu` (total ν; with it only |ν| ≥ `--nu-min` counts), optional `valid` (0/1; used
//! with `nu`), `tangent.x, tangent.y, tangent.z` (the streamed path's world direction; needed by
//! `--orthogonal`) and per arm of the table `armN.exec.{x,y,z,qw,qx,qy,qz}` (executed pose) and
//! `armN.dmp.{x,y,z,qw,qx,qy,qz}` (the DMP's streamed pose). The output is the table's layout plus
//! `updated` (1 where the sample was moved).

use controllers::dmp::bimanual::ArmPose;
use controllers::dmp::refinement::{d3_update, Pass, PoseTable, Refinement, NU_UPDATE_MIN};
use controllers::math::Quat;
use nalgebra::Vector3;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct RefineArgs {
    /// The nominal trajectory (t, armN.x … armN.qz).
    #[arg(long)]
    pub table: PathBuf,
    /// The recorded pass (te, [nu], [valid], [tangent.*], armN.exec.*, armN.dmp.*).
    #[arg(long)]
    pub pass: PathBuf,
    /// ζ ∈ [0, 1] of §D.3.
    #[arg(long)]
    pub zeta: f64,
    /// Drop the position deviation along the path tangent (needs the tangent.* columns).
    #[arg(long)]
    pub orthogonal: bool,
    /// Samples of the pass with |ν| below this are ignored (with a `nu` column).
    #[arg(long, default_value_t = NU_UPDATE_MIN)]
    pub nu_min: f64,
    /// The updated table (the table's columns plus `updated`).
    #[arg(long)]
    pub out: PathBuf,
}

/// A CSV file as named columns of numbers.
struct Columns {
    file: String,
    index: HashMap<String, usize>,
    rows: Vec<Vec<f64>>,
}

impl Columns {
    fn read(path: &Path) -> Result<Self, String> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read it ({e})"))?;
        let mut rows = crate::table::rows(&text, &file)?.into_iter();
        let (hline, header) = rows.next().ok_or_else(|| format!("{file}: empty file"))?;
        let mut index = HashMap::new();
        for (i, n) in header.iter().enumerate() {
            if index.insert(n.trim().to_string(), i).is_some() {
                return Err(format!("{file}:{hline}: column \"{}\" appears twice", n.trim()));
            }
        }
        let rows = rows
            .map(|(line, rec)| {
                if rec.len() != header.len() {
                    return Err(format!("{file}:{line}: {} fields, the header has {}", rec.len(), header.len()));
                }
                rec.iter()
                    .enumerate()
                    .map(|(c, v)| {
                        let v = v.trim();
                        match v.parse::<f64>() {
                            Ok(x) if x.is_finite() => Ok(x),
                            _ => Err(format!("{file}:{line}:{}: \"{v}\" is not a finite number", c + 1)),
                        }
                    })
                    .collect::<Result<Vec<f64>, String>>()
            })
            .collect::<Result<Vec<_>, String>>()?;
        if rows.is_empty() {
            return Err(format!("{file}: no rows"));
        }
        Ok(Self { file, index, rows })
    }
    fn has(&self, name: &str) -> bool {
        self.index.contains_key(name)
    }
    fn col(&self, name: &str) -> Result<Vec<f64>, String> {
        let i = *self.index.get(name).ok_or_else(|| format!("{}: no column \"{name}\"", self.file))?;
        Ok(self.rows.iter().map(|r| r[i]).collect())
    }
    /// Poses from the columns `prefix.x … prefix.qz`.
    fn poses(&self, prefix: &str) -> Result<Vec<ArmPose>, String> {
        let c: Vec<Vec<f64>> = ["x", "y", "z", "qw", "qx", "qy", "qz"]
            .iter()
            .map(|s| self.col(&format!("{prefix}.{s}")))
            .collect::<Result<_, _>>()?;
        Ok((0..self.rows.len())
            .map(|k| ArmPose {
                p: Vector3::new(c[0][k], c[1][k], c[2][k]),
                q: Quat::new(c[3][k], c[4][k], c[5][k], c[6][k]),
            })
            .collect())
    }
}

pub fn run(args: &RefineArgs) -> Result<(), String> {
    let tab = Columns::read(&args.table)?;
    let arms = (1..).take_while(|a| tab.has(&format!("arm{a}.x"))).count();
    if arms == 0 {
        return Err(format!("{}: no arm1.x column (expected t, arm1.x … arm1.qz, …)", tab.file));
    }
    let table = PoseTable {
        t: tab.col("t")?,
        arms: (1..=arms).map(|a| tab.poses(&format!("arm{a}"))).collect::<Result<_, _>>()?,
    };
    let ps = Columns::read(&args.pass)?;
    let tangent = if ps.has("tangent.x") {
        let c: Vec<Vec<f64>> =
            ["x", "y", "z"].iter().map(|s| ps.col(&format!("tangent.{s}"))).collect::<Result<_, _>>()?;
        Some((0..ps.rows.len()).map(|k| Vector3::new(c[0][k], c[1][k], c[2][k])).collect())
    } else {
        None
    };
    let pass = Pass {
        te: ps.col("te")?,
        executed: (1..=arms).map(|a| ps.poses(&format!("arm{a}.exec"))).collect::<Result<_, _>>()?,
        commanded: (1..=arms).map(|a| ps.poses(&format!("arm{a}.dmp"))).collect::<Result<_, _>>()?,
        nu: if ps.has("nu") { Some(ps.col("nu")?) } else { None },
        valid: if ps.has("valid") { Some(ps.col("valid")?.iter().map(|v| *v != 0.0).collect()) } else { None },
        tangent,
    };
    let opts = Refinement { zeta: args.zeta, orthogonal: args.orthogonal, nu_min: args.nu_min };
    let (new, mask) = d3_update(&table, &pass, &opts).map_err(|e| format!("{}: {e}", ps.file))?;
    write(&args.out, &new, &mask)
}

fn write(path: &Path, new: &PoseTable, mask: &[bool]) -> Result<(), String> {
    let file = path.display().to_string();
    let err = |e: csv::Error| format!("{file}: cannot write it ({e})");
    let mut w = csv::Writer::from_path(path).map_err(err)?;
    let mut header = vec!["t".to_string()];
    for a in 1..=new.arms.len() {
        header.extend(["x", "y", "z", "qw", "qx", "qy", "qz"].iter().map(|s| format!("arm{a}.{s}")));
    }
    header.push("updated".into());
    w.write_record(&header).map_err(err)?;
    for (j, t) in new.t.iter().enumerate() {
        let mut row = vec![t.to_string()];
        for arm in &new.arms {
            let (p, q) = (arm[j].p, arm[j].q);
            row.extend([p.x, p.y, p.z, q.w, q.x, q.y, q.z].iter().map(f64::to_string));
        }
        row.push(if mask[j] { "1" } else { "0" }.into());
        w.write_record(&row).map_err(err)?;
    }
    w.flush().map_err(|e| format!("{file}: cannot write it ({e})"))
}

#[cfg(test)]
mod tests {
    use super::Columns;

    fn read(text: &str) -> Result<Columns, String> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        std::fs::write(&path, text).unwrap();
        Columns::read(&path)
    }

    #[test]
    fn refuses_repeated_columns_and_non_finite_cells_naming_line_and_column() {
        let e = read("# a comment\nt,te,t\n0,1,2\n").err().unwrap();
        assert!(e.ends_with("t.csv:2: column \"t\" appears twice"), "{e}");
        let e = read("t,te\n0,1\n\n0.5,inf\n").err().unwrap();
        assert!(e.ends_with("t.csv:4:2: \"inf\" is not a finite number"), "{e}");
        let c = read("t,te\n0,1\n0.5,2\n").unwrap();
        assert_eq!(c.col("te").unwrap(), vec![1.0, 2.0]);
    }
}
