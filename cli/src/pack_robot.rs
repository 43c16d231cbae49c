//! `skillfmu pack PdBaseline|AdmittanceFtc --robot arm.json --out X.fmu` and
//! `skillfmu pack BimanualImpedance --rig rig.json --out X.fmu`: a controller FMU for the user's
//! arm. The description is checked with the loader the FMU uses, packed into `resources/robots/`
//! (a rig with the arm files it names; inline arms travel inside the rig file), made the start
//! value of the FMU's `robot` / `rig` parameter (in the packed modelDescription.xml and in
//! `resources/start_values.json`, which the runtime reads), and named on the documentation page.
//! A joint-space FMU is taken in the build for the arm's joint count (`PdBaseline` for 7 joints,
//! `PdBaseline<n>` for the other counts listed in `modelDescription/`).

use crate::pack::{base, required, PackArgs};
use controllers::bimanual_impedance::profile::StiffnessProfile;
use controllers::robot::{Arm, ArmDescription, Rig};
use model_description::docs::esc;
use model_description::ModelDescription;
use std::cell::RefCell;
use std::path::Path;

/// The name of a packed stiffness profile in the FMU's resources/.
const PROFILE_FILE: &str = "sigma_profile.json";

/// What the FMU `id` selects its nominal robot by: `robot` or `rig` (a String parameter).
pub fn robot_parameter(md: &ModelDescription) -> Option<&'static str> {
    ["robot", "rig"].into_iter().find(|p| {
        md.variable(p).is_some_and(|v| {
            v.ty == model_description::VarType::String && v.causality == model_description::Causality::Parameter
        })
    })
}

/// The workspace's modelDescription of `id`.
fn description(id: &str) -> Result<Option<ModelDescription>, String> {
    Ok(model_description::repository::descriptions()?.into_iter().find(|md| md.model_identifier() == id))
}

use model_description::joint_builds::joints as joints_of;

/// The build of `id` (PdBaseline, AdmittanceFtc) for an `n`-joint arm: `id` itself when it has n
/// joints, else `<id><n>`; the error lists the joint counts there are.
fn build_for(id: &str, n: usize, origin: &str) -> Result<String, String> {
    let mut counts = Vec::new();
    for candidate in [id.to_string(), model_description::joint_builds::identifier(id, n)] {
        if let Some(md) = description(&candidate)? {
            if joints_of(&md) == n {
                return Ok(candidate);
            }
        }
    }
    for md in model_description::repository::descriptions()? {
        let other = md.model_identifier();
        if other == id || other.strip_prefix(id).is_some_and(|s| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()))
        {
            counts.push(joints_of(&md));
        }
    }
    counts.sort();
    Err(format!("pack {id}: {origin} describes a {n}-joint arm; {id} is built for {counts:?} joints"))
}

/// A robot or rig name the FMU can be given: the file `resources/robots/<name>.json`.
fn check_name(name: &str, origin: &str, parameter: &str) -> Result<(), String> {
    if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') || name == "none" {
        return Err(format!(
            "pack: {origin}: \"name\": \"{name}\" cannot be a {parameter} name (it names resources/robots/<name>.json: no '/', '\\', leading '.', nor \"none\")"
        ));
    }
    Ok(())
}

/// One arm's line on the documentation page.
fn arm_html(d: &ArmDescription, from: &str) -> String {
    let mut s = format!(
        "<li><b>{}</b>: {}; {} joints ({:?} form); from <code>{}</code>",
        esc(&d.name),
        esc(d.description.as_deref().unwrap_or("no description")),
        d.joints.len(),
        d.kinematics,
        esc(from)
    );
    if !d.sources.is_empty() {
        s += "<ul>";
        for (k, v) in &d.sources {
            s += &format!("<li><code>{}</code>: {}</li>", esc(k), esc(v));
        }
        s += "</ul>";
    }
    s + "</li>\n"
}

fn file_name(path: &str) -> String {
    Path::new(path).file_name().map_or(path.to_string(), |f| f.to_string_lossy().into_owned())
}

/// What goes into the FMU: `(name, packed files under resources/robots/, documentation HTML)`.
type Packed = (String, Vec<(String, Vec<u8>)>, String);

fn pack_arm(id: &str, path: &str) -> Result<(String, Packed), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("pack: {path}: {e}"))?;
    let d = ArmDescription::from_json(&text, path).map_err(|e| format!("pack: {path} refused: {e}"))?;
    let n = d.joints.len();
    let build = build_for(id, n, path)?;
    // The loader of the FMU (fmu-src/models/robot_file.rs) for the arm's joint count.
    let checked = match n {
        7 => Arm::<7>::from_description(&d).map(drop),
        6 => Arm::<6>::from_description(&d).map(drop),
        // a <JointBuild> for another joint count needs its Arm::<n> loader here too
        _ => return Err(format!("pack: {path}: {n}-joint arms have a build but no loader in skillfmu pack")),
    };
    checked.map_err(|e| format!("pack: {path} refused: {e}"))?;
    check_name(&d.name, path, "robot")?;
    let html = format!(
        "<h2>Packed arm</h2>\n<p>The default of <code>robot</code> is <code>{}</code> (<code>resources/robots/{}.json</code>):</p>\n<ul>\n{}</ul>\n",
        esc(&d.name),
        esc(&d.name),
        arm_html(&d, &file_name(path))
    );
    Ok((build, (d.name.clone(), vec![(d.name, text.into_bytes())], html)))
}

