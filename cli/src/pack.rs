//! `skillfmu pack <ModelIdentifier> --model model.json --out my.fmu`: a packaged FMU with the
//! user's learned skill in `resources/model.json` (replacing the example skill it ships with).
//! `SymmetricProMp` is packed from a ProMP file and a surface file instead (`--promp`, `--surface`,
//! see [`crate::pack_symmetric`]). The controller FMUs are packed with the user's arm or rig
//! (`--robot`, `--rig`, see [`crate::pack_robot`]).

use crate::cli::{numbers, Numbers};
use clap::Args;
use controllers::dmp::bimanual_file::BimanualFile;
use controllers::dmp::skill::SkillModel;
use std::io::{Read, Write};
use std::path::PathBuf;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipArchive, ZipWriter};

/// Pack a learned model, or an arm, into a copy of a packaged FMU.
///
/// CartesianDmp and BimanualDmp take --model (from `learn dmp` / `learn bimanual`) and --out;
/// SymmetricProMp takes --promp and --surface (from `learn promp` / `learn symmetry`), and --out
/// and/or --model-out. PdBaseline and AdmittanceFtc take --robot (a skillfmu-robot/1 file; the
/// build for its joint count is chosen), BimanualImpedance --rig (a skillfmu-rig/1 file) and/or --sigma-profile, and --out:
/// the description becomes the FMU's default robot / rig. MujocoPlant (MujocoPlant6,
/// MujocoPlantBimanual) takes --scene [--assets] or --robot / --rig (a generated scene), and --out.
#[derive(Args, Debug)]
pub struct PackArgs {
    /// The FMU's model identifier: CartesianDmp, BimanualDmp, SymmetricProMp, PdBaseline,
    /// AdmittanceFtc, BimanualImpedance, MujocoPlant, MujocoPlant6 or MujocoPlantBimanual
    pub id: String,
    /// The skill model file (CartesianDmp, BimanualDmp)
    #[arg(long, value_name = "JSON")]
    pub model: Option<String>,
    /// The FMU to write
    #[arg(long, value_name = "FMU")]
    pub out: Option<String>,
    /// The packaged FMU to start from [default: ../fmu/<ID>.fmu beside this binary; for --robot,
    /// the build of the arm's joint count, e.g. ../fmu/PdBaseline6.fmu]
    #[arg(long, value_name = "FMU")]
    pub base: Option<String>,
    /// Arm 1's ProMP file (SymmetricProMp)
    #[arg(long, value_name = "JSON", help_heading = "SymmetricProMp")]
    pub promp: Option<String>,
    /// The symmetry surface file (SymmetricProMp)
    #[arg(long, value_name = "JSON", help_heading = "SymmetricProMp")]
    pub surface: Option<String>,
    /// Arm 2's base in arm 1's: rotation row-major r11..r33, then tx,ty,tz (SymmetricProMp)
    #[arg(
        long,
        value_name = "R11,..,R33,TX,TY,TZ",
        value_parser = numbers,
        allow_hyphen_values = true,
        help_heading = "SymmetricProMp"
    )]
    pub arm2_base: Option<Numbers>,
    /// Also write the model file (SymmetricProMp: for the FMU's `model` parameter)
    #[arg(long, value_name = "JSON", help_heading = "SymmetricProMp")]
    pub model_out: Option<String>,
    /// The arm the FMU controls by default (PdBaseline, AdmittanceFtc): a skillfmu-robot/1 file
    #[arg(long, value_name = "JSON", help_heading = "Controllers")]
    pub robot: Option<String>,
    /// The two-arm rig the FMU controls by default (BimanualImpedance): a skillfmu-rig/1 file;
    /// MujocoPlantBimanual: the rig whose scene it simulates
    #[arg(long, value_name = "JSON", help_heading = "Controllers")]
    pub rig: Option<String>,
    /// The stiffness profile Σ(x) the FMU adapts with by default (BimanualImpedance): a file from
    /// `skillfmu learn sigma-profile`, packed as resources/sigma_profile.json
    #[arg(long, value_name = "JSON", help_heading = "Controllers")]
    pub sigma_profile: Option<String>,
    /// The MJCF scene the plant simulates (MujocoPlant*; or --robot / --rig: a generated one)
    #[arg(long, value_name = "XML", help_heading = "MujocoPlant")]
    pub scene: Option<String>,
    /// A folder of files the scene refers to (meshes, textures, includes), packed beside it in resources/
    #[arg(long, value_name = "DIR", help_heading = "MujocoPlant")]
    pub assets: Option<String>,
}

/// The value of `--flag`, which this FMU needs.
pub fn required<'a>(a: &PackArgs, value: &'a Option<String>, flag: &str) -> Result<&'a str, String> {
    value.as_deref().ok_or_else(|| format!("pack {}: --{flag} is required", a.id))
}

