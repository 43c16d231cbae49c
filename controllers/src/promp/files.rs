//! The versioned JSON files of symmetric bimanual learning (docs/methods.md §H):
//! - [`ProMpFile`]: one arm's ProMP (§H.1), written by `skillfmu learn promp`;
//! - [`SurfaceFile`]: an estimated / refined symmetry surface with its per-demonstration parameter
//!   covariance and KL values (§H.4), written by `skillfmu learn symmetry`;
//! - [`SymmetricProMpFile`]: ProMP + surface (+ arm 2's base change), the `resources/model.json`
//!   that the SymmetricProMp FMU streams (§H.1–H.3), written by `skillfmu pack SymmetricProMp`.
//!
//! Every reader checks format and version first, so a file of the wrong kind is named as such
//! rather than reported as a missing field; then the content is validated.

use super::error::{invalid, PrompError};
use super::model::{LearnReport, ProMp};
use super::promp_symmetry::RigidTransform;
use super::symmetry::{Surface, SurfaceKind};
use nalgebra::Vector3;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

pub const PROMP_FORMAT: &str = "skillfmu-promp";
pub const SURFACE_FORMAT: &str = "skillfmu-symmetry-surface";
pub const SYMMETRIC_FORMAT: &str = "skillfmu-symmetric-promp";
pub const VERSION: u32 = 1;

/// Parses `text` as a file of `format` / [`VERSION`]; errors name `origin` (line:column for JSON).
fn read<T: DeserializeOwned>(text: &str, origin: &str, format: &str, what: &str) -> Result<T, PrompError> {
    let head: serde_json::Value = serde_json::from_str(text).map_err(|e| PrompError::NotJson {
        origin: origin.into(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    let found = head.get("format").and_then(|v| v.as_str()).unwrap_or("");
    if found != format {
        return Err(PrompError::WrongFormat {
            origin: origin.into(),
            kind: what.into(),
            found: found.into(),
            expected: format.into(),
        });
    }
    let version = head.get("version").and_then(|v| v.as_u64()).unwrap_or(0);
    if version != VERSION as u64 {
        return Err(PrompError::UnsupportedVersion {
            origin: origin.into(),
            kind: what.into(),
            version,
            supported: VERSION,
        });
    }
    serde_json::from_value(head).map_err(|e| PrompError::Malformed {
        origin: origin.into(),
        kind: what.into(),
        message: e.to_string(),
    })
}

fn positive_duration(duration: f64, origin: &str) -> Result<(), PrompError> {
    if !(duration > 0.0) || !duration.is_finite() {
        return Err(invalid!(origin, "duration = {duration} s must be positive and finite"));
    }
    Ok(())
}

/// One arm's ProMP with the demonstrations' mean duration (the ProMP lives in normalised time).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ProMpFile {
    pub format: String,
    pub version: u32,
    pub promp: ProMp,
    /// Mean duration of the demonstrations (s).
    pub duration: f64,
    pub report: LearnReport,
    #[serde(default)]
    pub provenance: Vec<String>,
}

impl ProMpFile {
    pub fn new(promp: ProMp, duration: f64, report: LearnReport, provenance: Vec<String>) -> Self {
        Self { format: PROMP_FORMAT.into(), version: VERSION, promp, duration, report, provenance }
    }
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a ProMP file serialises")
    }
    /// Reads and validates (the ProMP itself is validated while deserialising: dimensions, finite, SPD).
    pub fn from_json(text: &str, origin: &str) -> Result<Self, PrompError> {
        let f: Self = read(text, origin, PROMP_FORMAT, "ProMP file")?;
        positive_duration(f.duration, origin)?;
        Ok(f)
    }
}

/// A symmetry surface as estimated (and refined) by `skillfmu learn symmetry` (§H.4).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SurfaceFile {
    pub format: String,
    pub version: u32,
    /// The surface to use: the refined one when refinement ran, else the estimate.
    pub surface: Surface,
    /// The estimate from the two mean trajectories, before refinement.
    pub estimated: Surface,
    /// Per-demonstration parameter mean and unbiased covariance ([`Surface::params`] layout);
    /// absent when no demonstrations were given.
    pub params_mean: Option<Vec<f64>>,
    pub params_cov: Option<Vec<Vec<f64>>>,
    /// `KL(N₂ ‖ N_s1)` for the estimate and for `surface`.
    pub kl_estimated: f64,
    pub kl_final: f64,
    pub refined: bool,
    #[serde(default)]
    pub provenance: Vec<String>,
}

