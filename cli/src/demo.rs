//! Demonstration CSV files: a header row, then one sample per row.
//!
//! Columns: `t` (s, strictly increasing, required) and any of `x,y,z` (position, m),
//! `qw,qx,qy,qz` (orientation), `k_*` (stiffness, N/m or N·m/rad), `emg1..emgD` (raw sEMG) or
//! `j1..jn` (joint positions, rad); blank lines and `#` comment lines are skipped. Every problem is
//! reported with file, line and column and what was expected.

use std::collections::BTreeMap;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Demonstration {
    pub path: String,
    pub t: Vec<f64>,
    pub position: Option<Vec<[f64; 3]>>,
    /// (w, x, y, z), as written (normalisation and sign continuity happen in learning).
    pub orientation: Option<Vec<[f64; 4]>>,
    /// Stiffness channels in header order: (column name, samples).
    pub stiffness: Vec<(String, Vec<f64>)>,
    /// Raw sEMG channels emg1..emgD, in channel order.
    pub emg: Vec<Vec<f64>>,
    /// Joint positions j1..jn, in joint order.
    pub joints: Vec<Vec<f64>>,
}

const EXPECTED: &str = "t, x,y,z, qw,qx,qy,qz, k_<name>, emg1..emgD, j1..jn";

fn numbered(prefix: &str, name: &str) -> Option<usize> {
    name.strip_prefix(prefix)?.parse::<usize>().ok().filter(|&k| k >= 1)
}

/// Checks that `found` holds exactly 1..=n.
fn contiguous(path: &str, prefix: &str, found: &BTreeMap<usize, usize>) -> Result<(), String> {
    for (i, k) in found.keys().enumerate() {
        if *k != i + 1 {
            return Err(format!(
                "{path}:1: columns {prefix}1..{prefix}{} must be numbered without gaps; {prefix}{} is missing",
                found.len(),
                i + 1
            ));
        }
    }
    Ok(())
}

pub fn parse(text: &str, path: &str) -> Result<Demonstration, String> {
    let mut records = crate::table::rows(text, path)?.into_iter();
    let (header_line, header) =
        records.next().ok_or_else(|| format!("{path}: empty file; expected a header row ({EXPECTED})"))?;
    let names: Vec<String> = header.iter().map(|s| s.trim().to_string()).collect();
    let mut column = BTreeMap::new();
    let (mut emg, mut joints) = (BTreeMap::new(), BTreeMap::new());
    let mut stiffness = Vec::new();
    for (c, name) in names.iter().enumerate() {
        let at = format!("{path}:{header_line}:{}", c + 1);
        if column.insert(name.clone(), c).is_some() {
            return Err(format!("{at}: column '{name}' appears twice"));
        }
        match name.as_str() {
            "t" | "x" | "y" | "z" | "qw" | "qx" | "qy" | "qz" => {}
            n if n.starts_with("k_") && n.len() > 2 => stiffness.push((n.to_string(), c)),
            n if numbered("emg", n).is_some() => {
                emg.insert(numbered("emg", n).unwrap(), c);
            }
            n if numbered("j", n).is_some() => {
                joints.insert(numbered("j", n).unwrap(), c);
            }
            "" => return Err(format!("{at}: empty column name; expected one of {EXPECTED}")),
            n => return Err(format!("{at}: unknown column '{n}'; expected one of {EXPECTED}")),
        }
    }
    if !column.contains_key("t") {
        return Err(format!("{path}:{header_line}: no column 't' (time, s)"));
    }
    for group in [&["x", "y", "z"][..], &["qw", "qx", "qy", "qz"][..]] {
        let present = group.iter().filter(|n| column.contains_key(**n)).count();
        if present != 0 && present != group.len() {
            return Err(format!("{path}:{header_line}: columns {} come together; some are missing", group.join(",")));
        }
    }
    contiguous(path, "emg", &emg)?;
    contiguous(path, "j", &joints)?;

    let (mut rows, mut lines): (Vec<Vec<f64>>, Vec<u64>) = (Vec::new(), Vec::new());
    for (line, fields) in records {
        if fields.len() != names.len() {
            return Err(format!("{path}:{line}: {} fields, the header has {}", fields.len(), names.len()));
        }
        let mut row = Vec::with_capacity(fields.len());
        for (c, f) in fields.iter().enumerate() {
            let v: f64 = f.trim().parse().map_err(|_| {
                format!("{path}:{line}:{}: column '{}': expected a number, found '{}'", c + 1, names[c], f.trim())
            })?;
            if !v.is_finite() {
                return Err(format!("{path}:{line}:{}: column '{}': {v} is not finite", c + 1, names[c]));
            }
            row.push(v);
        }
        rows.push(row);
        lines.push(line);
    }
    if rows.len() < 3 {
        return Err(format!("{path}: {} samples; a demonstration needs at least 3", rows.len()));
    }
    let col = |c: usize| -> Vec<f64> { rows.iter().map(|r| r[c]).collect() };
    let t = col(column["t"]);
    if let Some(k) = (1..t.len()).find(|&k| t[k] <= t[k - 1]) {
        return Err(format!(
            "{path}:{}:{}: time must increase strictly ({} after {})",
            lines[k],
            column["t"] + 1,
            t[k],
            t[k - 1]
        ));
    }
    let position = column
        .contains_key("x")
        .then(|| rows.iter().map(|r| [r[column["x"]], r[column["y"]], r[column["z"]]]).collect());
    let orientation = column
        .contains_key("qw")
        .then(|| rows.iter().map(|r| [r[column["qw"]], r[column["qx"]], r[column["qy"]], r[column["qz"]]]).collect());
    Ok(Demonstration {
        path: path.to_string(),
        t,
        position,
        orientation,
        stiffness: stiffness.into_iter().map(|(n, c)| (n, col(c))).collect(),
        emg: emg.values().map(|&c| col(c)).collect(),
        joints: joints.values().map(|&c| col(c)).collect(),
    })
}

