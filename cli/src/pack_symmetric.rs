//! `skillfmu pack SymmetricProMp --promp promp.json --surface surface.json [--arm2-base …]
//! [--out my.fmu] [--model-out model.json]`: arm 1's ProMP (`learn promp`) and the symmetry surface
//! (`learn symmetry`) → the FMU's `resources/model.json` (docs/methods.md §H.1–H.3), validated as the
//! FMU validates it (surface, duration, and that the mean trajectory can be reflected).
//! `--model-out` writes that model file too (for the FMU's `model` parameter, or `cargo xtask fmus`,
//! which packs the example before a base FMU exists).

use crate::cli::Numbers;
use crate::pack::{required, PackArgs};
use controllers::promp::{ProMpFile, RigidTransform, SurfaceFile, SymmetricProMpFile};
use nalgebra::{Matrix3, Vector3};

fn read(path: &str) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))
}

pub fn run(a: &PackArgs) -> Result<(), String> {
    if a.model.is_some() {
        return Err("pack SymmetricProMp: takes --promp and --surface, not --model".into());
    }
    let (promp_path, surface_path) = (required(a, &a.promp, "promp")?, required(a, &a.surface, "surface")?);
    let (out, model_out) = (a.out.as_deref(), a.model_out.as_deref());
    if out.is_none() && model_out.is_none() {
        return Err("pack SymmetricProMp: give --out (an FMU) and/or --model-out (its model file)".into());
    }
    let promp = ProMpFile::from_json(&read(promp_path)?, promp_path)?;
    let surface = SurfaceFile::from_json(&read(surface_path)?, surface_path)?;
    let provenance = [promp.provenance.clone(), surface.provenance.clone(), vec![crate::cli::provenance()]].concat();
    let mut model = SymmetricProMpFile::new(promp.promp, surface.surface, promp.duration, provenance)
        .map_err(|e| format!("pack SymmetricProMp: {promp_path} with {surface_path}: {e}"))?;
    if let Some(Numbers(v)) = &a.arm2_base {
        if v.len() != 12 {
            return Err(format!(
                "pack SymmetricProMp: --arm2-base needs 12 values (rotation row-major r11..r33, then tx,ty,tz), got {}",
                v.len()
            ));
        }
        let r = Matrix3::from_row_slice(&v[..9]);
        let t = RigidTransform::new(r, Vector3::new(v[9], v[10], v[11]))
            .map_err(|e| format!("pack SymmetricProMp: --arm2-base: {e}"))?;
        model.base_change = Some(t);
    }
    let text = model.to_json();
    SymmetricProMpFile::from_json(&text, "the packed model")?; // what the FMU will read back
    if let Some(m) = model_out {
        std::fs::write(m, &text).map_err(|e| format!("{m}: {e}"))?;
        eprintln!("pack: wrote {m} (SymmetricProMp model)");
    }
    if let Some(out) = out {
        let base = crate::pack::base("SymmetricProMp", a.base.as_deref())?;
        crate::pack::write_fmu(&base, out, text.into_bytes())?;
        eprintln!("pack: wrote {out} (SymmetricProMp with {promp_path} and {surface_path})");
    }
    Ok(())
}