/// The packaged FMU to start from: `--base`, else `../fmu/<Id>.fmu` beside this binary
/// (`target/release/skillfmu` → `target/fmu/`).
pub fn base(id: &str, given: Option<&str>) -> Result<PathBuf, String> {
    if let Some(b) = given {
        return Ok(PathBuf::from(b));
    }
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let guess = exe.parent().and_then(|d| d.parent()).map(|d| d.join("fmu").join(format!("{id}.fmu")));
    guess.filter(|p| p.is_file()).ok_or_else(|| {
        format!("pack: no packaged {id}.fmu found beside this binary; give --base (build it with `cargo xtask fmus`)")
    })
}

pub fn run(a: &PackArgs) -> Result<(), String> {
    let id = a.id.as_str();
    if id.starts_with("MujocoPlant") {
        return crate::pack_plant::run(a);
    }
    if a.scene.is_some() || a.assets.is_some() {
        return Err(format!("pack {id}: --scene and --assets are for the MujocoPlant FMUs"));
    }
    if a.robot.is_some() || a.rig.is_some() || a.sigma_profile.is_some() {
        return crate::pack_robot::run(a);
    }
    let skill_fmus = model_description::repository::skill_fmus()?; // the FMUs with a `model` parameter
    if !skill_fmus.iter().any(|m| m == id) {
        return Err(format!(
            "pack: {id} does not take a skill model; expected one of {} (PdBaseline and AdmittanceFtc take --robot, BimanualImpedance --rig)",
            skill_fmus.join(", ")
        ));
    }
    if id == "SymmetricProMp" {
        return crate::pack_symmetric::run(a);
    }
    if a.promp.is_some() || a.surface.is_some() || a.arm2_base.is_some() || a.model_out.is_some() {
        return Err(format!("pack {id}: --promp, --surface, --arm2-base and --model-out are for SymmetricProMp"));
    }
    let (model_path, out) = (required(a, &a.model, "model")?, required(a, &a.out, "out")?);
    let text = std::fs::read_to_string(model_path).map_err(|e| format!("{model_path}: {e}"))?;
    match id {
        "BimanualDmp" => {
            BimanualFile::from_json(&text, model_path)?; // learned by `skillfmu learn bimanual`
        }
        "CartesianDmp" => {
            let model = SkillModel::from_json(&text, model_path)?;
            if model.position.is_none() || model.orientation.is_none() {
                return Err(format!("{model_path}: {id} needs a skill with position and orientation (learn it from x,y,z and qw,qx,qy,qz columns)"));
            }
        }
        // A new skill FMU in modelDescription/ needs its model-file check here before it can be packed.
        other => return Err(format!("pack: no model-file check for {other} yet")),
    }
    let base = base(id, a.base.as_deref())?;
    write_fmu(&base, out, text.into_bytes())?;
    eprintln!("pack: wrote {out} ({id} with {model_path})");
    Ok(())
}

/// Copies the FMU `base` to `out` with `model` as `resources/model.json` (reproducible: fixed
/// entry order, timestamps and permissions). `out` may be `base` itself: it is read first.
pub fn write_fmu(base: &std::path::Path, out: &str, model: Vec<u8>) -> Result<(), String> {
    write_entries(read_entries(base)?, out, vec![("resources/model.json".into(), model)])
}

/// The files of the FMU archive `base`: `(name, bytes, unix mode)`, in archive order.
pub fn read_entries(base: &std::path::Path) -> Result<Vec<(String, Vec<u8>, u32)>, String> {
    let file = std::fs::File::open(base).map_err(|e| format!("{}: {e}", base.display()))?;
    let mut archive = ZipArchive::new(file).map_err(|e| format!("{}: not an FMU archive: {e}", base.display()))?;
    let mut entries = Vec::new();
    for i in 0..archive.len() {
        let mut f = archive.by_index(i).map_err(|e| e.to_string())?;
        if f.is_dir() {
            continue;
        }
        let mut data = Vec::new();
        f.read_to_end(&mut data).map_err(|e| e.to_string())?;
        entries.push((f.name().to_string(), data, f.unix_mode().unwrap_or(0o644)));
    }
    Ok(entries)
}

/// Writes the archive `out`: `entries` without the names `replace` gives, then `replace` (mode
/// 0644), with fixed timestamps (reproducible).
pub fn write_entries(
    entries: Vec<(String, Vec<u8>, u32)>,
    out: &str,
    replace: Vec<(String, Vec<u8>)>,
) -> Result<(), String> {
    let mut entries: Vec<(String, Vec<u8>, u32)> =
        entries.into_iter().filter(|(n, _, _)| !replace.iter().any(|(r, _)| r == n)).collect();
    entries.extend(replace.into_iter().map(|(n, d)| (n, d, 0o644)));
    let out_file = std::fs::File::create(out).map_err(|e| format!("{out}: {e}"))?;
    let mut zip = ZipWriter::new(out_file);
    for (name, data, mode) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(mode & 0o777);
        zip.start_file(name.as_str(), options).map_err(|e| e.to_string())?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}
