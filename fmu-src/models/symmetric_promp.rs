//! `SymmetricProMp`: arm 1 streams a ProMP (controllers::promp, docs/methods.md §H.1) — its mean, or a
//! weight vector sampled once at initialization from `seed` — and arm 2 the reflection of arm 1's
//! motion through a plane, sphere or vertical cylinder (§H.2, differentiated in
//! controllers::promp::motion), optionally in arm 2's base frame (§H.3's base change).
//!
//! Time: the phase `s` advances by h / duration per step (so a change of the tunable `duration`
//! changes the speed without a jump) and holds at 1, where both arms stand still.
//! Surface: the model file's, or — with `surface_override` — the inputs, read at the start of each
//! step (held over [t, t + h]). A plane normal is **normalised** (with d), a zero one refused;
//! r ≤ 0 and arm 1 outside (0, 2R) of a curved surface's centre are refused with fmi2Error.
//! Everything is sized at initialization; fmi2DoStep does not allocate on success.

use super::resource_model::ResourceModel;
use super::{Instantiation, Model};
use crate::fmu_state::{decode, encode};
use crate::log;
use crate::logger::{Category, Logger};
use crate::model_info::tables::symmetric_pro_mp as var;
use crate::types::*;
use crate::values::Values;
use controllers::numerics::Rng;
use controllers::promp::files::{SymmetricProMpFile, CHECK_POINTS};
use controllers::promp::{EigenSampler, Motion, Surface, WeightMotion};
use nalgebra::Vector3;
use std::path::Path;

/// Outputs arm1.p, v, a, arm2.p, v, a (the slots of [`OUT`]).
type Cache = [f64; 18];

const OUT: [[usize; 3]; 6] = [var::ARM1_P, var::ARM1_V, var::ARM1_A, var::ARM2_P, var::ARM2_V, var::ARM2_A];

/// A plane normal shorter than this cannot be normalised meaningfully.
const MIN_NORMAL: f64 = 1e-9;

pub struct SymmetricProMp {
    file: ResourceModel<SymmetricProMpFile>,
    /// Arm 1's weights (mean or sample) with the basis buffers; built at initialization.
    motion: Option<WeightMotion>,
    /// Phase s ∈ [0, 1].
    s: f64,
    cache: Cache,
}

pub fn create(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(Box::new(SymmetricProMp { file: ResourceModel::new(inst), motion: None, s: 0.0, cache: [0.0; 18] }))
}

/// What the FMU state holds besides the values: (phase, arm 1's weights, the outputs).
type Saved = (f64, Vec<f64>, Cache);

/// The symmetric ProMP of a model file (the resource loader's parse step).
fn open(text: &str, path: &Path, log: &Logger) -> Result<SymmetricProMpFile, String> {
    let file = SymmetricProMpFile::from_json(text, &path.display().to_string())?;
    log!(
        log,
        Category::Events,
        "loaded symmetric ProMP {} ({} basis functions, duration {} s, surface {:?})",
        path.display(),
        file.promp.basis().n_basis,
        file.duration,
        file.surface
    );
    Ok(file)
}

impl SymmetricProMp {
    fn load(&mut self, v: &Values, log: &Logger) -> Result<(), String> {
        self.file.load(&v.string[var::MODEL], |text, path| open(text, path, log))
    }

    fn file(&self) -> Result<&SymmetricProMpFile, String> {
        self.file.get().ok_or_else(|| "no symmetric ProMP model loaded".to_string())
    }

    /// The surface in use for the step starting now (allocation-free unless it is refused). Inputs
    /// are finite here: the runtime refuses NaN / Inf in fmi2SetReal.
    fn surface(&self, v: &Values) -> Result<Surface, String> {
        let file = self.file()?;
        if !v.boolean[var::SURFACE_OVERRIDE] {
            return Ok(file.surface);
        }
        let r = v.real[var::SURFACE_R];
        let c = v.reals(&var::SURFACE_C);
        match v.integer[var::SURFACE_KIND] {
            1 => {
                let n = Vector3::from(v.reals(&var::SURFACE_N));
                if n.norm() < MIN_NORMAL {
                    return Err(format!(
                        "surface.n = [{}, {}, {}] has length {:e}: a plane normal must be non-zero (it is normalised, together with surface.d)",
                        n.x,
                        n.y,
                        n.z,
                        n.norm()
                    ));
                }
                Surface::plane(n, v.real[var::SURFACE_D]).map_err(|e| format!("surface.n / surface.d: {e}"))
            }
            k @ (2 | 3) => {
                if r <= 0.0 {
                    return Err(format!(
                        "surface.r = {r} refused: the {} radius must be > 0",
                        if k == 2 { "sphere" } else { "cylinder" }
                    ));
                }
                if k == 2 { Surface::sphere(Vector3::from(c), r) } else { Surface::cylinder([c[0], c[1]], r) }
                    .map_err(|e| format!("surface.c / surface.r: {e}"))
            }
            k => Err(format!("surface_kind = {k}: expected 1 (plane), 2 (sphere) or 3 (cylinder)")),
        }
    }

    fn duration(&self, v: &Values) -> Result<f64, String> {
        let d = v.real[var::DURATION];
        Ok(if d == 0.0 { self.file()?.duration } else { d })
    }

