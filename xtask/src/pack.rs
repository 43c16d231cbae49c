//! Packaging: `target/fmu/<ModelIdentifier>.fmu` for every `modelDescription/*.xml`.
//!
//! Layout (FMI 2.0 §2.4): `modelDescription.xml`, `binaries/linux64/<ModelIdentifier>.so` (the one
//! library of all models, under each model's name), `resources/…` (from `resources/<ModelIdentifier>/`
//! when that folder exists), `documentation/index.html` (generated from the modelDescription).
//! Packing is reproducible: entries in a fixed order, fixed timestamps and permissions.

use crate::{cargo, root, run};
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// The model descriptions with their generated joint builds, checked (the same checks as build.rs):
/// `(text, parsed)`.
pub fn model_descriptions() -> Result<Vec<(String, model_description::ModelDescription)>, String> {
    let dir = root().join("modelDescription");
    model_description::joint_builds::sources(&dir)?
        .into_iter()
        .map(|(name, text)| {
            let md = model_description::check_text(&text, &dir.join(&name)).map_err(|p| p.to_string())?;
            Ok((text, md))
        })
        .collect()
}

/// Every file under `dir`, relative to it, sorted (so the archive order never depends on the
/// file system).
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        if let Ok(entries) = std::fs::read_dir(&d) {
            for e in entries.flatten() {
                let p = e.path();
                if p.is_dir() {
                    stack.push(p);
                } else {
                    out.push(p.strip_prefix(dir).unwrap().to_path_buf());
                }
            }
        }
    }
    out.sort();
    out
}

/// Models that stream a learned skill carry a default one (`resources/model.json`), learned at pack
/// time by the `skillfmu` CLI from example demonstrations, so the packaged FMU runs out of the box;
/// `skillfmu pack` replaces it with the user's model. Each model's commands run in order; `{dir}`
/// stands for `target/skills/<Id>/` (intermediate files), `{out}` for `target/skills/<Id>.json`,
/// the model that is packed. Globs are not expanded (no shell): demo lists are spelled out.
const DEFAULT_SKILLS: &[(&str, &[&[&str]])] = &[
    ("CartesianDmp", &[&["learn", "dmp", "--demo", "examples/demos/reach_and_tilt.csv", "--out", "{out}"]]),
    (
        "BimanualDmp",
        &[&[
            "learn",
            "bimanual",
            "--left",
            "examples/demos/bimanual_left.csv",
            "--right",
            "examples/demos/bimanual_right.csv",
            "--out",
            "{out}",
        ]],
    ),
    (
        "SymmetricProMp",
        &[
            &["learn", "promp", "--demo", "{arm1}", "--out", "{dir}/arm1.json"],
            &["learn", "promp", "--demo", "{arm2}", "--out", "{dir}/arm2.json"],
            &[
                "learn",
                "symmetry",
                "--arm1",
                "{dir}/arm1.json",
                "--arm2",
                "{dir}/arm2.json",
                "--surface",
                "plane",
                "--refine",
                "--demos1",
                "{arm1}",
                "--demos2",
                "{arm2}",
                "--out",
                "{dir}/surface.json",
            ],
            &[
                "pack",
                "SymmetricProMp",
                "--promp",
                "{dir}/arm1.json",
                "--surface",
                "{dir}/surface.json",
                "--model-out",
                "{out}",
            ],
        ],
    ),
];

/// `{arm1}` / `{arm2}`: the plane-symmetric example demonstrations of SymmetricProMp.
fn symmetric_demos(arm: usize) -> Vec<String> {
    (1..=8).map(|k| format!("examples/demos/symmetric_reach/arm{arm}_{k:02}.csv")).collect()
}

/// The example skill of a skill FMU (`ModelDescription::takes_skill_model`, the rule `skillfmu pack`
/// uses too); `None` for the other FMUs. A recipe must exist for exactly the skill FMUs.
fn default_skill(md: &model_description::ModelDescription, target: &Path) -> Result<Option<PathBuf>, String> {
    let id = md.model_identifier();
    let recipe = DEFAULT_SKILLS.iter().find(|(m, _)| *m == id);
    let steps = match (md.takes_skill_model(), recipe) {
        (false, None) => return Ok(None),
        (true, Some((_, steps))) => steps,
        (true, None) => {
            return Err(format!("{id} takes a skill model (String parameter `model`) but xtask/src/pack.rs has no DEFAULT_SKILLS recipe for it"))
        }
        (false, Some(_)) => {
            return Err(format!("xtask/src/pack.rs has a DEFAULT_SKILLS recipe for {id}, which has no String parameter `model`"))
        }
    };
    let out = target.join("skills").join(format!("{id}.json"));
    let dir = target.join("skills").join(id);
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let cli = target.join("release/skillfmu");
    for step in *steps {
        let mut cmd = std::process::Command::new(&cli);
        cmd.current_dir(root());
        for arg in *step {
            match *arg {
                "{out}" => {
                    cmd.arg(&out);
                }
                "{arm1}" => {
                    cmd.args(symmetric_demos(1));
                }
                "{arm2}" => {
                    cmd.args(symmetric_demos(2));
                }
                a => {
                    cmd.arg(a.replace("{dir}", &dir.to_string_lossy()));
                }
            }
        }
        run(&mut cmd)?;
    }
    Ok(Some(out))
}