/// The description a robot or rig `name` names: `<dir>/<name>.json`, else `resources/robots/<name>.json`
/// of a packaged FMU (`shipped` reads a file of its archive). Returns `(where it was read, text)`.
pub fn named(
    dir: &Path,
    name: &str,
    shipped: &dyn Fn(&str) -> Result<String, String>,
) -> Result<(String, String), String> {
    if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
        return Err(format!("\"{name}\" is not a robot name (resources/robots/<name>.json)"));
    }
    let beside = dir.join(format!("{name}.json"));
    match std::fs::read_to_string(&beside) {
        Ok(t) => Ok((beside.display().to_string(), t)),
        Err(e) => {
            let inside = format!("resources/robots/{name}.json");
            let t = shipped(&inside).map_err(|s| format!("cannot read {} ({e}), and {s}", beside.display()))?;
            Ok((format!("{inside} of the FMU"), t))
        }
    }
}

/// A reader of the files inside the packaged FMU `id` (`base`, else the one beside this binary, see
/// [`crate::pack::base`]): the descriptions it ships under `resources/robots/`.
pub fn shipped_by<'a>(id: &str, base: Option<&'a str>) -> impl Fn(&str) -> Result<String, String> + 'a {
    let id = id.to_string();
    move |inside: &str| {
        let b = crate::pack::base(&id, base)?;
        let entries = crate::pack::read_entries(&b)?;
        let found = entries.into_iter().find(|(n, _, _)| n == inside);
        found
            .map(|(_, d, _)| String::from_utf8_lossy(&d).into_owned())
            .ok_or_else(|| format!("{} ships no {inside}", b.display()))
    }
}

/// The rig file and the arm files it names, read from beside the rig file or else from the FMU's
/// own `resources/robots/` (the shipped arms).
fn pack_rig(path: &str, shipped: &dyn Fn(&str) -> Result<String, String>) -> Result<Packed, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("pack: {path}: {e}"))?;
    let dir = Path::new(path).parent().unwrap_or(Path::new("."));
    let read: RefCell<Vec<(String, String, String)>> = RefCell::new(Vec::new()); // (name, from, text)
    let reader = |arm: &str| -> Result<String, String> {
        let (from, t) = named(dir, arm, shipped)?;
        read.borrow_mut().push((arm.to_string(), from, t.clone()));
        Ok(t)
    };
    let rig = Rig::from_json(&text, path, reader).map_err(|e| format!("pack: {path} refused: {e}"))?;
    check_name(&rig.name, path, "rig")?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("pack: {path}: {e}"))?;
    let mut arms = String::new();
    let named = read.into_inner();
    let mut files = vec![(rig.name.clone(), text.as_bytes().to_vec())];
    for (k, a) in value["arms"].as_array().into_iter().flatten().enumerate() {
        let prefix = a["prefix"].as_str().unwrap_or("");
        let (d, from) = match &a["robot"] {
            serde_json::Value::String(name) => {
                let (_, from, t) = named.iter().find(|(n, _, _)| n == name).ok_or("the rig read no such arm")?;
                (ArmDescription::from_json(t, from).map_err(|e| e.to_string())?, file_name(from))
            }
            inline => (
                serde_json::from_value::<ArmDescription>(inline.clone())
                    .map_err(|e| format!("{path}: arms[{k}]: {e}"))?,
                format!("inline in {}", file_name(path)),
            ),
        };
        arms += &arm_html(&d, &from).replacen("<li>", &format!("<li><code>{}</code> ", esc(prefix)), 1);
    }
    for (name, from, t) in named {
        if !from.ends_with("of the FMU") && !files.iter().any(|(n, _)| *n == name) {
            files.push((name, t.into_bytes()));
        }
    }
    let html = format!(
        "<h2>Packed rig</h2>\n<p>The default of <code>rig</code> is <code>{}</code> (<code>resources/robots/{}.json</code>), from <code>{}</code>:</p>\n<ul>\n{arms}</ul>\n",
        esc(&rig.name),
        esc(&rig.name),
        esc(&file_name(path))
    );
    Ok((rig.name, files, html))
}