    /// Both arms at the current phase into the cache (§H.1 for arm 1, §H.2–H.3 for arm 2).
    fn compute(&mut self, v: &Values) -> Result<(), String> {
        let surface = self.surface(v)?;
        let duration = self.duration(v)?;
        let base = self.file()?.base_change;
        let s = self.s;
        let motion = self.motion.as_mut().ok_or_else(|| "not initialized".to_string())?;
        let mut arm1 = motion.at(s, duration);
        if s >= 1.0 {
            // Finished: hold the final position.
            arm1.v = Vector3::zeros();
            arm1.a = Vector3::zeros();
        }
        let mut arm2 = surface.reflect_motion(&arm1).map_err(|e| {
            let origin = match (v.boolean[var::SURFACE_OVERRIDE], surface) {
                (false, _) => format!("the model file's surface {surface:?}"),
                (true, Surface::Plane { n, d }) => {
                    format!("the surface inputs (surface_kind = 1, normalised surface.n = {n:?}, surface.d = {d})")
                }
                (true, Surface::Sphere { c, r }) => {
                    format!("the surface inputs (surface_kind = 2, surface.c = {c:?}, surface.r = {r})")
                }
                (true, Surface::Cylinder { c_xy, r }) => {
                    format!("the surface inputs (surface_kind = 3, surface.c[1..2] = {c_xy:?}, surface.r = {r})")
                }
            };
            format!("arm 2 at phase {s}: reflecting arm 1 through {origin}: {e}")
        })?;
        if let Some(t) = base {
            let r = t.rotation();
            arm2 = Motion { p: t.apply(&arm2.p), v: r * arm2.v, a: r * arm2.a };
        }
        for (k, x) in [arm1.p, arm1.v, arm1.a, arm2.p, arm2.v, arm2.a].iter().enumerate() {
            self.cache[3 * k..3 * k + 3].copy_from_slice(x.as_slice());
        }
        Ok(())
    }

    /// Arm 1's weights: the mean, or one sample with `seed` (§H.1, eigen-decomposition sampling).
    fn weights(&self, v: &Values, log: &Logger) -> Result<Vec<f64>, String> {
        let p = &self.file()?.promp;
        if !v.boolean[var::SAMPLE] {
            return Ok(p.mean_weights().to_vec());
        }
        let seed = v.integer[var::SEED];
        let w = EigenSampler::new(p.mean_weights(), p.cov_weights())?.sample(&mut Rng::new(seed as u64));
        let dist: f64 = w.iter().zip(p.mean_weights()).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        log!(log, Category::Events, "sample = true, seed = {seed}: weights drawn at |w - mu_w| = {dist:e}");
        Ok(w)
    }
}

impl Model for SymmetricProMp {
    fn enter_initialization(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.load(v, log)
    }

    fn initialize(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.load(v, log)?;
        let basis = self.file()?.promp.basis();
        self.motion = Some(WeightMotion::new(basis, self.weights(v, log)?)?);
        // The whole trajectory must be reflectable through the initial surface: refuse now rather
        // than fail in the middle of a run.
        let duration = self.duration(v)?;
        let surface = self.surface(v)?;
        let motion = self.motion.as_mut().unwrap();
        for i in 0..CHECK_POINTS {
            let s = i as f64 / (CHECK_POINTS - 1) as f64;
            let p = motion.at(s, duration).p;
            surface
                .reflect_point(&p)
                .map_err(|e| format!("arm 1 at phase {s:.3} cannot be reflected through {surface:?}: {e}"))?;
        }
        self.s = 0.0;
        self.compute(v)
    }

    fn evaluate(&mut self, v: &mut Values, _: &Logger) -> fmi2Status {
        if self.motion.is_none() {
            return fmi2OK; // before initialization: outputs keep their start values
        }
        for (k, slots) in OUT.iter().enumerate() {
            v.set_reals(slots, &[self.cache[3 * k], self.cache[3 * k + 1], self.cache[3 * k + 2]]);
        }
        v.real[var::PHASE] = self.s;
        v.boolean[var::DONE] = self.s >= 1.0;
        fmi2OK
    }

    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64, _: &Logger) -> Result<fmi2Status, String> {
        let previous = self.s;
        self.s = (self.s + h / self.duration(v)?).min(1.0);
        if let Err(e) = self.compute(v) {
            self.s = previous; // a refused step leaves the trajectory where it was
            return Err(e);
        }
        Ok(fmi2OK)
    }

    fn reset(&mut self) {
        self.motion = None;
        self.s = 0.0;
        self.cache = [0.0; 18];
    }

    /// `None` before initialization.
    fn save_state(&self, out: &mut Vec<u8>) {
        let saved: Option<Saved> = self.motion.as_ref().map(|m| (self.s, m.weights().to_vec(), self.cache));
        encode(&saved, out);
    }

    fn restore_state(&mut self, v: &Values, data: &[u8], log: &Logger) -> Result<(), String> {
        let Some((s, weights, cache)) = decode::<Option<Saved>>(data, "SymmetricProMp state")? else {
            // A state taken before initialization.
            self.reset();
            return Ok(());
        };
        if !(0.0..=1.0).contains(&s) || cache.iter().any(|x| !x.is_finite()) {
            return Err(format!("SymmetricProMp state: phase {s} or outputs invalid"));
        }
        let motion = |file: &mut SymmetricProMpFile| {
            WeightMotion::new(file.promp.basis(), weights).map_err(|e| format!("SymmetricProMp state: {e}"))
        };
        self.motion = Some(self.file.load_and(&v.string[var::MODEL], |t, p| open(t, p, log), motion)?);
        self.s = s;
        self.cache = cache;
        Ok(())
    }
}
