//! `skillfmu learn mesh --rig rig.json --demo D1.csv --demo D2.csv … --objects objects.json [--states K]
//! [--edges FRACTION --reduce weight|spring] --out mesh.json`: demonstrations of a two-arm motion →
//! a distance-mesh model (docs/methods.md §J; `controllers::distance_mesh`).
//!
//! Demonstration CSV (one sample per row, `#` comments and blank lines skipped), columns in any order:
//! * `t` — time [s], strictly increasing;
//! * `<prefix>q1` … `<prefix>q7` for both arms of the rig, with the rig's prefixes (`arm1.q1` …
//!   `arm2.q7` for rig_wam2) — joint angles [rad];
//! * `<object>.x`, `.y`, `.z`, `.qw`, `.qx`, `.qy`, `.qz` for every object of the objects file — its
//!   world pose [m, unit quaternion], e.g. `box.x` … `box.qz`.
//!
//! Objects file (`skillfmu-mesh-objects/1`): `objects` [{`name`, `points`: [[x, y, z], …] in the
//! object's frame}], `environment` [{`name`, `points` in the world}].

use clap::{Args, ValueEnum};
use controllers::distance_mesh::model::ReductionDefault;
use controllers::distance_mesh::{learn, LearnDemo, LearnOptions, MeshError, ObjectsFile, Reduction};
use controllers::math::quaternion::Quat;
use controllers::robot::{Frame, Rig};
use nalgebra::Vector3;
use std::collections::BTreeMap;
use std::path::Path;

/// Learn a distance mesh (docs/methods.md §J) from demonstrations of a two-arm rig. Demonstration CSV
/// columns: t [s]; <prefix>q1..<prefix>q7 for both arms with the rig's prefixes (arm1.q1 … arm2.q7) [rad];
/// <object>.x,.y,.z,.qw,.qx,.qy,.qz for every object of --objects (its world pose).
#[derive(Args, Debug)]
pub struct MeshArgs {
    /// The rig (skillfmu-rig/1); arm descriptions named by file stem are read from beside it
    #[arg(long, value_name = "JSON")]
    pub rig: String,
    /// A demonstration CSV (repeat for several, at least 2; aligned by DTW to the medoid, §B.1)
    #[arg(long = "demo", value_name = "CSV", required = true)]
    pub demos: Vec<String>,
    /// Object and environment points (skillfmu-mesh-objects/1)
    #[arg(long, value_name = "JSON")]
    pub objects: String,
    /// GMM states per edge (§J.2; the method is sensitive to it: report it)
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub states: f64,
    /// Samples of the aligned time grid the GMMs are fitted on
    #[arg(long, default_value_t = 100.0, allow_hyphen_values = true)]
    pub grid: f64,
    /// σ_f [m]: floor of the GMM conditional std and of the weights' std (§J.2, §J.3)
    #[arg(long, default_value_t = 5e-3, allow_hyphen_values = true)]
    pub sigma_floor: f64,
    /// Default fraction of edges the controller keeps (§J.5), with --reduce
    #[arg(long, value_name = "FRACTION", requires = "reduce", allow_hyphen_values = true)]
    pub edges: Option<f64>,
    /// Which §J.5 reduction the fraction uses
    #[arg(long, value_enum, requires = "edges")]
    pub reduce: Option<ReduceArg>,
    /// The model file to write
    #[arg(long, value_name = "JSON")]
    pub out: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ReduceArg {
    /// (a) the largest time-averaged weights
    Weight,
    /// (b) the spring-energy criterion
    Spring,
}

const POSE: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

fn whole(name: &str, v: f64, min: f64) -> Result<usize, String> {
    if v >= min && v.fract() == 0.0 && v.is_finite() {
        Ok(v as usize)
    } else {
        Err(format!("learn mesh: --{name} {v}: expected a whole number ≥ {min}"))
    }
}

fn read(path: &str) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))
}