impl SurfaceFile {
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a surface file serialises")
    }
    pub fn from_json(text: &str, origin: &str) -> Result<Self, PrompError> {
        let f: Self = read(text, origin, SURFACE_FORMAT, "symmetry-surface file")?;
        f.surface.validate().map_err(|e| e.context(format!("{origin}: surface")))?;
        f.estimated.validate().map_err(|e| e.context(format!("{origin}: estimated")))?;
        if let (Some(m), Some(c)) = (&f.params_mean, &f.params_cov) {
            let n = f.surface.kind().n_params();
            if m.len() != n || c.len() != n || c.iter().any(|r| r.len() != n) {
                return Err(invalid!(
                    origin,
                    "params_mean / params_cov must have {n} / {n}x{n} entries for a {:?}",
                    f.surface.kind()
                ));
            }
        }
        Ok(f)
    }
}

/// What the SymmetricProMp FMU streams: arm 1's ProMP, the surface, optionally arm 2's base change.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SymmetricProMpFile {
    pub format: String,
    pub version: u32,
    pub promp: ProMp,
    pub surface: Surface,
    /// Coordinates of arm 2's base from the common frame, applied after the reflection (§H.3);
    /// none: arm 2 is streamed in the common frame.
    #[serde(default)]
    pub base_change: Option<RigidTransform>,
    /// Demonstrated duration (s), the default of the FMU's `duration` parameter.
    pub duration: f64,
    #[serde(default)]
    pub provenance: Vec<String>,
}

/// Grid on which [`SymmetricProMpFile::validate`] checks that the mean trajectory can be reflected.
pub const CHECK_POINTS: usize = 201;

impl SymmetricProMpFile {
    pub fn new(promp: ProMp, surface: Surface, duration: f64, provenance: Vec<String>) -> Result<Self, PrompError> {
        let f = Self {
            format: SYMMETRIC_FORMAT.into(),
            version: VERSION,
            promp,
            surface,
            base_change: None,
            duration,
            provenance,
        };
        f.validate("symmetric ProMP")?;
        Ok(f)
    }
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a symmetric ProMP file serialises")
    }
    pub fn from_json(text: &str, origin: &str) -> Result<Self, PrompError> {
        let f: Self = read(text, origin, SYMMETRIC_FORMAT, "symmetric ProMP model")?;
        f.validate(origin)?;
        Ok(f)
    }

    /// Surface and base change valid, duration positive, and the mean trajectory inside the region
    /// where the surface's map is defined (r < 2R for sphere / cylinder, §H.2) on [`CHECK_POINTS`].
    pub fn validate(&self, origin: &str) -> Result<(), PrompError> {
        self.surface.validate().map_err(|e| e.context(format!("{origin}: surface")))?;
        positive_duration(self.duration, origin)?;
        if let Some(t) = &self.base_change {
            t.validate().map_err(|e| e.context(format!("{origin}: base_change")))?;
        }
        check_reflectable(&self.promp, &self.surface).map_err(|e| e.context(origin))
    }
}

/// Fails, naming the normalised time, if the surface cannot reflect the mean trajectory.
pub fn check_reflectable(promp: &ProMp, surface: &Surface) -> Result<(), PrompError> {
    for (i, p) in promp.mean_trajectory(CHECK_POINTS)?.iter().enumerate() {
        surface
            .reflect_point(&Vector3::from(*p))
            .map_err(|e| PrompError::NotReflectable { s: i as f64 / (CHECK_POINTS - 1) as f64, source: Box::new(e) })?;
    }
    Ok(())
}

/// Parses `plane|sphere|cylinder`.
pub fn parse_kind(s: &str) -> Result<SurfaceKind, PrompError> {
    match s {
        "plane" => Ok(SurfaceKind::Plane),
        "sphere" => Ok(SurfaceKind::Sphere),
        "cylinder" => Ok(SurfaceKind::Cylinder),
        other => Err(PrompError::UnknownSurfaceKind { name: other.into() }),
    }
}
