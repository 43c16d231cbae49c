//! The twelve packaged FMUs, unzipped once, and the library their calls go to: the in-process rlib
//! (default: the source under test, with each FMU's resources and bundled MuJoCo) or, with
//! SKILLFMU_FUZZ_LIBRARY=packaged, each FMU's own `binaries/linux64/*.so`.

use importer::md::{Causality, Initial, ModelDescription, VarType, Variability, Variable};
use importer::Fmi2Api;
use std::ffi::c_void;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub const MODELS: [&str; 12] = [
    "PdBaseline",
    "PdBaseline6",
    "AdmittanceFtc",
    "AdmittanceFtc6",
    "CartesianDmp",
    "BimanualDmp",
    "BimanualImpedance",
    "SymmetricProMp",
    "JointQuintic",
    "MujocoPlant",
    "MujocoPlant6",
    "MujocoPlantBimanual",
];

pub struct Library {
    pub api: Arc<Fmi2Api>,
}

impl Library {
    /// Any export of the library under test (the Model-Exchange functions are not in `api`).
    pub fn symbol(&self, name: &str) -> *const c_void {
        self.api.symbol(name).unwrap_or_else(|| super::model_exchange::in_process(name))
    }
}

pub struct Model {
    pub name: &'static str,
    pub md: ModelDescription,
    /// The unzipped FMU (resources/, binaries/).
    pub root: PathBuf,
    pub lib: Arc<Library>,
    /// The DefaultExperiment's stepSize.
    pub h: f64,
    /// Variables by type: Real, Integer, Boolean, String.
    pub by_type: [Vec<Variable>; 4],
    pub real_outputs: Vec<u32>,
}

pub fn type_index(ty: VarType) -> usize {
    match ty {
        VarType::Real => 0,
        VarType::Integer => 1,
        VarType::Boolean => 2,
        VarType::String => 3,
    }
}

impl Model {
    pub fn var(&self, ty: VarType, vr: u32) -> Option<&Variable> {
        self.by_type[type_index(ty)].iter().find(|v| v.value_reference == vr)
    }
    /// A valid instance through the importer (logging off, messages recorded).
    pub fn instance(&self, name: &str) -> Result<importer::Instance, importer::InstantiateFailure> {
        let cfg = importer::InstanceConfig {
            name: name.into(),
            fmu_type: importer::ffi::fmi2CoSimulation,
            guid: Some(self.md.guid().into()),
            resource_location: Some(self.uri()),
            visible: false,
            logging_on: false,
            record_log: true,
            null_logger: false,
            null_callbacks: false,
        };
        importer::Instance::instantiate(self.lib.api.clone(), None, &cfg)
    }
    pub fn uri(&self) -> String {
        url::Url::from_file_path(self.root.join("resources")).unwrap().to_string()
    }
}

/// The `initial` of a variable, with the default of FMI 2.0 §2.2.7 (table of causality ×
/// variability) where the attribute is absent.
pub fn initial(v: &Variable) -> Option<Initial> {
    if v.initial.is_some() {
        return v.initial;
    }
    match (v.causality, v.variability) {
        (Causality::Input | Causality::Independent, _) => None,
        (_, Variability::Constant) => Some(Initial::Exact),
        (Causality::Parameter, _) => Some(Initial::Exact),
        _ => Some(Initial::Calculated),
    }
}

/// The rows of the §4.2.4 table's conditions for fmi2Set*: whether `v` may be set in `st`.
pub fn settable(v: &Variable, st: super::standard::St) -> bool {
    use super::standard::St;
    if v.variability == Variability::Constant {
        return false;
    }
    let input = v.causality == Causality::Input;
    match st {
        St::Instantiated => input || matches!(initial(v), Some(Initial::Exact | Initial::Approx)),
        St::InitializationMode => input || initial(v) == Some(Initial::Exact),
        St::StepComplete => input || (v.causality == Causality::Parameter && v.variability == Variability::Tunable),
        _ => false,
    }
}

fn in_process() -> Arc<Library> {
    // SAFETY: the lookup returns the exports of the linked rlib, each of the standard's signature.
    let api = unsafe { Fmi2Api::from_lookup(importer::in_process_lookup!(skillfmu)) }.unwrap();
    Arc::new(Library { api: Arc::new(api) })
}

/// Unzips every FMU of target/fmu into `into` (unless done since it was packed) and describes it.
pub fn load_all(into: &Path) -> Vec<Model> {
    let packaged = std::env::var("SKILLFMU_FUZZ_LIBRARY").is_ok_and(|v| v == "packaged");
    let shared = (!packaged).then(in_process);
    MODELS
        .iter()
        .map(|&name| {
            let fmu = fmu_path(name);
            assert!(fmu.is_file(), "{} missing: build the FMUs with `cargo xtask fmus`", fmu.display());
            let root = into.join(name);
            let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
            let md_file = root.join("modelDescription.xml");
            if modified(&md_file) < modified(&fmu) {
                let _ = std::fs::remove_dir_all(&root);
                let file = std::fs::File::open(&fmu).unwrap();
                zip::ZipArchive::new(file).unwrap().extract(&root).unwrap();
                // The extracted files keep the archive's times: mark the extraction as new.
                std::fs::File::options()
                    .append(true)
                    .open(&md_file)
                    .unwrap()
                    .set_modified(std::time::SystemTime::now())
                    .unwrap();
            }
            let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
            let md = importer::parse_model_description(&xml, name).unwrap();
            let lib = match &shared {
                Some(l) => l.clone(),
                None => {
                    let so = root.join("binaries/linux64").join(format!("{name}.so"));
                    Arc::new(Library { api: Arc::new(Fmi2Api::load(&so).unwrap()) })
                }
            };
            let h = md.default_experiment.as_ref().and_then(|d| d.step_size).unwrap_or(1e-3);
            let mut by_type: [Vec<Variable>; 4] = Default::default();
            for v in &md.variables {
                by_type[type_index(v.ty)].push(v.clone());
            }
            let real_outputs =
                by_type[0].iter().filter(|v| v.causality == Causality::Output).map(|v| v.value_reference).collect();
            Model { name, md, root, lib, h, by_type, real_outputs }
        })
        .collect()
}

pub fn fmu_path(model: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    let target = if target.is_absolute() { target } else { root.join(target) };
    target.join("fmu").join(format!("{model}.fmu"))
}