/// The expected columns: `t`, both arms' joints, every object's pose.
fn expected(rig: &Rig, objects: &ObjectsFile) -> Vec<String> {
    let mut c = vec!["t".to_string()];
    for p in &rig.prefixes {
        c.extend((1..=7).map(|j| format!("{p}q{j}")));
    }
    for o in &objects.objects {
        c.extend(POSE.iter().map(|f| format!("{}.{f}", o.name)));
    }
    c
}

/// Why a column that is not expected is there: another rig's arm, or an object the file does not have.
fn unexpected(name: &str, rig: &Rig, objects: &ObjectsFile) -> String {
    let names: Vec<&str> = objects.objects.iter().map(|o| o.name.as_str()).collect();
    if let Some((object, field)) = name.rsplit_once('.') {
        if POSE.contains(&field) && !names.contains(&object) {
            return format!(
                "column '{name}': no object '{object}' in the objects file (its objects: {}); the demonstrations and the objects file must name the same points",
                names.join(", ")
            );
        }
    }
    if name.rsplit_once('q').is_some_and(|(_, j)| j.parse::<usize>().is_ok()) {
        return format!(
            "column '{name}': not a joint of rig '{}' (its arms: {}q1..q7, {}q1..q7); was the demonstration recorded on another rig?",
            rig.name, rig.prefixes[0], rig.prefixes[1]
        );
    }
    format!("unknown column '{name}'; expected t, the rig's joints and the objects' poses")
}

fn parse_demo(path: &str, rig: &Rig, objects: &ObjectsFile) -> Result<LearnDemo, String> {
    let text = read(path)?;
    let mut records = crate::table::rows(&text, path)?.into_iter();
    let (header_line, header) = records.next().ok_or_else(|| format!("{path}: empty file; expected a header row"))?;
    let mut column = BTreeMap::new();
    let want = expected(rig, objects);
    for (c, name) in header.iter().map(str::trim).enumerate() {
        if !want.iter().any(|w| w == name) {
            return Err(format!("{path}:{header_line}:{}: {}", c + 1, unexpected(name, rig, objects)));
        }
        if column.insert(name.to_string(), c).is_some() {
            return Err(format!("{path}:{header_line}:{}: column '{name}' appears twice", c + 1));
        }
    }
    if let Some(missing) = want.iter().find(|w| !column.contains_key(*w)) {
        return Err(format!(
            "{path}:{header_line}: no column '{missing}' (needed: t, {}q1..q7, {}q1..q7 and <object>.x,y,z,qw,qx,qy,qz for {})",
            rig.prefixes[0],
            rig.prefixes[1],
            objects.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>().join(", ")
        ));
    }
    let index: Vec<usize> = want.iter().map(|w| column[w]).collect();
    let mut demo = LearnDemo { t: Vec::new(), q: Vec::new(), objects: Vec::new() };
    for (line, fields) in records {
        if fields.len() != header.len() {
            return Err(format!("{path}:{line}: {} fields, the header has {}", fields.len(), header.len()));
        }
        let mut row = Vec::with_capacity(want.len());
        for (k, &c) in index.iter().enumerate() {
            let f = fields[c].trim();
            let x: f64 = f.parse().map_err(|_| {
                format!("{path}:{line}:{}: column '{}': expected a number, found '{f}'", c + 1, want[k])
            })?;
            if !x.is_finite() {
                return Err(format!("{path}:{line}:{}: column '{}': {x} is not finite", c + 1, want[k]));
            }
            row.push(x);
        }
        if let Some(&last) = demo.t.last() {
            if row[0] <= last {
                return Err(format!("{path}:{line}: time must increase strictly ({} after {last})", row[0]));
            }
        }
        demo.t.push(row[0]);
        demo.q.push(std::array::from_fn(|i| row[1 + i]));
        let mut poses = Vec::with_capacity(objects.objects.len());
        for (b, o) in objects.objects.iter().enumerate() {
            let p = &row[15 + 7 * b..22 + 7 * b];
            let q = Quat::new(p[3], p[4], p[5], p[6]);
            if (q.norm() - 1.0).abs() > 1e-3 {
                return Err(format!(
                    "{path}:{line}: {}.qw..qz = {:?} is not a unit quaternion (norm {:.6})",
                    o.name,
                    &p[3..],
                    q.norm()
                ));
            }
            poses.push(Frame { r: q.normalized().rotation_matrix(), p: Vector3::new(p[0], p[1], p[2]) });
        }
        demo.objects.push(poses);
    }
    Ok(demo)
}