/// The files a model carries in `resources/`: `(source, path under resources/)`. A model with a
/// String parameter `robot` (or `rig`) selects its nominal robot model by name at run time, so every
/// description of `robots/` ships with it (robots/ stays the one source of truth).
pub fn resources_of(md: &model_description::ModelDescription) -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    let takes_robot = md
        .variables
        .iter()
        .any(|v| (v.name == "robot" || v.name == "rig") && v.ty == model_description::VarType::String);
    if takes_robot {
        let dir = root().join("robots");
        for rel in files_under(&dir) {
            if rel.extension().is_some_and(|x| x == "json") && rel.parent() == Some(Path::new("")) {
                out.push((dir.join(&rel), format!("robots/{}", rel.to_string_lossy())));
            }
        }
    }
    out
}

/// Writes one .fmu with the modelDescription `xml` (text); `extra` are further `(source, path under
/// resources/)` files, `files` further `(source, path in the archive)` ones (e.g. binaries/…).
pub fn pack(
    xml: &str,
    md: &model_description::ModelDescription,
    library: &Path,
    out: &Path,
    extra: &[(PathBuf, String)],
    files: &[(PathBuf, String)],
) -> Result<(), String> {
    let id = md.model_identifier();
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), xml.as_bytes().to_vec()),
        (
            format!("binaries/linux64/{id}.so"),
            std::fs::read(library).map_err(|e| format!("{}: {e}", library.display()))?,
        ),
        ("documentation/index.html".into(), model_description::docs::index_html(md, "").into_bytes()),
    ];
    let mut resources = resources_of(md);
    resources.extend_from_slice(extra);
    for (source, dest) in resources {
        let data = std::fs::read(&source).map_err(|e| format!("{}: {e}", source.display()))?;
        entries.push((format!("resources/{dest}"), data));
    }
    for (source, dest) in files {
        let data = std::fs::read(source).map_err(|e| format!("{}: {e}", source.display()))?;
        entries.push((dest.clone(), data));
    }
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = ZipWriter::new(file);
    for (name, data) in entries {
        let mode = if name.starts_with("binaries/") { 0o755 } else { 0o644 };
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default()) // 1980-01-01 00:00: reproducible archives
            .unix_permissions(mode);
        zip.start_file(name.as_str(), options).map_err(|e| e.to_string())?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

/// `cargo xtask fmus`.
pub fn build_and_pack_all() -> Result<Vec<PathBuf>, String> {
    run(cargo().args(["build", "--release", "--package", "skillfmu", "--lib"]))?;
    // The CLI learns the example skills packed into the skill FMUs (a separate invocation: `--lib`
    // would apply to it too and build nothing).
    run(cargo().args(["build", "--release", "--package", "skillfmu-cli"]))?;
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root().join("target"));
    let library = target.join("release/libskillfmu.so");
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    let mut written = Vec::new();
    for (xml, md) in model_descriptions()? {
        let out = out_dir.join(format!("{}.fmu", md.model_identifier()));
        let id = md.model_identifier();
        let mut extra: Vec<(PathBuf, String)> =
            default_skill(&md, &target)?.map(|s| (s, "model.json".to_string())).into_iter().collect();
        let mut files = Vec::new();
        if crate::mujoco::is_plant(id) {
            extra.push((crate::mujoco::default_scene(id, &target)?, "scene.xml".into()));
            files = crate::mujoco::wheel_files()?;
        }
        pack(&xml, &md, &library, &out, &extra, &files)?;
        eprintln!("xtask: wrote {}", out.display());
        written.push(out);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    #[test]
    fn every_skill_fmu_has_a_default_skill_recipe_and_no_other_fmu_has_one() {
        let mds = model_descriptions().unwrap();
        for (_, md) in &mds {
            let id = md.model_identifier();
            assert_eq!(md.takes_skill_model(), DEFAULT_SKILLS.iter().any(|(m, _)| *m == id), "{id}");
        }
        assert!(DEFAULT_SKILLS.iter().all(|(m, _)| mds.iter().any(|(_, md)| md.model_identifier() == *m)));
    }

    #[test]
    fn packing_is_reproducible_and_has_the_standard_layout() {
        let dir = std::env::temp_dir().join(format!("pack-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let library = dir.join("lib.so");
        std::fs::write(&library, b"\x7fELF not really a library").unwrap();
        let (xml, md) =
            model_descriptions().unwrap().into_iter().find(|(_, m)| m.model_identifier() == "PdBaseline").unwrap();
        let (a, b) = (dir.join("a.fmu"), dir.join("b.fmu"));
        pack(&xml, &md, &library, &a, &[], &[]).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1100)); // a clock tick would show in the bytes
        pack(&xml, &md, &library, &b, &[], &[]).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap(), "same inputs must give the same bytes");

        let mut zip = zip::ZipArchive::new(std::fs::File::open(&a).unwrap()).unwrap();
        let names: Vec<String> = (0..zip.len()).map(|i| zip.by_index(i).unwrap().name().to_string()).collect();
        for wanted in ["modelDescription.xml", "binaries/linux64/PdBaseline.so", "documentation/index.html"] {
            assert!(names.iter().any(|n| n == wanted), "{wanted} missing from {names:?}");
        }
        let mut text = String::new();
        zip.by_name("modelDescription.xml").unwrap().read_to_string(&mut text).unwrap();
        assert_eq!(text, xml, "the modelDescription is packed verbatim");
        assert_eq!(xml, std::fs::read_to_string(root().join("modelDescription/PdBaseline.xml")).unwrap());
        let mut doc = String::new();
        zip.by_name("documentation/index.html").unwrap().read_to_string(&mut doc).unwrap();
        assert!(doc.contains("<code>tau_max[7]</code>") && doc.contains(md.guid()));
        std::fs::remove_dir_all(dir).unwrap();
    }
}