pub fn read(path: &str) -> Result<Demonstration, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    parse(&text, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_every_kind_of_column() {
        let d = parse("t,x,y,z,qw,qx,qy,qz,k_x,emg2,emg1,j1\n0,1,2,3,1,0,0,0,200,5,6,0.1\n0.1,1,2,3,1,0,0,0,210,5,6,0.2\n0.2,1,2,3,1,0,0,0,220,5,6,0.3\n", "d.csv").unwrap();
        assert_eq!(d.t, vec![0.0, 0.1, 0.2]);
        assert_eq!(d.position.unwrap()[1], [1.0, 2.0, 3.0]);
        assert_eq!(d.orientation.unwrap()[2], [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(d.stiffness[0].0, "k_x");
        assert_eq!(d.emg, vec![vec![6.0; 3], vec![5.0; 3]], "emg channels in channel order, not column order");
        assert_eq!(d.joints[0], vec![0.1, 0.2, 0.3]);
    }

    #[test]
    fn errors_name_file_line_column_and_expectation() {
        let e = parse("t,x,y,z\n0,1,2,3\n0.1,1,oops,3\n0.2,1,2,3\n", "a.csv").unwrap_err();
        assert_eq!(e, "a.csv:3:3: column 'y': expected a number, found 'oops'");
        let e = parse("t,x,y\n0,1,2\n", "a.csv").unwrap_err();
        assert!(e.contains("x,y,z come together"), "{e}");
        let e = parse("t,speed\n", "a.csv").unwrap_err();
        assert!(e.starts_with("a.csv:1:2: unknown column 'speed'"), "{e}");
        let e = parse("t,x,y,z\n0,1,2,3\n0.1,1,2,3\n0.1,1,2,3\n", "a.csv").unwrap_err();
        assert!(e.starts_with("a.csv:4:1: time must increase"), "{e}");
        let e = parse("t,emg1,emg3\n", "a.csv").unwrap_err();
        assert!(e.contains("emg2 is missing"), "{e}");
        let e = parse("x,y,z\n1,2,3\n", "a.csv").unwrap_err();
        assert!(e.contains("no column 't'"), "{e}");
        let e = parse("t,x,y,z\n0,1,2,3\n0.1,1,2\n", "a.csv").unwrap_err();
        assert_eq!(e, "a.csv:3: 3 fields, the header has 4");
        let e = parse("t,x,y,z\n0,1,2,inf\n", "a.csv").unwrap_err();
        assert!(e.contains("is not finite"), "{e}");
    }
}