pub fn run(a: &PackArgs) -> Result<(), String> {
    let id = a.id.as_str();
    let md = description(id)?.ok_or_else(|| format!("pack: no FMU named {id}"))?;
    let parameter = robot_parameter(&md)
        .ok_or_else(|| format!("pack {id}: this FMU has no robot or rig parameter; --robot and --rig do not apply"))?;
    if a.model.is_some() || a.promp.is_some() || a.surface.is_some() || a.arm2_base.is_some() || a.model_out.is_some() {
        return Err(format!(
            "pack {id}: --model, --promp, --surface, --arm2-base and --model-out are for the skill FMUs"
        ));
    }
    if a.sigma_profile.is_some() && md.variable("sigma_profile").is_none() {
        return Err(format!("pack {id}: --sigma-profile is for BimanualImpedance"));
    }
    let out = required(a, &a.out, "out")?;
    let (build, robot) = match (parameter, &a.robot, &a.rig) {
        ("robot", Some(path), None) => {
            let (build, packed) = pack_arm(id, path)?;
            (build, Some(packed))
        }
        ("rig", None, Some(path)) => (id.to_string(), Some(pack_rig(path, &shipped_by(id, a.base.as_deref()))?)),
        ("rig", None, None) if a.sigma_profile.is_some() => (id.to_string(), None),
        _ => return Err(format!("pack {id}: give --{parameter} (and only that of --robot / --rig)")),
    };
    let base_path = base(&build, a.base.as_deref())?;
    let entries = crate::pack::read_entries(&base_path)?;
    let entry = |name: &str| entries.iter().find(|(n, _, _)| n == name).map(|(_, d, _)| d.clone());
    let xml =
        entry("modelDescription.xml").ok_or_else(|| format!("{}: no modelDescription.xml", base_path.display()))?;
    let mut xml = String::from_utf8(xml).map_err(|e| format!("{}: {e}", base_path.display()))?;
    let found = model_description::parse_str(&xml, &base_path.display().to_string())?;
    if found.model_identifier() != build {
        return Err(format!(
            "pack {id}: --base {} is a {} FMU; this {parameter} needs {build}",
            base_path.display(),
            found.model_identifier()
        ));
    }
    // Start values: those the base already carries (an FMU packed before), then the new ones.
    let mut starts: serde_json::Map<String, serde_json::Value> = match entry("resources/start_values.json") {
        Some(d) => {
            serde_json::from_slice(&d).map_err(|e| format!("{}: start_values.json: {e}", base_path.display()))?
        }
        None => serde_json::Map::new(),
    };
    let (mut files, mut html, mut said) = (Vec::new(), String::new(), Vec::new());
    if let Some((name, arms, text)) = robot {
        for (file, data) in arms {
            files.push((format!("resources/robots/{file}.json"), data));
        }
        said.push(format!("{parameter} = \"{name}\""));
        starts.insert(parameter.into(), name.into());
        html += &text;
    }
    if let Some(path) = &a.sigma_profile {
        let text = std::fs::read_to_string(path).map_err(|e| format!("pack: {path}: {e}"))?;
        let profile = StiffnessProfile::from_json(&text, path).map_err(|e| format!("pack: {path} refused: {e}"))?;
        files.push((format!("resources/{PROFILE_FILE}"), text.into_bytes()));
        said.push(format!("sigma_profile = \"{PROFILE_FILE}\""));
        starts.insert("sigma_profile".into(), PROFILE_FILE.into());
        html += &format!(
            "<h2>Packed stiffness profile</h2>\n<p>The default of <code>sigma_profile</code> is <code>{PROFILE_FILE}</code> (resources/), from <code>{}</code>: {} basis functions over the phase{}.</p>\n",
            esc(&file_name(path)),
            profile.sigma.weights.first().map_or(0, Vec::len),
            if profile.wrench.is_some() { ", with the recorded wrenches" } else { "" }
        );
    }
    for (k, v) in &starts {
        let v = v.as_str().ok_or_else(|| format!("{}: start_values.json: {k} is not a string", base_path.display()))?;
        xml = model_description::edit::with_string_start(&xml, "modelDescription.xml", k, v)?;
    }
    let packed_md = model_description::parse_str(&xml, "modelDescription.xml")?;
    let starts = serde_json::to_string_pretty(&starts).map_err(|e| e.to_string())?;
    let mut replace: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), xml.into_bytes()),
        ("documentation/index.html".into(), model_description::docs::index_html(&packed_md, &html).into_bytes()),
        ("resources/start_values.json".into(), starts.into_bytes()),
    ];
    for (entry, data) in files {
        if entries.iter().any(|(n, _, _)| *n == entry) {
            eprintln!("pack: {entry} replaces the file of that name the FMU shipped");
        }
        replace.push((entry, data));
    }
    crate::pack::write_entries(entries, out, replace)?;
    eprintln!("pack: wrote {out} ({build} with {})", said.join(", "));
    Ok(())
}