/// A library refusal about demonstration k, with its file named.
fn name_demo(e: MeshError, files: &[String]) -> String {
    let demo = match &e {
        MeshError::Demo { demo, .. } | MeshError::DemoTooShort { demo, .. } | MeshError::ObjectCount { demo, .. } => {
            Some(*demo)
        }
        _ => None,
    };
    match demo {
        Some(k) => format!("learn mesh: {}: {e}", files[k]),
        None => format!("learn mesh: {e}"),
    }
}

pub fn run(a: &MeshArgs) -> Result<(), String> {
    let states = whole("states", a.states, 1.0)?;
    let grid = whole("grid", a.grid, 2.0)?;
    let reduction = match (a.edges, a.reduce) {
        (Some(f), Some(r)) => {
            if !(f > 0.0 && f <= 1.0) {
                return Err(format!("learn mesh: --edges {f}: expected a fraction in (0, 1]"));
            }
            let criterion = if r == ReduceArg::Weight { Reduction::Weight } else { Reduction::Spring };
            Some(ReductionDefault { criterion, fraction: f })
        }
        _ => None,
    };
    let dir = Path::new(&a.rig).parent().unwrap_or(Path::new(".")).to_path_buf();
    let arm = |stem: &str| read(&dir.join(format!("{stem}.json")).display().to_string());
    let rig = Rig::from_json(&read(&a.rig)?, &a.rig, arm).map_err(|e| format!("learn mesh: {e}"))?;
    let objects = ObjectsFile::from_json(&read(&a.objects)?, &a.objects).map_err(|e| format!("learn mesh: {e}"))?;
    let demos = a.demos.iter().map(|d| parse_demo(d, &rig, &objects)).collect::<Result<Vec<_>, _>>()?;
    let mut o = LearnOptions { grid, reduction, ..LearnOptions::default() };
    o.gmm.states = states;
    o.gmm.sigma_floor = a.sigma_floor;
    eprintln!(
        "learn mesh: {} demonstration(s) on rig '{}', {} object(s); DTW to the medoid (§B.1), {grid}-sample grid, {states} GMM states per edge (§J.2)",
        demos.len(),
        rig.name,
        objects.objects.len()
    );
    let (model, report) = learn(&rig, &rig.name, &objects, &demos, &o, vec![crate::cli::provenance()])
        .map_err(|e| name_demo(e, &a.demos))?;
    eprintln!(
        "learn mesh: {} points, {} edges ({} constant-length edges excluded, §J.1), medoid {}; {} EM fit(s) not monotone, at most {} iterations",
        report.points,
        report.edges,
        report.constant_edges,
        a.demos[report.medoid],
        report.non_monotone,
        report.max_iterations
    );
    match model.grasp {
        Some(g) => eprintln!(
            "learn mesh: '{}' is held from phase {:.3} to {:.3} (where it moves)",
            model.objects[g.object], g.start, g.end
        ),
        None => eprintln!("learn mesh: no object moves: nothing is held"),
    }
    if let Some(r) = reduction {
        eprintln!(
            "learn mesh: default reduction {:?} keeps {} of {} edges (§J.5)",
            r.criterion,
            model.kept_edges(Some(r)).len(),
            model.edges.len()
        );
    }
    std::fs::write(&a.out, model.to_json()).map_err(|e| format!("{}: {e}", a.out))?;
    eprintln!("learn mesh: wrote {}", a.out);
    Ok(())
}
